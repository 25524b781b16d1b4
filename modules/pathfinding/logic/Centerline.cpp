/// \file Centerline.cpp
/// The whole pipeline behind `viren-cli centerline` and `viren-cli skeleton`: preparation,
/// distance map, parallel thinning, then the stages of CenterlinePath.cpp / DistancePath.cpp.

#include "logic/Centerline.h"

#include <chrono>

#include "viren/core/Error.h"

namespace viren::path {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Dims3 dimsOf(const ImageGeometry& g) { return {g.dimensions[0], g.dimensions[1], g.dimensions[2]}; }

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
  const Volume prepared =
      prepareCenterlineMask(mask, options.preparation, progress.sub(0.0, pPrepare));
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
  const std::vector<float> radius = lumenRadiusMm(m, g, progress.sub(pPrepare, pMap));
  result.seconds.push_back({"distance_map", secondsSince(t0)});
  progress.throwIfCanceled();

  if (distance) {
    progress.setMessage("Minimum-cost path");
    t0 = Clock::now();
    result.path =
        distanceTransformPath(m, radius.data(), g, startMm, endMm, options.distance, options.stepMm,
                              options.smoothingWindow, progress.sub(pMap, 1.0));
    result.seconds.push_back({"path", secondsSince(t0)});
    progress.setFraction(1.0);
    return result;
  }

  progress.setMessage("Thinning");
  t0 = Clock::now();
  std::vector<std::uint8_t> skeleton(m, m + g.voxelCount());
  result.thinningStats =
      parallelThinning(skeleton, dimsOf(g), options.thinning, progress.sub(pMap, pThin));
  result.seconds.push_back({"thinning", secondsSince(t0)});
  progress.throwIfCanceled();

  progress.setMessage("Skeleton graph and path");
  CenterlineResult rest = centerlineFromSkeleton(m, radius.data(), skeleton.data(), g, startMm,
                                                 endMm, options, progress.sub(pThin, 1.0));
  result.path = std::move(rest.path);
  result.skeleton = std::move(rest.skeleton);
  result.seconds.insert(result.seconds.end(), rest.seconds.begin(), rest.seconds.end());
  progress.setFraction(1.0);
  return result;
}

SkeletonGraph computeSkeleton(const Volume& mask, const CenterlineOptions& options,
                              const Progress::Range& progress, ParallelThinningStats* stats) {
  progress.setMessage("Preparing the mask");
  const Volume prepared = prepareCenterlineMask(mask, options.preparation, progress.sub(0.0, 0.05));
  const ImageGeometry& g = prepared.geometry();
  const std::uint8_t* m = prepared.dataAs<std::uint8_t>();
  progress.setMessage("Distance map");
  const std::vector<float> radius = lumenRadiusMm(m, g, progress.sub(0.05, 0.15));
  progress.setMessage("Thinning");
  std::vector<std::uint8_t> skeleton(m, m + g.voxelCount());
  const ParallelThinningStats s =
      parallelThinning(skeleton, dimsOf(g), options.thinning, progress.sub(0.15, 0.95));
  if (stats) *stats = s;
  progress.throwIfCanceled();
  progress.setMessage("Skeleton graph");
  SkeletonGraph graph = buildSkeletonGraph(skeleton.data(), g, radius.data());
  if (options.pruneEnabled) pruneSkeleton(graph, options.prune);
  if (options.breakLoops) breakLoops(graph);
  progress.setFraction(1.0);
  return graph;
}

}  // namespace viren::path
