#pragma once
/// \file OverviewScene.h
/// The overview's VTK pipeline, apart from any widget (as EndoscopicVolume is the endoscopic
/// view's): the lumen surface (semi-transparent, opacity adjustable), the skeleton's branches as
/// thin lines, the path flown as a tube, and the endoscope camera as its view frustum (lines from
/// the camera position to the four corners of the image plane, the image plane as a translucent
/// quad, the up vector as an arrow, the position as a small sphere). It fills a vtkRenderer that
/// OverviewView shows in its QVTKOpenGLNativeWidget, or an offscreen render window in a test.
/// The camera glyph's points are moved in place on every camera change; nothing else is rebuilt.
/// The surface may be coloured by the wall's coverage (issue 16: seen, unseen, reviewed per
/// triangle, CoverageItem): a colour array on the scene's own shallow copy of the mesh, filled
/// in place on each change; off by default, and without coverage the surface is as before.

#include <QColor>
#include <QString>
#include <QStringList>
#include <array>
#include <cstdint>
#include <vector>

#include <vtkSmartPointer.h>

#include "viren/core/ImageGeometry.h"
#include "viren/nav/Camera.h"

class vtkActor;
class vtkConeSource;
class vtkPoints;
class vtkPolyData;
class vtkRenderer;
class vtkSphereSource;
class vtkUnsignedCharArray;

namespace viren {

struct PathData;

/// The endoscope camera's glyph in world mm, as the overview draws it.
struct Frustum {
  Vec3 apex{0, 0, 0};  ///< the camera position
  /// Corners of the image plane as the endoscope sees them: bottom left, bottom right, top
  /// right, top left.
  std::array<Vec3, 4> corners{};
  Vec3 upTip{0, 0, 0};    ///< tip of the up arrow (apex + 0.8 x distance along camera.up())
  double distanceMm = 0;  ///< distance of the image plane from the apex along forward()
};

/// The frustum of `camera` with vertical field of view `fovDegrees`, aspect `aspect` (width /
/// height) and the image plane at `distanceMm`.
Frustum frustumOf(const nav::Camera& camera, double fovDegrees, double aspect, double distanceMm);

class OverviewScene {
 public:
  /// The parts, as parts() names them and setPartVisible() takes them.
  static constexpr const char* kSurface = "surface";
  static constexpr const char* kSkeleton = "skeleton";
  static constexpr const char* kPath = "path";
  static constexpr const char* kCamera = "camera";
  /// Colours of the path tube, the skeleton lines and the camera glyph (frustum and plane).
  static const QColor& pathColor();
  static const QColor& skeletonColor();
  static const QColor& cameraColor();
  /// Colours of the surface's triangles when coloured by coverage.
  static const QColor& seenColor();
  static const QColor& unseenColor();
  static const QColor& reviewedColor();

  /// Adds the scene's actors to `renderer` (the widget's, or an offscreen window's).
  explicit OverviewScene(vtkSmartPointer<vtkRenderer> renderer);
  ~OverviewScene();
  OverviewScene(const OverviewScene&) = delete;
  OverviewScene& operator=(const OverviewScene&) = delete;
  vtkRenderer* renderer() const;

  /// The skeleton lines and the path tube of `path` (null: neither).
  void setPath(const PathData* path);
  /// The lumen surface (world mm; null or empty: none). The mesh is shared, not copied.
  void setSurface(vtkPolyData* mesh);
  /// The camera glyph at `camera` with the image plane at `distanceMm` (null: no glyph).
  void setCamera(const nav::Camera* camera, double fovDegrees, double aspect, double distanceMm);
  /// The coverage of the surface's triangles (CoverageItem::states(): 0 unseen, 1 seen, 2
  /// reviewed; one per polygon, in cell order), copied into the colour array; null, or a count
  /// that is not the surface's polygon count: none.
  void setCoverage(const std::vector<std::uint8_t>* states);
  /// Whether the surface shows the coverage's colours (when there is one); default false.
  void setCoverageVisible(bool visible);
  bool coverageVisible() const { return showCoverage_; }
  /// The surface is coloured now (visible, with a coverage that fits it).
  bool coverageShown() const;
  /// Opacity of the lumen surface, 0 (invisible) .. 1 (opaque); default 0.3.
  void setSurfaceOpacity(double opacity);
  double surfaceOpacity() const { return opacity_; }
  /// Shows or hides a part; false for an unknown name (nothing changes).
  bool setPartVisible(const QString& part, bool visible);
  bool partVisible(const QString& part) const;
  /// The parts that exist and are visible, in the order surface, skeleton, path, camera.
  QStringList parts() const;
  /// The camera glyph as last placed (world mm); zero without a camera.
  const Frustum& frustum() const { return frustum_; }
  /// Looks from anterior with superior up (patient's left on screen right), fitting the
  /// surface, skeleton and path (not the camera glyph, which may reach out of the organ).
  void resetCamera();
  /// The actors a click picks on (null while there is none).
  vtkActor* surfaceActor() const;
  vtkActor* pathActor() const;

 private:
  void buildCameraGlyph();
  void applyCoverageColours();
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkPolyData> surfaceData_;  ///< shallow copy of the mesh: its own cell data
  vtkSmartPointer<vtkUnsignedCharArray> coverageColours_;
  bool hasCoverage_ = false, showCoverage_ = false;
  vtkSmartPointer<vtkActor> surface_, skeleton_, path_;
  // The camera glyph; its points are moved on every camera change.
  vtkSmartPointer<vtkPoints> frustumPoints_, planePoints_, upPoints_;
  vtkSmartPointer<vtkPolyData> frustumData_, planeData_, upData_;
  vtkSmartPointer<vtkConeSource> upCone_;
  vtkSmartPointer<vtkSphereSource> marker_;
  /// frustum lines, image plane, up line, up cone, position sphere
  std::array<vtkSmartPointer<vtkActor>, 5> cameraActors_;
  bool hasCamera_ = false;
  double opacity_ = 0.3;
  bool showSurface_ = true, showSkeleton_ = true, showPath_ = true, showCamera_ = true;
  Frustum frustum_;
};

}  // namespace viren
