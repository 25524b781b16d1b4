#pragma once
/// \file Grid.h
/// The grid layer below the algorithm modules: byte grids (uint8, x fastest, index
/// i + nx * (j + ny * k)) with their dimensions, and the index boxes on them. Segmentation,
/// pathfinding and navigation share these (and FloodFill.h, DistanceTransform.h,
/// BinaryMorphology.h) without linking one another. IndexBox and LargeBuffer live in core,
/// which is below this layer (Volume uses them).

#include <array>
#include <cstdint>
#include <vector>

#include "viren/core/Volume.h"

namespace viren::grid {

/// Grid dimensions (nx, ny, nz), the same type as core's Index3.
using Dims3 = std::array<std::int64_t, 3>;

inline std::int64_t voxelCount(const Dims3& d) { return d[0] * d[1] * d[2]; }

/// Whether an inclusive box holds no voxel.
inline bool boxIsEmpty(const IndexBox& b) {
  return b.hi[0] < b.lo[0] || b.hi[1] < b.lo[1] || b.hi[2] < b.lo[2];
}
/// Voxels per axis of an inclusive box.
inline Dims3 boxSize(const IndexBox& b) {
  return {b.hi[0] - b.lo[0] + 1, b.hi[1] - b.lo[1] + 1, b.hi[2] - b.lo[2] + 1};
}

/// Bounding box of the nonzero voxels of a byte grid (an empty box when there are none); rows
/// are skipped eight bytes at a time.
IndexBox nonzeroBox(const std::uint8_t* grid, const Dims3& dims);
/// `box` grown by `margin` voxels per side, clamped to the grid.
IndexBox grow(IndexBox box, const Dims3& margin, const Dims3& dims);
/// The voxels of `box` as a dense 0/1 grid of boxSize(box) (nonzero -> 1, or inverted).
std::vector<std::uint8_t> extractBox(const std::uint8_t* grid, const Dims3& dims,
                                     const IndexBox& box, bool invert);

}  // namespace viren::grid
