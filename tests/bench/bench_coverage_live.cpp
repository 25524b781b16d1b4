// Frame rate of the endoscopic view with the live coverage on and off (issue 16): 512 x 512
// frames at 100 degrees along the colon phantom's centre curve (`viren-cli phantom colon`'s
// default grid, 128 x 128 x 96 voxels of 1 x 1 x 1.5 mm), one frame per mm, rendered by
// render::EndoscopicRenderer as the pane renders at rest and while moving. With the coverage on,
// every frame's pose goes to the CoveragePresenter through the NavigationPosition, as the
// workstation publishes it: its visibility pass (160 x 160 at the camera's field of view) runs on
// the presenter's worker thread, at most one in flight and the latest pose queued, merged on this
// thread between frames; BM_LiveVisibilityPass times one pass alone. Counters: passes per frame
// (below 1 when the passes cannot keep up and poses are dropped) and the seen percentage at the
// end. Needs a display (Xvfb: Mesa llvmpipe, which renders on the same CPU cores as the passes);
// reported, never asserted.

#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <cstdlib>
#include <memory>

#include "CoveragePresenter.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/io/Phantoms.h"
#include "viren/nav/PathFrames.h"
#include "viren/render/EndoscopicRenderer.h"
#include "viren/surface/Surface.h"

using namespace viren;

namespace {

QCoreApplication& app() {
  static int argc = 1;
  static char name[] = "viren_benchmarks";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* a = QCoreApplication::instance() ? QCoreApplication::instance()
                                                            : new QCoreApplication(argc, argv);
  return *a;
}

/// The colon phantom, its lumen's surface and its centre curve (every mm).
struct Colon {
  Volume ct;
  vtkSmartPointer<vtkPolyData> mesh;
  std::vector<Vec3> path;
  Colon() : ct(makePhantom(options())) {
    Volume mask(ct.geometry(), ScalarType::UInt8);
    const auto* hu = ct.dataAs<std::int16_t>();
    auto* m = mask.dataAs<std::uint8_t>();
    for (std::int64_t i = 0; i < ct.geometry().voxelCount(); ++i) m[i] = hu[i] < -500 ? 1 : 0;
    mesh = surface::extractSurface(mask).mesh;
    const std::vector<Vec3> curve = colonCentreCurve(options());
    for (std::size_t i = 0; i < curve.size(); i += 2) path.push_back(curve[i]);
  }
  static PhantomOptions options() {
    PhantomOptions o;
    o.kind = "colon";
    return o;
  }
};

const Colon& colon() {
  static const Colon c;
  return c;
}

/// range(0): coverage off (0) or on (1); range(1): the frame at rest (0) or while moving (1).
void BM_EndoscopicFrameWithLiveCoverage(benchmark::State& state) {
  if (!std::getenv("DISPLAY")) {
    state.SkipWithError("no display (the endoscopic view needs OpenGL)");
    return;
  }
  app();
  const Colon& c = colon();
  Study study;
  NavigationPosition navigation;
  CoveragePresenter presenter(study, navigation, {});
  PathData d;
  d.pointsMm = c.path;
  d.surfaceId = study.addItem(std::make_shared<SurfaceItem>(c.mesh, 0.0, 0.0));
  const ItemId pathId = study.addItem(std::make_shared<PathItem>(d));
  const nav::PathFrames frames(c.path);
  const bool live = state.range(0) == 1;
  presenter.setLive(live);
  auto publish = [&](double s) {
    const nav::Camera cam = frames.cameraAt(s);
    navigation.publishCamera(
        {nav::fromGlm(cam.position), nav::fromGlm(cam.forward()), nav::fromGlm(cam.up()), 100});
    navigation.publish(pathId, s, nav::fromGlm(cam.position));
  };
  publish(0);
  QElapsedTimer t;
  t.start();
  while (!presenter.ready() && t.elapsed() < 60000) QCoreApplication::processEvents();
  if (!presenter.ready()) {
    state.SkipWithError("the coverage's wall was not ready");
    return;
  }
  render::EndoscopicRenderer r(c.ct);
  render::FrameOptions o;
  o.width = o.height = 512;
  o.fieldOfViewDeg = 100;
  o.sampleDistanceMm = state.range(1) == 0 ? 0.5 : 2.0;
  o.imageSampleDistance = state.range(1) == 0 ? 1 : 2;
  r.render(frames.cameraAt(0), o);  // shaders
  const int framesBefore = presenter.frames();
  double s = 0;
  for (auto _ : state) {
    s = s + 1 > frames.length() ? 0 : s + 1;
    r.render(frames.cameraAt(s), o);
    publish(s);
    QCoreApplication::processEvents();  // merges the passes that are done; never waits
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["fps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["passes_per_frame"] = (presenter.frames() - framesBefore) / n;
  state.counters["seen_percent"] = presenter.seenPercent();
  state.counters["triangles"] = static_cast<double>(presenter.renderer()->wall().size());
  // The last pass ends before the presenter goes (its destructor joins the worker).
  while (presenter.passesPending() > 0) QCoreApplication::processEvents();
}
BENCHMARK(BM_EndoscopicFrameWithLiveCoverage)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"coverage", "moving"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// One visibility pass alone (what the worker thread does per pose): 160 x 160 at 100 degrees
/// along the same path, on this thread.
void BM_LiveVisibilityPass(benchmark::State& state) {
  const Colon& c = colon();
  auto wall = std::make_shared<const coverage::WallMesh>(coverage::wallMeshFrom(c.mesh));
  const coverage::VisibilityRenderer renderer(wall);
  const nav::PathFrames frames(c.path);
  double s = 0;
  std::size_t seen = 0;
  for (auto _ : state) {
    s = s + 1 > frames.length() ? 0 : s + 1;
    const nav::Camera cam = frames.cameraAt(s);
    const CameraPose pose{nav::fromGlm(cam.position), nav::fromGlm(cam.forward()),
                          nav::fromGlm(cam.up()), 100};
    seen += renderer.visibleTriangles(pose, 160, 160, {}).size();
  }
  state.counters["triangles_per_pass"] = static_cast<double>(seen) / state.iterations();
}
BENCHMARK(BM_LiveVisibilityPass)->Unit(benchmark::kMillisecond);

}  // namespace
