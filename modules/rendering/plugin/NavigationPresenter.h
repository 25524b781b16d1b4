#pragma once
/// \file NavigationSession.h
/// What the endoscopic view and the overview share: the path being flown (a PathItem of the
/// study), the intensity volume rendered, the lumen's collision field and surface mesh, and the
/// endoscope camera with the four ways to move it (the paper's planned, guided and manual
/// navigation):
/// - Planned: the camera sits on the path looking along it (forward or backward); the autopilot
///   (Space) runs it at a speed in mm/s, Page Up/Down step, R reverses; the view may be turned
///   away from the path direction and the turn is kept as the camera moves on.
/// - Guided on path: the position stays on the path, the view turns freely (nav::GuidedNavigator
///   OnPath); moves along the view count by their component along the path.
/// - Guided soft: the camera may leave the path but is pulled back to it while the walls push it
///   away; it never gets closer to the wall than the minimum clearance.
/// - Manual: free flight with six degrees of freedom, collision with the wall optional.
/// Guided modes and manual flight with collision need the lumen mask (the path's, else the
/// study's first label map); its distance field is computed in a background job when a path is
/// chosen. The slice views' crosshair follows the camera (optional). Keyframes store camera
/// poses and play them back smoothly (Catmull-Rom positions, slerp orientations).

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <QVector3D>
#include <memory>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "logic/Navigation.h"
#include "viren/core/PathItem.h"

namespace viren {

class BackgroundJob;
class Study;
class Volume;
struct UiContext;

class NavigationSession : public QObject {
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
  enum class Mode { Planned = 0, GuidedOnPath = 1, GuidedSoft = 2, Manual = 3 };

  explicit NavigationSession(UiContext& ui);
  ~NavigationSession() override;
  UiContext& ui() { return ui_; }

  // --- the path and what goes with it --------------------------------------------------------
  struct PathChoice {
    ItemId id = 0;
    QString name;
  };
  /// The study's path items, in study order.
  std::vector<PathChoice> pathChoices() const;
  /// The path flown (0: none). By default the newest path item of the study.
  ItemId pathItem() const { return pathId_; }
  void setPathItem(ItemId id);
  /// Reads a PATH.json (viren-cli centerline) into the study and flies along it; a message via
  /// failed() when it cannot be read.
  Q_INVOKABLE void openPathFile(const QString& file);
  /// The path's content (null without a path).
  const PathData* path() const { return path_ ? &path_->data() : nullptr; }
  std::shared_ptr<const nav::PathFrames> frames() const { return frames_; }
  /// The intensity volume rendered in the endoscopic view: the study's active volume.
  std::shared_ptr<const Volume> volume() const;
  /// The lumen mask used for collision and the surface (the path's, else the study's first label
  /// map), null when there is none.
  std::shared_ptr<const Volume> lumenMask() const { return mask_; }
  /// The collision field, null until its background job has finished (or without a mask).
  std::shared_ptr<const nav::Clearance> clearance() const { return clearance_; }
  /// The lumen surface (world mm), null until built.
  vtkSmartPointer<vtkPolyData> surface() const { return surface_; }
  double surfaceAreaMm2() const { return surfaceArea_; }
  double surfaceVolumeMl() const { return surfaceVolume_; }
  /// True while the collision field and surface are computed (a background job of the session's
  /// own, with progress and cancel in the pane).
  bool preparing() const { return prepJob_ != nullptr; }
  /// True while the preparation is in a stage that cannot report a fraction (the distance
  /// field): the pane shows a busy bar then.
  bool preparationBusy() const;
  void cancelPreparation();
  /// Starts the preparation again (after it was canceled or failed).
  void prepare();
  /// Lumen radius along the path at the camera (mm), or 0 when unknown.
  double radiusAtCamera() const;

  // --- the camera -------------------------------------------------------------------------------
  const nav::Camera& camera() const { return camera_; }
  /// Arc length of the path point nearest to the camera, mm (0 without a path).
  double pathPosition() const { return s_; }
  /// +1 forward along the path, -1 backward (autopilot and Page Up/Down).
  int direction() const { return direction_; }
  /// Vertical field of view of the endoscopic view, degrees (30 .. 140), and its aspect ratio
  /// (width / height); the overview draws the frustum with them.
  double fieldOfView() const { return fov_; }
  void setFieldOfView(double degrees);
  double aspect() const { return aspect_; }
  void setAspect(double widthOverHeight);

  Mode mode() const { return mode_; }
  /// Switches the navigation mode, keeping the camera where it can (guided modes start at the
  /// nearest path point). A mode that needs the collision field before it is ready, or without a
  /// mask, is refused with a message via failed().
  void setMode(Mode m);
  static QString modeName(Mode m);
  bool collision() const { return collision_; }
  void setCollision(bool on);  ///< manual flight only
  double minClearanceMm() const { return minClearance_; }

