// Region growing benchmarks: a 512 x 512 x 400 int16 CT-like volume (generated in memory once)
// holding one big connected labyrinth of air tubes (a gyroid level set, about 17 % of the volume,
// -900 HU) in soft tissue (40 HU), both with 40 HU noise. Grown from one seed with 6- and
// 26-connectivity, and confidence connected. Reported: time per growth and region voxels per
// second (the region's size over the time; the whole volume is thresholded each time).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <vector>

#include "viren/core/Volume.h"
#include "viren/seg/Morphology.h"
#include "viren/seg/RegionGrower.h"

namespace {

constexpr int kNx = 512, kNy = 512, kNz = 400;
constexpr double kPeriod = 64;  // voxels
constexpr double kLevel = 1.0;  // gyroid > level: air

struct BenchVolume {
  viren::Volume image;
  viren::Vec3 seed;
};

const BenchVolume& benchVolume() {
  static const BenchVolume v = [] {
    viren::ImageGeometry g;
    g.dimensions = {kNx, kNy, kNz};
    g.spacing = {0.78, 0.78, 1.0};
    g.origin = {-200, -200, -300};
    BenchVolume b{viren::Volume(g, viren::ScalarType::Int16), {0, 0, 0}};
    const double w = 2 * M_PI / kPeriod;
    std::vector<double> sx(kNx), cx(kNx), sy(kNy), cy(kNy), sz(kNz), cz(kNz);
    for (int i = 0; i < kNx; ++i) sx[i] = std::sin(w * i), cx[i] = std::cos(w * i);
    for (int j = 0; j < kNy; ++j) sy[j] = std::sin(w * j), cy[j] = std::cos(w * j);
    for (int k = 0; k < kNz; ++k) sz[k] = std::sin(w * k), cz[k] = std::cos(w * k);
    // Gaussian noise from a table indexed by a cheap generator (generating 100 M normal
    // variates would take longer than the benchmark).
    std::mt19937 rng(42);
    std::normal_distribution<double> normal(0.0, 40.0);
    std::vector<std::int16_t> noise(1 << 20);
    for (auto& n : noise) n = static_cast<std::int16_t>(std::lround(normal(rng)));
    std::uint32_t state = 12345;
    auto* p = b.image.dataAs<std::int16_t>();
    std::int64_t n = 0;
    for (int k = 0; k < kNz; ++k)
      for (int j = 0; j < kNy; ++j)
        for (int i = 0; i < kNx; ++i, ++n) {
          const double gy = sx[i] * cy[j] + sy[j] * cz[k] + sz[k] * cx[i];
          // Partial volume over about one voxel at the wall.
          const double f = std::clamp((gy - kLevel) * 4 + 0.5, 0.0, 1.0);
          state = state * 1664525u + 1013904223u;
          p[n] =
              static_cast<std::int16_t>(std::lround(-900 * f + 40 * (1 - f)) + noise[state >> 12]);
        }
    // Seed: the voxel nearest the centre deep inside the labyrinth.
    double best = 1e30;
    for (int k = kNz / 2 - 32; k < kNz / 2 + 32; ++k)
      for (int j = kNy / 2 - 32; j < kNy / 2 + 32; ++j)
        for (int i = kNx / 2 - 32; i < kNx / 2 + 32; ++i) {
          const double gy = sx[i] * cy[j] + sy[j] * cz[k] + sz[k] * cx[i];
          const double d =
              std::pow(i - kNx / 2.0, 2) + std::pow(j - kNy / 2.0, 2) + std::pow(k - kNz / 2.0, 2);
          if (gy > 1.3 && d < best) {
            best = d;
            b.seed = g.indexToWorld({double(i), double(j), double(k)});
          }
        }
    return b;
  }();
  return v;
}

void reportRegion(benchmark::State& state, std::int64_t regionVoxels) {
  const auto& g = benchVolume().image.geometry();
  state.counters["region_voxels"] = static_cast<double>(regionVoxels);
  state.counters["region_fraction"] =
      static_cast<double>(regionVoxels) / static_cast<double>(g.voxelCount());
  state.counters["region_voxels_per_s"] = benchmark::Counter(
      static_cast<double>(regionVoxels), benchmark::Counter::kIsIterationInvariantRate);
  state.SetItemsProcessed(state.iterations() * g.voxelCount());  // volume voxels per second
}

void BM_GrowConnectedThreshold512x512x400(benchmark::State& state) {
  const BenchVolume& v = benchVolume();
  viren::seg::GrowOptions o;
  o.lower = -1100;
  o.upper = -500;
  o.connectivity = static_cast<int>(state.range(0));
  std::int64_t region = 0;
  for (auto _ : state) {
    viren::Volume m = viren::seg::growConnectedThreshold(v.image, {v.seed}, o);
    benchmark::DoNotOptimize(m.data());
    state.PauseTiming();
    region = viren::seg::countVoxels(m);
    state.ResumeTiming();
  }
  reportRegion(state, region);
}
BENCHMARK(BM_GrowConnectedThreshold512x512x400)
    ->Arg(6)
    ->Arg(26)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_GrowConfidenceConnected512x512x400(benchmark::State& state) {
  const BenchVolume& v = benchVolume();
  std::int64_t region = 0;
  for (auto _ : state) {
    viren::seg::ConfidenceResult r =
        viren::seg::growConfidenceConnected(v.image, {v.seed}, 2.5, 2, 1, 6);
    benchmark::DoNotOptimize(r.mask.data());
    state.PauseTiming();
    region = viren::seg::countVoxels(r.mask);
    state.ResumeTiming();
  }
  reportRegion(state, region);
}
BENCHMARK(BM_GrowConfidenceConnected512x512x400)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The 6-connected region of the benchmark volume, grown once.
const viren::Volume& benchMask() {
  static const viren::Volume m = [] {
    viren::seg::GrowOptions o;
    o.lower = -1100;
    o.upper = -500;
    return viren::seg::growConnectedThreshold(benchVolume().image, {benchVolume().seed}, o);
  }();
  return m;
}

/// Morphology on the grown 512 x 512 x 400 mask (its bounding box is the whole volume).
void BM_MaskMorphology512x512x400(benchmark::State& state) {
  const viren::Volume& m = benchMask();
  for (auto _ : state) {
    viren::Volume out;
    switch (state.range(0)) {
      case 0:
        out = viren::seg::fillHoles(m);
        break;
      case 1:
        out = viren::seg::keepLargestComponent(m, 6);
        break;
      case 2:
        out = viren::seg::close(m, 2.0);
        break;
      default:
        out = viren::seg::open(m, 2.0);
        break;
    }
    benchmark::DoNotOptimize(out.data());
  }
  static const char* names[] = {"fillHoles", "keepLargestComponent", "close 2 mm", "open 2 mm"};
  state.SetLabel(names[state.range(0)]);
}
BENCHMARK(BM_MaskMorphology512x512x400)
    ->DenseRange(0, 3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
