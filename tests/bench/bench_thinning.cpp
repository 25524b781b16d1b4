/// \file bench_thinning.cpp
/// Thinning and centerline benchmarks on a CT-sized mask: a 512 x 512 x 400 uint8 volume (1 mm
/// voxels) holding one tortuous tube of radius 12 voxels, about 1330 voxels long, around an
/// analytic curve (a helix of 1.5 turns with a varying radius and sinusoidal wobbles on every
/// axis; the curve's smallest radius of curvature is about 32 voxels, its turns are far apart).
/// The same curve is in tools/compare_skimage.py. A 256^3 case holds the same curve scaled, radius
/// 6. Reported: time per run, object and skeleton voxels, thinning iterations, end points.
/// The whole mask is generated once per size, in memory; timings are never asserted.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "viren/core/Volume.h"
#include "viren/path/Centerline.h"
#include "viren/path/ParallelThinning.h"

namespace {

using P3 = std::array<double, 3>;

/// The tube's centreline at u in [0, 1], in voxel index coordinates of a grid of `n` voxels.
P3 tubeCurve(double u, const std::array<std::int64_t, 3>& n) {
  const double tp = 2 * M_PI;
  const double theta = tp * 1.5 * u;
  const double r = 0.26 * (1 + 0.2 * std::sin(tp * 2 * u));
  return {n[0] * (0.5 + r * std::cos(theta) + 0.04 * std::sin(tp * 4 * u)),
          n[1] * (0.5 + r * std::sin(theta) + 0.04 * std::cos(tp * 3 * u + 0.5)),
          n[2] * (0.1 + 0.8 * u + 0.02 * std::sin(tp * 3 * u))};
}

struct TubeMask {
  viren::Volume mask;
  viren::Vec3 startMm, endMm;  ///< the curve's ends (inside the tube)
  std::int64_t objectVoxels = 0;
};

/// Voxels within `radius` of the polyline through `samples` + 1 points of the curve.
TubeMask makeTubeMask(const std::array<std::int64_t, 3>& n, double radius) {
  viren::ImageGeometry g;
  g.dimensions = {n[0], n[1], n[2]};
  g.spacing = {1.0, 1.0, 1.0};
  g.origin = {-0.5 * n[0], -0.5 * n[1], -200};
  TubeMask t{viren::Volume(g, viren::ScalarType::UInt8), {}, {}, 0};
  std::uint8_t* m = t.mask.dataAs<std::uint8_t>();
  const int samples = 4000;
  P3 a = tubeCurve(0, n);
  for (int s = 1; s <= samples; ++s) {
    const P3 b = tubeCurve(double(s) / samples, n);
    const P3 d{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    std::int64_t lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::max<std::int64_t>(0, std::int64_t(std::floor(std::min(a[c], b[c]) - radius)));
      hi[c] =
          std::min<std::int64_t>(n[c] - 1, std::int64_t(std::ceil(std::max(a[c], b[c]) + radius)));
    }
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
          const double qx = i - a[0], qy = j - a[1], qz = k - a[2];
          const double u =
              dd > 0 ? std::clamp((qx * d[0] + qy * d[1] + qz * d[2]) / dd, 0.0, 1.0) : 0;
          const double x = qx - u * d[0], y = qy - u * d[1], z = qz - u * d[2];
          if (x * x + y * y + z * z <= radius * radius) m[i + n[0] * (j + n[1] * k)] = 1;
        }
    a = b;
  }
  t.objectVoxels = std::count(m, m + g.voxelCount(), std::uint8_t{1});
  const P3 s = tubeCurve(0, n), e = tubeCurve(1, n);
  t.startMm = g.indexToWorld({s[0], s[1], s[2]});
  t.endMm = g.indexToWorld({e[0], e[1], e[2]});
  return t;
}

