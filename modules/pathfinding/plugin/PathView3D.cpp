#include "PathView3D.h"

#include <QVariant>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkRenderWindowInteractor.h>

namespace viren {

PathView3D::PathView3D(QWidget* parent) : QVTKOpenGLNativeWidget(parent) {
  setObjectName("PathView3D");
  setFormat(QVTKOpenGLNativeWidget::defaultFormat());
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  setRenderWindow(window_);
  window_->AddRenderer(scene_.renderer());
  if (vtkRenderWindowInteractor* i = window_->GetInteractor())
    i->SetInteractorStyle(vtkSmartPointer<vtkInteractorStyleTrackballCamera>::New());
  setToolTip(tr("3D view: left drag rotates, right drag or wheel zooms, middle drag pans"));
  setProperty("parts", QVariant(scene_.parts()));
}

PathView3D::~PathView3D() = default;

void PathView3D::setScene(std::shared_ptr<const PathComputation> c, bool showSkeleton,
                          bool showPath, std::optional<Vec3> start, std::optional<Vec3> target) {
  scene_.setScene(std::move(c), showSkeleton, showPath, start, target);
  setProperty("parts", QVariant(scene_.parts()));
  render();
}

void PathView3D::resetCamera() {
  scene_.resetCamera();
  render();
}

void PathView3D::render() {
  // paintGL only shows the last frame: a changed scene must be rendered. Before the widget has
  // its OpenGL context, the first paint renders.
  if (isValid())
    window_->Render();
  else
    update();
}

}  // namespace viren
