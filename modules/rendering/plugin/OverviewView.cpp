/// \file OverviewView.cpp
/// The Overview pane's 3D view: the OverviewScene filled from the navigation presenter, the
/// endoscope's frustum glyph moved on every camera change, picking on the path and the surface.
#include "OverviewView.h"

#include "FindingLink.h"

#include <QLineF>
#include <QMouseEvent>
#include <QVariant>
#include <QWheelEvent>

#include <vtkActor.h>
#include <vtkCellPicker.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>

#include "NavigationPresenter.h"
#include "WallMeasure.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/ui/VtkScene.h"

namespace viren {

namespace {

// Hand jitter during a click moves the mouse a pixel or two; 4 px separates that from a drag
// that turns the view.
/// Below this many logical pixels between press and release a left press is a click.
constexpr double kClickSlopPx = 4.0;
// Relative to the window's diagonal, as vtkCellPicker measures it: the thin path tube stays
// clickable at any window size without picking far off it.
/// Pick tolerance, a fraction of the render window's diagonal.
constexpr double kPickTolerance = 0.004;

}  // namespace

OverviewView::OverviewView(NavigationPresenter& navigation, QWidget* parent)
    : QVTKOpenGLNativeWidget(parent), nav_(navigation) {
  setObjectName("OverviewView");
  // The trackball style drives the overview's own VTK camera; the endoscope camera is only drawn
  // as a glyph here, never moved by this interaction except through a pick.
  renderer_ = vtkscene::setUpTrackballScene(this, window_);
  scene_ = std::make_unique<OverviewScene>(renderer_);
  setToolTip(
      tr("Overview: left drag rotates, right drag or wheel zooms, middle drag pans; "
         "click the path (or double-click the surface) to move the endoscope there; "
         "Shift+click the surface to put the crosshair there"));

  // A zero-interval single shot coalesces the many change signals of one event-loop pass (a camera
  // move, a state change) into one render.
  renderTimer_.setSingleShot(true);
  renderTimer_.setInterval(0);
  connect(&renderTimer_, &QTimer::timeout, this, &OverviewView::renderNow);

  connect(&nav_, &NavigationPresenter::pathChanged, this, &OverviewView::rebuildPath);
  // The wall's coverage (a CoverageItem of the surface shown) changes its colours only.
  auto onCoverage = [this](ItemId id) {
    if (nav_.study().itemAs<CoverageItem>(id)) updateCoverage();
  };
  connect(&nav_.study(), &Study::itemAdded, this, onCoverage);
  connect(&nav_.study(), &Study::itemChanged, this, onCoverage);
  connect(&nav_.study(), &Study::itemRemoved, this, [this](ItemId) { updateCoverage(); });
  connect(&nav_, &NavigationPresenter::surfaceChanged, this, [this] {
    rebuildSurface();
    if (autoFit_) resetCamera();
  });
  // Only the glyph's points move on a camera change (OverviewScene::setCamera); the surface and the
  // path actors stay.
  connect(&nav_, &NavigationPresenter::cameraChanged, this, &OverviewView::updateCamera);
  // The lumen radius at the camera (the frustum's depth) is known once the clearance is.
  connect(&nav_, &NavigationPresenter::clearanceChanged, this, &OverviewView::updateCamera);
  // The study's measurements (a wall ruler, ROIs drawn in the slices) as lines in the scene.
  auto* measurements = new MeasurementActors(nav_.study(), {renderer_.Get()}, this);
  connect(measurements, &MeasurementActors::changed, this, &OverviewView::requestRender);
  // The findings (FindingLink.h) as numbered spheres in their category's colour.
  auto* findings = new FindingActors(nav_.study(), {renderer_.Get()}, this);
  connect(findings, &FindingActors::changed, this, &OverviewView::requestRender);
  rebuildPath();
}

OverviewView::~OverviewView() = default;

void OverviewView::rebuildPath() {
  // A new path brings its own surface and camera, and the view fits it again even after the user
  // turned or zoomed: the old framing belonged to the old organ.
  scene_->setPath(nav_.path());
  rebuildSurface();
  updateCamera();
  autoFit_ = true;
  resetCamera();
}

void OverviewView::rebuildSurface() {
  scene_->setSurface(nav_.surface());
  updateCoverage();
  updateParts();
  requestRender();
}

void OverviewView::updateCoverage() {
  const bool before = scene_->coverageShown();
  const PathData* path = nav_.path();
  std::shared_ptr<CoverageItem> c =
      path && nav_.surface() ? coverageOfSurface(nav_.study(), path->surfaceId) : nullptr;
  scene_->setCoverage(c ? &c->states() : nullptr);
  if (before != scene_->coverageShown() || scene_->coverageShown()) {
    setProperty("coverageShown", scene_->coverageShown());
    requestRender();
  }
}

void OverviewView::setCoverageVisible(bool visible) {
  scene_->setCoverageVisible(visible);
  setProperty("coverageShown", scene_->coverageShown());
  requestRender();
}

void OverviewView::updateCamera() {
  if (nav_.frames()) {
    // The glyph's depth follows the lumen's size so the frustum roughly spans the lumen, with a
    // floor of 5 mm so it stays visible where the radius is unknown (0) or tiny.
    const double d = std::max(5.0, 1.2 * nav_.radiusAtCamera());  // about the lumen's width
    scene_->setCamera(&nav_.camera(), nav_.fieldOfView(), nav_.aspect(), d);
  } else {
    scene_->setCamera(nullptr, 0, 1, 0);
  }
  updateParts();
  requestRender();
}

void OverviewView::updateParts() {
  // "parts" is a dynamic property for tests (what the image shows), updated and announced only on
  // a change.
  const QStringList p = scene_->parts();
  if (p == parts_) return;
  parts_ = p;
  setProperty("parts", QVariant(parts_));
  emit partsChanged();
}

void OverviewView::setSurfaceOpacity(double opacity) {
  opacity = std::clamp(opacity, 0.0, 1.0);
  // Exact comparison is fine here: both sides were clamped the same way.
  if (opacity == scene_->surfaceOpacity()) return;
  scene_->setSurfaceOpacity(opacity);
  requestRender();
}

void OverviewView::setPartVisible(const QString& part, bool visible) {
  if (!scene_->setPartVisible(part, visible)) return;
  updateParts();
  requestRender();
}

void OverviewView::resetCamera() {
  scene_->resetCamera();
  requestRender();
}

std::array<double, 2> OverviewView::toDisplay(const QPoint& widgetPos) const {
  // As QVTKInteractorAdapter does: device pixels, y flipped (VTK's origin is bottom left).
  const double dpr = devicePixelRatioF();
  const int h = window_->GetSize()[1];
  return {widgetPos.x() * dpr, h - widgetPos.y() * dpr - 1};
}

QPoint OverviewView::projectToWidget(const Vec3& world) const {
  // The inverse of toDisplay(): world LPS mm through VTK's view and projection to display pixels,
  // then back to logical widget pixels with y pointing down.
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
  // A hidden prop cannot be clicked; the pick list restricts the picker to the one prop asked for,
  // so the glyph or the skeleton in front does not take the click.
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
  // The picked point lies on the tube's surface, not on the centreline; jumpToNearest projects it
  // onto the path.
  const auto w = pickWorld(widgetPos, scene_->pathActor());
  if (!w) return false;
  nav_.jumpToNearest(*w);
  return true;
}

bool OverviewView::pickSurfaceAt(const QPoint& widgetPos) {
  if (scene_->surfaceOpacity() <= 0) return false;  // an invisible wall is not clicked on
  const auto w = pickWorld(widgetPos, scene_->surfaceActor());
  if (!w) return false;
  nav_.jumpToNearest(*w);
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
  if (click && (e->modifiers() & Qt::ShiftModifier)) {
    // Shift+click: the crosshair on the surface point (a path end can be set there).
    if (scene_->surfaceOpacity() > 0)
      if (const auto w = pickWorld(e->pos(), scene_->surfaceActor())) nav_.setCrosshairAt(*w);
  } else if (click) {
    pickPathAt(e->pos());
  }
}

void OverviewView::mouseDoubleClickEvent(QMouseEvent* e) {
  // Qt sends this instead of the second press; its release is not a click of its own. The VTK
  // interactor has seen it; QWidget's default would call mousePressEvent, so it is not called.
  pressButton_ = Qt::NoButton;
  e->accept();
  // A double click tries the path first (it is inside the translucent surface, so the user may have
  // aimed at it), then the surface.
  if (e->button() == Qt::LeftButton && !pickPathAt(e->pos())) pickSurfaceAt(e->pos());
}

void OverviewView::wheelEvent(QWheelEvent* e) {
  autoFit_ = false;
  e->accept();  // VTK zooms; a scroll area around the pane must not scroll as well
}

void OverviewView::requestRender() {
  // An active timer already has a render queued for this pass of the event loop.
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
