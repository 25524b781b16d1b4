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
/// autopilot, R reverse, Home look along the path; Shift moves five times farther. Mouse: left
/// drag turns the view, wheel moves forward and back. Ctrl+click on the wall twice measures the
/// 3D distance between the two wall points (a polyp's size): a Ruler measurement of the study,
/// drawn here, in the overview and in the slice views (WallMeasure.h); Esc drops a first point.

#include <QVTKOpenGLNativeWidget.h>
#include <QElapsedTimer>
#include <QPoint>
#include <QTimer>
#include <memory>
#include <optional>
#include <vector>

#include <vtkSmartPointer.h>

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

/// One flight key binding of the endoscopic view: its keys, what they do, and the action. The
/// view's key handling and Help > Keyboard Shortcuts (KeyHelpEntry) are both built from this one
/// table, so the help says what the keys do.
struct FlightKey {
  std::vector<int> keys;  ///< Qt::Key values
  const char* help;       ///< translatable text (context "EndoscopicView")
  void (*act)(NavigationPresenter& navigation, bool shift);
};
/// The flight keys, in the order Help lists them.
const std::vector<FlightKey>& flightKeys();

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
