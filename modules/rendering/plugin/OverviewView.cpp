/// \file OverviewView.cpp
/// The Overview pane's 3D view: scene actors from the navigation session, the endoscope's
/// frustum glyph moved in place on every camera change, picking on the path and the surface.
#include "OverviewView.h"

#include <QLineF>
#include <QMouseEvent>
#include <QVariant>
#include <QWheelEvent>

#include <vtkActor.h>
#include <vtkAlgorithm.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellPicker.h>
#include <vtkConeSource.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkMath.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "NavigationSession.h"
#include "viren/ui/VtkScene.h"

namespace viren {

namespace {

using namespace vtkscene;

/// Below this many logical pixels between press and release a left press is a click.
constexpr double kClickSlopPx = 4.0;
/// Pick tolerance, a fraction of the render window's diagonal.
constexpr double kPickTolerance = 0.004;

Vec3 toVec3(const nav::dvec3& v) { return {v.x, v.y, v.z}; }

/// Grows `b` (xmin, xmax, ymin, ...) by the bounds of `a` when it has any.
void addBounds(double b[6], bool& any, vtkActor* a) {
  if (!a) return;
  const double* ab = a->GetBounds();
  if (!ab || !vtkMath::AreBoundsInitialized(ab)) return;
  for (int i = 0; i < 3; ++i) {
    b[2 * i] = any ? std::min(b[2 * i], ab[2 * i]) : ab[2 * i];
    b[2 * i + 1] = any ? std::max(b[2 * i + 1], ab[2 * i + 1]) : ab[2 * i + 1];
  }
  any = true;
}

}  // namespace

Frustum frustumOf(const nav::Camera& camera, double fovDegrees, double aspect, double distanceMm) {
  const nav::dvec3 p = camera.position, f = camera.forward(), u = camera.up(), r = camera.right();
  const double hh = distanceMm * std::tan(vtkMath::RadiansFromDegrees(fovDegrees) / 2);
  const double hw = hh * aspect;
  const nav::dvec3 c = p + f * distanceMm;
  Frustum out;
  out.apex = toVec3(p);
  out.corners = {toVec3(c - r * hw - u * hh), toVec3(c + r * hw - u * hh),
                 toVec3(c + r * hw + u * hh), toVec3(c - r * hw + u * hh)};
  out.upTip = toVec3(p + u * (0.8 * distanceMm));
  out.distanceMm = distanceMm;
  return out;
}

const QColor& OverviewView::pathColor() {
  static const QColor c(0, 230, 255);  // as the Centerline pane draws the path
  return c;
}
const QColor& OverviewView::skeletonColor() {
  static const QColor c(170, 110, 255);
  return c;
}
const QColor& OverviewView::cameraColor() {
  static const QColor c(255, 205, 40);
  return c;
}

OverviewView::OverviewView(NavigationSession& session, QWidget* parent)
    : QVTKOpenGLNativeWidget(parent), session_(session) {
  setObjectName("OverviewView");
  renderer_ = setUpTrackballScene(this, window_);
  setToolTip(
      tr("Overview: left drag rotates, right drag or wheel zooms, middle drag pans; "
         "click the path (or double-click the surface) to move the endoscope there"));

  // The camera glyph. Its point sets are filled by updateCamera.
  frustumPoints_ = vtkSmartPointer<vtkPoints>::New();
  frustumPoints_->SetNumberOfPoints(5);  // apex, then the four corners
  auto frustumLines = vtkSmartPointer<vtkCellArray>::New();
  for (vtkIdType c = 1; c <= 4; ++c) {
    const vtkIdType ids[2] = {0, c};
    frustumLines->InsertNextCell(2, ids);
  }
  const vtkIdType rim[5] = {1, 2, 3, 4, 1};
  frustumLines->InsertNextCell(5, rim);
  frustumData_ = vtkSmartPointer<vtkPolyData>::New();
  frustumData_->SetPoints(frustumPoints_);
  frustumData_->SetLines(frustumLines);

  planePoints_ = vtkSmartPointer<vtkPoints>::New();
  planePoints_->SetNumberOfPoints(4);
  auto quad = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType quadIds[4] = {0, 1, 2, 3};
  quad->InsertNextCell(4, quadIds);
  planeData_ = vtkSmartPointer<vtkPolyData>::New();
  planeData_->SetPoints(planePoints_);
  planeData_->SetPolys(quad);

  upPoints_ = vtkSmartPointer<vtkPoints>::New();
  upPoints_->SetNumberOfPoints(2);
  auto upLine = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType upIds[2] = {0, 1};
  upLine->InsertNextCell(2, upIds);
  upData_ = vtkSmartPointer<vtkPolyData>::New();
  upData_->SetPoints(upPoints_);
  upData_->SetLines(upLine);

  upCone_ = vtkSmartPointer<vtkConeSource>::New();
  upCone_->SetResolution(16);
  upCone_->CappingOn();
  marker_ = vtkSmartPointer<vtkSphereSource>::New();
  marker_->SetThetaResolution(16);
  marker_->SetPhiResolution(12);

  const QColor upColor(255, 110, 60);
  cameraActors_[0] = actorFor(frustumData_);
  setColor(cameraActors_[0], cameraColor());
  cameraActors_[0]->GetProperty()->SetLineWidth(2);
  cameraActors_[0]->GetProperty()->LightingOff();
  cameraActors_[1] = actorFor(planeData_);
  setColor(cameraActors_[1], cameraColor());
  cameraActors_[1]->GetProperty()->SetOpacity(0.25);
  cameraActors_[1]->GetProperty()->LightingOff();
  cameraActors_[2] = actorFor(upData_);
  setColor(cameraActors_[2], upColor);
  cameraActors_[2]->GetProperty()->SetLineWidth(2);
  cameraActors_[2]->GetProperty()->LightingOff();
  cameraActors_[3] = actorForSource(upCone_);
  setColor(cameraActors_[3], upColor);
  cameraActors_[4] = actorForSource(marker_);
  setColor(cameraActors_[4], cameraColor());
  for (auto& a : cameraActors_) {
    a->PickableOff();  // clicks go through the glyph to the path and the surface
    a->VisibilityOff();
    renderer_->AddActor(a);
  }

  renderTimer_.setSingleShot(true);
  renderTimer_.setInterval(0);
  connect(&renderTimer_, &QTimer::timeout, this, &OverviewView::renderNow);

  connect(&session_, &NavigationSession::pathChanged, this, &OverviewView::rebuildPath);
  connect(&session_, &NavigationSession::surfaceChanged, this, [this] {
    rebuildSurface();
    if (autoFit_) resetCamera();
  });
  connect(&session_, &NavigationSession::cameraChanged, this, &OverviewView::updateCamera);
  // The lumen radius at the camera (the frustum's depth) is known once the clearance is.
  connect(&session_, &NavigationSession::clearanceChanged, this, &OverviewView::updateCamera);
  rebuildPath();
}

OverviewView::~OverviewView() = default;

void OverviewView::rebuildPath() {
  if (skeleton_) renderer_->RemoveActor(skeleton_);
  if (path_) renderer_->RemoveActor(path_);
  skeleton_ = path_ = nullptr;
  const PathData* d = session_.path();

  if (d && !d->skeletonMm.empty()) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    for (const auto& b : d->skeletonMm) {
      if (b.size() < 2) continue;
      lines->InsertNextCell(static_cast<int>(b.size()));
      for (const Vec3& p : b) lines->InsertCellPoint(points->InsertNextPoint(p.data()));
    }
    if (lines->GetNumberOfCells() > 0) {
      auto pd = vtkSmartPointer<vtkPolyData>::New();
      pd->SetPoints(points);
      pd->SetLines(lines);
      skeleton_ = actorFor(pd);
      setColor(skeleton_, skeletonColor());
      skeleton_->GetProperty()->SetLineWidth(1.5);
      skeleton_->GetProperty()->LightingOff();
      skeleton_->PickableOff();
      skeleton_->SetVisibility(showSkeleton_);
      renderer_->AddActor(skeleton_);
    }
  }
  if (d && d->pointsMm.size() >= 2) {
    auto tube = vtkSmartPointer<vtkTubeFilter>::New();
    tube->SetInputData(polyline(d->pointsMm));
    tube->SetRadius(std::clamp(0.2 * medianRadius(d->radiusMm), 0.3, 2.0));
    tube->SetNumberOfSides(12);
    tube->CappingOn();
    tube->Update();
    path_ = actorFor(tube->GetOutput());
    setColor(path_, pathColor());
    path_->SetVisibility(showPath_);
    renderer_->AddActor(path_);
  }
  rebuildSurface();
  updateCamera();
  autoFit_ = true;
  resetCamera();
}

