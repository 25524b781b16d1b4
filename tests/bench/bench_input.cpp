// Latency from a 6-DOF device's report to the camera's move (issue 17).
// - BM_InputComputeChain: the work per report on one thread: the report decoded (applyReport),
//   the axes processed and the buttons' edges taken (InputDriver::step), and the move applied
//   (nav::NavigationController::drive, guided on the path of a straight tube).
// - BM_InputEndToEnd: with the threads the workstation runs: a report pushed into the fake
//   backend, read by the DeviceManager's reader thread, seen by a consumer that polls active()
//   every 8 ms (125 Hz, as the input service's timer) and drives the controller; the latency is
//   from the push to the first drive that moves the camera (the report turns a neutral cap into
//   full forward deflection). Reports come at random phases of the poll. Counters: the median
//   and 99th percentile in ms of that latency, and of the reader alone (push -> decoded).
// Reported, never asserted.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "InputLumen.h"
#include "viren/input/DeviceManager.h"
#include "viren/input/Profile.h"
#include "viren/nav/NavigationController.h"

using namespace viren;
using namespace viren::input;
using Clock = std::chrono::steady_clock;

namespace {

std::vector<std::uint8_t> splitReport(std::uint8_t id, int x, int y, int z) {
  const auto b = [](int v, int shift) { return static_cast<std::uint8_t>((v >> shift) & 0xff); };
  return {id, b(x, 0), b(x, 8), b(y, 0), b(y, 8), b(z, 0), b(z, 8)};
}

void startGuided(nav::NavigationController& c) {
  const test::InputLumen& lumen = test::straightTube();
  c.setPath(lumen.path);
  c.setClearance(lumen.clearance);
  c.setMode(nav::NavigationMode::GuidedOnPath);
}

/// Turns round before the path's end, so the flight goes on.
void keepOnPath(nav::NavigationController& c) {
  const double s = c.pathPosition(), length = c.path()->length();
  if ((c.direction() > 0 && s > length - 5) || (c.direction() < 0 && s < 5)) c.reverse();
}

double percentileMs(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

static void BM_InputComputeChain(benchmark::State& state) {
  nav::NavigationController c;
  startGuided(c);
  const InputProfile profile = defaultProfile();
  InputDriver driver;
  DeviceState device;
  const std::vector<std::vector<std::uint8_t>> reports = {
      splitReport(1, 20, -300, 10), splitReport(2, 0, 5, 120), splitReport(1, -10, -250, 0),
      splitReport(2, 30, 0, -80)};
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& r = reports[i++ % reports.size()];
    applyReport(ReportFormat::Split, r.data(), r.size(), device);
    const DriveStep step = driver.step(device, profile, 0.008);
    c.drive(nav::toGlm(step.motion.translationMmPerS), nav::toGlm(step.motion.rotationRadPerS),
            step.motion.seconds);
    keepOnPath(c);
    benchmark::DoNotOptimize(c.camera().position);
  }
}
BENCHMARK(BM_InputComputeChain);

static void BM_InputEndToEnd(benchmark::State& state) {
  auto owned = std::make_unique<FakeHidBackend>();
  FakeHidBackend& backend = *owned;
  HidDeviceInfo info;
  info.path = "fake0";
  info.vendor = 0x046d;
  info.product = 0xc626;
  backend.attach(info);
  DeviceManager manager(std::move(owned));

  std::mutex m;
  std::condition_variable cv;
  Clock::time_point pushed{}, decoded{};
  std::vector<double> readMs, cameraMs;
  bool waiting = false;  ///< a deflection was pushed; the camera has not moved for it yet
  manager.setReportObserver([&](const DeviceSnapshot& s) {
    const std::lock_guard lock(m);
    if (waiting && s.state.translation[1] != 0 && decoded < pushed) decoded = Clock::now();
  });
  manager.scanNow();
  manager.start();

  // The consumer: the input service's 8 ms timer, on a thread of its own.
  std::atomic<bool> stop{false};
  std::thread consumer([&] {
    nav::NavigationController c;
    startGuided(c);
    const InputProfile profile = defaultProfile();
    InputDriver driver;
    auto last = Clock::now();
    auto next = last;
    while (!stop.load()) {
      next += std::chrono::milliseconds(8);
      std::this_thread::sleep_until(next);
      const auto now = Clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      last = now;
      const auto active = manager.active();
      if (!active) continue;
      const nav::dvec3 before = c.camera().position;
      const DriveStep step = driver.step(active->state, profile, dt);
      c.drive(nav::toGlm(step.motion.translationMmPerS), nav::toGlm(step.motion.rotationRadPerS),
              step.motion.seconds);
      keepOnPath(c);
      if (c.camera().position != before) {
        const std::lock_guard lock(m);
        if (waiting) {
          const auto moved = Clock::now();
          cameraMs.push_back(std::chrono::duration<double, std::milli>(moved - pushed).count());
          if (decoded >= pushed)
            readMs.push_back(std::chrono::duration<double, std::milli>(decoded - pushed).count());
          waiting = false;
          cv.notify_all();
        }
      }
    }
  });

  std::mt19937 rng(17);
  std::uniform_int_distribution<int> phaseUs(0, 8000);
  for (auto _ : state) {
    {
      std::unique_lock lock(m);
      pushed = Clock::now();
      waiting = true;
    }
    backend.push("fake0", splitReport(1, 0, -350, 0));  // full forward
    {
      std::unique_lock lock(m);
      if (!cv.wait_for(lock, std::chrono::seconds(2), [&] { return !waiting; })) {
        state.SkipWithError("the camera did not move within 2 s");
        break;
      }
    }
    backend.push("fake0", splitReport(1, 0, 0, 0));  // released: the camera stops
    // The next report at a random phase of the poll, after the release was seen.
    std::this_thread::sleep_for(std::chrono::milliseconds(20) +
                                std::chrono::microseconds(phaseUs(rng)));
  }
  stop.store(true);
  consumer.join();
  manager.stop();
  state.counters["camera_median_ms"] = percentileMs(cameraMs, 0.5);
  state.counters["camera_p99_ms"] = percentileMs(cameraMs, 0.99);
  state.counters["read_median_ms"] = percentileMs(readMs, 0.5);
  state.counters["read_p99_ms"] = percentileMs(readMs, 0.99);
  state.counters["samples"] = static_cast<double>(cameraMs.size());
}
BENCHMARK(BM_InputEndToEnd)->Iterations(300)->Unit(benchmark::kMillisecond)->UseRealTime();
