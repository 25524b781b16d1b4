#pragma once
/// \file OverviewView.h
/// The Overview pane's 3D view (a QVTKOpenGLNativeWidget): where the endoscope is in the
/// organ. The scene (surface, skeleton, path tube, camera glyph) is an OverviewScene, which the
/// view fills from the navigation presenter: the camera glyph follows
/// NavigationPresenter::cameraChanged() live (only its points move); the surface actor is rebuilt
/// only when the surface or the path changes. The view adds the interaction and the picking.
///
/// Interaction: left drag rotates, right drag or wheel zooms, middle drag pans (VTK trackball
/// camera of the overview's own VTK camera). A single left click (press and release less than
/// 4 px apart) on the path moves the endoscope to the nearest path point; a double click on the
/// surface (or the path) does the same with the picked point. The view starts looking from
/// anterior with superior up (patient's left on screen right) and fits the scene again when the
/// path changes. With setCoverageVisible the surface is coloured seen / unseen / reviewed from
/// the study's CoverageItem of the path's surface (through core: no coverage plugin needed).

#include <QVTKOpenGLNativeWidget.h>
#include <QColor>
#include <QPoint>
#include <QStringList>
#include <QTimer>
#include <array>
#include <memory>
#include <optional>

#include <vtkSmartPointer.h>

#include "OverviewScene.h"
#include "viren/core/ImageGeometry.h"
#include "viren/nav/Camera.h"

class vtkGenericOpenGLRenderWindow;
class vtkProp;
class vtkRenderer;

namespace viren {

class NavigationPresenter;

class OverviewView : public QVTKOpenGLNativeWidget {
  Q_OBJECT
 public:
  /// The parts, as parts() names them and setPartVisible() takes them.
  static constexpr const char* kSurface = OverviewScene::kSurface;
  static constexpr const char* kSkeleton = OverviewScene::kSkeleton;
  static constexpr const char* kPath = OverviewScene::kPath;
  static constexpr const char* kCamera = OverviewScene::kCamera;
  /// Colours of the path tube, the skeleton lines and the camera glyph (frustum and plane).
  static const QColor& pathColor() { return OverviewScene::pathColor(); }
  static const QColor& skeletonColor() { return OverviewScene::skeletonColor(); }
  static const QColor& cameraColor() { return OverviewScene::cameraColor(); }

  /// `navigation` must outlive the view.
  explicit OverviewView(NavigationPresenter& navigation, QWidget* parent = nullptr);
  ~OverviewView() override;

  /// Opacity of the lumen surface, 0 (invisible) .. 1 (opaque); default 0.3.
  void setSurfaceOpacity(double opacity);
  double surfaceOpacity() const { return scene_->surfaceOpacity(); }
  /// Shows or hides one of the parts ("surface", "skeleton", "path", "camera"); all are shown
  /// by default. Unknown names are ignored.
  void setPartVisible(const QString& part, bool visible);
  bool partVisible(const QString& part) const { return scene_->partVisible(part); }
  /// What the view shows now: the parts that exist (a surface needs the navigation's surface job to
  /// have finished, the others a path) and are visible; also the widget's "parts" property.
  QStringList parts() const { return parts_; }

  /// Colours the surface by the coverage of its triangles (seen, unseen, reviewed: the
  /// CoverageItem of the surface shown, if any); off by default. The colours follow the item's
  /// Study::itemChanged.
  void setCoverageVisible(bool visible);
  bool coverageVisible() const { return scene_->coverageVisible(); }
  /// The surface shows coverage colours now (also the widget's "coverageShown" property).
  bool coverageShown() const { return scene_->coverageShown(); }

  /// The camera glyph as last drawn (world mm); zero without a path.
  const Frustum& frustum() const { return scene_->frustum(); }
  /// The VTK pipeline shown.
  const OverviewScene& scene() const { return *scene_; }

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
  /// Skeleton and path actors from the navigation's path; resets the overview camera.
  void rebuildPath();
  /// The surface actor from the navigation's surface.
  void rebuildSurface();
  /// Moves the camera glyph to the navigation's camera.
  void updateCamera();
  /// The colours from the coverage of the surface shown (core's coverageOfSurface).
  void updateCoverage();
  void updateParts();
  void requestRender();
  /// Logical widget pixels -> VTK display coordinates (device pixels, origin bottom left).
  std::array<double, 2> toDisplay(const QPoint& widgetPos) const;

  NavigationPresenter& nav_;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  std::unique_ptr<OverviewScene> scene_;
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
