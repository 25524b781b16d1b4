#include "PathView3D.h"

#include <QVariant>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>

#include <algorithm>
#include <cmath>

#include "PathSession.h"
#include "logic/Surface.h"
#include "viren/core/Volume.h"
#include "viren/ui/VtkScene.h"

namespace viren {

namespace {

using namespace vtkscene;

}  // namespace

vtkSmartPointer<vtkMatrix4x4> indexToWorldMatrix(const ImageGeometry& g) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, g.direction[r * 3 + c] * g.spacing[c]);
    m->SetElement(r, 3, g.origin[r]);
  }
  return m;
}

vtkSmartPointer<vtkPolyData> extractMaskSurface(const Volume& mask,
                                                const Progress::Range& progress) {
  // The surface module's mesh in index space; the actor's user matrix places it.
  surface::SurfaceOptions o;
  o.smoothingIterations = 12;
  o.indexSpace = true;
  return surface::extractSurface(mask, o, progress).mesh;
}

PathView3D::PathView3D(QWidget* parent) : QVTKOpenGLNativeWidget(parent) {
  setObjectName("PathView3D");
  renderer_ = setUpTrackballScene(this, window_);
  setToolTip(tr("3D view: left drag rotates, right drag or wheel zooms, middle drag pans"));
  setProperty("parts", QVariant(parts_));
}

PathView3D::~PathView3D() = default;

void PathView3D::setScene(std::shared_ptr<const PathComputation> c, bool showSkeleton,
                          bool showPath, std::optional<Vec3> start, std::optional<Vec3> target) {
  const bool newResult = c.get() != shown_.get();
  shown_ = std::move(c);
  renderer_->RemoveAllViewProps();
  parts_.clear();
  const PathComputation* pc = shown_.get();
  const double radius = pc ? medianRadius(pc->result.path.radiusMm) : 2.0;

  if (pc && pc->surface && pc->surface->GetNumberOfPoints() > 0) {
    auto a = actorFor(pc->surface);
    a->SetUserMatrix(indexToWorldMatrix(pc->mask->geometry()));
    a->GetProperty()->SetColor(0.90, 0.72, 0.50);
    a->GetProperty()->SetOpacity(0.28);
    a->GetProperty()->SetSpecular(0.2);
    renderer_->AddActor(a);
    parts_ << "surface";
  }
  if (pc && showSkeleton && !pc->result.skeleton.branches.empty()) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    for (const auto& b : pc->result.skeleton.branches) {
      if (b.removed || b.pointsMm.size() < 2) continue;
      lines->InsertNextCell(static_cast<int>(b.pointsMm.size()));
      for (const Vec3& p : b.pointsMm) lines->InsertCellPoint(points->InsertNextPoint(p.data()));
    }
    if (lines->GetNumberOfCells() > 0) {
      auto pd = vtkSmartPointer<vtkPolyData>::New();
      pd->SetPoints(points);
      pd->SetLines(lines);
      auto a = actorFor(pd);
      setColor(a, pathOverlayColor(PathSession::kSkeletonOverlay));
      a->GetProperty()->SetLineWidth(2);
      a->GetProperty()->LightingOff();
      renderer_->AddActor(a);
      parts_ << "skeleton";
    }
  }
  if (pc && showPath && pc->result.path.pointsMm.size() >= 2) {
    auto tube = vtkSmartPointer<vtkTubeFilter>::New();
    tube->SetInputData(polyline(pc->result.path.pointsMm));
    tube->SetRadius(std::clamp(0.2 * radius, 0.3, 2.0));
    tube->SetNumberOfSides(12);
    tube->CappingOn();
    tube->Update();
    auto a = actorFor(tube->GetOutput());
    setColor(a, pathOverlayColor(PathSession::kPathOverlay));
    renderer_->AddActor(a);
    parts_ << "path";
  }
  auto sphere = [&](const std::optional<Vec3>& p, const char* id, const char* part) {
    if (!p) return;
    auto s = vtkSmartPointer<vtkSphereSource>::New();
    s->SetCenter((*p)[0], (*p)[1], (*p)[2]);
    s->SetRadius(std::clamp(0.5 * radius, 1.0, 6.0));
    s->SetThetaResolution(24);
    s->SetPhiResolution(16);
    s->Update();
    auto a = actorFor(s->GetOutput());
    setColor(a, pathOverlayColor(id));
    renderer_->AddActor(a);
    parts_ << part;
  };
  sphere(start, PathSession::kStartOverlay, "start");
  sphere(target, PathSession::kTargetOverlay, "target");
  setProperty("parts", QVariant(parts_));
  if (newResult) resetCamera();
  render();
}

void PathView3D::resetCamera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  // LPS: anterior is -y, superior +z. Looking along +y with +z up puts +x (left) on the right.
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(0, -1, 0);
  cam->SetViewUp(0, 0, 1);
  renderer_->ResetCamera();
  cam->Zoom(1.15);
  renderer_->ResetCameraClippingRange();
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
