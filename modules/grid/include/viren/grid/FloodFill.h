#pragma once
/// \file FloodFill.h
/// Scanline flood fill on a byte grid, the building block of region growing, hole filling and
/// connected components.

#include <cstdint>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/grid/Grid.h"

namespace viren::grid {

/// Scanline flood fill on a byte grid (x fastest, index i + nx*(j + ny*k)): every voxel whose
/// value is `from` and that is connected to one of `seeds` (linear indices) through voxels of
/// value `from` becomes `to`. Seeds whose voxel is not `from` are ignored. `connectivity` is 6
/// (faces) or 26 (faces, edges, corners); a grid with nz = 1 gives 4- or 8-connectivity in 2D.
/// Reports progress as filled / `expectedTotal` (when > 0) and checks cancel about every million
/// voxels (throws viren::Canceled). Returns the number of voxels changed. `from` != `to`.
std::int64_t floodFill(std::uint8_t* grid, const Dims3& dims,
                       const std::vector<std::int64_t>& seeds, std::uint8_t from, std::uint8_t to,
                       int connectivity, const Progress::Range& progress = nullProgress().range(),
                       std::int64_t expectedTotal = 0);

/// Throws viren::Error unless `c` is 6 or 26.
void checkConnectivity(int c);

}  // namespace viren::grid
