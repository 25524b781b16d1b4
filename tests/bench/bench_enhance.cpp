// Enhancement benchmarks on a 512 x 512 x 100 int16 CT-like volume (0.7 x 0.7 x 1.25 mm,
// generated in memory): gaussian3d, the per-slice median (3x3 through OpenCV, 7x7 through the
// sliding histogram) and 5 iterations of diffusion3d. Reported: wall time per run (the filters
// run on OpenCV's thread pool) and MB/s of input voxels (SetBytesProcessed).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "viren/core/Volume.h"
#include "viren/enhance/Filters.h"

namespace {

/// Air outside an elliptic body of soft tissue (40 HU) with a bright spine-like disc and a dark
/// airway, plus 15 HU Gaussian noise. Built once.
const viren::Volume& ctVolume() {
  static const viren::Volume v = [] {
    constexpr int nx = 512, ny = 512, nz = 100;
    viren::ImageGeometry g;
    g.dimensions = {nx, ny, nz};
    g.spacing = {0.7, 0.7, 1.25};
    viren::Volume vol(g, viren::ScalarType::Int16);
    auto* p = vol.dataAs<std::int16_t>();
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0.0, 15.0);
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const double x = (i - nx / 2.0) / (nx * 0.42), y = (j - ny / 2.0) / (ny * 0.32);
          double hu = -1000.0;
          if (x * x + y * y < 1.0) {
            hu = 40.0;
            const double sx = i - nx / 2.0, sy = j - ny * 0.72;
            if (sx * sx + sy * sy < 900) hu = 700.0;
            const double ax = i - nx / 2.0 - 10 * std::sin(k * 0.05), ay = j - ny * 0.4;
            if (ax * ax + ay * ay < 150) hu = -950.0;
          }
          p[i + nx * (j + ny * static_cast<std::int64_t>(k))] =
              static_cast<std::int16_t>(std::lround(hu + noise(rng)));
        }
    return vol;
  }();
  return v;
}

void runFilter(benchmark::State& state, const std::string& name,
               const viren::enhance::FilterParams& params) {
  const viren::Volume& v = ctVolume();
  for (auto _ : state) {
    viren::Volume out = viren::enhance::applyFilter(v, name, params);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(v.byteSize()));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          v.geometry().dimensions[2]);  // slices
}

void BM_Gaussian3d(benchmark::State& state) {
  runFilter(state, "gaussian3d", {{"sigma_mm", static_cast<double>(state.range(0)) / 10}});
}
void BM_MedianPerSlice(benchmark::State& state) {
  runFilter(state, "median", {{"radius", static_cast<double>(state.range(0))}});
}
void BM_Diffusion3d(benchmark::State& state) {
  runFilter(state, "diffusion3d", {{"iterations", static_cast<double>(state.range(0))}});
}

}  // namespace

// Gaussian sigma in tenths of a mm (10 = 1.0 mm: kernels of 9, 9 and 7 taps).
BENCHMARK(BM_Gaussian3d)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();
// Median radius (1 = 3x3, 3 = 7x7).
BENCHMARK(BM_MedianPerSlice)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime();
// Diffusion iterations.
BENCHMARK(BM_Diffusion3d)->Arg(5)->Unit(benchmark::kMillisecond)->UseRealTime();
