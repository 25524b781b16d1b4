#pragma once
/// \file CrossSection.h
/// The lumen's cross-section in a plane through a path point: the plane normal to the path's
/// tangent is sampled on a fine square grid (half the smallest voxel spacing by default) with
/// trilinear interpolation of the mask, the region at the 0.5 level connected to the path point
/// is kept, and its outline is traced by marching squares with sub-pixel edge positions. Area,
/// perimeter, equivalent diameter, minimum and maximum Feret diameters (calipers) and the
/// maximum inscribed circle are measured on that outline, in mm.
///
/// Interpolating the mask and taking the 0.5 level, rather than counting the voxels a plane
/// touches, makes the measures sub-voxel accurate and independent of the grid's orientation:
/// an oblique plane through an anisotropic or mirrored grid sees the same boundary as an
/// axis-aligned one (tests/unit/measurement/test_cross_section.cpp measures the error).

#include <array>
#include <vector>

#include "viren/core/Vec3.h"
#include "viren/measure/Sampling.h"

namespace viren::measure {

/// A point in a cross-section's plane: mm along its u and v axes from the path point.
struct Point2 {
  double x = 0;
  double y = 0;
};

struct CrossSectionOptions {
  double pixelMm = 0;             ///< in-plane sampling step; 0 = half the smallest voxel spacing
  double initialHalfWidthMm = 0;  ///< first half width of the sampled square; 0 = 16 mm
  double maxHalfWidthMm = 250;    ///< the square grows (doubling) up to this while the region
                                  ///< touches its border
  int maxPixels = 1025;           ///< per side; the step grows beyond it
  /// Gaussian smoothing of the sampled plane before the 0.5 level is taken (sigma, mm);
  /// negative = half the largest voxel spacing, 0 = none (the bare trilinear level).
  double smoothingMm = -1;
};

/// Feret (caliper) diameters of a point set in the plane, with the calipers' end points.
struct Feret {
  double minMm = 0;
  double maxMm = 0;
  std::array<Point2, 2> minCaliper{};  ///< a point of the set and its projection on the
                                       ///< opposite supporting line
  std::array<Point2, 2> maxCaliper{};  ///< the two points farthest apart
};

struct CrossSection {
  Vec3 pointMm{0, 0, 0};  ///< the path point (the plane's origin)
  Vec3 tangent{0, 0, 1};  ///< the plane's normal
  Vec3 uAxis{1, 0, 0};    ///< in-plane axes (u = the path frame's normal, v = tangent x u)
  Vec3 vAxis{0, 1, 0};
  bool inObject = false;   ///< the path point (within one voxel diagonal) lies in the object
  bool truncated = false;  ///< the region still touched the border at maxHalfWidthMm (the
                           ///< plane runs along the organ): its measures are of the cut-off part
  double areaMm2 = 0;
  double perimeterMm = 0;
  double equivalentDiameterMm = 0;  ///< 2 sqrt(area / pi)
  double minDiameterMm = 0;         ///< minimum Feret diameter
  double maxDiameterMm = 0;         ///< maximum Feret diameter
  double inscribedDiameterMm = 0;   ///< diameter of the largest circle inside the region
  Point2 inscribedCentre{};
  Feret feret{};
  /// The region's outlines (closed, in-plane mm, the inside on the left): the outer one first,
  /// then holes.
  std::vector<std::vector<Point2>> contours;

  Vec3 toWorld(const Point2& p) const;
};

/// Measures the cross-section of `mask` (object >= 0.5 after interpolation: a 0/1 mask or a
/// label map reduced to 0/1) through `pointMm` normal to `tangent`; `uHint` (made orthogonal to
/// the tangent) is the plane's u axis. A path point outside the object but within one voxel
/// diagonal of it is moved to the nearest in-plane object pixel; farther out the section is
/// empty with inObject false.
CrossSection measureCrossSection(const LinearSampler& mask, const Vec3& pointMm,
                                 const Vec3& tangent, const Vec3& uHint,
                                 const CrossSectionOptions& options = {});

/// Minimum and maximum Feret diameters of a point set (its convex hull; rotating calipers).
Feret feretDiameters(const std::vector<Point2>& points);
/// Signed area of a closed polygon (positive counter-clockwise), mm^2.
double polygonArea(const std::vector<Point2>& loop);
/// Length of a closed polygon, mm.
double polygonPerimeter(const std::vector<Point2>& loop);

}  // namespace viren::measure
