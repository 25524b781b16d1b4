/// \file Centerline.cpp
/// The whole pipeline behind `viren-cli centerline` and `viren-cli skeleton`: preparation,
/// distance map, parallel thinning, then the stages of CenterlinePath.cpp / DistancePath.cpp.

#include "logic/Centerline.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "viren/core/Error.h"
#include "viren/core/LargeBuffer.h"
#include "logic/Morphology.h"

namespace viren::path {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Dims3 dimsOf(const ImageGeometry& g) { return {g.dimensions[0], g.dimensions[1], g.dimensions[2]}; }

/// The prepared mask cropped to the object's bounding box plus `margin` background voxels on
/// every side (the box may reach beyond the grid: outside the grid is background anyway). Every
/// later stage works in world mm, so it runs on the box unchanged; `offset` maps box indices back.
struct Cropped {
  Volume mask;
  std::array<std::int64_t, 3> offset{};  ///< full index = box index + offset
};

Cropped cropToObject(const Volume& mask, std::int64_t margin) {
  const ImageGeometry& g = mask.geometry();
  if (!mask.data() || g.voxelCount() <= 0) throw Error("the mask is empty");
  const std::int64_t nx = g.dimensions[0], ny = g.dimensions[1], nz = g.dimensions[2];
  std::int64_t lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
  Cropped out;
  // Any scalar type: nonzero is object (NaN is background). Two passes over the typed voxels:
  // the bounding box, then the box's rows into a 0/1 uint8 grid; no full-size copy.
  dispatchScalar(mask.scalarType(), const_cast<void*>(mask.data()), [&](auto* p) {
    auto isObject = [](auto v) {
      const double x = static_cast<double>(v);
      return x > 0 || x < 0;
    };
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
    for (std::int64_t k = 0; k < nz; ++k)
      for (std::int64_t j = 0; j < ny; ++j) {
        const auto* row = p + nx * (j + ny * k);
        std::int64_t first = 0;
        if constexpr (std::is_integral_v<T>) {  // skip zero runs eight bytes at a time
          const auto* bytes = reinterpret_cast<const std::uint8_t*>(row);
          const std::int64_t nb = nx * static_cast<std::int64_t>(sizeof(T));
          std::int64_t b = 0;
          for (std::uint64_t w; b + 8 <= nb; b += 8) {
            std::memcpy(&w, bytes + b, 8);
            if (w) break;
          }
          first = b / static_cast<std::int64_t>(sizeof(T));
        }
        while (first < nx && !isObject(row[first])) ++first;
        if (first == nx) continue;
        std::int64_t last = nx - 1;
        while (!isObject(row[last])) --last;
        lo[0] = std::min(lo[0], first), hi[0] = std::max(hi[0], last);
        lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
        lo[2] = std::min(lo[2], k), hi[2] = std::max(hi[2], k);
      }
    if (hi[0] < 0) throw Error("the mask has no object voxels (every voxel is zero)");
    ImageGeometry box = g;
    for (int a = 0; a < 3; ++a) {
      out.offset[static_cast<std::size_t>(a)] = lo[a] - margin;
      box.dimensions[static_cast<std::size_t>(a)] = hi[a] - lo[a] + 1 + 2 * margin;
    }
    box.origin =
        g.indexToWorld({double(out.offset[0]), double(out.offset[1]), double(out.offset[2])});
    out.mask = Volume(box, ScalarType::UInt8);
    out.mask.metadata() = mask.metadata();
    std::uint8_t* dst = out.mask.dataAs<std::uint8_t>();
    const std::int64_t bx = box.dimensions[0], by = box.dimensions[1];
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
        const auto* src = p + nx * (j + ny * k);
        std::uint8_t* row =
            dst + (lo[0] - out.offset[0]) + bx * ((j - out.offset[1]) + by * (k - out.offset[2]));
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i) row[i - lo[0]] = isObject(src[i]);
      }
  });
  return out;
}

