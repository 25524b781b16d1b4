#pragma once
/// \file PathView3D.h
/// The Centerline pane's 3D view: a QVTKOpenGLNativeWidget showing a PathScene3D (the VTK
/// pipeline lives there, apart from the widget). Left drag rotates, right drag or wheel zooms,
/// middle drag pans (VTK trackball camera). A single left click (press and release less than 4 px
/// apart) on the lumen surface emits surfacePicked with the world point under the mouse (a
/// vtkCellPicker restricted to the surface actor): the Centerline pane sets a path end there.

#include <QVTKOpenGLNativeWidget.h>
#include <QPoint>
#include <QStringList>
#include <memory>
#include <optional>

#include <vtkSmartPointer.h>

#include "PathScene3D.h"
#include "viren/core/ImageGeometry.h"

class vtkGenericOpenGLRenderWindow;

namespace viren {

struct PathComputation;

class PathView3D : public QVTKOpenGLNativeWidget {
  Q_OBJECT
 public:
  explicit PathView3D(QWidget* parent = nullptr);
  ~PathView3D() override;

  /// Rebuilds the scene (PathScene3D::setScene) and renders it.
  void setScene(std::shared_ptr<const PathComputation> c, bool showSkeleton, bool showPath,
                std::optional<Vec3> start, std::optional<Vec3> target);
  /// What the scene shows (also the widget's "parts" property, for tests).
  QStringList parts() const { return scene_.parts(); }
  /// Looks from anterior again, fitting the scene.
  void resetCamera();

  /// The world point (LPS mm) of the surface under `widgetPos` (logical pixels, origin top left).
  std::optional<Vec3> pickSurface(const QPoint& widgetPos) const;
  /// Where `world` (mm) appears in the widget (logical pixels, origin top left).
  QPoint projectToWidget(const Vec3& world) const;

  QSize sizeHint() const override { return {320, 260}; }

 signals:
  /// A single left click hit the surface at `world` (LPS mm).
  void surfacePicked(const viren::Vec3& world);

 protected:
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;

 private:
  void render();
  QPoint pressPos_;
  bool leftPressed_ = false;

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  PathScene3D scene_;
};

}  // namespace viren