  double speed() const { return speed_; }  ///< autopilot, mm/s
  void setSpeed(double mmPerSecond);
  bool autopilotRunning() const { return timer_.isActive() && !playingKeys_; }
  /// Space: starts or stops the autopilot (along the path; in manual flight: along the view).
  void toggleAutopilot();
  void stopAutopilot();
  /// R: reverses the direction along the path (the view turns around).
  void reverse();
  /// Page Up / Page Down: along the path by `mm` in the current direction (negative: back).
  void stepAlongPath(double mm);
  /// Arrows / WASD: a move in camera axes (x right, y up, z forward), mm.
  void moveLocal(const nav::dvec3& mm);
  /// Turns the view (radians, camera axes; positive yaw left, positive pitch up).
  void turn(double yaw, double pitch, double roll = 0);
  /// To arc length s on the path (clamped), looking along the path in the current direction.
  void jumpToPath(double s);
  /// To the path point nearest to `world` (overview clicks).
  void jumpToNearest(const Vec3& world);
  /// Looks along the path again, the turn undone (keeps the position on the path).
  void lookAlongPath();

  // The same, as the properties above give them.
  double pathLength() const { return frames_ ? frames_->length() : 0.0; }
  int modeIndex() const { return static_cast<int>(mode_); }
  bool prepared() const { return clearance_ != nullptr; }
  int keyframeCount() const { return static_cast<int>(keys_.size()); }
  QVector3D cameraPosition() const;
  QVector3D cameraForward() const;
  QVector3D cameraUp() const;
  /// Invokable forms for tests (QMetaObject::invokeMethod).
  Q_INVOKABLE void jumpTo(double s) { jumpToPath(s); }
  Q_INVOKABLE void setModeIndex(int m) { setMode(static_cast<Mode>(m)); }

  // --- keyframes --------------------------------------------------------------------------------
  const std::vector<nav::Keyframe>& keyframes() const { return keys_; }
  void storeKeyframe();
  void clearKeyframes();
  /// Plays the stored poses, `secondsPerKey` from one to the next; false with fewer than two.
  bool playKeyframes(double secondsPerKey = 2.0);
  bool playingKeyframes() const { return playingKeys_; }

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

 private:
  void rebuildFromPath();
  void startBackgroundWork();
  /// The camera moved; `s` its path position when known (else the nearest path point's).
  void setCamera(const nav::Camera& c, double s = -1);
  void markMoved();
  /// Stops a keyframe playback (navigation input takes over from the pose reached).
  void interruptKeyframes();
  /// The nearest position on the path to arc length s that keeps the minimum clearance (throws
  /// viren::Error when none does).
  nav::dvec3 pathPointKeepingClearance(double s) const;
  /// Manual flight from `c`; a message (and the camera kept) when `c` is not allowed.
  void placeManual(const nav::Camera& c);
  /// Why the collision field is not there for `what` (being computed, not prepared, no mask).
  QString fieldMissingMessage(const QString& what) const;
  /// Planned mode: the path frame at s_ in the current direction, turned by the view offset.
  nav::Camera plannedCamera() const;
  void tick();
  void rebuildNavigators(Mode m);
  std::shared_ptr<const Volume> studyMask() const;

  UiContext& ui_;
  ItemId pathId_ = 0;
  bool pathChosen_ = false;  ///< the user picked a path (else the newest one is followed)
  std::shared_ptr<const PathItem> path_;
  std::shared_ptr<const nav::PathFrames> frames_;
  std::shared_ptr<const Volume> mask_;
  std::shared_ptr<const nav::Clearance> clearance_;
  vtkSmartPointer<vtkPolyData> surface_;
  double surfaceArea_ = 0, surfaceVolume_ = 0;
  unsigned generation_ = 0;  ///< invalidates background results for an older path
  BackgroundJob* prepJob_ = nullptr;

  nav::Camera camera_;
  nav::dquat viewOffset_{1, 0, 0, 0};  ///< planned mode: the turn relative to the path frame
  double s_ = 0;
  int direction_ = 1;
  double fov_ = 100, aspect_ = 1;
  Mode mode_ = Mode::Planned;
  bool collision_ = true;
  double minClearance_ = 0.5;
  double speed_ = 10;
  std::unique_ptr<nav::GuidedNavigator> guided_;
  std::unique_ptr<nav::ManualNavigator> manual_;

  std::vector<nav::Keyframe> keys_;
  bool playingKeys_ = false;
  double keyTime_ = 0;

  QTimer timer_;  ///< autopilot / keyframe playback ticks
  QElapsedTimer clock_;
  QTimer restTimer_;  ///< fires 250 ms after the last move
  bool moving_ = false;
  bool followSlices_ = true;
};

}  // namespace viren
