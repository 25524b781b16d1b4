// Frame rate of the endoscopic view: a 512 x 512 frame at 100 degrees from inside a synthetic
// colon-like tube (256 x 256 x 256 voxels of 0.7 mm, air lumen with folds), at full quality
// (ray step half a voxel) and as the pane renders while moving (two voxels, rays every second
// pixel); and in a study-sized CT with the whole volume or a subvolume around the camera on the
// GPU. Needs a display (Xvfb here: Mesa llvmpipe, software); reported, never asserted.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "viren/render/EndoscopicRenderer.h"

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
  // As the pane renders: at rest half a voxel per step; moving four times that and rays every
  // second pixel.
  o.sampleDistanceMm = state.range(0) == 0 ? 0.35 : 1.4;
  o.imageSampleDistance = state.range(0) == 0 ? 1 : 2;
  double z = 20;
  r.render(nav::Camera::looking({20 * std::sin(z / 30), 0, z}, {0, 0, 1}, {0, 1, 0}),
           o);  // shaders
  for (auto _ : state) {
    z = 20 + std::fmod(z + 1.0, 120.0);
    r.render(nav::Camera::looking({20 * std::sin(z / 30), 0, z}, {0.66 * std::cos(z / 30), 0, 1},
                                  {0, 1, 0}),
             o);
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(state.range(0) == 0
                     ? "512x512 fov 100, full quality (step 0.35 mm)"
                     : "512x512 fov 100, moving (step 1.4 mm, half-resolution rays)");
}
BENCHMARK(BM_EndoscopicFrame)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

/// A study-sized CT (512 x 512 x 320 voxels of 0.7 mm, 168 MB) with the same tube along z.
const Volume& bigCt() {
  static const std::unique_ptr<Volume> v = [] {
    ImageGeometry g;
    g.dimensions = {512, 512, 320};
    g.spacing = {0.7, 0.7, 0.7};
    auto out = std::make_unique<Volume>(g, ScalarType::Int16);
    auto* p = out->dataAs<std::int16_t>();
    for (std::int64_t k = 0; k < 320; ++k)
      for (std::int64_t j = 0; j < 512; ++j)
        for (std::int64_t i = 0; i < 512; ++i) {
          const double x = i * 0.7 - 179.2, y = j * 0.7 - 179.2, z = k * 0.7;
          const double cx = 20 * std::sin(z / 30), r = std::hypot(x - cx, y);
          const double radius = 22 - 6 * std::pow(std::sin(z / 8), 8);
          p[i + 512 * (j + 512 * k)] = static_cast<std::int16_t>(r < radius ? -1000 : 40);
        }
    return out;
  }();
  return *v;
}

/// Flying 1 mm per frame along the tube of the big CT at rest quality: the whole volume on the
/// GPU, or only a 120 mm cube around the camera (moved every 30 mm, its extraction counted).
void BM_EndoscopicSubvolume(benchmark::State& state) {
  if (!std::getenv("DISPLAY")) {
    state.SkipWithError("no display (the endoscopic view needs OpenGL)");
    return;
  }
  render::EndoscopicRenderer r(bigCt());
  render::FrameOptions o;
  o.width = o.height = 512;
  o.fieldOfViewDeg = 100;
  o.subvolumeMm = state.range(0) == 0 ? 0 : 120;
  double z = 20;
  auto cam = [&z] {
    return nav::Camera::looking({20 * std::sin(z / 30), 0, z}, {0.66 * std::cos(z / 30), 0, 1},
                                {0, 1, 0});
  };
  r.render(cam(), o);  // shaders and the first upload
  double seconds = 0;
  for (auto _ : state) {
    z = 20 + std::fmod(z + 1.0, 180.0);
    r.render(cam(), o);
    seconds += r.lastSeconds();
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["frame_ms"] = 1000 * seconds / std::max<double>(1, state.iterations());
  state.SetLabel(state.range(0) == 0 ? "512x512x320 CT, whole volume on the GPU"
                                     : "512x512x320 CT, 120 mm subvolume around the camera");
}
BENCHMARK(BM_EndoscopicSubvolume)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

}  // namespace