/// Case 0: 256^3, radius 6; case 1: 512 x 512 x 400, radius 12. Generated on first use only.
const TubeMask& tubeMask(int which) {
  if (which == 0) {
    static const TubeMask small = makeTubeMask({256, 256, 256}, 6);
    return small;
  }
  static const TubeMask ct = makeTubeMask({512, 512, 400}, 12);
  return ct;
}

const char* caseName(int which) { return which == 0 ? "256^3 r6" : "512x512x400 r12"; }

viren::path::ThinningVariant variantOf(std::int64_t arg) {
  return arg == 0 ? viren::path::ThinningVariant::Viren : viren::path::ThinningVariant::MaSonka;
}

/// Thinning alone on the raw grid (a fresh copy of the mask each run, not timed).
void BM_ThinTortuousTube(benchmark::State& state) {
  const TubeMask& t = tubeMask(static_cast<int>(state.range(0)));
  const auto& g = t.mask.geometry();
  const viren::path::Dims3 dims{g.dimensions[0], g.dimensions[1], g.dimensions[2]};
  const std::uint8_t* src = t.mask.dataAs<std::uint8_t>();
  viren::path::ParallelThinningOptions o;
  o.variant = variantOf(state.range(1));
  std::vector<std::uint8_t> grid(static_cast<std::size_t>(g.voxelCount()));
  viren::path::ParallelThinningStats stats;
  for (auto _ : state) {
    state.PauseTiming();
    std::memcpy(grid.data(), src, grid.size());
    state.ResumeTiming();
    stats = viren::path::parallelThinning(grid, dims, o);
    benchmark::DoNotOptimize(grid.data());
  }
  state.counters["object_voxels"] = static_cast<double>(stats.objectVoxels);
  state.counters["skeleton_voxels"] = static_cast<double>(stats.skeletonVoxels);
  state.counters["iterations"] = stats.iterations;
  state.counters["object_voxels_per_s"] = benchmark::Counter(
      static_cast<double>(stats.objectVoxels), benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(std::string(caseName(static_cast<int>(state.range(0)))) + " " +
                 viren::path::thinningVariantName(o.variant));
}
BENCHMARK(BM_ThinTortuousTube)
    ->ArgNames({"case", "variant"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

/// The whole pipeline (prepare, distance map, thinning, graph, prune, path) from one tube end to
/// the other, as `viren-cli centerline` runs it; argument "centring" is
/// CenterlineOptions::centringIterations (0: the path before issue 12, for the cost of centring).
void BM_CenterlineTortuousTube(benchmark::State& state) {
  const TubeMask& t = tubeMask(static_cast<int>(state.range(0)));
  viren::path::CenterlineOptions o;
  o.thinning.variant = variantOf(state.range(1));
  o.centringIterations = static_cast<int>(state.range(2));
  viren::path::CenterlineResult r;
  for (auto _ : state) {
    try {
      r = viren::path::computeCenterline(t.mask, t.startMm, t.endMm, o);
    } catch (const std::exception& e) {  // e.g. ma-sonka splitting the tube: no route
      state.SkipWithError(e.what());
      break;
    }
    benchmark::DoNotOptimize(r.path.pointsMm.data());
  }
  state.counters["object_voxels"] = static_cast<double>(t.objectVoxels);
  state.counters["skeleton_voxels"] = static_cast<double>(r.skeleton.voxelCount());
  state.counters["end_points"] = r.skeleton.endPointCount();
  state.counters["path_length_mm"] = r.path.lengthMm;
  for (const auto& [stage, seconds] : r.seconds) state.counters["s_" + stage] = seconds;
  state.SetLabel(std::string(caseName(static_cast<int>(state.range(0)))) + " " +
                 viren::path::thinningVariantName(o.thinning.variant));
}
BENCHMARK(BM_CenterlineTortuousTube)
    ->ArgNames({"case", "variant", "centring"})
    ->Args({0, 0, 4})
    ->Args({1, 0, 4})
    ->Args({1, 0, 0})
    ->Args({1, 1, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
