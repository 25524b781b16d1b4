#pragma once
/// \file PathScene3D.h
/// The Centerline 3D view's VTK pipeline, apart from the widget that shows it (as the rendering
/// module's EndoscopicVolume is apart from the endoscopic view), so that a test renders it
/// offscreen: the lumen surface (the published SurfaceItem's mesh, world LPS mm,
/// semi-transparent), the live skeleton branches as lines, the path as a tube, and start and
/// target as spheres, in one vtkRenderer. The camera starts looking from anterior with superior
/// up (patient's left on screen right).

#include <QStringList>
#include <memory>
#include <optional>

#include <vtkProp.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include "viren/core/ImageGeometry.h"

namespace viren {

struct PathComputation;

class PathScene3D {
 public:
  PathScene3D();

  /// The renderer holding the scene (add it to any render window, on screen or offscreen).
  vtkRenderer* renderer() const { return renderer_; }

  /// Rebuilds the props: `c`'s surface, skeleton (when `showSkeleton`) and path (when
  /// `showPath`), and the start and target spheres. Returns true when `c` is another computation
  /// than the one shown before (the camera was then reset to fit it).
  bool setScene(std::shared_ptr<const PathComputation> c, bool showSkeleton, bool showPath,
                std::optional<Vec3> start, std::optional<Vec3> target);
  /// What the scene shows: any of "surface", "skeleton", "path", "start", "target".
  const QStringList& parts() const { return parts_; }
  /// Looks from anterior again, fitting the scene.
  void resetCamera();
  /// The lumen surface's actor (null without a surface): what a click in 3D picks path ends on.
  vtkProp* surfaceActor() const { return surface_; }

 private:
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkProp> surface_;
  std::shared_ptr<const PathComputation> shown_;
  QStringList parts_;
};

}  // namespace viren
