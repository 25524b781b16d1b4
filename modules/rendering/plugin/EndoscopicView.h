#pragma once
/// \file EndoscopicView.h
/// The endoscopic view (VTK in a QVTKOpenGLNativeWidget): perspective direct volume rendering of
/// the study's volume from the NavigationPresenter's camera (render::EndoscopicVolume: GPU ray
/// casting, air / contrast presets, shading), or the lumen's surface mesh from the same camera,
/// or both side by side for comparison.
///
/// Interactive quality (adaptive refinement): while the camera moves the rays take a coarse step
/// and the image is cast at half resolution; 250 ms after the last move one full-quality frame
/// follows. With a subvolume set, only the voxels in a box around the camera go to the GPU (it
/// follows the camera). A frame-time readout sits in the bottom-left corner (toggle). Stereo:
/// anaglyph (red/cyan) or side by side, through VTK's stereo modes.
///
/// Keys (the view takes the keyboard focus on click): Up/W forward, Down/S back, Left/A and
/// Right/D turn, Q/E up/down, Shift+A/D sideways, Z/X roll, Page Up/Down along the path, Space
/// autopilot, R reverse, Home look along the path, V the next stereo mode, H the HUD; Shift moves
/// five times farther. Each is a KeyBindings command (context kEndoscopicView, id
/// "endoscopic.forward" ...; EndoscopicViewKeys.cpp), so the reader can rebind them. Mouse: left
/// drag turns the view, wheel moves forward and back. Ctrl+click on the wall twice measures the
/// 3D distance between the two wall points (a polyp's size): a Ruler measurement of the study,
/// drawn here, in the overview and in the slice views (WallMeasure.h); Esc drops a first point.

#include <QVTKOpenGLNativeWidget.h>
#include <QElapsedTimer>
#include <QPoint>
#include <QTimer>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "viren/core/Registry.h"
#include "viren/core/Vec3.h"
#include "viren/render/EndoscopicRenderer.h"

class vtkActor;
class vtkGenericOpenGLRenderWindow;
class vtkRenderer;
class vtkTextActor;
class QLabel;

namespace viren {

class MeasurementActors;
class NavigationPresenter;
class SliceViewerModel;
class Volume;

class EndoscopicView;
class KeyBindings;
struct KeyHelpEntry;

/// One flight key command of the endoscopic view: its KeyBindings id, its default keys, what it
/// does, and the action. The view's key handling, the KeyBindings commands and Help > Keyboard
/// Shortcuts (KeyHelpEntry) are all built from this one table, so the help says what the keys do.
struct FlightKey {
  const char* id;         ///< KeyBindings command id ("endoscopic.forward")
  std::vector<int> keys;  ///< the default keys, Qt::Key values without modifiers
  const char* help;       ///< translatable text (context "EndoscopicView")
  /// `shift`: Shift was held and the command is not bound with it (the larger step).
  void (*act)(EndoscopicView& view, NavigationPresenter& navigation, bool shift);
};
/// The flight keys, in the order Help lists them.
const std::vector<FlightKey>& flightKeys();
/// The flight key command `id` (null for another id).
const FlightKey* flightKey(const QString& id);
/// Registers every flight key as a KeyBindings command (context kEndoscopicView) and its row in
/// Help > Keyboard Shortcuts, which follows the command's current keys while `context` lives
/// (the module's object that goes before its help rows do). Either may be null.
void registerFlightKeys(KeyBindings* bindings, Registry<KeyHelpEntry>* help,
                        const std::string& module, QObject* context);

class EndoscopicView : public QVTKOpenGLNativeWidget {
  Q_OBJECT
  // For tests, through Qt's meta-object system.
  Q_PROPERTY(QObject* navigation READ navigationObject)
  Q_PROPERTY(int framesRendered READ framesRendered)
  Q_PROPERTY(bool lastFrameCoarse READ lastFrameCoarse)
  Q_PROPERTY(double lastFrameSeconds READ lastFrameSeconds)
  Q_PROPERTY(qlonglong voxelsSent READ voxelsSentQt)
  Q_PROPERTY(QString frameTimeText READ frameTimeText)
  Q_PROPERTY(bool frameTimeShown READ frameTimeShown)
  Q_PROPERTY(QString hint READ hintText)
  Q_PROPERTY(QString hudText READ hudText)
  Q_PROPERTY(bool hudVisible READ hudVisible)
 public:
  enum class Display { Volume = 0, Surface = 1, SideBySide = 2 };
  enum class Stereo { Off = 0, Anaglyph = 1, SideBySide = 2 };

  explicit EndoscopicView(NavigationPresenter& navigation, QWidget* parent = nullptr);
  /// The slice viewer's state, for View > Anonymize Display (the corner overlay follows it).
  void setIdentitySource(const SliceViewerModel* viewer);
  ~EndoscopicView() override;

