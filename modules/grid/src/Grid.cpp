#include "viren/grid/Grid.h"

#include <algorithm>

#include "viren/core/ByteScan.h"

namespace viren::grid {

/// Bounding box of the nonzero voxels (empty box when there are none).
IndexBox nonzeroBox(const std::uint8_t* m, const Dims3& d) {
  IndexBox b;
  b.lo = {d[0], d[1], d[2]};
  b.hi = {-1, -1, -1};
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j) {
      const std::uint8_t* row = m + d[0] * (j + d[1] * k);
      // Per row, the first nonzero byte by a word-wise scan and the last by a short backward
      // loop: most rows of a sparse mask are empty and cost only the fast scan.
      const std::int64_t first = firstNonZeroByte(row, d[0]);
      if (first < 0) continue;
      std::int64_t last = d[0] - 1;
      while (!row[last]) --last;
      b.lo[0] = std::min(b.lo[0], first);
      b.hi[0] = std::max(b.hi[0], last);
      b.lo[1] = std::min(b.lo[1], j);
      b.hi[1] = std::max(b.hi[1], j);
      b.lo[2] = std::min(b.lo[2], k);
      b.hi[2] = std::max(b.hi[2], k);
    }
  // The default IndexBox is the canonical empty box (hi < lo), what boxIsEmpty tests.
  if (b.hi[0] < 0) return IndexBox{};
  return b;
}

// Grows a box by a per-axis margin in voxels, clamped to the grid [0, dims - 1].
IndexBox grow(IndexBox b, const Dims3& margin, const Dims3& dims) {
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::max<std::int64_t>(0, b.lo[a] - margin[a]);
    b.hi[a] = std::min<std::int64_t>(dims[a] - 1, b.hi[a] + margin[a]);
  }
  return b;
}

/// Copies a sub-box of a mask into a dense buffer (nonzero -> 1, or inverted).
std::vector<std::uint8_t> extractBox(const std::uint8_t* m, const Dims3& d, const IndexBox& b,
                                     bool invert) {
  const Dims3 s = boxSize(b);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(voxelCount(s)));
  for (std::int64_t k = 0; k < s[2]; ++k)
    for (std::int64_t j = 0; j < s[1]; ++j) {
      const std::uint8_t* src = m + b.lo[0] + d[0] * ((b.lo[1] + j) + d[1] * (b.lo[2] + k));
      std::uint8_t* dst = out.data() + s[0] * (j + s[1] * k);
      // Normalised to 0/1 so callers can hand the result straight to the distance transform as a
      // feature mask (invert = the background is the feature, for erosion).
      for (std::int64_t i = 0; i < s[0]; ++i) dst[i] = (src[i] != 0) != invert;
    }
  return out;
}

}  // namespace viren::grid