void OverviewView::rebuildSurface() {
  if (surface_) renderer_->RemoveActor(surface_);
  surface_ = nullptr;
  vtkSmartPointer<vtkPolyData> mesh = session_.surface();
  if (mesh && mesh->GetNumberOfPoints() > 0) {
    surface_ = actorFor(mesh);
    surface_->GetProperty()->SetColor(0.90, 0.72, 0.50);
    surface_->GetProperty()->SetOpacity(opacity_);
    surface_->GetProperty()->SetSpecular(0.2);
    surface_->GetProperty()->SetSpecularPower(20);
    surface_->SetVisibility(showSurface_);
    renderer_->AddActor(surface_);
  }
  updateParts();
  requestRender();
}

void OverviewView::updateCamera() {
  hasCamera_ = session_.frames() != nullptr;
  const bool show = hasCamera_ && showCamera_;
  for (auto& a : cameraActors_) a->SetVisibility(show);
  if (!hasCamera_) {
    frustum_ = Frustum{};
    updateParts();
    requestRender();
    return;
  }
  const nav::Camera& cam = session_.camera();
  const double d = std::max(5.0, 1.2 * session_.radiusAtCamera());  // about the lumen's width
  frustum_ = frustumOf(cam, session_.fieldOfView(), session_.aspect(), d);

  frustumPoints_->SetPoint(0, frustum_.apex.data());
  for (int c = 0; c < 4; ++c) {
    frustumPoints_->SetPoint(c + 1, frustum_.corners[c].data());
    planePoints_->SetPoint(c, frustum_.corners[c].data());
  }
  const nav::dvec3 p = cam.position, u = cam.up();
  const Vec3 shaftEnd = toVec3(p + u * (0.6 * d)), coneCentre = toVec3(p + u * (0.7 * d));
  upPoints_->SetPoint(0, frustum_.apex.data());
  upPoints_->SetPoint(1, shaftEnd.data());
  for (vtkPoints* pts : {frustumPoints_.Get(), planePoints_.Get(), upPoints_.Get()})
    pts->Modified();
  frustumData_->Modified();
  planeData_->Modified();
  upData_->Modified();
  upCone_->SetCenter(coneCentre[0], coneCentre[1], coneCentre[2]);
  upCone_->SetDirection(u.x, u.y, u.z);
  upCone_->SetHeight(0.2 * d);
  upCone_->SetRadius(0.07 * d);
  marker_->SetCenter(frustum_.apex[0], frustum_.apex[1], frustum_.apex[2]);
  marker_->SetRadius(std::clamp(0.08 * d, 0.3, 2.5));
  updateParts();
  // The glyph may have left the depth range the overview camera clips to.
  renderer_->ResetCameraClippingRange();
  requestRender();
}

