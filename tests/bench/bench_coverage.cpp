// Coverage benchmark (issue 16): the CPU triangle-id buffer on the colon phantom's wall (the
// lumen of `viren-cli phantom colon` thresholded at -500 HU, the surface module's mesh at full
// resolution) at 128, 160 and 256 px from cameras along the centre curve, and the whole
// offscreen flight (both directions, a frame every mm, 160 px, no patch views) on one and on two
// threads (wall time). The phantom on its default grid (1 x 1 x 1.5 mm, fine 0: 69k
// triangles), on one of half the spacing (fine 1: 279k) and of a third (fine 2: 635k; about a
// minute to generate). Reported, never asserted.

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "viren/core/Volume.h"
#include "viren/coverage/Coverage.h"
#include "viren/io/Phantoms.h"
#include "viren/nav/PathFrames.h"
#include "viren/surface/Surface.h"

namespace {

struct ColonWall {
  std::shared_ptr<const viren::coverage::WallMesh> wall;
  std::unique_ptr<viren::coverage::VisibilityRenderer> renderer;
  std::vector<viren::Vec3> path;  ///< the centre curve from 4 % to 96 % of its points
};

const ColonWall& colonWall(int fine) {
  static ColonWall walls[3];
  ColonWall& w = walls[fine];
  if (w.renderer) return w;
  viren::PhantomOptions o;
  o.kind = "colon";
  o.noiseHu = 0;
  if (fine == 1) {
    o.dimensions = {255, 255, 191};
    o.spacing = {0.5, 0.5, 0.75};
  } else if (fine == 2) {
    o.dimensions = {384, 384, 288};
    o.spacing = {1.0 / 3, 1.0 / 3, 0.5};
  }
  const viren::Volume ct = viren::makePhantom(o);
  viren::Volume mask(ct.geometry(), viren::ScalarType::UInt8);
  const auto* hu = ct.dataAs<std::int16_t>();
  auto* m = mask.dataAs<std::uint8_t>();
  for (std::int64_t i = 0; i < ct.geometry().voxelCount(); ++i) m[i] = hu[i] < -500 ? 1 : 0;
  const auto surface = viren::surface::extractSurface(mask);
  w.wall = std::make_shared<viren::coverage::WallMesh>(viren::coverage::wallMeshFrom(surface.mesh));
  w.renderer = std::make_unique<viren::coverage::VisibilityRenderer>(w.wall);
  const std::vector<viren::Vec3> curve = viren::colonCentreCurve(o);
  w.path.assign(curve.begin() + static_cast<std::ptrdiff_t>(curve.size() * 4 / 100),
                curve.begin() + static_cast<std::ptrdiff_t>(curve.size() * 96 / 100));
  return w;
}

// One id buffer per iteration, the camera stepping along the path (forward), with the seen
// test of visibleTriangles.
void BM_CoverageIdBuffer(benchmark::State& state) {
  const ColonWall& w = colonWall(static_cast<int>(state.range(1)));
  const int size = static_cast<int>(state.range(0));
  const viren::nav::PathFrames frames(w.path);
  double s = 0;
  std::size_t visible = 0, n = 0;
  for (auto _ : state) {
    const viren::nav::PathFrame f = frames.at(s);
    viren::CameraPose pose;
    pose.positionMm = viren::nav::fromGlm(f.position);
    pose.forward = viren::nav::fromGlm(f.tangent);
    pose.up = viren::nav::fromGlm(f.normal);
    pose.fieldOfViewDeg = 90;
    const auto ids = w.renderer->visibleTriangles(pose, size, size, {});
    visible += ids.size();
    ++n;
    s += 1;
    if (s > frames.length()) s = 0;
  }
  state.counters["triangles"] = static_cast<double>(w.wall->size());
  state.counters["visible_per_frame"] = n ? static_cast<double>(visible) / n : 0;
  state.counters["frames_per_s"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CoverageIdBuffer)
    ->ArgsProduct({{128, 160, 256}, {0, 1, 2}})
    ->ArgNames({"px", "fine"})
    ->Unit(benchmark::kMillisecond);

void BM_CoverageFlight(benchmark::State& state) {
  const ColonWall& w = colonWall(static_cast<int>(state.range(0)));
  viren::coverage::FlightOptions o;
  o.size = 160;
  o.maxPatchViews = 0;
  o.threads = static_cast<int>(state.range(1));
  double seen = 0;
  int frames = 0;
  for (auto _ : state) {
    const auto r =
        viren::coverage::simulateFlight(*w.renderer, w.path, o, viren::nullProgress().range());
    seen = r.seenPercent;
    frames = r.frames;
  }
  state.counters["triangles"] = static_cast<double>(w.wall->size());
  state.counters["frames"] = frames;
  state.counters["seen_percent"] = seen;
}
BENCHMARK(BM_CoverageFlight)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->ArgNames({"fine", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace
