#pragma once
/// \file OverviewView.h
/// The Overview pane's 3D view (VTK in a QVTKOpenGLNativeWidget): where the endoscope is in the
/// organ. It shows the lumen surface of the navigation session (semi-transparent, opacity
/// adjustable), the skeleton's branches as thin lines, the path flown as a tube, and the
/// endoscope camera as its view frustum: lines from the camera position to the four corners of
/// the image plane at a distance (max(5 mm, 1.2 x the lumen radius at the camera)), the image plane
/// as a translucent quad, the up vector as an arrow and the position as a small sphere. The
/// camera glyph follows NavigationSession::cameraChanged() live (its points are moved, nothing
/// else is rebuilt); the surface actor is rebuilt only when the surface or the path changes.
///
/// Interaction: left drag rotates, right drag or wheel zooms, middle drag pans (VTK trackball
/// camera of the overview's own VTK camera). A single left click (press and release less than
/// 4 px apart) on the path moves the endoscope to the nearest path point; a double click on the
/// surface (or the path) does the same with the picked point. The view starts looking from
/// anterior with superior up (patient's left on screen right) and fits the scene again when the
/// path changes.

#include <QVTKOpenGLNativeWidget.h>
#include <QColor>
#include <QPoint>
#include <QStringList>
#include <QTimer>
#include <array>
#include <optional>

#include <vtkSmartPointer.h>

#include "logic/Camera.h"
#include "viren/core/ImageGeometry.h"

class vtkActor;
class vtkConeSource;
class vtkGenericOpenGLRenderWindow;
class vtkPoints;
class vtkPolyData;
class vtkProp;
class vtkRenderer;
class vtkSphereSource;

namespace viren {

class NavigationSession;

/// The endoscope camera's glyph in world mm, as the overview draws it.
struct Frustum {
  Vec3 apex{0, 0, 0};  ///< the camera position
  /// Corners of the image plane as the endoscope sees them: bottom left, bottom right, top
  /// right, top left.
  std::array<Vec3, 4> corners{};
  Vec3 upTip{0, 0, 0};    ///< tip of the up arrow (apex + 0.8 x distance along camera.up())
  double distanceMm = 0;  ///< distance of the image plane from the apex along forward()
};

/// The frustum of `camera` with vertical field of view `fovDegrees`, aspect `aspect` (width /
/// height) and the image plane at `distanceMm`.
Frustum frustumOf(const nav::Camera& camera, double fovDegrees, double aspect, double distanceMm);

class OverviewView : public QVTKOpenGLNativeWidget {
  Q_OBJECT
 public:
  /// The parts, as parts() names them and setPartVisible() takes them.
  static constexpr const char* kSurface = "surface";
  static constexpr const char* kSkeleton = "skeleton";
  static constexpr const char* kPath = "path";
  static constexpr const char* kCamera = "camera";
  /// Colours of the path tube, the skeleton lines and the camera glyph (frustum and plane).
  static const QColor& pathColor();
  static const QColor& skeletonColor();
  static const QColor& cameraColor();

  /// `session` must outlive the view.
  explicit OverviewView(NavigationSession& session, QWidget* parent = nullptr);
  ~OverviewView() override;

  /// Opacity of the lumen surface, 0 (invisible) .. 1 (opaque); default 0.3.
  void setSurfaceOpacity(double opacity);
  double surfaceOpacity() const { return opacity_; }
  /// Shows or hides one of the parts ("surface", "skeleton", "path", "camera"); all are shown
  /// by default. Unknown names are ignored.
  void setPartVisible(const QString& part, bool visible);
  bool partVisible(const QString& part) const;
  /// What the view shows now: the parts that exist (a surface needs the session's surface job to
  /// have finished, the others a path) and are visible; also the widget's "parts" property.
  QStringList parts() const { return parts_; }

  /// The camera glyph as last drawn (world mm); zero without a path.
  const Frustum& frustum() const { return frustum_; }

  /// Looks from anterior with superior up again, fitting the surface, skeleton and path.
  void resetCamera();

  /// Picks the path tube at `widgetPos` (logical widget pixels, origin top left); when it is
  /// hit, moves the endoscope to the path point nearest to the picked point and returns true.
  /// What the single left click does.
  bool pickPathAt(const QPoint& widgetPos);
  /// The same with the lumen surface (what a double click does when it misses the path).
  bool pickSurfaceAt(const QPoint& widgetPos);
  /// The world point (mm) of `prop`'s surface under `widgetPos`, if `prop` is hit there.
  std::optional<Vec3> pickWorld(const QPoint& widgetPos, vtkProp* prop) const;
  /// Where `world` (mm) appears in the widget (logical pixels, origin top left) with the current
  /// overview camera.
  QPoint projectToWidget(const Vec3& world) const;

  /// Renders now (normally changes are rendered once control returns to the event loop).
  void renderNow();

  QSize sizeHint() const override { return {420, 360}; }

 signals:
  /// parts() changed.
  void partsChanged();

 protected:
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  /// Skeleton and path actors from the session's path; resets the overview camera.
  void rebuildPath();
  /// The surface actor from the session's surface.
  void rebuildSurface();
  /// Moves the camera glyph to the session's camera.
  void updateCamera();
  void updateParts();
  void requestRender();
  /// Logical widget pixels -> VTK display coordinates (device pixels, origin bottom left).
  std::array<double, 2> toDisplay(const QPoint& widgetPos) const;

  NavigationSession& session_;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkActor> surface_, skeleton_, path_;
  // The camera glyph; its points are moved on every camera change.
  vtkSmartPointer<vtkPoints> frustumPoints_, planePoints_, upPoints_;
  vtkSmartPointer<vtkPolyData> frustumData_, planeData_, upData_;
  vtkSmartPointer<vtkConeSource> upCone_;
  vtkSmartPointer<vtkSphereSource> marker_;
  /// frustum lines, image plane, up line, up cone, position sphere
  std::array<vtkSmartPointer<vtkActor>, 5> cameraActors_;
  bool hasCamera_ = false;

  double opacity_ = 0.3;
  bool showSurface_ = true, showSkeleton_ = true, showPath_ = true, showCamera_ = true;
  Frustum frustum_;
  QStringList parts_;
  /// True from a path change until the user turns or zooms: the view fits the surface once it
  /// arrives.
  bool autoFit_ = true;
  QPoint pressPos_;
  Qt::MouseButton pressButton_ = Qt::NoButton;  ///< the button of the press being followed
  bool dragged_ = false;                        ///< it moved 4 px or more
  QTimer renderTimer_;
};

}  // namespace viren
