#pragma once
/// \file PathView3D.h
/// The Centerline pane's 3D view: a QVTKOpenGLNativeWidget showing a PathScene3D (the VTK
/// pipeline lives there, apart from the widget). Left drag rotates, right drag or wheel zooms,
/// middle drag pans (VTK trackball camera).

#include <QVTKOpenGLNativeWidget.h>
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

  QSize sizeHint() const override { return {320, 260}; }

 private:
  void render();

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  PathScene3D scene_;
};

}  // namespace viren