void OverviewView::updateParts() {
  QStringList p;
  if (surface_ && showSurface_) p << kSurface;
  if (skeleton_ && showSkeleton_) p << kSkeleton;
  if (path_ && showPath_) p << kPath;
  if (hasCamera_ && showCamera_) p << kCamera;
  if (p == parts_) return;
  parts_ = p;
  setProperty("parts", QVariant(parts_));
  emit partsChanged();
}

void OverviewView::setSurfaceOpacity(double opacity) {
  opacity = std::clamp(opacity, 0.0, 1.0);
  if (opacity == opacity_) return;
  opacity_ = opacity;
  if (surface_) surface_->GetProperty()->SetOpacity(opacity_);
  requestRender();
}

void OverviewView::setPartVisible(const QString& part, bool visible) {
  if (part == kSurface) {
    showSurface_ = visible;
    if (surface_) surface_->SetVisibility(visible);
  } else if (part == kSkeleton) {
    showSkeleton_ = visible;
    if (skeleton_) skeleton_->SetVisibility(visible);
  } else if (part == kPath) {
    showPath_ = visible;
    if (path_) path_->SetVisibility(visible);
  } else if (part == kCamera) {
    showCamera_ = visible;
    for (auto& a : cameraActors_) a->SetVisibility(visible && hasCamera_);
  } else {
    return;
  }
  updateParts();
  requestRender();
}

bool OverviewView::partVisible(const QString& part) const {
  if (part == kSurface) return showSurface_;
  if (part == kSkeleton) return showSkeleton_;
  if (part == kPath) return showPath_;
  if (part == kCamera) return showCamera_;
  return false;
}

