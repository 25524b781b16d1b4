/// \file DistancePath.cpp
/// Method distance (the paper's comparison): minimum-cost route through the object voxels with a
/// cost per mm that falls with the distance to the wall.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "viren/core/Error.h"
#include "viren/path/Centerline.h"

namespace viren::path {

namespace {

// World LPS mm for error messages (same format as CenterlinePath.cpp's).
std::string formatMm(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.1f, %.1f, %.1f) mm", p[0], p[1], p[2]);
  return buf;
}

// Eight bytes per heap entry: float costs and 32-bit ranks keep the heap small on a CT-sized
// object, where a Dijkstra may hold millions of entries. Only the cost orders the heap.
struct HeapItem {
  float cost;
  std::uint32_t rank;
  bool operator>(const HeapItem& o) const { return cost > o.cost; }
};

}  // namespace

CenterlinePath distanceTransformPath(const std::uint8_t* mask, const float* radiusMm,
                                     const ImageGeometry& g, const Vec3& startMm, const Vec3& endMm,
                                     const DistanceCostOptions& costOptions, double stepMm,
                                     double smoothingWindow, const Progress::Range& progress) {
  if (!(costOptions.epsilon > 0) || !(costOptions.power > 0))
    throw Error("distance path: epsilon and power must be positive");
  const std::int64_t startVoxel = snapToObject(mask, g, startMm, "start point");
  const std::int64_t endVoxel = snapToObject(mask, g, endMm, "end point");
  const auto& d = g.dimensions;
  // Same refusal as the thinning method's: a one-point path is useless to render and fly through.
  if (startVoxel == endVoxel) {
    const Vec3 at = g.indexToWorld({double(startVoxel % d[0]), double((startVoxel / d[0]) % d[1]),
                                    double(startVoxel / (d[0] * d[1]))});
    throw Error("start and target are the same point (after snapping to the object voxel at " +
                formatMm(at) + "): no path to compute; pick a target farther along the organ");
  }
  const std::int64_t nx = d[0], ny = d[1], nz = d[2];

  // Object voxels in memory order with the first rank of every row (j, k): a voxel's rank is
  // found by a binary search within its row, so only object voxels carry Dijkstra state.
  const std::int64_t rows = ny * nz;
  std::vector<std::int64_t> rowStart(static_cast<std::size_t>(rows + 1), 0);
  for (std::int64_t r = 0; r < rows; ++r) {
    const std::uint8_t* row = mask + r * nx;
    std::int64_t c = 0;
    for (std::int64_t i = 0; i < nx; ++i) c += row[i] != 0;
    rowStart[static_cast<std::size_t>(r + 1)] = rowStart[static_cast<std::size_t>(r)] + c;
  }
  const std::int64_t objectCount = rowStart.back();
  if (objectCount >= static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max()))
    throw Error("distance path: too many object voxels");
  // Per object voxel: its column i (sorted within each row, as the ranks are in memory order) and
  // its cost per mm. The cost is normalised by dmax, the largest radius in the object, so epsilon
  // and power mean the same for a narrow and a wide organ.
  std::vector<std::int32_t> column(static_cast<std::size_t>(objectCount));  // i of each rank
  std::vector<float> cost(static_cast<std::size_t>(objectCount));
  double dmax = 0;
  for (std::int64_t r = 0, q = 0; r < rows; ++r) {
    const std::uint8_t* row = mask + r * nx;
    for (std::int64_t i = 0; i < nx; ++i)
      if (row[i]) {
        column[static_cast<std::size_t>(q++)] = static_cast<std::int32_t>(i);
        dmax = std::max(dmax, static_cast<double>(radiusMm[r * nx + i]));
      }
  }
  // Only a radius map of zeros (a degenerate object) gets here; any positive value avoids 0/0.
  if (!(dmax > 0)) dmax = 1;
  for (std::int64_t r = 0, q = 0; r < rows; ++r) {
    for (std::int64_t c = rowStart[static_cast<std::size_t>(r)];
         c < rowStart[static_cast<std::size_t>(r + 1)]; ++c, ++q) {
      const double dist = radiusMm[r * nx + column[static_cast<std::size_t>(c)]];
      cost[static_cast<std::size_t>(q)] =
          static_cast<float>(1.0 / std::pow(costOptions.epsilon + dist / dmax, costOptions.power));
    }
  }
  progress.setFraction(0.05);
  progress.throwIfCanceled();

  // Rank of voxel (i, row r), or -1 when it is not an object voxel.
  auto rankOf = [&](std::int64_t i, std::int64_t r) -> std::int64_t {
    const auto b = column.begin() + rowStart[static_cast<std::size_t>(r)];
    const auto e = column.begin() + rowStart[static_cast<std::size_t>(r + 1)];
    const auto it = std::lower_bound(b, e, static_cast<std::int32_t>(i));
    return it != e && *it == i ? static_cast<std::int64_t>(it - column.begin()) : -1;
  };
  auto rankOfVoxel = [&](std::int64_t v) { return rankOf(v % nx, v / nx); };

  struct Step {
    int dx, dy, dz;
    float mm;
  };
  std::vector<Step> steps;
  // Step lengths in mm from the geometry (anisotropic spacing, direction matrix), so that the cost
  // of a route is its length weighted by the cost, not a count of voxel steps.
  const Vec3 o = g.indexToWorld({0, 0, 0});
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const Vec3 w = g.indexToWorld({double(dx), double(dy), double(dz)});
        steps.push_back({dx, dy, dz,
                         static_cast<float>(std::sqrt((w[0] - o[0]) * (w[0] - o[0]) +
                                                      (w[1] - o[1]) * (w[1] - o[1]) +
                                                      (w[2] - o[2]) * (w[2] - o[2])))});
      }

  const std::int64_t source = rankOfVoxel(startVoxel), target = rankOfVoxel(endVoxel);
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> dist(static_cast<std::size_t>(objectCount), inf);
  // The predecessor is stored as the index of the step that reached a voxel (one byte) rather than
  // as a rank (eight bytes).
  std::vector<std::uint8_t> via(static_cast<std::size_t>(objectCount), 255);  // step index
  std::vector<std::uint8_t> done(static_cast<std::size_t>(objectCount), 0);
  std::vector<HeapItem> heap;
  heap.reserve(1024);
  dist[static_cast<std::size_t>(source)] = 0;
  heap.push_back({0.0f, static_cast<std::uint32_t>(source)});
  std::int64_t settled = 0;
  bool reached = false;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const HeapItem top = heap.back();
    heap.pop_back();
    const std::size_t u = top.rank;
    // Lazy deletion: a voxel may be pushed again with a lower cost; the stale entries are skipped.
    // The search stops as soon as the target is settled, which usually is long before the whole
    // object has been visited.
    if (done[u]) continue;
    done[u] = 1;
    if (static_cast<std::int64_t>(u) == target) {
      reached = true;
      break;
    }
    if ((++settled & 0xffff) == 0) {
      progress.throwIfCanceled();
      progress.setFraction(0.05 +
                           0.9 * static_cast<double>(settled) / static_cast<double>(objectCount));
    }
    // Row of rank u: the last row whose start is <= u.
    const std::int64_t r =
        static_cast<std::int64_t>(
            std::upper_bound(rowStart.begin(), rowStart.end(), static_cast<std::int64_t>(u)) -
            rowStart.begin()) -
        1;
    const std::int64_t i = column[u], j = r % ny, k = r / ny;
    for (std::size_t s = 0; s < steps.size(); ++s) {
      const Step& st = steps[s];
      const std::int64_t ii = i + st.dx, jj = j + st.dy, kk = k + st.dz;
      if (ii < 0 || jj < 0 || kk < 0 || ii >= nx || jj >= ny || kk >= nz) continue;
      const std::int64_t rr = jj + ny * kk;
      if (!mask[ii + nx * rr]) continue;
      const std::int64_t v = rankOf(ii, rr);
      if (v < 0 || done[static_cast<std::size_t>(v)]) continue;
      // Trapezoidal rule: the step's length times the mean cost of its two ends
      // (DistanceCostOptions).
      const float dv = top.cost + st.mm * 0.5f * (cost[u] + cost[static_cast<std::size_t>(v)]);
      if (dv < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = dv;
        via[static_cast<std::size_t>(v)] = static_cast<std::uint8_t>(s);
        heap.push_back({dv, static_cast<std::uint32_t>(v)});
        std::push_heap(heap.begin(), heap.end(), std::greater<>());
      }
    }
  }
  if (!reached)
    throw Error("end point " + formatMm(endMm) + " is not connected to the start point " +
                formatMm(startMm) + " inside the object");

  // Walk back from the end voxel along the recorded steps.
  std::vector<Vec3> raw;
  // Linear grid indices here, not ranks: each step is undone in index space.
  std::int64_t v = endVoxel;
  while (true) {
    const std::int64_t i = v % nx, j = (v / nx) % ny, k = v / (nx * ny);
    raw.push_back(g.indexToWorld({double(i), double(j), double(k)}));
    if (v == startVoxel) break;
    const std::uint8_t s = via[static_cast<std::size_t>(rankOfVoxel(v))];
    const Step& st = steps[s];
    v = (i - st.dx) + nx * ((j - st.dy) + ny * (k - st.dz));
  }
  std::reverse(raw.begin(), raw.end());
  progress.setFraction(0.95);
  // The same smoothing and resampling as the thinning method, so the two methods differ only in
  // the route.
  CenterlinePath path = smoothAndResample(raw, mask, radiusMm, g, stepMm, smoothingWindow);
  if (path.pointsMm.size() < 2)
    throw Error("the path from " + formatMm(startMm) + " to " + formatMm(endMm) +
                " has fewer than two points: no path to compute");
  progress.setFraction(1.0);
  return path;
}

}  // namespace viren::path
