#pragma once
// Shared by the pathfinding tests: a byte grid with shape stamping (tubes along curves, implicit
// fills), topology of a grid, and the curve-shape measures of a skeleton (end points, largest
// neighbour count, simple points left, 2x2x2 blocks).

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "viren/path/Neighbourhood.h"
#include "viren/path/Topology.h"

namespace viren::path::test {

// ----- Shapes ------------------------------------------------------------------------------

struct Grid {
  Dims3 dims;
  std::vector<std::uint8_t> v;
  explicit Grid(Dims3 d) : dims(d), v(static_cast<std::size_t>(d[0] * d[1] * d[2]), 0) {}
  std::uint8_t& at(std::int64_t i, std::int64_t j, std::int64_t k) {
    return v[static_cast<std::size_t>(i + dims[0] * (j + dims[1] * k))];
  }
  std::uint8_t at(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return v[static_cast<std::size_t>(i + dims[0] * (j + dims[1] * k))];
  }
  void fill(const std::function<bool(double, double, double)>& inside) {
    for (std::int64_t k = 0; k < dims[2]; ++k)
      for (std::int64_t j = 0; j < dims[1]; ++j)
        for (std::int64_t i = 0; i < dims[0]; ++i)
          if (inside(double(i), double(j), double(k))) at(i, j, k) = 1;
  }
  /// Union of balls of radius r centred on the points of a curve sampled finely.
  void stampTube(const std::function<std::array<double, 3>(double)>& curve, double t0, double t1,
                 int samples, double r) {
    for (int s = 0; s <= samples; ++s) {
      const auto c = curve(t0 + (t1 - t0) * s / samples);
      for (std::int64_t k = std::max<std::int64_t>(0, std::int64_t(c[2] - r - 1));
           k <= std::min<std::int64_t>(dims[2] - 1, std::int64_t(c[2] + r + 1)); ++k)
        for (std::int64_t j = std::max<std::int64_t>(0, std::int64_t(c[1] - r - 1));
             j <= std::min<std::int64_t>(dims[1] - 1, std::int64_t(c[1] + r + 1)); ++j)
          for (std::int64_t i = std::max<std::int64_t>(0, std::int64_t(c[0] - r - 1));
               i <= std::min<std::int64_t>(dims[0] - 1, std::int64_t(c[0] + r + 1)); ++i) {
            const double dx = i - c[0], dy = j - c[1], dz = k - c[2];
            if (dx * dx + dy * dy + dz * dz <= r * r) at(i, j, k) = 1;
          }
    }
  }
};

inline TopologySummary topo(const Grid& g) { return analyseTopology(g.v.data(), g.dims); }

/// Largest number of object 26-neighbours of a skeleton voxel, and the end point count.
struct CurveShape {
  int maxNeighbours = 0;
  int endPoints = 0;
  int deletable = 0;  // simple non-end points left (must be 0 when thinning has converged)
  int blocks2x2x2 = 0;
};

inline CurveShape curveShape(const Grid& s) {
  CurveShape c;
  for (std::int64_t k = 0; k < s.dims[2]; ++k)
    for (std::int64_t j = 0; j < s.dims[1]; ++j)
      for (std::int64_t i = 0; i < s.dims[0]; ++i) {
        if (!s.v[static_cast<std::size_t>(i + s.dims[0] * (j + s.dims[1] * k))]) continue;
        const Mask27 m = packNeighbourhood(s.v.data(), s.dims, i, j, k);
        const int n = objectNeighbourCount(m);
        c.maxNeighbours = std::max(c.maxNeighbours, n);
        if (n == 1) ++c.endPoints;
        if (n != 1 && isSimplePoint(m)) ++c.deletable;
        const Mask27 block =
            (Mask27{1} << neighbourBit(0, 0, 0)) | (Mask27{1} << neighbourBit(1, 0, 0)) |
            (Mask27{1} << neighbourBit(0, 1, 0)) | (Mask27{1} << neighbourBit(1, 1, 0)) |
            (Mask27{1} << neighbourBit(0, 0, 1)) | (Mask27{1} << neighbourBit(1, 0, 1)) |
            (Mask27{1} << neighbourBit(0, 1, 1)) | (Mask27{1} << neighbourBit(1, 1, 1));
        if ((m & block) == block) ++c.blocks2x2x2;
      }
  return c;
}

}  // namespace viren::path::test
