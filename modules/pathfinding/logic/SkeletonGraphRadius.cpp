/// \file SkeletonGraphRadius.cpp
/// The dense lumen radius map (lumenRadiusMm, SkeletonGraph.h): the exact Euclidean distance
/// transform of the mask's walls, bounded by the grid's outside where the wall region reaches
/// beyond it. The on-demand field of the thinning method is LumenRadius.cpp.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "viren/core/Error.h"
#include "viren/grid/DistanceTransform.h"
#include "viren/path/SkeletonGraph.h"

namespace viren::path {

std::vector<float> lumenRadiusMm(const std::uint8_t* mask, const ImageGeometry& geometry,
                                 const Progress::Range& progress) {
  const auto& d = geometry.dimensions;
  // The wall region [-1, n] along each axis: the whole grid and the one-voxel layer outside it,
  // so every background voxel and the outside count as walls.
  return lumenRadiusMm(mask, geometry, {-1, -1, -1}, {d[0], d[1], d[2]}, progress);
}

std::vector<float> lumenRadiusMm(const std::uint8_t* mask, const ImageGeometry& geometry,
                                 const std::array<std::int64_t, 3>& wallLo,
                                 const std::array<std::int64_t, 3>& wallHi,
                                 const Progress::Range& progress) {
  const Dims3 d{geometry.dimensions[0], geometry.dimensions[1], geometry.dimensions[2]};
  const std::int64_t n = d[0] * d[1] * d[2];
  if (n <= 0) throw Error("lumenRadiusMm: the grid is empty");
  auto inRange = [&](std::int64_t i, std::size_t a) { return i >= wallLo[a] && i <= wallHi[a]; };
  // The wall grid lives only in this block: it is released before the second pass, so the peak
  // memory is one float and one byte per voxel.
  std::vector<float> out(static_cast<std::size_t>(n));
  {
    std::vector<std::uint8_t> walls(static_cast<std::size_t>(n));
    for (std::int64_t k = 0; k < d[2]; ++k)
      for (std::int64_t j = 0; j < d[1]; ++j)
        for (std::int64_t i = 0; i < d[0]; ++i) {
          const std::int64_t v = i + d[0] * (j + d[1] * k);
          walls[static_cast<std::size_t>(v)] =
              mask[v] == 0 && inRange(i, 0) && inRange(j, 1) && inRange(k, 2);
        }
    grid::squaredDistanceTransform(walls.data(), d, geometry.spacing, out.data(),
                                   progress.sub(0.0, 0.9));
  }
  // The grid's outside is background: where the wall region reaches beyond the grid on a side,
  // the virtual voxel just outside bounds the distance (the axes are orthogonal in mm). A voxel
  // with no wall at all gets the distance to the wall region's edge (as LumenRadius::onDemand).
  const Vec3& s = geometry.spacing;
  for (std::int64_t k = 0; k < d[2]; ++k) {
    progress.throwIfCanceled();
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const std::int64_t idx[3] = {i, j, k};
        double bound2 = std::numeric_limits<double>::infinity();
        double edge2 = std::numeric_limits<double>::infinity();
        for (std::size_t a = 0; a < 3; ++a) {
          // lo and hi: distances (mm) along axis a to the virtual outside voxels at index -1 and n.
          // e: distance to the first index beyond the wall region on either side.
          const double lo = static_cast<double>(idx[a] + 1) * s[a];
          const double hi = static_cast<double>(d[a] - idx[a]) * s[a];
          if (wallLo[a] < 0) bound2 = std::min(bound2, lo * lo);
          if (wallHi[a] >= d[a]) bound2 = std::min(bound2, hi * hi);
          const double e =
              static_cast<double>(std::min(idx[a] - wallLo[a] + 1, wallHi[a] - idx[a] + 1)) * s[a];
          edge2 = std::min(edge2, e * e);
        }
        float& r = out[static_cast<std::size_t>(i + d[0] * (j + d[1] * k))];
        double r2 = std::min(static_cast<double>(r), bound2);
        // kFarSquared marks "no wall voxel inside the grid": the transform had no feature to
        // measure to.
        if (r2 >= grid::kFarSquared) r2 = edge2;
        r = static_cast<float>(std::sqrt(r2));
      }
  }
  progress.setFraction(1.0);
  return out;
}

}  // namespace viren::path