/// seg::fillHoles done in the box's own buffer (no second and third grid): background 6-connected
/// to the box's faces is outside; the rest of the background (cavities) becomes object.
void fillCavitiesInPlace(Volume& box, const Progress::Range& progress) {
  const auto& d = box.geometry().dimensions;
  const std::int64_t nx = d[0], ny = d[1], nz = d[2], n = nx * ny * nz;
  std::uint8_t* v = box.dataAs<std::uint8_t>();
  std::int64_t background = 0;
  for (std::int64_t i = 0; i < n; ++i) {  // object -> 0, background -> 2
    v[i] = v[i] ? 0 : 2;
    background += v[i] != 0;
  }
  std::vector<std::int64_t> seeds;
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j) {
      const bool faceRow = k == 0 || k == nz - 1 || j == 0 || j == ny - 1;
      for (std::int64_t i = 0; i < nx; i += (faceRow || i == nx - 1) ? 1 : nx - 1) {
        const std::int64_t idx = i + nx * (j + ny * k);
        if (v[idx] == 2) seeds.push_back(idx);
      }
    }
  seg::floodFill(v, {nx, ny, nz}, seeds, 2, 1, 6, progress.sub(0.0, 0.9), background);
  for (std::int64_t i = 0; i < n; ++i) v[i] = v[i] != 1;  // outside (1) -> 0, the rest -> 1
  progress.setFraction(1.0);
}

/// Cavity filling and handle closing on the (already 0/1) box.
Volume prepareBox(Volume box, const MaskPreparation& p, const Progress::Range& progress) {
  if (p.fillCavities) fillCavitiesInPlace(box, progress.sub(0.0, 0.4));
  if (p.closeHandlesMm > 0) box = seg::close(box, p.closeHandlesMm, progress.sub(0.4, 1.0));
  progress.setFraction(1.0);
  return box;
}

/// Moves a graph built on the box back onto the full grid (voxels outside it are dropped).
void moveGraphToGrid(SkeletonGraph& graph, const std::array<std::int64_t, 3>& offset,
                     const ImageGeometry& full) {
  const auto& bd = graph.geometry.dimensions;
  const auto& fd = full.dimensions;
  auto move = [&](std::vector<std::int64_t>& voxels) {
    std::vector<std::int64_t> out;
    out.reserve(voxels.size());
    for (std::int64_t v : voxels) {
      const std::int64_t i = v % bd[0] + offset[0], j = (v / bd[0]) % bd[1] + offset[1],
                         k = v / (bd[0] * bd[1]) + offset[2];
      if (i < 0 || j < 0 || k < 0 || i >= fd[0] || j >= fd[1] || k >= fd[2]) continue;
      out.push_back(i + fd[0] * (j + fd[1] * k));
    }
    voxels = std::move(out);
  };
  for (auto& n : graph.nodes) move(n.voxels);
  for (auto& b : graph.branches) move(b.voxels);
  graph.geometry = full;
}

/// The on-demand lumen radius of the box with the walls limited to the original grid.
LumenRadius radiusField(const std::uint8_t* m, const ImageGeometry& box,
                        const std::array<std::int64_t, 3>& offset, const ImageGeometry& full) {
  std::array<std::int64_t, 3> lo{}, hi{};
  for (std::size_t a = 0; a < 3; ++a) {
    lo[a] = -offset[a];
    hi[a] = full.dimensions[a] - 1 - offset[a];
  }
  return LumenRadius::onDemand(m, box, lo, hi);
}

/// Margin of the box: one background voxel, plus the reach of the handle-closing dilation.
std::int64_t cropMargin(const ImageGeometry& g, const MaskPreparation& p) {
  const double minSpacing = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  return 1 + (p.closeHandlesMm > 0 ? static_cast<std::int64_t>(std::ceil(p.closeHandlesMm / minSpacing)) + 1 : 0);
}

}  // namespace

