#include "PathView3D.h"

#include <QLineF>
#include <QMouseEvent>
#include <QVariant>
#include <cmath>

#include <vtkCellPicker.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkRenderWindowInteractor.h>

namespace viren {

namespace {
// A press and release closer than this are a click, not a turn of the view (the overview's rule).
constexpr double kClickSlopPx = 4.0;
}  // namespace

PathView3D::PathView3D(QWidget* parent) : QVTKOpenGLNativeWidget(parent) {
  setObjectName("PathView3D");
  setFormat(QVTKOpenGLNativeWidget::defaultFormat());
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  setRenderWindow(window_);
  window_->AddRenderer(scene_.renderer());
  if (vtkRenderWindowInteractor* i = window_->GetInteractor())
    i->SetInteractorStyle(vtkSmartPointer<vtkInteractorStyleTrackballCamera>::New());
  setToolTip(
      tr("3D view: left drag rotates, right drag or wheel zooms, middle drag pans; with \"Pick "
         "start/target in 3D\" on, a click on the surface sets that end"));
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

std::optional<Vec3> PathView3D::pickSurface(const QPoint& widgetPos) const {
  vtkProp* surface = scene_.surfaceActor();
  if (!surface) return std::nullopt;
  // As QVTKInteractorAdapter maps the mouse: device pixels, y up from the bottom.
  const double dpr = devicePixelRatioF();
  const int h = window_->GetSize()[1];
  auto picker = vtkSmartPointer<vtkCellPicker>::New();
  picker->SetTolerance(0.002);
  picker->PickFromListOn();
  picker->AddPickList(surface);  // the skeleton and the path inside do not take the click
  if (!picker->Pick(widgetPos.x() * dpr, h - widgetPos.y() * dpr - 1, 0, scene_.renderer()))
    return std::nullopt;
  double w[3];
  picker->GetPickPosition(w);
  return Vec3{w[0], w[1], w[2]};
}

QPoint PathView3D::projectToWidget(const Vec3& world) const {
  vtkRenderer* r = scene_.renderer();
  r->SetWorldPoint(world[0], world[1], world[2], 1.0);
  r->WorldToDisplay();
  double d[3];
  r->GetDisplayPoint(d);
  const double dpr = devicePixelRatioF();
  const int h = window_->GetSize()[1];
  return {static_cast<int>(std::lround(d[0] / dpr)),
          static_cast<int>(std::lround((h - 1 - d[1]) / dpr))};
}

// The VTK interactor has seen the events already (QVTKOpenGLNativeWidget::event); these handlers
// only tell a click from a drag.
void PathView3D::mousePressEvent(QMouseEvent* e) {
  leftPressed_ = e->button() == Qt::LeftButton;
  pressPos_ = e->pos();
  e->accept();
}

void PathView3D::mouseReleaseEvent(QMouseEvent* e) {
  const bool click = leftPressed_ && e->button() == Qt::LeftButton &&
                     QLineF(pressPos_, e->pos()).length() < kClickSlopPx;
  if (e->button() == Qt::LeftButton) leftPressed_ = false;
  e->accept();
  if (!click) return;
  if (const auto w = pickSurface(e->pos())) emit surfacePicked(*w);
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
