/// \file OverviewScene.cpp
/// The overview's actors: built from the path and the surface, the camera glyph moved in place.
#include "OverviewScene.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkConeSource.h>
#include <vtkMath.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

#include "viren/core/PathItem.h"
#include "viren/ui/VtkScene.h"

namespace viren {

namespace {

using namespace vtkscene;

// The scene speaks viren::Vec3 (what VTK's double[3] calls take via data()); the camera's GLM
// vectors are converted here, at the boundary.
Vec3 toVec3(const nav::dvec3& v) { return {v.x, v.y, v.z}; }

/// Grows `b` (xmin, xmax, ymin, ...) by the bounds of `a` when it has any.
// Uninitialised bounds (an actor with empty data) are skipped rather than merged, so they cannot
// drag the camera reset towards VTK's placeholder bounds.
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

/// Poly data over `points` with the given lines and polygons (either may be null).
vtkSmartPointer<vtkPolyData> polyData(vtkPoints* points, vtkCellArray* lines, vtkCellArray* polys) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  if (lines) pd->SetLines(lines);
  if (polys) pd->SetPolys(polys);
  return pd;
}

/// The skeleton's branches as one poly line each; null when there are none.
vtkSmartPointer<vtkPolyData> skeletonLines(const std::vector<std::vector<Vec3>>& branches) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& b : branches) {
    if (b.size() < 2) continue;
    // vtkCellArray's legacy insertion: the cell size first, then its point ids; every branch gets
    // its own points, shared junction points are simply duplicated.
    lines->InsertNextCell(static_cast<int>(b.size()));
    for (const Vec3& p : b) lines->InsertCellPoint(points->InsertNextPoint(p.data()));
  }
  if (lines->GetNumberOfCells() == 0) return nullptr;
  return polyData(points, lines, nullptr);
}

}  // namespace

// Image plane at distanceMm ahead, half height from the vertical field of view, half width from
// the aspect ratio (width / height) that the endoscopic view reports; camera axes as in Camera.h
// (forward is the camera's -z).
Frustum frustumOf(const nav::Camera& camera, double fovDegrees, double aspect, double distanceMm) {
  const nav::dvec3 p = camera.position, f = camera.forward(), u = camera.up(), r = camera.right();
  const double hh = distanceMm * std::tan(vtkMath::RadiansFromDegrees(fovDegrees) / 2);
  const double hw = hh * aspect;
  const nav::dvec3 c = p + f * distanceMm;
  Frustum out;
  out.apex = toVec3(p);
  out.corners = {toVec3(c - r * hw - u * hh), toVec3(c + r * hw - u * hh),
                 toVec3(c + r * hw + u * hh), toVec3(c - r * hw + u * hh)};
  // The up arrow reaches 0.8 of the plane's distance: long enough to read the roll, short of the
  // plane so it does not cross the quad.
  out.upTip = toVec3(p + u * (0.8 * distanceMm));
  out.distanceMm = distanceMm;
  return out;
}

const QColor& OverviewScene::pathColor() {
  static const QColor c(0, 230, 255);  // as the Centerline pane draws the path
  return c;
}
const QColor& OverviewScene::skeletonColor() {
  static const QColor c(170, 110, 255);
  return c;
}
const QColor& OverviewScene::cameraColor() {
  static const QColor c(255, 205, 40);
  return c;
}
const QColor& OverviewScene::seenColor() {
  static const QColor c(70, 190, 90);
  return c;
}
const QColor& OverviewScene::unseenColor() {
  static const QColor c(230, 50, 40);
  return c;
}
const QColor& OverviewScene::reviewedColor() {
  static const QColor c(70, 120, 240);
  return c;
}

// The camera glyph exists from the start (hidden); the path and surface actors come and go with
// the data.
OverviewScene::OverviewScene(vtkSmartPointer<vtkRenderer> renderer)
    : renderer_(std::move(renderer)) {
  buildCameraGlyph();
}

OverviewScene::~OverviewScene() = default;

vtkRenderer* OverviewScene::renderer() const { return renderer_; }
vtkActor* OverviewScene::surfaceActor() const { return surface_; }
vtkActor* OverviewScene::pathActor() const { return path_; }