CenterlineResult computeCenterline(const Volume& mask, const Vec3& startMm, const Vec3& endMm,
                                   const CenterlineOptions& options,
                                   const Progress::Range& progress) {
  if (!(options.stepMm > 0)) throw Error("the path step must be positive");
  const bool distance = options.method == CenterlineMethod::Distance;
  // Progress shares per stage (distance: no thinning, the Dijkstra takes most of the time).
  const double pPrepare = 0.05, pMap = distance ? 0.2 : 0.12, pThin = distance ? 0.2 : 0.8;

  progress.setMessage("Preparing the mask");
  auto t0 = Clock::now();
  // Crop first (cheap, and every later stage then costs the object's box, not the CT's grid).
  Cropped box = cropToObject(mask, cropMargin(mask.geometry(), options.preparation));
  const Volume prepared =
      prepareBox(std::move(box.mask), options.preparation, progress.sub(0.01, pPrepare));
  const ImageGeometry& g = prepared.geometry();
  const std::uint8_t* m = prepared.dataAs<std::uint8_t>();
  // Points outside the object are the user's most likely mistake: say so before the slow work.
  snapToObject(m, g, startMm, "start point");
  snapToObject(m, g, endMm, "end point");
  CenterlineResult result;
  result.method = options.method;
  result.variant = options.thinning.variant;
  result.seconds.push_back({"prepare", secondsSince(t0)});
  progress.throwIfCanceled();

  progress.setMessage("Distance map");
  t0 = Clock::now();
  // The distance method needs the radius at every object voxel (dense exact EDT); the thinning
  // method only along the skeleton and the path (exact, on demand).
  const std::vector<float> dense =
      distance ? lumenRadiusMm(m, g, progress.sub(pPrepare, pMap)) : std::vector<float>{};
  const LumenRadius radius = distance ? LumenRadius(dense.data()) : radiusField(m, g, box.offset, mask.geometry());
  result.seconds.push_back({"distance_map", secondsSince(t0)});
  progress.throwIfCanceled();

  if (distance) {
    progress.setMessage("Minimum-cost path");
    t0 = Clock::now();
    result.path =
        distanceTransformPath(m, dense.data(), g, startMm, endMm, options.distance, options.stepMm,
                              options.smoothingWindow, progress.sub(pMap, 1.0));
    result.seconds.push_back({"path", secondsSince(t0)});
    progress.setFraction(1.0);
    return result;
  }

  progress.setMessage("Thinning");
  t0 = Clock::now();
  LargeBuffer<std::uint8_t> skeleton(static_cast<std::size_t>(g.voxelCount()));
  std::memcpy(skeleton.data(), m, skeleton.size());
  result.thinningStats =
      parallelThinning(skeleton.data(), dimsOf(g), options.thinning, progress.sub(pMap, pThin));
  result.seconds.push_back({"thinning", secondsSince(t0)});
  progress.throwIfCanceled();

  progress.setMessage("Skeleton graph and path");
  CenterlineResult rest = centerlineFromSkeleton(m, radius, skeleton.data(), g, startMm, endMm,
                                                 options, progress.sub(pThin, 1.0));
  result.path = std::move(rest.path);
  result.skeleton = std::move(rest.skeleton);
  moveGraphToGrid(result.skeleton, box.offset, mask.geometry());
  result.seconds.insert(result.seconds.end(), rest.seconds.begin(), rest.seconds.end());
  progress.setFraction(1.0);
  return result;
}

SkeletonGraph computeSkeleton(const Volume& mask, const CenterlineOptions& options,
                              const Progress::Range& progress, ParallelThinningStats* stats) {
  progress.setMessage("Preparing the mask");
  Cropped box = cropToObject(mask, cropMargin(mask.geometry(), options.preparation));
  const Volume prepared =
      prepareBox(std::move(box.mask), options.preparation, progress.sub(0.01, 0.05));
  const ImageGeometry& g = prepared.geometry();
  const std::uint8_t* m = prepared.dataAs<std::uint8_t>();
  progress.setMessage("Distance map");
  const LumenRadius radius = radiusField(m, g, box.offset, mask.geometry());
  progress.setMessage("Thinning");
  LargeBuffer<std::uint8_t> skeleton(static_cast<std::size_t>(g.voxelCount()));
  std::memcpy(skeleton.data(), m, skeleton.size());
  const ParallelThinningStats s =
      parallelThinning(skeleton.data(), dimsOf(g), options.thinning, progress.sub(0.15, 0.95));
  if (stats) *stats = s;
  progress.throwIfCanceled();
  progress.setMessage("Skeleton graph");
  SkeletonGraph graph = buildSkeletonGraph(skeleton.data(), g, radius);
  // Loops first: the branches a cut leaves terminal are then pruned like any other spur.
  if (options.breakLoops) breakLoops(graph);
  if (options.pruneEnabled) pruneSkeleton(graph, options.prune);
  orientFromRoot(graph, widestEndPosition(graph));
  moveGraphToGrid(graph, box.offset, mask.geometry());
  progress.setFraction(1.0);
  return graph;
}

}  // namespace viren::path
