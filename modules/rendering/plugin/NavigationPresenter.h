#pragma once
/// \file NavigationPresenter.h
/// What the endoscopic view and the overview share, between the study and the widgets: the path
/// being flown (a PathItem of the study), the intensity volume rendered, the path's lumen and
/// surface (the study's LumenItem and SurfaceItem), and the endoscope camera, which
/// nav::NavigationController owns and moves (the paper's planned, guided and manual navigation;
/// modes, collision, autopilot and keyframes are its, see NavigationController.h and
/// Navigator.h).
///
/// The presenter is the thin Qt side of it: a 16 ms QTimer ticks the controller while the
/// autopilot or a keyframe playback runs, the controller's changes become Qt signals, the views'
/// keys and buttons become controller commands, and a moving / resting state drives the
/// endoscopic view's adaptive refinement. It needs no widget: what it needs from the workstation
/// (the study, the slice views' crosshair) comes through NavigationHost, so it runs under a
/// QCoreApplication in a test.
///
/// Derived data: a path computed by the Centerline pane names its LumenItem and SurfaceItem
/// (PathData::lumenId / surfaceId); the presenter only builds the collision field
/// (nav::MaskClearance) from the lumen, in a background job of its own. A path without them (a
/// PATH.json read from a file) gets them here: the lumen prepared from the path's mask (its
/// provenance's source, else the study's first label map) by path::prepareLumen with the path's
/// preparation, the surface by surface::extractSurface, both published as study items (undoable)
/// and named in the path. The study's aboutToClear() stops the job and the timers and forgets the
/// path and all that goes with it; with several volumes open, only the active volume's paths
/// are flown.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <QVector3D>
#include <memory>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "viren/core/DerivedItems.h"
#include "viren/core/PathItem.h"
#include "viren/nav/NavigationController.h"

namespace viren {

class BackgroundJob;
class Study;
class Volume;

/// What the presenter needs from the workstation around it (no widgets): the study, and the
/// slice views' crosshair that follows the camera.
class NavigationHost {
 public:
  virtual ~NavigationHost() = default;
  virtual Study& study() = 0;
  /// Moves the slice views' crosshair to `worldMm` (LPS mm).
  virtual void setCrosshair(const Vec3& worldMm) = 0;
};

class NavigationPresenter : public QObject {
  Q_OBJECT
  // For tests and scripting, through Qt's meta-object system (the plugin's classes are not
  // linked into other binaries).
  Q_PROPERTY(double pathPosition READ pathPosition)
  Q_PROPERTY(double pathLength READ pathLength)
  Q_PROPERTY(int direction READ direction)
  Q_PROPERTY(int mode READ modeIndex)
  Q_PROPERTY(bool autopilot READ autopilotRunning)
  Q_PROPERTY(bool prepared READ prepared)
  Q_PROPERTY(bool moving READ moving)
  Q_PROPERTY(double fieldOfView READ fieldOfView)
  Q_PROPERTY(int keyframeCount READ keyframeCount)
  Q_PROPERTY(QVector3D cameraPosition READ cameraPosition)
  Q_PROPERTY(QVector3D cameraForward READ cameraForward)
  Q_PROPERTY(QVector3D cameraUp READ cameraUp)
 public:
  using Mode = nav::NavigationMode;

  /// `host` must outlive the presenter.
  explicit NavigationPresenter(NavigationHost& host);
  ~NavigationPresenter() override;
  Study& study() { return host_.study(); }

  // --- the path and what goes with it --------------------------------------------------------
  struct PathChoice {
    ItemId id = 0;
    QString name;
  };
  /// The path items of the active volume (and those of no volume), in study order.
  std::vector<PathChoice> pathChoices() const;
  /// The path flown (0: none). By default the newest path item of the active volume.
  ItemId pathItem() const { return pathId_; }
  void setPathItem(ItemId id);
  /// Reads a PATH.json (viren-cli centerline) into the study (a path of the active volume) and
  /// flies along it; a message via failed() when it cannot be read.
  Q_INVOKABLE void openPathFile(const QString& file);
  /// The path's content (null without a path).
  const PathData* path() const { return path_ ? &path_->data() : nullptr; }
  std::shared_ptr<const nav::PathFrames> frames() const { return controller_.path(); }
  /// The intensity volume rendered in the endoscopic view: the study's active volume.
  std::shared_ptr<const Volume> volume() const;
  /// The path's lumen (null until it is known or prepared).
  std::shared_ptr<const LumenItem> lumen() const { return lumen_; }
  /// Whether the navigation can be prepared: the path has a lumen, or a mask to prepare it from.
  bool canPrepare() const { return lumen_ || mask_; }
  /// The collision field, null until its background job has finished (or without a lumen).
  std::shared_ptr<const nav::Clearance> clearance() const { return controller_.clearance(); }
  /// The lumen surface (world mm), null until known or built.
  vtkSmartPointer<vtkPolyData> surface() const;
  double surfaceAreaMm2() const { return surface_ ? surface_->areaMm2() : 0.0; }
  /// The volume the surface mesh encloses, ml.
  double surfaceEnclosedVolumeMl() const { return surface_ ? surface_->enclosedVolumeMl() : 0.0; }
  /// The lumen's voxel volume with its cavities filled, ml (0 without a lumen).
  double lumenVolumeMl() const { return lumen_ ? lumen_->volumeMl() : 0.0; }
  /// True while the collision field (and what the path lacks of its lumen and surface) is
  /// computed (a background job of the presenter's own, with progress and cancel in the pane).
  bool preparing() const { return prepJob_ != nullptr; }
  /// True while the preparation is in a stage that cannot report a fraction (the distance
  /// field): the pane shows a busy bar then.
  bool preparationBusy() const;
  void cancelPreparation();
  /// Starts the preparation again (after it was canceled or failed).
  void prepare();
  /// Lumen radius along the path at the camera (mm), or 0 when unknown.
  double radiusAtCamera() const;

