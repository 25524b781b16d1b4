#pragma once
/// \file MaskLookup.h
/// Private to the pathfinding library: whether a world point (mm) falls in an object voxel of a
/// byte mask on grid `g`, by nearest-voxel lookup (outside the grid is background). The path's
/// smoothing and its centring both keep their points inside the lumen with it.

#include <cstdint>

#include "viren/core/ImageGeometry.h"

namespace viren::path::detail {

inline bool insideObject(const std::uint8_t* mask, const ImageGeometry& g, const Vec3& pointMm) {
  const Index3 n = g.worldToNearestIndex(pointMm);
  if (!g.contains(n)) return false;
  return mask[n[0] + g.dimensions[0] * (n[1] + g.dimensions[1] * n[2])] != 0;
}

}  // namespace viren::path::detail
