// The whole input chain: recorded report streams of both formats replayed by the fake backend,
// read by the DeviceManager's threads, turned into motion by the InputDriver and applied by
// nav::NavigationController::drive on a straight tube: the camera moves forward by speed x time
// and turns by the expected angle; buttons toggle the autopilot. And the property test: random
// device input (full deflection, random buttons, ticks up to 0.5 s) never takes the camera out of
// the lumen in the guided modes, nor in manual flight with collision.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <thread>

#include "InputLumen.h"
#include "viren/input/DeviceManager.h"
#include "viren/input/Profile.h"
#include "viren/nav/NavigationController.h"

using namespace viren;
using namespace viren::input;
using namespace std::chrono_literals;

namespace {

/// What the rendering plugin's InputLink does with the actions the chain needs here.
void applyAction(nav::NavigationController& c, NavigationAction a) {
  if (a == NavigationAction::ToggleAutopilot) c.toggleAutopilot();
  if (a == NavigationAction::Reverse) c.reverse();
  if (a == NavigationAction::ResetView) c.lookAlongPath();
}

/// The fake backend with one device, a DeviceManager reading it, and the controller it drives.
struct Chain {
  FakeHidBackend* backend = nullptr;
  std::unique_ptr<DeviceManager> manager;
  nav::NavigationController controller;
  InputDriver driver;
  InputProfile profile = defaultProfile();
  std::uint64_t expected = 0;  ///< reports pushed so far

  std::string vidPid;