void OverviewScene::buildCameraGlyph() {
  // Point sets of a fixed size, filled by setCamera: apex then the four corners; the quad; the
  // up line.
  frustumPoints_ = vtkSmartPointer<vtkPoints>::New();
  frustumPoints_->SetNumberOfPoints(5);
  auto frustumLines = vtkSmartPointer<vtkCellArray>::New();
  // Four edges from the apex to the corners, then the rim as one closed polyline.
  for (vtkIdType c = 1; c <= 4; ++c) {
    const vtkIdType ids[2] = {0, c};
    frustumLines->InsertNextCell(2, ids);
  }
  const vtkIdType rim[5] = {1, 2, 3, 4, 1};
  frustumLines->InsertNextCell(5, rim);
  frustumData_ = polyData(frustumPoints_, frustumLines, nullptr);

  planePoints_ = vtkSmartPointer<vtkPoints>::New();
  planePoints_->SetNumberOfPoints(4);
  auto quad = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType quadIds[4] = {0, 1, 2, 3};
  quad->InsertNextCell(4, quadIds);
  planeData_ = polyData(planePoints_, nullptr, quad);

  upPoints_ = vtkSmartPointer<vtkPoints>::New();
  upPoints_->SetNumberOfPoints(2);
  auto upLine = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType upIds[2] = {0, 1};
  upLine->InsertNextCell(2, upIds);
  upData_ = polyData(upPoints_, upLine, nullptr);

  upCone_ = vtkSmartPointer<vtkConeSource>::New();
  upCone_->SetResolution(16);
  upCone_->CappingOn();
  marker_ = vtkSmartPointer<vtkSphereSource>::New();
  marker_->SetThetaResolution(16);
  marker_->SetPhiResolution(12);

  // A colour apart from the glyph's, so the up arrow (the roll of the view) stands out.
  const QColor upColor(255, 110, 60);
  cameraActors_[0] = actorFor(frustumData_);
  setColor(cameraActors_[0], cameraColor());
  cameraActors_[0]->GetProperty()->SetLineWidth(2);
  cameraActors_[0]->GetProperty()->LightingOff();
  cameraActors_[1] = actorFor(planeData_);
  setColor(cameraActors_[1], cameraColor());
  // Translucent, unlit: the plane shows the field of view without hiding what lies behind it.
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
}

void OverviewScene::setPath(const PathData* d) {
  // Rebuilt from scratch: a path change is rare compared with camera moves, which never come here.
  if (skeleton_) renderer_->RemoveActor(skeleton_);
  if (path_) renderer_->RemoveActor(path_);
  skeleton_ = path_ = nullptr;
  if (!d) return;
  // The skeleton is context (all branches the centerline search saw); it is not pickable, so a
  // click lands on the path flown or the surface, never on a branch the camera cannot reach.
  if (vtkSmartPointer<vtkPolyData> lines = skeletonLines(d->skeletonMm)) {
    skeleton_ = actorFor(lines);
    setColor(skeleton_, skeletonColor());
    skeleton_->GetProperty()->SetLineWidth(1.5);
    skeleton_->GetProperty()->LightingOff();
    skeleton_->PickableOff();
    skeleton_->SetVisibility(showSkeleton_);
    renderer_->AddActor(skeleton_);
  }
  if (d->pointsMm.size() >= 2) {
    // A tube about a fifth of the lumen wide: visible inside the translucent surface.
    auto tube = vtkSmartPointer<vtkTubeFilter>::New();
    tube->SetInputData(polyline(d->pointsMm));
    // Clamped between 0.3 and 2 mm so a very thin or very wide lumen still gets a usable tube.
    tube->SetRadius(std::clamp(0.2 * medianRadius(d->radiusMm), 0.3, 2.0));
    tube->SetNumberOfSides(12);
    tube->CappingOn();
    tube->Update();
    path_ = actorFor(tube->GetOutput());
    setColor(path_, pathColor());
    path_->SetVisibility(showPath_);
    renderer_->AddActor(path_);
  }
}

void OverviewScene::setSurface(vtkPolyData* mesh) {
  if (surface_) renderer_->RemoveActor(surface_);
  surface_ = nullptr;
  // An empty mesh would make VTK's bounds uninitialised; no actor is better than an empty one.
  surfaceData_ = nullptr;
  hasCoverage_ = false;
  if (!mesh || mesh->GetNumberOfPoints() == 0) return;
  // The study's mesh is never modified: the colours go on a copy that shares its arrays.
  surfaceData_ = vtkSmartPointer<vtkPolyData>::New();
  surfaceData_->ShallowCopy(mesh);
  surface_ = actorFor(surfaceData_);
  surface_->GetProperty()->SetColor(0.90, 0.72, 0.50);
  surface_->GetProperty()->SetOpacity(opacity_);
  surface_->GetProperty()->SetSpecular(0.2);
  surface_->GetProperty()->SetSpecularPower(20);
  surface_->SetVisibility(showSurface_);
  renderer_->AddActor(surface_);
}

void OverviewScene::setCamera(const nav::Camera* cam, double fovDegrees, double aspect, double d) {
  hasCamera_ = cam != nullptr;
  for (auto& a : cameraActors_) a->SetVisibility(hasCamera_ && showCamera_);
  if (!cam) {
    frustum_ = Frustum{};
    return;
  }
  // Moving points in place (and Modified()) is cheaper than rebuilding the glyph's poly data and
  // actors on every camera change, which happens at the autopilot's tick rate.
  frustum_ = frustumOf(*cam, fovDegrees, aspect, d);
  frustumPoints_->SetPoint(0, frustum_.apex.data());
  for (int c = 0; c < 4; ++c) {
    frustumPoints_->SetPoint(c + 1, frustum_.corners[c].data());
    planePoints_->SetPoint(c, frustum_.corners[c].data());
  }
  // The arrow is a shaft to 0.6 d and a cone centred at 0.7 d, height 0.2 d: its tip is at 0.8 d,
  // Frustum::upTip.
  const nav::dvec3 p = cam->position, u = cam->up();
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
  // Clamped so that the marker stays visible for a tiny glyph and does not swallow the lumen for a
  // large one.
  marker_->SetRadius(std::clamp(0.08 * d, 0.3, 2.5));
  // The glyph may have left the depth range the overview camera clips to.
  renderer_->ResetCameraClippingRange();
}

