// Lumen profile benchmark (issue 13): the cross-sections of a 400 mm path at 1 mm steps through
// a 512 x 512 x 400 uint8 mask (0.78 x 0.78 x 1 mm, generated in memory once) holding a
// tortuous tube of 10 mm radius around the path. Reported: time per profile (401 sections:
// plane sampling, smoothing, outline, Feret calipers, inscribed circle) and sections per
// second; and the straightened CPR of the same path at 0.5 mm.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "viren/core/Volume.h"
#include "viren/measure/Cpr.h"
#include "viren/measure/Profile.h"

namespace {

constexpr int kNx = 512, kNy = 512, kNz = 400;
constexpr double kRadius = 10, kPathMm = 400;

struct BenchTube {
  viren::Volume mask;
  std::vector<viren::Vec3> path;
};

const BenchTube& benchTube() {
  static const BenchTube t = [] {
    viren::ImageGeometry g;
    g.dimensions = {kNx, kNy, kNz};
    g.spacing = {0.78, 0.78, 1.0};
    g.origin = {-200, -200, -200};
    BenchTube b{viren::Volume(g, viren::ScalarType::UInt8), {}};
    // A curve swinging in x and y while it climbs in z, cut at 400 mm of arc length.
    double length = 0;
    viren::Vec3 last{};
    for (int k = 0; length < kPathMm; ++k) {
      const double z = -180 + 0.25 * k;
      const viren::Vec3 p{60 * std::sin(z / 40), 40 * std::cos(z / 55), z};
      if (k > 0) length += viren::distance(p, last);
      last = p;
      b.path.push_back(p);
    }
    std::uint8_t* m = b.mask.dataAs<std::uint8_t>();
    // Voxels within the radius of the path's points, each point marking its neighbourhood box.
    const int ri = static_cast<int>(std::ceil(kRadius / 0.78)) + 1,
              rk = static_cast<int>(kRadius) + 1;
    for (const viren::Vec3& p : b.path) {
      const viren::Index3 c = g.worldToNearestIndex(p);
      for (std::int64_t k = std::max<std::int64_t>(0, c[2] - rk);
           k <= std::min<std::int64_t>(kNz - 1, c[2] + rk); ++k)
        for (std::int64_t j = std::max<std::int64_t>(0, c[1] - ri);
             j <= std::min<std::int64_t>(kNy - 1, c[1] + ri); ++j)
          for (std::int64_t i = std::max<std::int64_t>(0, c[0] - ri);
               i <= std::min<std::int64_t>(kNx - 1, c[0] + ri); ++i)
            if (viren::distance(g.indexToWorld({double(i), double(j), double(k)}), p) <= kRadius)
              m[i + kNx * (j + static_cast<std::int64_t>(kNy) * k)] = 1;
    }
    return b;
  }();
  return t;
}

void BM_Profile400mm(benchmark::State& state) {
  const BenchTube& t = benchTube();
  std::size_t sections = 0;
  double meanDiameter = 0;
  for (auto _ : state) {
    const viren::measure::LumenProfile p = viren::measure::computeProfile(t.mask, t.path, {});
    sections = p.samples.size();
    meanDiameter = 0;
    for (const auto& s : p.samples) meanDiameter += s.section.equivalentDiameterMm / sections;
    benchmark::DoNotOptimize(p.samples.data());
  }
  state.counters["sections"] = static_cast<double>(sections);
  state.counters["mean_diameter_mm"] = meanDiameter;
  state.counters["sections_per_s"] = benchmark::Counter(
      static_cast<double>(sections), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Profile400mm)->Unit(benchmark::kMillisecond);

void BM_StraightenedCpr400mm(benchmark::State& state) {
  const BenchTube& t = benchTube();
  viren::measure::CprOptions o;
  o.spacingMm = 0.5;
  for (auto _ : state) {
    const viren::measure::CprImage img = viren::measure::curvedPlanarReformation(t.mask, t.path, o);
    benchmark::DoNotOptimize(img.values.data());
    state.counters["pixels"] = static_cast<double>(img.values.size());
  }
}
BENCHMARK(BM_StraightenedCpr400mm)->Unit(benchmark::kMillisecond);

}  // namespace
