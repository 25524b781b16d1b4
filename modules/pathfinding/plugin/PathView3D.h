#pragma once
/// \file PathView3D.h
/// The Centerline pane's 3D view (VTK in a QVTKOpenGLNativeWidget): the mask surface
/// (semi-transparent, flying edges on the 0/1 mask in grid index space, placed in world LPS mm by
/// a user matrix built from the ImageGeometry, so oblique and mirrored grids show correctly),
/// the live skeleton branches as lines, the path as a tube, and start and target as spheres.
/// Left drag rotates, right drag or wheel zooms, middle drag pans (VTK trackball camera). The
/// camera starts looking from anterior with superior up (patient's left on screen right).

#include <QVTKOpenGLNativeWidget.h>
#include <QStringList>
#include <memory>
#include <optional>

#include <vtkMatrix4x4.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "viren/core/ImageGeometry.h"
#include "viren/core/Progress.h"

class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace viren {

class Volume;
struct PathComputation;

class PathView3D : public QVTKOpenGLNativeWidget {
  Q_OBJECT
 public:
  explicit PathView3D(QWidget* parent = nullptr);
  ~PathView3D() override;

  /// Rebuilds the scene: `c`'s surface, skeleton (when `showSkeleton`) and path (when
  /// `showPath`), and the start and target spheres. The camera is reset when `c` is another
  /// computation than the one shown before.
  void setScene(std::shared_ptr<const PathComputation> c, bool showSkeleton, bool showPath,
                std::optional<Vec3> start, std::optional<Vec3> target);
  /// What the scene shows: any of "surface", "skeleton", "path", "start", "target" (also the
  /// widget's "parts" property, for tests).
  QStringList parts() const { return parts_; }
  /// Looks from anterior again, fitting the scene.
  void resetCamera();

  QSize sizeHint() const override { return {320, 260}; }

 private:
  void render();

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  std::shared_ptr<const PathComputation> shown_;
  QStringList parts_;
};

/// Surface of a 0/1 uint8 mask at 0.5 (vtkFlyingEdges3D, windowed-sinc smoothing, normals) in
/// grid index coordinates; place it with indexToWorldMatrix. Runs on any thread.
vtkSmartPointer<vtkPolyData> extractMaskSurface(const Volume& mask,
                                                const Progress::Range& progress);

/// world = origin + D * diag(spacing) * index as a 4x4 matrix (a VTK user matrix).
vtkSmartPointer<vtkMatrix4x4> indexToWorldMatrix(const ImageGeometry& g);

}  // namespace viren
