#pragma once
/// \file GridCurve.h
/// What a user sees in a written 0/1 skeleton grid, counted the way a user counts it: voxels,
/// voxels with exactly one 26-neighbour (end points), with exactly two, without any, and
/// 26-connected components. Shared by the skeleton's logic and CLI tests.

#include <array>
#include <cstdint>
#include <vector>

namespace viren::test {

struct GridCurveCounts {
  std::int64_t voxels = 0;
  int oneNeighbour = 0;
  int twoNeighbours = 0;
  int isolated = 0;
  int components = 0;
};

/// `s`: d[0] * d[1] * d[2] bytes, x fastest; nonzero is the curve.
inline GridCurveCounts countGridCurve(const std::uint8_t* s, const std::array<std::int64_t, 3>& d) {
  const std::int64_t n = d[0] * d[1] * d[2];
  auto forNeighbours = [&](std::int64_t v, auto&& f) {
    const std::int64_t i = v % d[0], j = (v / d[0]) % d[1], k = v / (d[0] * d[1]);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const std::int64_t ii = i + dx, jj = j + dy, kk = k + dz;
          if ((dx || dy || dz) && ii >= 0 && jj >= 0 && kk >= 0 && ii < d[0] && jj < d[1] &&
              kk < d[2])
            f(ii + d[0] * (jj + d[1] * kk));
        }
  };
  GridCurveCounts c;
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  for (std::int64_t v = 0; v < n; ++v) {
    if (!s[v]) continue;
    ++c.voxels;
    int count = 0;
    forNeighbours(v, [&](std::int64_t u) { count += s[u] != 0; });
    c.oneNeighbour += count == 1;
    c.twoNeighbours += count == 2;
    c.isolated += count == 0;
    if (seen[static_cast<std::size_t>(v)]) continue;
    // A new component: flood it so its other voxels are not counted again.
    ++c.components;
    std::vector<std::int64_t> queue{v};
    seen[static_cast<std::size_t>(v)] = 1;
    for (std::size_t q = 0; q < queue.size(); ++q)
      forNeighbours(queue[q], [&](std::int64_t u) {
        if (s[u] && !seen[static_cast<std::size_t>(u)]) {
          seen[static_cast<std::size_t>(u)] = 1;
          queue.push_back(u);
        }
      });
  }
  return c;
}

}  // namespace viren::test
