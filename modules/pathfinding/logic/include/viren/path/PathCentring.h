#pragma once
/// \file PathCentring.h
/// Centring of the optimal path in the lumen after the graph search (issue 12). The skeleton of a
/// voxel mask lies on the voxel grid and, in a tortuous lumen, its shortest route cuts the inner
/// side of the bends; the moving average of smoothAndResample then shortens the curve further.
/// Centring moves each point, within the plane normal to the path, to the area centroid of the
/// lumen's cross-section there (found by casting rays in that plane to the wall, located at
/// sub-voxel precision on the trilinear interpolation of the mask), alternating with a
/// non-shrinking (Taubin) smoothing and a re-sampling at uniform arc length, so the points keep
/// their spacing instead of bunching where the curve was straightened. All in world mm: an
/// anisotropic spacing and a direction matrix only enter through the index <-> world mapping.

#include <cstdint>
#include <vector>

#include "viren/core/ImageGeometry.h"
#include "viren/path/LumenRadius.h"

namespace viren::path {

/// How smoothAndResample centres the path (CenterlineOptions::centringIterations).
struct PathCentring {
  int iterations = 0;  ///< centring + smoothing rounds; 0 = off (the path as before issue 12)
  bool fixFirst =
      false;             ///< keep the first point (the user's start point the path was extended to)
  bool fixLast = false;  ///< keep the last point (the user's target point)
};

/// Centres a polyline (world mm, inside the object of the 0/1 `mask` on `geometry`'s grid) in the
/// lumen as described in the file comment, `centring.iterations` rounds. Returns the centred
/// polyline, re-sampled every quarter of its median lumen radius (at least one voxel). A point
/// whose centroid would fall outside the object keeps its position, so the result stays inside the
/// object wherever the input was (the straight segments between points are checked by the caller).
std::vector<Vec3> centrePolyline(const std::vector<Vec3>& pointsMm, const std::uint8_t* mask,
                                 const LumenRadius& radiusMm, const ImageGeometry& geometry,
                                 const PathCentring& centring);

/// Extends a route (world mm) at its front (`atFront`) or back to `pointMm` when that point lies
/// in the object beyond the route's end: further along the route's direction there (within 75
/// degrees of it) and joined to the end by a straight segment inside the object; a point within
/// half a voxel of the end replaces it. On a coarse grid the skeleton stops a radius or more short
/// of the lumen's ends, so without this the path would not reach the requested start and target.
/// Returns whether it extended the route.
bool extendRouteToPoint(std::vector<Vec3>& routeMm, const Vec3& pointMm, bool atFront,
                        const std::uint8_t* mask, const ImageGeometry& geometry);

}  // namespace viren::path