void OverviewScene::setCoverage(const std::vector<std::uint8_t>* states) {
  hasCoverage_ = false;
  // Only a mesh of polygons alone lines up one state per cell.
  if (states && surfaceData_ && surfaceData_->GetNumberOfVerts() == 0 &&
      surfaceData_->GetNumberOfLines() == 0 && surfaceData_->GetNumberOfStrips() == 0 &&
      static_cast<std::size_t>(surfaceData_->GetNumberOfPolys()) == states->size()) {
    if (!coverageColours_) {
      coverageColours_ = vtkSmartPointer<vtkUnsignedCharArray>::New();
      coverageColours_->SetName("coverage");
      coverageColours_->SetNumberOfComponents(3);
    }
    coverageColours_->SetNumberOfTuples(static_cast<vtkIdType>(states->size()));
    const QColor* colours[3] = {&unseenColor(), &seenColor(), &reviewedColor()};
    unsigned char* out = coverageColours_->GetPointer(0);
    for (std::size_t i = 0; i < states->size(); ++i) {
      const QColor& c = *colours[(*states)[i] <= 2 ? (*states)[i] : 0];
      out[3 * i] = static_cast<unsigned char>(c.red());
      out[3 * i + 1] = static_cast<unsigned char>(c.green());
      out[3 * i + 2] = static_cast<unsigned char>(c.blue());
    }
    coverageColours_->Modified();  // the only thing that changes: the mapper uploads the colours
    if (surfaceData_->GetCellData()->GetArray("coverage") != coverageColours_)
      surfaceData_->GetCellData()->AddArray(coverageColours_);
    hasCoverage_ = true;
  } else if (surfaceData_ && surfaceData_->GetCellData()->GetArray("coverage")) {
    surfaceData_->GetCellData()->RemoveArray("coverage");
  }
  applyCoverageColours();
}

void OverviewScene::setCoverageVisible(bool visible) {
  showCoverage_ = visible;
  applyCoverageColours();
}

bool OverviewScene::coverageShown() const { return surface_ && hasCoverage_ && showCoverage_; }

void OverviewScene::applyCoverageColours() {
  if (!surface_) return;
  vtkMapper* m = surface_->GetMapper();
  if (coverageShown()) {
    m->SetScalarModeToUseCellFieldData();
    m->SelectColorArray("coverage");
    m->SetColorModeToDirectScalars();
    m->ScalarVisibilityOn();
  } else {
    m->ScalarVisibilityOff();
  }
}

void OverviewScene::setSurfaceOpacity(double opacity) {
  // Out-of-range values are clamped rather than refused; the slider cannot produce them anyway.
  opacity_ = std::clamp(opacity, 0.0, 1.0);
  if (surface_) surface_->GetProperty()->SetOpacity(opacity_);
}

// The part names are the ones the pane's check boxes and the tests use; an unknown name is
// reported so a caller's typo does not pass silently.
bool OverviewScene::setPartVisible(const QString& part, bool visible) {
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
    return false;
  }
  return true;
}

bool OverviewScene::partVisible(const QString& part) const {
  if (part == kSurface) return showSurface_;
  if (part == kSkeleton) return showSkeleton_;
  if (part == kPath) return showPath_;
  if (part == kCamera) return showCamera_;
  return false;
}

QStringList OverviewScene::parts() const {
  // Only what is present and shown, so a test can tell what the image contains.
  QStringList p;
  if (surface_ && showSurface_) p << kSurface;
  if (skeleton_ && showSkeleton_) p << kSkeleton;
  if (path_ && showPath_) p << kPath;
  if (hasCamera_ && showCamera_) p << kCamera;
  return p;
}

void OverviewScene::resetCamera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  // LPS: anterior is -y, superior +z. Looking along +y with +z up puts +x (left) on the right.
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(0, -1, 0);
  cam->SetViewUp(0, 0, 1);
  // Bounds of the data only, not of the camera glyph: the overview frames the organ, and the glyph
  // moves with every camera change.
  double b[6] = {0, 0, 0, 0, 0, 0};
  bool any = false;
  addBounds(b, any, surface_);
  addBounds(b, any, skeleton_);
  addBounds(b, any, path_);
  if (any)
    renderer_->ResetCamera(b);
  else
    renderer_->ResetCamera();
  // A little zoom in after ResetCamera, which leaves a generous margin around the bounds.
  cam->Zoom(1.1);
  renderer_->ResetCameraClippingRange();
}

}  // namespace viren
