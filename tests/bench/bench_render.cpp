// Frame rate of the endoscopic view: a 512 x 512 frame at 100 degrees from inside a synthetic
// colon-like tube (256 x 256 x 256 voxels of 0.7 mm, air lumen with folds), at full quality
// (ray step half a voxel) and with the coarse step used while moving (two voxels). Needs a
// display (Xvfb here: Mesa llvmpipe, software); reported, never asserted.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "logic/EndoscopicRenderer.h"

using namespace viren;

namespace {

const Volume& colonCt() {
  static const std::unique_ptr<Volume> v = [] {
    ImageGeometry g;
    g.dimensions = {256, 256, 256};
    g.spacing = {0.7, 0.7, 0.7};
    auto out = std::make_unique<Volume>(g, ScalarType::Int16);
    auto* p = out->dataAs<std::int16_t>();
    for (std::int64_t k = 0; k < 256; ++k)
      for (std::int64_t j = 0; j < 256; ++j)
        for (std::int64_t i = 0; i < 256; ++i) {
          const double x = i * 0.7 - 89.6, y = j * 0.7 - 89.6, z = k * 0.7;
          const double cx = 20 * std::sin(z / 30), r = std::hypot(x - cx, y);
          const double radius = 22 - 6 * std::pow(std::sin(z / 8), 8);  // haustral folds
          p[i + 256 * (j + 256 * k)] = static_cast<std::int16_t>(r < radius ? -1000 : 40);
        }
    return out;
  }();
  return *v;
}

void BM_EndoscopicFrame(benchmark::State& state) {
  if (!std::getenv("DISPLAY")) {
    state.SkipWithError("no display (the endoscopic view needs OpenGL)");
    return;
  }
  render::EndoscopicRenderer r(colonCt());
  render::FrameOptions o;
  o.width = o.height = 512;
  o.fieldOfViewDeg = 100;
  o.sampleDistanceMm = state.range(0) == 0 ? 0.35 : 1.4;
  double z = 20;
  r.render(nav::Camera::looking({20 * std::sin(z / 30), 0, z}, {0, 0, 1}, {0, 1, 0}), o);  // shaders
  for (auto _ : state) {
    z = 20 + std::fmod(z + 1.0, 120.0);
    r.render(nav::Camera::looking({20 * std::sin(z / 30), 0, z}, {0.66 * std::cos(z / 30), 0, 1}, {0, 1, 0}), o);
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(state.range(0) == 0 ? "512x512 fov 100, full quality (step 0.35 mm)"
                                     : "512x512 fov 100, moving (step 1.4 mm)");
}
BENCHMARK(BM_EndoscopicFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