void OverviewView::resetCamera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  // LPS: anterior is -y, superior +z. Looking along +y with +z up puts +x (left) on the right.
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(0, -1, 0);
  cam->SetViewUp(0, 0, 1);
  // Fit the organ (surface, skeleton, path), not the camera glyph, which may reach out of it.
  double b[6] = {0, 0, 0, 0, 0, 0};
  bool any = false;
  addBounds(b, any, surface_);
  addBounds(b, any, skeleton_);
  addBounds(b, any, path_);
  if (any)
    renderer_->ResetCamera(b);
  else
    renderer_->ResetCamera();
  cam->Zoom(1.1);
  renderer_->ResetCameraClippingRange();
  requestRender();
}

std::array<double, 2> OverviewView::toDisplay(const QPoint& widgetPos) const {
  // As QVTKInteractorAdapter does: device pixels, y flipped (VTK's origin is bottom left).
  const double dpr = devicePixelRatioF();
  const int h = window_->GetSize()[1];
  return {widgetPos.x() * dpr, h - widgetPos.y() * dpr - 1};
}

QPoint OverviewView::projectToWidget(const Vec3& world) const {
  renderer_->SetWorldPoint(world[0], world[1], world[2], 1.0);
  renderer_->WorldToDisplay();
  double d[3];
  renderer_->GetDisplayPoint(d);
  const double dpr = devicePixelRatioF();
  const int h = window_->GetSize()[1];
  return {static_cast<int>(std::lround(d[0] / dpr)),
          static_cast<int>(std::lround((h - 1 - d[1]) / dpr))};
}

std::optional<Vec3> OverviewView::pickWorld(const QPoint& widgetPos, vtkProp* prop) const {
  if (!prop || !prop->GetVisibility()) return std::nullopt;
  const auto d = toDisplay(widgetPos);
  auto picker = vtkSmartPointer<vtkCellPicker>::New();
  picker->SetTolerance(kPickTolerance);
  picker->PickFromListOn();
  picker->AddPickList(prop);
  if (!picker->Pick(d[0], d[1], 0, renderer_)) return std::nullopt;
  double w[3];
  picker->GetPickPosition(w);
  return Vec3{w[0], w[1], w[2]};
}

bool OverviewView::pickPathAt(const QPoint& widgetPos) {
  const auto w = pickWorld(widgetPos, path_);
  if (!w) return false;
  session_.jumpToNearest(*w);
  return true;
}

bool OverviewView::pickSurfaceAt(const QPoint& widgetPos) {
  if (opacity_ <= 0) return false;  // an invisible wall is not clicked on
  const auto w = pickWorld(widgetPos, surface_);
  if (!w) return false;
  session_.jumpToNearest(*w);
  return true;
}

void OverviewView::mousePressEvent(QMouseEvent* e) {
  // The VTK interactor has already seen the event (QVTKOpenGLNativeWidget::event); these
  // handlers only tell clicks from drags.
  pressPos_ = e->pos();
  pressButton_ = e->button();
  dragged_ = false;
  e->accept();  // not passed on to the pane
}

void OverviewView::mouseMoveEvent(QMouseEvent* e) {
  if (pressButton_ != Qt::NoButton && QLineF(pressPos_, e->pos()).length() >= kClickSlopPx) {
    dragged_ = true;
    autoFit_ = false;  // the user turns, zooms or pans: keep the view
  }
  e->accept();
}

void OverviewView::mouseReleaseEvent(QMouseEvent* e) {
  const bool click = e->button() == Qt::LeftButton && pressButton_ == Qt::LeftButton && !dragged_ &&
                     QLineF(pressPos_, e->pos()).length() < kClickSlopPx;
  if (e->button() == pressButton_) pressButton_ = Qt::NoButton;
  e->accept();
  if (click) pickPathAt(e->pos());
}

void OverviewView::mouseDoubleClickEvent(QMouseEvent* e) {
  // Qt sends this instead of the second press; its release is not a click of its own. The VTK
  // interactor has seen it; QWidget's default would call mousePressEvent, so it is not called.
  pressButton_ = Qt::NoButton;
  e->accept();
  if (e->button() == Qt::LeftButton && !pickPathAt(e->pos())) pickSurfaceAt(e->pos());
}

void OverviewView::wheelEvent(QWheelEvent* e) {
  autoFit_ = false;
  e->accept();  // VTK zooms; a scroll area around the pane must not scroll as well
}

void OverviewView::requestRender() {
  if (!renderTimer_.isActive()) renderTimer_.start();
}

void OverviewView::renderNow() {
  renderTimer_.stop();
  // paintGL only shows the last frame: a changed scene must be rendered. Before the widget has
  // its OpenGL context, the first paint renders.
  if (isValid())
    window_->Render();
  else
    update();
}

}  // namespace viren