  // --- the camera (nav::NavigationController's) -----------------------------------------------
  const nav::Camera& camera() const { return controller_.camera(); }
  double pathPosition() const { return controller_.pathPosition(); }
  int direction() const { return controller_.direction(); }
  /// Vertical field of view of the endoscopic view, degrees (30 .. 140), and its aspect ratio
  /// (width / height); the overview draws the frustum with them.
  double fieldOfView() const { return fov_; }
  void setFieldOfView(double degrees);
  double aspect() const { return aspect_; }
  void setAspect(double widthOverHeight);

  Mode mode() const { return controller_.mode(); }
  /// Switches the navigation mode; a mode that needs the collision field before it is ready, or
  /// without a lumen, is refused with a message via failed().
  void setMode(Mode m);
  static QString modeName(Mode m);
  bool collision() const { return controller_.collision(); }
  void setCollision(bool on);  ///< manual flight only
  double minClearanceMm() const { return controller_.minClearanceMm(); }

  double speed() const { return controller_.speed(); }  ///< autopilot, mm/s
  void setSpeed(double mmPerSecond) { controller_.setSpeed(mmPerSecond); }
  bool autopilotRunning() const { return controller_.autopilotRunning(); }
  /// Space: starts or stops the autopilot (along the path; in manual flight: along the view).
  void toggleAutopilot() { controller_.toggleAutopilot(); }
  void stopAutopilot() { controller_.stopAutopilot(); }
  /// R: reverses the direction along the path (the view turns around).
  void reverse() { controller_.reverse(); }
  /// Page Up / Page Down: along the path by `mm` in the current direction (negative: back).
  void stepAlongPath(double mm) { controller_.stepAlongPath(mm); }
  /// Arrows / WASD: a move in camera axes (x right, y up, z forward), mm.
  void moveLocal(const nav::dvec3& mm) { controller_.move(mm); }
  /// Turns the view (radians, camera axes; positive yaw left, positive pitch up).
  void turn(double yaw, double pitch, double roll = 0) { controller_.turn(yaw, pitch, roll); }
  /// To arc length s on the path (clamped), looking along the path in the current direction.
  void jumpToPath(double s) { controller_.jumpTo(s); }
  /// Puts the slice views' crosshair on a point picked in 3D (a wall or surface point), without
  /// moving the camera: the slices show it, and the panes that take the crosshair (the
  /// Centerline pane's Set start / target here) use it.
  void setCrosshairAt(const Vec3& worldMm) { host_.setCrosshair(worldMm); }
  /// To the path point nearest to `world` (overview clicks).
  void jumpToNearest(const Vec3& world) {
    controller_.jumpToNearest({world[0], world[1], world[2]});
  }
  /// Looks along the path again, the turn undone (keeps the position on the path).
  void lookAlongPath() { controller_.lookAlongPath(); }
  /// An input device's velocity command (NavigationController::drive, in the mode that is on).
  /// What it cannot do (the wall, the path's end; at most once a second) comes as driveRefused,
  /// not failed: a status-bar line, not a message box, for a device held there.
  void drive(const nav::dvec3& translationMmPerS, const nav::dvec3& rotationRadPerS,
             double seconds) {
    driving_ = true;
    controller_.drive(translationMmPerS, rotationRadPerS, seconds);
    driving_ = false;
  }
  /// Runs `f` (an input device's button action) with its refusals reported as driveRefused, as
  /// drive()'s are: a status-bar line, not a message box.
  template <typename F>
  void asDevice(F&& f) {
    const bool was = driving_;
    driving_ = true;
    f();
    driving_ = was;
  }
  /// Puts the camera at a stored pose (a finding's): NavigationController::setCamera.
  void setCameraPose(const nav::Camera& c) { controller_.setCamera(c); }
  /// M in the endoscopic view: asks for a finding at the wall point under the mouse (the view's
  /// owner picks it and asks NavigationPosition::requestFinding; FindingLink.h).
  void requestFindingMark() { emit findingMarkRequested(); }

