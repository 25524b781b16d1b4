#include "viren/path/LumenRadius.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace viren::path {

// The on-demand field: the boundary background voxels (the only candidates for the nearest wall,
// see LumenRadius.h) in buckets of kCell^3 voxels, searched ring by ring around the query. The
// mask is not owned; it must outlive the field. Distances use the spacing only: a direction
// matrix rotates the grid but does not change distances between voxel centres.
struct LumenRadius::Sparse {
  const std::uint8_t* mask = nullptr;
  std::array<std::int64_t, 3> dims{};
  Vec3 spacing{1, 1, 1};
  double minSpacing = 1;
  static constexpr int kCell = 8;  ///< bucket edge in voxels
  std::array<std::int64_t, 3> cells{};
  /// Boundary background voxels (index coordinates, -1..n), grouped by bucket.
  std::vector<std::array<std::int32_t, 3>> points;
  std::vector<std::int64_t> cellStart;  ///< points of bucket c: [cellStart[c], cellStart[c+1])
  std::array<std::int64_t, 3> wallLo{}, wallHi{};
  mutable std::unordered_map<std::int64_t, float> cache;

  // Wall voxels can lie one voxel outside the grid (index -1), hence the +1 shift; the clamp puts
  // the far side's outside voxels into the last bucket.
  std::int64_t cellOf(std::int64_t i, int a) const {
    return std::clamp<std::int64_t>((i + 1) / kCell, 0, cells[static_cast<std::size_t>(a)] - 1);
  }

  float query(std::int64_t v) const {
    const std::int64_t nx = dims[0], ny = dims[1];
    const std::int64_t p[3] = {v % nx, (v / nx) % ny, v / (nx * ny)};
    const std::int64_t c[3] = {cellOf(p[0], 0), cellOf(p[1], 1), cellOf(p[2], 2)};
    double best2 = std::numeric_limits<double>::infinity();
    // Rings grow until no closer wall can exist: the bound below is a lower bound on the distance
    // to anything in this ring or farther, so once it exceeds the best found the answer is exact.
    for (std::int64_t ring = 0;; ++ring) {
      // Every voxel of a bucket `ring` buckets away is at least (ring - 1) * kCell + 1 voxels
      // away along some axis.
      if (ring >= 1) {
        const double bound = static_cast<double>((ring - 1) * kCell + 1) * minSpacing;
        if (bound * bound >= best2) break;
      }
      bool any = false;
      for (std::int64_t z = c[2] - ring; z <= c[2] + ring; ++z) {
        if (z < 0 || z >= cells[2]) continue;
        for (std::int64_t y = c[1] - ring; y <= c[1] + ring; ++y) {
          if (y < 0 || y >= cells[1]) continue;
          // Only the shell of the ring's cube: the inner buckets were searched by the smaller
          // rings.
          const bool yzShell = std::abs(z - c[2]) == ring || std::abs(y - c[1]) == ring;
          for (std::int64_t x = c[0] - ring; x <= c[0] + ring; ++x) {
            if (x < 0 || x >= cells[0]) continue;
            if (!yzShell && std::abs(x - c[0]) != ring) continue;
            any = true;
            const std::int64_t cell = x + cells[0] * (y + cells[1] * z);
            for (std::int64_t q = cellStart[static_cast<std::size_t>(cell)];
                 q < cellStart[static_cast<std::size_t>(cell) + 1]; ++q) {
              const auto& b = points[static_cast<std::size_t>(q)];
              const double dx = (b[0] - p[0]) * spacing[0], dy = (b[1] - p[1]) * spacing[1],
                           dz = (b[2] - p[2]) * spacing[2];
              best2 = std::min(best2, dx * dx + dy * dy + dz * dz);
            }
          }
        }
      }
      if (!any) break;  // the rings left the bucket grid
    }
    // This happens when every background neighbour of the object lies beyond the wall region (an
    // object that fills its whole region); the edge of the region is then the best known bound.
    if (std::isinf(best2)) {  // no wall at all: the distance to the edge of the wall region
      best2 = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        const double e =
            static_cast<double>(std::min(p[a] - wallLo[static_cast<std::size_t>(a)] + 1,
                                         wallHi[static_cast<std::size_t>(a)] - p[a] + 1)) *
            spacing[static_cast<std::size_t>(a)];
        best2 = std::min(best2, e * e);
      }
    }
    return static_cast<float>(std::sqrt(best2));
  }
};

LumenRadius LumenRadius::onDemand(const std::uint8_t* mask, const ImageGeometry& geometry) {
  // The whole grid plus its one-voxel outside: every background voxel counts as a wall.
  return onDemand(mask, geometry, {-1, -1, -1},
                  {geometry.dimensions[0], geometry.dimensions[1], geometry.dimensions[2]});
}

