#pragma once
/// \file DistanceTransform.h
/// Exact Euclidean distance transform on anisotropic grids, in mm: the lumen radius of the
/// pathfinding, the navigation's clearance and the large-ball morphology all come from it.

#include <cstdint>

#include "viren/core/ImageGeometry.h"
#include "viren/core/Progress.h"
#include "viren/grid/Grid.h"

namespace viren::grid {

/// Exact squared Euclidean distance transform (Felzenszwalb & Huttenlocher), in mm^2: for each
/// voxel centre the squared distance to the nearest voxel centre where `feature` is nonzero, with
/// the grid's anisotropic `spacing` (mm). Voxels with no feature anywhere get kFarSquared.
/// `out` holds dims[0]*dims[1]*dims[2] floats.
void squaredDistanceTransform(const std::uint8_t* feature, const Dims3& dims, const Vec3& spacing,
                              float* out, const Progress::Range& progress = nullProgress().range());
/// The value squaredDistanceTransform gives where there is no feature voxel at all.
constexpr float kFarSquared = 1e30f;

}  // namespace viren::grid