  Chain(const std::string& device, nav::NavigationMode mode) : vidPid(device) {
    auto owned = std::make_unique<FakeHidBackend>();
    backend = owned.get();
    backend->run(FakeHidBackend::parseScript("attach " + vidPid + " fake0\n"));
    manager = std::make_unique<DeviceManager>(std::move(owned), 20ms);
    manager->start();  // its first scan opens the device on the scan thread
    const auto end = std::chrono::steady_clock::now() + 2s;
    while (!manager->active() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(1ms);
    const test::InputLumen& lumen = test::straightTube();
    controller.setPath(lumen.path);
    controller.setClearance(lumen.clearance);
    controller.setMode(mode);
  }

  /// Replays report lines and waits until the reader has decoded them.
  void replay(const std::string& lines) {
    const auto steps = FakeHidBackend::parseScript("attach " + vidPid + " fake0\n" + lines);
    for (std::size_t i = 1; i < steps.size(); ++i) backend->push("fake0", steps[i].report);
    expected += steps.size() - 1;
    const auto end = std::chrono::steady_clock::now() + 2s;
    while (std::chrono::steady_clock::now() < end) {
      const auto a = manager->active();
      if (a && a->reports + a->malformed >= expected) return;
      std::this_thread::sleep_for(1ms);
    }
    ADD_FAILURE() << "the reader did not decode " << expected << " reports";
  }

  /// `ticks` input ticks of `dt` seconds on the device's current state.
  std::vector<NavigationAction> fly(int ticks, double dt) {
    std::vector<NavigationAction> actions;
    for (int i = 0; i < ticks; ++i) {
      const auto a = manager->active();
      if (!a) return actions;
      const DriveStep step = driver.step(a->state, profile, dt);
      for (NavigationAction act : step.actions) {
        applyAction(controller, act);
        actions.push_back(act);
      }
      const NavigationMotion& m = step.motion;
      controller.drive(nav::toGlm(m.translationMmPerS), nav::toGlm(m.rotationRadPerS), m.seconds);
    }
    return actions;
  }
};

double angleDeg(const nav::dvec3& a, const nav::dvec3& b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180 /
         std::numbers::pi;
}

}  // namespace

// The split format (SpaceNavigator): translation and rotation in separate reports.
TEST(InputChain, SplitFormatDrivesTheCameraAlongThePath) {
  Chain chain("046d:c626", nav::NavigationMode::GuidedOnPath);
  ASSERT_TRUE(chain.manager->active());
  const double s0 = chain.controller.pathPosition();
  const nav::dvec3 forward0 = chain.controller.camera().forward();
  // The cap pushed fully away from the user (ty = -350 = a2 fe): forward at 20 mm/s.
  chain.replay("01 00 00 a2 fe 00 00\n");
  chain.fly(125, 0.008);  // 1 s
  EXPECT_NEAR(chain.controller.pathPosition() - s0, 20.0, 0.05);
  EXPECT_LT(angleDeg(chain.controller.camera().forward(), forward0), 1e-6);
  // Released, then twisted clockwise (rz = +350 = 5e 01): 45 deg/s to the right, on the spot.
  const double s1 = chain.controller.pathPosition();
  chain.replay("01 00 00 00 00 00 00\n02 00 00 00 00 5e 01\n");
  chain.fly(50, 0.02);  // 1 s
  EXPECT_NEAR(chain.controller.pathPosition(), s1, 1e-9);
  const nav::dvec3 f = chain.controller.camera().forward();
  EXPECT_NEAR(angleDeg(f, forward0), 45.0, 0.5);
  // Turned right: towards the camera's initial right.
  EXPECT_GT(glm::dot(f, chain.controller.path()->cameraAt(s1).right()), 0.5);
  // Half deflection with the default curve (1.5) and dead zone (0.08): (0.5 - 0.08) / 0.92
  // to the power 1.5 = 0.30846 of 20 mm/s, for 2 s in 4 ticks of 0.5 s.
  chain.replay("02 00 00 00 00 00 00\n01 00 00 51 ff 00 00\n");  // ty = -175
  const double s2 = chain.controller.pathPosition();
  chain.fly(4, 0.5);
  EXPECT_NEAR(chain.controller.pathPosition() - s2, 2 * 20 * std::pow(0.42 / 0.92, 1.5), 0.01);
  chain.manager->stop();
}

// The combined format (SpaceMouse Compact): all six axes in report 1; manual flight.
TEST(InputChain, CombinedFormatFliesManually) {
  Chain chain("256f:c635", nav::NavigationMode::Manual);
  const nav::dvec3 p0 = chain.controller.camera().position;
  const nav::dvec3 forward0 = chain.controller.camera().forward();
  chain.replay("01 00 00 a2 fe 00 00 00 00 00 00 00 00\n");  // forward, full
  chain.fly(100, 0.01);
  const nav::dvec3 moved = chain.controller.camera().position - p0;
  EXPECT_NEAR(glm::length(moved), 20.0, 0.05);
  EXPECT_NEAR(glm::dot(moved, forward0), 20.0, 0.05);
  // Tilted back (rx = +350): looks up at 45 deg/s for 0.5 s, no move.
  chain.replay("01 00 00 00 00 00 00 5e 01 00 00 00 00\n");
  const nav::dvec3 p1 = chain.controller.camera().position;
  chain.fly(25, 0.02);
  EXPECT_LT(glm::length(chain.controller.camera().position - p1), 1e-9);
  EXPECT_NEAR(angleDeg(chain.controller.camera().forward(), forward0), 22.5, 0.5);
  EXPECT_GT(
      glm::dot(chain.controller.camera().forward(), chain.controller.path()->cameraAt(0).up()),
      0.3);
  chain.manager->stop();
}

TEST(InputChain, ButtonsToggleTheAutopilotOncePerPress) {
  Chain chain("046d:c626", nav::NavigationMode::Planned);
  EXPECT_FALSE(chain.controller.autopilotRunning());
  chain.replay("03 01\n");
  EXPECT_EQ(chain.fly(10, 0.01),
            (std::vector<NavigationAction>{NavigationAction::ToggleAutopilot}));
  EXPECT_TRUE(chain.controller.autopilotRunning());
  // Held down: no second toggle. Released and pressed again (each seen by a poll): one more.
  chain.replay("03 01\n");
  EXPECT_TRUE(chain.fly(10, 0.01).empty());
  EXPECT_TRUE(chain.controller.autopilotRunning());
  chain.replay("03 00\n");
  EXPECT_TRUE(chain.fly(1, 0.01).empty());
  chain.replay("03 01\n");
  EXPECT_EQ(chain.fly(10, 0.01).size(), 1u);
  EXPECT_FALSE(chain.controller.autopilotRunning());
  // Button 1: reverse.
  const int direction = chain.controller.direction();
  chain.replay("03 02\n");
  EXPECT_EQ(chain.fly(3, 0.01), (std::vector<NavigationAction>{NavigationAction::Reverse}));
  EXPECT_EQ(chain.controller.direction(), -direction);
  chain.manager->stop();
}

// The device pulled out mid-stream: the chain stops driving, and takes it up again when the
// device comes back.
TEST(InputChain, DeviceVanishingMidStream) {
  Chain chain("046d:c626", nav::NavigationMode::GuidedOnPath);
  chain.replay("01 00 00 a2 fe 00 00\n");
  chain.fly(10, 0.01);
  chain.backend->detach("fake0");
  const auto end = std::chrono::steady_clock::now() + 2s;
  while (chain.manager->active() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(1ms);
  EXPECT_FALSE(chain.manager->active());
  const double s = chain.controller.pathPosition();
  EXPECT_TRUE(chain.fly(10, 0.01).empty());
  EXPECT_EQ(chain.controller.pathPosition(), s);
  chain.backend->run(FakeHidBackend::parseScript("attach 046d:c626 fake0\n"));
  const auto end2 = std::chrono::steady_clock::now() + 2s;
  while (!chain.manager->active() && std::chrono::steady_clock::now() < end2)
    std::this_thread::sleep_for(1ms);
  ASSERT_TRUE(chain.manager->active());
  EXPECT_EQ(chain.manager->active()->state, DeviceState{});  // a fresh state
}

namespace {

std::vector<std::uint8_t> le(std::uint8_t id, const std::vector<int>& values) {
  std::vector<std::uint8_t> r{id};
  for (int v : values) {
    r.push_back(static_cast<std::uint8_t>(v & 0xff));
    r.push_back(static_cast<std::uint8_t>((v >> 8) & 0xff));
  }
  return r;
}

}  // namespace

// Random device input never takes the camera out of the lumen: guided on path, guided soft and
// manual flight with collision, on the bent tube, through the decoder, the axis processing and
// drive, with the autopilot and reverse from the buttons in between.
TEST(InputChainProperty, RandomInputNeverLeavesTheLumen) {
  const test::InputLumen& lumen = test::bentTube();
  InputProfile fast = defaultProfile();
  fast.maxSpeedMmPerS = 200;
  fast.maxTurnDegPerS = 360;
  for (auto& a : fast.axes) a.sensitivity = 10;
  fast.buttons[2] = NavigationAction::ResetView;
  const std::vector<InputProfile> profiles = {defaultProfile(), fast};
  int checked = 0;
  for (const nav::NavigationMode mode :
       {nav::NavigationMode::GuidedOnPath, nav::NavigationMode::GuidedSoft,
        nav::NavigationMode::Manual}) {
    for (std::size_t p = 0; p < profiles.size(); ++p) {
      const unsigned seed = 1700u + static_cast<unsigned>(mode) * 10u + static_cast<unsigned>(p);
      std::mt19937 rng(seed);
      nav::NavigationController c;
      c.setPath(lumen.path);
      c.setClearance(lumen.clearance);
      c.setCollision(true);
      c.setMode(mode);
      ASSERT_EQ(c.mode(), mode);
      const ReportFormat format = p == 0 ? ReportFormat::Split : ReportFormat::Combined;
      DeviceState state;
      InputDriver driver;
      std::uniform_int_distribution<int> axis(-400, 400), kind(0, 9), buttons(0, 7);
      std::uniform_real_distribution<double> dt(0.0, 0.5);
      double travelled = 0;
      for (int tick = 0; tick < 4000; ++tick) {
        const nav::dvec3 before = c.camera().position;
        // A new report now and then: small, full (+-350 and beyond) or extreme deflections.
        if (kind(rng) < 6) {
          std::vector<int> v(6);
          for (int& x : v) {
            const int k = kind(rng);
            x = k < 5 ? axis(rng) : k < 8 ? (k % 2 ? 350 : -350) : (k % 2 ? 32767 : -32768);
          }
          std::vector<std::vector<std::uint8_t>> reports;
          if (format == ReportFormat::Split) {
            reports.push_back(le(1, {v[0], v[1], v[2]}));
            reports.push_back(le(2, {v[3], v[4], v[5]}));
          } else {
            reports.push_back(le(1, v));
          }
          if (kind(rng) < 2) reports.push_back({3, static_cast<std::uint8_t>(buttons(rng))});
          for (const auto& r : reports) applyReport(format, r.data(), r.size(), state);
        }
        const double seconds = kind(rng) == 0 ? 0.5 : dt(rng);
        const DriveStep step = driver.step(state, profiles[p], seconds);
        for (NavigationAction a : step.actions) applyAction(c, a);
        const NavigationMotion& m = step.motion;
        c.drive(nav::toGlm(m.translationMmPerS), nav::toGlm(m.rotationRadPerS), m.seconds);
        if (c.ticking()) c.tick(seconds);
        const nav::dvec3 at = c.camera().position;
        ASSERT_TRUE(std::isfinite(at.x) && std::isfinite(at.y) && std::isfinite(at.z))
            << "seed " << seed << " tick " << tick;
        const double clearance = lumen.clearance->at(at);
        ASSERT_GE(clearance, c.minClearanceMm() - 1e-6)
            << "seed " << seed << " mode " << static_cast<int>(mode) << " tick " << tick;
        travelled += glm::length(at - before);
        ++checked;
      }
      // The input did fly the camera about (the property is not met by standing still).
      EXPECT_GT(travelled, 200.0) << "seed " << seed;
    }
  }
  EXPECT_EQ(checked, 3 * 2 * 4000);
}