LumenRadius LumenRadius::onDemand(const std::uint8_t* mask, const ImageGeometry& geometry,
                                  const std::array<std::int64_t, 3>& wallLo,
                                  const std::array<std::int64_t, 3>& wallHi) {
  auto s = std::make_shared<Sparse>();
  s->wallLo = wallLo;
  s->wallHi = wallHi;
  s->mask = mask;
  s->dims = {geometry.dimensions[0], geometry.dimensions[1], geometry.dimensions[2]};
  s->spacing = geometry.spacing;
  s->minSpacing = std::min({geometry.spacing[0], geometry.spacing[1], geometry.spacing[2]});
  const std::int64_t nx = s->dims[0], ny = s->dims[1], nz = s->dims[2];
  // Boundary background voxels: 6-neighbours of object voxels that are background or outside.
  std::vector<std::array<std::int32_t, 3>> found;
  const std::int64_t off[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                  {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j) {
      const std::uint8_t* row = mask + nx * (j + ny * k);
      // One scan of the mask; a boundary voxel is found once per object neighbour, the duplicates
      // are removed after sorting.
      for (std::int64_t i = 0; i < nx; ++i) {
        if (!row[i]) continue;
        for (const auto& o : off) {
          const std::int64_t x = i + o[0], y = j + o[1], z = k + o[2];
          if (x < wallLo[0] || y < wallLo[1] || z < wallLo[2] || x > wallHi[0] || y > wallHi[1] ||
              z > wallHi[2])
            continue;  // not a wall
          const bool outside = x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz;
          if (outside || !mask[x + nx * (y + ny * z)])
            found.push_back({static_cast<std::int32_t>(x), static_cast<std::int32_t>(y),
                             static_cast<std::int32_t>(z)});
        }
      }
    }
  for (int a = 0; a < 3; ++a)
    s->cells[static_cast<std::size_t>(a)] =
        // Buckets cover indices -1..n along each axis (n + 2 positions).
        (s->dims[static_cast<std::size_t>(a)] + 2) / Sparse::kCell + 1;
  auto cellIndex = [&](const std::array<std::int32_t, 3>& b) {
    return s->cellOf(b[0], 0) +
           s->cells[0] * (s->cellOf(b[1], 1) + s->cells[1] * s->cellOf(b[2], 2));
  };
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  const std::int64_t cellCount = s->cells[0] * s->cells[1] * s->cells[2];
  // Counting sort of the points by bucket: counts, prefix sums, then placement, so each bucket's
  // points are contiguous and the query reads them without indirection.
  s->cellStart.assign(static_cast<std::size_t>(cellCount) + 1, 0);
  for (const auto& b : found) ++s->cellStart[static_cast<std::size_t>(cellIndex(b)) + 1];
  for (std::int64_t c = 0; c < cellCount; ++c)
    s->cellStart[static_cast<std::size_t>(c) + 1] += s->cellStart[static_cast<std::size_t>(c)];
  s->points.resize(found.size());
  std::vector<std::int64_t> fill(s->cellStart.begin(), s->cellStart.end() - 1);
  for (const auto& b : found)
    s->points[static_cast<std::size_t>(fill[static_cast<std::size_t>(cellIndex(b))]++)] = b;
  LumenRadius r;
  r.sparse_ = std::move(s);
  return r;
}

float LumenRadius::operator()(std::int64_t v) const {
  if (dense_) return dense_[v];
  // Background (and a default-constructed field) has radius 0. Each object
  // voxel is searched once and then answered from the cache; the cache is why a const query
  // mutates and why the field is not thread-safe.
  if (!sparse_ || !sparse_->mask[v]) return 0.0f;
  auto it = sparse_->cache.find(v);
  if (it != sparse_->cache.end()) return it->second;
  const float r = sparse_->query(v);
  sparse_->cache.emplace(v, r);
  return r;
}

// In a dense map exactly the walls have radius 0: lumenRadiusMm gives background beyond the wall
// region its distance to a wall, like an object voxel.
bool LumenRadius::isWall(std::int64_t v) const {
  if (dense_) return dense_[v] == 0.0f;
  if (!sparse_) return false;
  if (sparse_->mask[v]) return false;
  const std::int64_t nx = sparse_->dims[0], ny = sparse_->dims[1];
  const std::int64_t p[3] = {v % nx, (v / nx) % ny, v / (nx * ny)};
  for (int a = 0; a < 3; ++a)
    if (p[a] < sparse_->wallLo[static_cast<std::size_t>(a)] ||
        p[a] > sparse_->wallHi[static_cast<std::size_t>(a)])
      return false;
  return true;
}

}  // namespace viren::path