  void setDisplay(Display d);
  Display display() const { return display_; }
  void setPreset(render::LumenPreset p);
  render::LumenPreset preset() const;
  void setStereo(Stereo s);
  Stereo stereo() const { return stereo_; }
  /// Subvolume edge in mm (0: the whole volume goes to the GPU).
  void setSubvolumeSize(double edgeMm);
  double subvolumeSize() const { return subEdge_; }
  /// Adaptive refinement on (coarse while moving) or off (always full quality).
  void setAdaptive(bool on);
  bool adaptive() const { return adaptive_; }
  void setFrameTimeShown(bool on);
  bool frameTimeShown() const { return showTime_; }
  /// Off -> anaglyph -> side by side -> off (the flight key V).
  void cycleStereo();

  /// Where the flight keys are looked up (null: the defaults of flightKeys(), as in tests).
  void setKeyBindings(const KeyBindings* bindings) { bindings_ = bindings; }
  /// The flight key command a key press means ("" for none): the key with its modifiers, else,
  /// with Shift held, the key without Shift (`*shift` then says so: the larger step).
  QString flightCommandFor(int key, Qt::KeyboardModifiers modifiers, bool* shift) const;

  /// The navigation HUD (EndoscopicViewHud.cpp): arc length along the path, mode, autopilot
  /// speed and the next finding ahead, over the top-left of the view. Shown in full screen, and
  /// in the docked view while setHudShown(true) (the pane's "HUD" box, the flight key H).
  void setHudShown(bool on);
  bool hudShown() const { return hudShown_; }
  /// The full-screen window sets this while it holds the view (the HUD is shown there).
  void setFullScreenMode(bool on);
  bool fullScreenMode() const { return fullScreen_; }
  bool hudVisible() const;
  /// The HUD's lines as shown (computed while it is visible).
  QString hudText() const;

  /// The last frame: seconds it took (GPU included) and whether it was a coarse one.
  double lastFrameSeconds() const { return lastSeconds_; }
  bool lastFrameCoarse() const { return lastCoarse_; }
  int framesRendered() const { return frames_; }
  /// Voxels the volume mapper holds (the subvolume's or the whole volume's), 0 without volume.
  std::int64_t voxelsSent() const;
  /// The frame-time readout's text (for tests).
  QString frameTimeText() const;
  /// The hint shown instead of a scene ("No path yet..."), empty when there is none.
  QString hintText() const;
  QObject* navigationObject() const;
  qlonglong voxelsSentQt() const { return voxelsSent(); }
  /// Renders now (the pane and tests; normally renders are scheduled).
  Q_INVOKABLE void renderNow();
  /// The wall point under widget pixel `pos` (world mm): in the surface (or the side-by-side's
  /// surface half) the surface pick, else the first opaque sample of the volume along the
  /// view ray with the preset's opacity (firstOpaquePoint). nullopt: no wall there.
  std::optional<Vec3> pickWall(const QPoint& pos);

  QSize sizeHint() const override { return {512, 512}; }

 signals:
  void frameRendered(double seconds, bool coarse);
  void stereoChanged(int stereo);    ///< EndoscopicView::Stereo
  void hudShownChanged(bool shown);  ///< setHudShown (the flight key H included)

 protected:
  void keyPressEvent(QKeyEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

 private:
  void scheduleRender();
  void rebuildVolume();
  void rebuildSurface();
  void updateViewports();
  /// Ctrl+click: the first wall point, or the second, which adds the ruler (one undo step).
  void measureClick(const QPoint& pos);
  MeasurementActors* measureActors_ = nullptr;  ///< the study's measurements in 3D

  NavigationPresenter& nav_;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> volumeRenderer_, surfaceRenderer_;
  vtkSmartPointer<vtkActor> surfaceActor_;
  vtkSmartPointer<vtkTextActor> hint_;
  QLabel* timeLabel_ = nullptr;
  /// The patient and study corner overlay (PatientOverlay.h), Qt labels over the GL widget as
  /// the time readout; `identity_` says whether the display is anonymized.
  QLabel *patientLabel_ = nullptr, *studyLabel_ = nullptr;
  const SliceViewerModel* identity_ = nullptr;
  void updateIdentity();
  void placeIdentity();
  QLabel* hud_ = nullptr;  ///< the navigation HUD (EndoscopicViewHud.cpp)
  bool hudShown_ = false, fullScreen_ = false;
  void createHud();
  void updateHud();
  const KeyBindings* bindings_ = nullptr;
  std::unique_ptr<render::EndoscopicVolume> volume_;
  std::shared_ptr<const Volume> volumeSource_;
  Display display_ = Display::Volume;
  Stereo stereo_ = Stereo::Off;
  render::LumenPreset preset_ = render::LumenPreset::Air;
  double subEdge_ = 0;
  bool adaptive_ = true, showTime_ = true;
  bool renderPending_ = false;
  QTimer refineTimer_;
  double lastSeconds_ = 0;
  bool lastCoarse_ = false;
  int frames_ = 0;
  QPoint dragFrom_;
  bool dragging_ = false;
};

}  // namespace viren
