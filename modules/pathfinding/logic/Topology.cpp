#include "viren/path/Topology.h"

#include <algorithm>
#include <vector>

#include "viren/grid/FloodFill.h"

namespace viren::path {

// Used by the tests to check that thinning preserved topology: the Euler characteristic and the
// numbers of components and cavities of the skeleton must equal the object's.
TopologySummary analyseTopology(const std::uint8_t* grid, const Dims3& dims) {
  TopologySummary s;
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  std::int64_t lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i)
        if (grid[i + nx * (j + ny * k)]) {
          ++s.voxels;
          const std::int64_t c[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
        }
  if (s.voxels == 0) return s;

  // Bounding box padded by one background voxel on every side.
  const Dims3 bd{hi[0] - lo[0] + 3, hi[1] - lo[1] + 3, hi[2] - lo[2] + 3};
  std::vector<std::uint8_t> box(static_cast<std::size_t>(bd[0] * bd[1] * bd[2]), 0);
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
        if (grid[i + nx * (j + ny * k)])
          box[(i - lo[0] + 1) + bd[0] * ((j - lo[1] + 1) + bd[1] * (k - lo[2] + 1))] = 1;
  // Out-of-box indices read as background, so the cell loop below needs no special cases at the
  // edge of the padded box.
  auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) -> bool {
    if (i < 0 || j < 0 || k < 0 || i >= bd[0] || j >= bd[1] || k >= bd[2]) return false;
    return box[i + bd[0] * (j + bd[1] * k)] != 0;
  };

  // Euler characteristic: a cell of the doubled grid (a, b, c) belongs to the complex when a
  // voxel whose closed cube contains it is set. Along an axis an even coordinate 2t touches
  // voxels t-1 and t, an odd one 2t+1 only voxel t. Dimension of the cell = odd coordinates.
  for (std::int64_t c = 0; c <= 2 * bd[2]; ++c)
    for (std::int64_t b = 0; b <= 2 * bd[1]; ++b)
      for (std::int64_t a = 0; a <= 2 * bd[0]; ++a) {
        const std::int64_t ia0 = (a & 1) ? a / 2 : a / 2 - 1, ia1 = a / 2;
        const std::int64_t ib0 = (b & 1) ? b / 2 : b / 2 - 1, ib1 = b / 2;
        const std::int64_t ic0 = (c & 1) ? c / 2 : c / 2 - 1, ic1 = c / 2;
        bool present = false;
        for (std::int64_t z = ic0; z <= ic1 && !present; ++z)
          for (std::int64_t y = ib0; y <= ib1 && !present; ++y)
            for (std::int64_t x = ia0; x <= ia1 && !present; ++x) present = at(x, y, z);
        if (!present) continue;
        // Euler characteristic = vertices - edges + faces - cubes of the cubical complex of the
        // object (closed unit cubes around the voxels), which is the topology of 26-connected
        // voxels.
        const int dim = static_cast<int>((a & 1) + (b & 1) + (c & 1));
        s.euler += (dim % 2 == 0) ? 1 : -1;
      }

  // Components: 26-connected object, then 6-connected background (the padding makes the outside
  // one component, so cavities = background components - 1).
  // Labels: 1 object not yet visited, 2 object visited, 0 background not visited, 3 visited.
  std::vector<std::uint8_t> work(box);
  std::int64_t objectComponents = 0, backgroundComponents = 0;
  for (std::size_t p = 0; p < work.size(); ++p) {
    if (work[p] == 1) {
      grid::floodFill(work.data(), bd, {static_cast<std::int64_t>(p)}, 1, 2, 26);
      ++objectComponents;
    } else if (work[p] == 0) {
      grid::floodFill(work.data(), bd, {static_cast<std::int64_t>(p)}, 0, 3, 6);
      ++backgroundComponents;
    }
  }
  s.components = objectComponents;
  s.cavities = backgroundComponents - 1;
  return s;
}

}  // namespace viren::path