  // The same, as the properties above give them.
  double pathLength() const { return frames() ? frames()->length() : 0.0; }
  int modeIndex() const { return static_cast<int>(mode()); }
  bool prepared() const { return clearance() != nullptr; }
  int keyframeCount() const { return static_cast<int>(keyframes().size()); }
  QVector3D cameraPosition() const;
  QVector3D cameraForward() const;
  QVector3D cameraUp() const;
  /// Invokable forms for tests (QMetaObject::invokeMethod).
  Q_INVOKABLE void jumpTo(double s) { jumpToPath(s); }
  Q_INVOKABLE void setModeIndex(int m) { setMode(static_cast<Mode>(m)); }

  // --- keyframes --------------------------------------------------------------------------------
  const std::vector<nav::Keyframe>& keyframes() const { return controller_.keyframes().keys(); }
  void storeKeyframe() { controller_.storeKeyframe(); }
  void clearKeyframes() { controller_.clearKeyframes(); }
  /// A saved flight put back (NavigationController::restore); false while its mode must wait.
  bool restoreFlight(const nav::Camera& c, int direction, Mode m,
                     const std::vector<nav::Keyframe>& keys) {
    return controller_.restore(c, direction, m, keys);
  }
  /// Plays the stored poses, `secondsPerKey` from one to the next; false with fewer than two.
  bool playKeyframes(double secondsPerKey = 2.0) {
    return controller_.playKeyframes(secondsPerKey);
  }
  bool playingKeyframes() const { return controller_.playingKeyframes(); }

  /// True while the camera moves (the autopilot or keyframes run, or a move in the last 250 ms):
  /// the endoscopic view renders coarse then and refines once it rests.
  bool moving() const { return moving_; }

  bool followSlices() const { return followSlices_; }
  void setFollowSlices(bool on);

 signals:
  /// Another path, or the path's content changed (the camera was placed at its start).
  void pathChanged();
  void surfaceChanged();
  void clearanceChanged();
  void preparingChanged(bool preparing);
  void preparationProgress(double fraction, const QString& message);
  /// The camera moved or turned.
  void cameraChanged();
  void movingChanged(bool moving);
  /// Mode, autopilot, speed, direction, field of view, keyframes or options changed.
  void stateChanged();
  /// Something the user asked for could not be done; `message` says why.
  void failed(const QString& message);
  /// A device's motion the mode did not make (drive()).
  void driveRefused(const QString& message);
  /// M was pressed in the endoscopic view (requestFindingMark).
  void findingMarkRequested();

 private:
  void connectStudy();
  /// Whether the presenter flies `id` (a path of the active volume, or of no volume).
  bool flies(ItemId id) const;
  /// The newest path it flies, 0 when none.
  ItemId newestPath() const;
  void rebuildFromPath();
  /// Drops a running preparation (its result would be for another path).
  void dropPreparation();
  /// Forgets the path and all that goes with it (the study is being closed).
  void forget();
  /// The path's lumen and surface items, when it names them and they are in the study.
  void resolveDerivedItems();
  void startBackgroundWork();
  struct Prepared;
  /// Takes a finished preparation: the field, and the lumen and surface it made, published.
  void adopt(const Prepared& out);
  /// The camera moved: the crosshair follows, the view knows it moves.
  void onCameraChanged();
  void markMoved();
  /// The timer runs exactly while the controller wants ticks.
  void syncTimer();
  void tick();
  /// Why the collision field is not there for `what` (being computed, not prepared, no lumen).
  QString fieldMissingMessage(const QString& what) const;
  /// The mask a lumen is prepared from: the path's source mask, else the study's first label
  /// map (a snapshot: the label map may be edited while the job reads it); its item in `id`.
  std::shared_ptr<const Volume> maskForLumen(ItemId& id) const;

  NavigationHost& host_;
  nav::NavigationController controller_;
  ItemId pathId_ = 0;
  bool pathChosen_ = false;  ///< the user picked a path (else the newest one is followed)
  bool publishing_ = false;  ///< the presenter itself updates the path's item ids
  std::shared_ptr<const PathItem> path_;
  std::shared_ptr<const LumenItem> lumen_;
  std::shared_ptr<const SurfaceItem> surface_;
  std::shared_ptr<const Volume> mask_;  ///< to prepare the lumen from, when the path has none
  ItemId maskId_ = 0;
  unsigned generation_ = 0;  ///< invalidates background results for an older path
  BackgroundJob* prepJob_ = nullptr;

  double fov_ = 100, aspect_ = 1;
  QTimer timer_;  ///< autopilot / keyframe playback ticks
  QElapsedTimer clock_;
  QTimer restTimer_;  ///< fires 250 ms after the last move
  bool moving_ = false;
  bool driving_ = false;  ///< inside drive(): a refusal is driveRefused
  bool followSlices_ = true;
};

}  // namespace viren
