#include "PathScene3D.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>

#include <algorithm>

#include "PathPresenter.h"
#include "viren/ui/VtkScene.h"

namespace viren {

using namespace vtkscene;

PathScene3D::PathScene3D() : renderer_(vtkSmartPointer<vtkRenderer>::New()) {
  // The dark gradient of every 3D view of the workstation (setUpTrackballScene's).
  renderer_->SetBackground(0.05, 0.05, 0.07);
  renderer_->SetBackground2(0.18, 0.19, 0.24);
  renderer_->GradientBackgroundOn();
}

// Rebuilt from scratch on every call: the scene has a handful of actors, and rebuilding is
// simpler than tracking which of them changed. The camera is reset only for a new result, so
// toggling the skeleton or moving a seed does not lose the user's view. parts_ lists what is
// shown, for the tests.
bool PathScene3D::setScene(std::shared_ptr<const PathComputation> c, bool showSkeleton,
                           bool showPath, std::optional<Vec3> start, std::optional<Vec3> target) {
  const bool newResult = c.get() != shown_.get();
  shown_ = std::move(c);
  renderer_->RemoveAllViewProps();
  surface_ = nullptr;
  parts_.clear();
  const PathComputation* pc = shown_.get();
  // Tube and spheres are sized from the median lumen radius (mm), so they look the same relative
  // to the organ whatever its size; 2 mm without a result.
  const double radius = pc ? medianRadius(pc->result.path.radiusMm) : 2.0;

  if (pc && pc->surface.mesh && pc->surface.mesh->GetNumberOfPoints() > 0) {
    auto a = actorFor(pc->surface.mesh);  // world mm already: no user matrix
    a->GetProperty()->SetColor(0.90, 0.72, 0.50);
    // Translucent, so the path and skeleton inside the lumen stay visible through the wall.
    a->GetProperty()->SetOpacity(0.28);
    a->GetProperty()->SetSpecular(0.2);
    renderer_->AddActor(a);
    surface_ = a;
    parts_ << "surface";
  }
  if (pc && showSkeleton && !pc->result.skeleton.branches.empty()) {
    // All live branches in one poly data (one line cell per branch): one actor instead of hundreds.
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
      setColor(a, pathOverlayColor(PathPresenter::kSkeletonOverlay));
      a->GetProperty()->SetLineWidth(2);
      // Unlit lines keep the marker colour the slice views use.
      a->GetProperty()->LightingOff();
      renderer_->AddActor(a);
      parts_ << "skeleton";
    }
  }
  if (pc && showPath && pc->result.path.pointsMm.size() >= 2) {
    auto tube = vtkSmartPointer<vtkTubeFilter>::New();
    tube->SetInputData(polyline(pc->result.path.pointsMm));
    // Thin enough to leave the lumen visible around it, thick enough to see at a glance.
    tube->SetRadius(std::clamp(0.2 * radius, 0.3, 2.0));
    tube->SetNumberOfSides(12);
    tube->CappingOn();
    tube->Update();
    auto a = actorFor(tube->GetOutput());
    setColor(a, pathOverlayColor(PathPresenter::kPathOverlay));
    renderer_->AddActor(a);
    parts_ << "path";
  }
  auto sphere = [&](const std::optional<Vec3>& p, const char* id, const char* part) {
    if (!p) return;
    auto s = vtkSmartPointer<vtkSphereSource>::New();
    s->SetCenter((*p)[0], (*p)[1], (*p)[2]);
    // Clamped in mm so a seed stays visible in a thin airway and does not fill a wide colon.
    s->SetRadius(std::clamp(0.5 * radius, 1.0, 6.0));
    s->SetThetaResolution(24);
    s->SetPhiResolution(16);
    s->Update();
    auto a = actorFor(s->GetOutput());
    setColor(a, pathOverlayColor(id));
    renderer_->AddActor(a);
    parts_ << part;
  };
  sphere(start, PathPresenter::kStartOverlay, "start");
  sphere(target, PathPresenter::kTargetOverlay, "target");
  if (newResult) resetCamera();
  return newResult;
}

void PathScene3D::resetCamera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  // LPS: anterior is -y, superior +z. Looking along +y with +z up puts +x (left) on the right.
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(0, -1, 0);
  cam->SetViewUp(0, 0, 1);
  // ResetCamera fits the bounds of everything shown along the direction set above.
  renderer_->ResetCamera();
  cam->Zoom(1.15);
  renderer_->ResetCameraClippingRange();
}

}  // namespace viren
