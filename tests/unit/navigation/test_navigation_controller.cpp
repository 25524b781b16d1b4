// NavigationController (modules/navigation/logic), the camera the workstation's endoscopic view
// flies: seeded random command sequences (keys, buttons, autopilot ticks, keyframes, mode and
// collision switches) in every mode on a synthetic colon-like lumen (a helical tube whose radius
// swells and narrows like haustra, on an anisotropic grid), with the invariants checked after
// every command; and the autopilot, keyframes and refusals one by one.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "viren/core/Volume.h"
#include "viren/nav/NavigationController.h"

using namespace viren;
using namespace viren::nav;

namespace {

constexpr double kPi = std::numbers::pi;

/// A helix of radius 14 mm, 1.25 turns over 40 mm of height, with a lumen radius of
/// 4 + 1.2 sin(12 t) mm (2.8 .. 5.2 mm: folds every few centimetres), on 0.8 x 0.9 x 1.25 mm
/// voxels; its centre line is the path.
struct ColonLumen {
  static constexpr double kHelix = 14, kTurns = 1.25, kHeight = 40;
  std::vector<Vec3> centre;
  std::shared_ptr<const PathFrames> path;
  std::shared_ptr<const Clearance> clearance;
  std::shared_ptr<Volume> mask;

  static Vec3 at(double t) {
    const double a = 2 * kPi * kTurns * t;
    return {kHelix * std::cos(a), kHelix * std::sin(a), kHeight * t};
  }
  static double radius(double t) { return 4 + 1.2 * std::sin(12 * kPi * t); }

  ColonLumen() {
    for (int i = 0; i <= 400; ++i) centre.push_back(at(i / 400.0));
    ImageGeometry g;
    g.spacing = {0.8, 0.9, 1.25};
    g.dimensions = {50, 45, 42};
    g.origin = {-19.6, -19.8, -6.0};
    mask = std::make_shared<Volume>(g, ScalarType::UInt8);
    std::vector<Vec3> dense;
    std::vector<double> radii;
    for (int i = 0; i <= 2000; ++i) {
      dense.push_back(at(i / 2000.0));
      radii.push_back(radius(i / 2000.0));
    }
    auto* m = mask->dataAs<std::uint8_t>();
    for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
      for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
        for (std::int64_t i = 0; i < g.dimensions[0]; ++i) {
          const Vec3 p = g.indexToWorld({double(i), double(j), double(k)});
          if (std::abs(std::hypot(p[0], p[1]) - kHelix) > 6.5) continue;
          bool inside = false;
          for (std::size_t q = 0; q < dense.size() && !inside; ++q)
            inside =
                std::hypot(p[0] - dense[q][0], p[1] - dense[q][1], p[2] - dense[q][2]) <= radii[q];
          m[i + g.dimensions[0] * (j + g.dimensions[1] * k)] = inside;
        }
    path = std::make_shared<PathFrames>(centre);
    clearance = std::make_shared<MaskClearance>(*mask);
  }
};

const ColonLumen& lumen() {
  static const ColonLumen l;  // built once: the mask takes a moment
  return l;
}

bool finite(const dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// The invariants of the controller's state, with `what` (the step and its command) in each
/// failure. Returns false once one fails, so a sequence stops at its first violation.
bool checkInvariants(const NavigationController& c, const std::string& what, bool keysInsideLumen) {
  const Camera& cam = c.camera();
  const dquat& q = cam.orientation;
  EXPECT_TRUE(finite(cam.position)) << what;
  EXPECT_TRUE(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z))
      << what;
  EXPECT_NEAR(glm::length(q), 1.0, 1e-9) << what;
  const dvec3 r = cam.right(), u = cam.up(), f = cam.forward();
  EXPECT_NEAR(glm::dot(r, u), 0.0, 1e-9) << what;
  EXPECT_NEAR(glm::dot(r, f), 0.0, 1e-9) << what;
  EXPECT_NEAR(glm::dot(u, f), 0.0, 1e-9) << what;
  EXPECT_NEAR(glm::length(glm::cross(r, u) + f), 0.0, 1e-9) << what;  // right-handed
  EXPECT_GE(c.speed(), NavigationController::kMinSpeed) << what;
  EXPECT_LE(c.speed(), NavigationController::kMaxSpeed) << what;
  EXPECT_GE(c.pathPosition(), 0.0) << what;
  EXPECT_LE(c.pathPosition(), c.path()->length() + 1e-9) << what;
  EXPECT_TRUE(c.direction() == 1 || c.direction() == -1) << what;
  const bool playing = c.playingKeyframes();
  const NavigationMode m = c.mode();
  if (!playing && (m == NavigationMode::Planned || m == NavigationMode::GuidedOnPath)) {
    // On the path, at the path position it reports.
    EXPECT_LT(glm::length(cam.position - c.path()->at(c.pathPosition()).position), 1e-6) << what;
  }
  // The lumen: the modes that keep the camera inside do (a keyframe playback too, when its poses
  // were stored inside; a pose stored in free flight without collision may lie outside).
  if (c.needsClearance(m) && (!playing || keysInsideLumen)) {
    EXPECT_GE(c.clearance()->at(cam.position), c.minClearanceMm() - 1e-9) << what;
  }
  return !::testing::Test::HasFailure();
}

/// One random command of the kind a user gives through the pane's keys and buttons (and the
/// timer's ticks); its description in `what`.
void randomCommand(NavigationController& c, std::mt19937& rng, std::string& what) {
  std::uniform_real_distribution<double> unit(-1, 1), pos(0, 1);
  const int kind = std::uniform_int_distribution<int>(0, 99)(rng);
  if (kind < 22) {
    const dvec3 d(5 * unit(rng), 5 * unit(rng), 8 * unit(rng));
    what = "move";
    c.move(d);
  } else if (kind < 38) {
    what = "turn";
    c.turn(0.4 * unit(rng), 0.4 * unit(rng), 0.3 * unit(rng));
  } else if (kind < 48) {
    what = "step along path";
    c.stepAlongPath(25 * unit(rng));
  } else if (kind < 62) {
    what = "tick";
    c.tick(0.7 * pos(rng));  // up to beyond the 0.5 s cap
  } else if (kind < 66) {
    what = "toggle autopilot";
    c.toggleAutopilot();
  } else if (kind < 69) {
    what = "reverse";
    c.reverse();
  } else if (kind < 72) {
    what = "jump";
    c.jumpTo((1.2 * pos(rng) - 0.1) * c.path()->length());  // also outside, clamped
  } else if (kind < 75) {
    what = "jump to nearest";
    c.jumpToNearest(dvec3(20 * unit(rng), 20 * unit(rng), 20 + 25 * unit(rng)));
  } else if (kind < 77) {
    what = "look along path";
    c.lookAlongPath();
  } else if (kind < 80) {
    what = "speed";
    c.setSpeed(300 * unit(rng));  // also out of range, clamped
  } else if (kind < 85) {
    what = "store keyframe";
    c.storeKeyframe();
  } else if (kind < 88) {
    what = "play keyframes";
    c.playKeyframes(0.2 + pos(rng));
  } else if (kind < 90) {
    what = "clear keyframes";
    c.clearKeyframes();
  } else if (kind < 92) {
    what = "stop autopilot";
    c.stopAutopilot();
  } else if (kind < 95) {
    const auto m = static_cast<NavigationMode>(std::uniform_int_distribution<int>(0, 3)(rng));
    what = "mode " + std::to_string(static_cast<int>(m));
    c.setMode(m);
  } else {
    what = "collision";
    c.setCollision(!c.collision());
  }
}

/// Whether every stored keyframe keeps the minimum clearance.
bool keysInside(const NavigationController& c) {
  for (const Keyframe& k : c.keyframes().keys())
    if (c.clearance()->at(k.camera.position) < c.minClearanceMm()) return false;
  return true;
}

}  // namespace

TEST(NavigationController, RandomCommandsInEveryModeKeepTheInvariants) {
  const ColonLumen& l = lumen();
  ASSERT_GT(l.path->length(), 100);
  int failuresSeen = 0, modeSwitches = 0;
  for (int start = 0; start < 4; ++start) {
    for (int collisionOff = 0; collisionOff < (start == 3 ? 2 : 1); ++collisionOff) {
      NavigationController c;
      int failures = 0;
      c.setListener({nullptr, nullptr, [&](const std::string&) { ++failures; }});
      c.setPath(l.path);
      c.setClearance(l.clearance);
      const auto mode = static_cast<NavigationMode>(start);
      if (collisionOff) c.setCollision(false);
      c.setMode(mode);
      ASSERT_EQ(c.mode(), mode);
      std::mt19937 rng(1234 + 17 * start + collisionOff);
      std::string what;
      for (int step = 0; step < 3000; ++step) {
        const NavigationMode before = c.mode();
        // Mostly the mode under test: most mode switches are undone at once.
        if (c.mode() != mode && step % 7 == 0) c.setMode(mode);
        randomCommand(c, rng, what);
        modeSwitches += c.mode() != before;
        const std::string where = "start mode " + std::to_string(start) +
                                  (collisionOff ? " (no collision)" : "") + ", step " +
                                  std::to_string(step) + ": " + what;
        if (!checkInvariants(c, where, keysInside(c))) return;
      }
      failuresSeen += failures;
    }
  }
  EXPECT_GT(modeSwitches, 100);  // the sequences did switch between the modes
  // Some commands are refused (a pose that breaks the clearance): reported, never thrown.
  SUCCEED() << failuresSeen << " refusals";
}

TEST(NavigationController, AutopilotRunsAtItsSpeedStopsAtTheEndAndReversesThere) {
  const ColonLumen& l = lumen();
  NavigationController c;
  int cameraChanges = 0, stateChanges = 0;
  c.setListener({[&] { ++cameraChanges; }, [&] { ++stateChanges; }, nullptr});
  c.setPath(l.path);
  EXPECT_EQ(cameraChanges, 0);  // a new path announces itself elsewhere
  c.setSpeed(20);
  c.toggleAutopilot();
  EXPECT_TRUE(c.autopilotRunning());
  c.tick(0.25);
  EXPECT_NEAR(c.pathPosition(), 5.0, 1e-9);
  c.tick(10);  // a stalled event loop: as if 0.5 s had passed
  EXPECT_NEAR(c.pathPosition(), 15.0, 1e-9);
  EXPECT_GT(cameraChanges, 1);
  for (int i = 0; i < 100 && c.autopilotRunning(); ++i) c.tick(0.5);
  EXPECT_FALSE(c.autopilotRunning());
  EXPECT_NEAR(c.pathPosition(), l.path->length(), 1e-9);
  // Started again at the end, it turns round and flies back.
  c.toggleAutopilot();
  EXPECT_EQ(c.direction(), -1);
  c.tick(0.5);
  EXPECT_NEAR(c.pathPosition(), l.path->length() - 10, 1e-9);
  EXPECT_GT(glm::dot(c.camera().forward(), -l.path->at(c.pathPosition()).tangent), 0.999);
  c.setSpeed(1000);
  EXPECT_EQ(c.speed(), NavigationController::kMaxSpeed);
  c.setSpeed(0);
  EXPECT_EQ(c.speed(), NavigationController::kMinSpeed);
  EXPECT_GT(stateChanges, 3);
}

TEST(NavigationController, ModesNeedTheClearanceAndKeepTheCameraWhenRefused) {
  const ColonLumen& l = lumen();
  NavigationController c;
  std::vector<std::string> messages;
  c.setListener({nullptr, nullptr, [&](const std::string& m) { messages.push_back(m); }});
  c.setMode(NavigationMode::GuidedOnPath);  // no path
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("no path"), std::string::npos) << messages[0];
  c.setPath(l.path);
  c.jumpTo(30);
  const dvec3 at = c.camera().position;
  for (NavigationMode m :
       {NavigationMode::GuidedOnPath, NavigationMode::GuidedSoft, NavigationMode::Manual}) {
    c.setMode(m);
    EXPECT_EQ(c.mode(), NavigationMode::Planned);
  }
  EXPECT_EQ(messages.size(), 4u);
  EXPECT_EQ(c.camera().position, at);
  // Manual flight without collision needs no field; with it, it does.
  c.setCollision(false);
  c.setMode(NavigationMode::Manual);
  EXPECT_EQ(c.mode(), NavigationMode::Manual);
  c.setCollision(true);
  EXPECT_FALSE(c.collision());
  // Out through the wall without collision; once the field is there, collision brings the
  // camera back to the path.
  c.turn(kPi / 2, 0, 0);
  c.move({0, 0, 20});
  c.setClearance(l.clearance);
  EXPECT_LT(l.clearance->at(c.camera().position), c.minClearanceMm());
  c.setCollision(true);
  EXPECT_TRUE(c.collision());
  EXPECT_GE(l.clearance->at(c.camera().position), c.minClearanceMm());
  c.setMode(NavigationMode::GuidedSoft);
  EXPECT_EQ(c.mode(), NavigationMode::GuidedSoft);
}

TEST(NavigationController, KeyframesPlayBackAndTheModeTakesOver) {
  const ColonLumen& l = lumen();
  NavigationController c;
  c.setPath(l.path);
  c.setClearance(l.clearance);
  c.setMode(NavigationMode::GuidedOnPath);
  EXPECT_FALSE(c.playKeyframes());  // none stored
  // Poses 3 mm apart: the spline between them stays inside the lumen (one far apart may cut a
  // bend, and the playback then stops at the wall, as the guided modes keep the camera inside).
  for (double s : {10.0, 13.0, 16.0}) {
    c.jumpTo(s);
    c.storeKeyframe();
  }
  ASSERT_EQ(c.keyframes().keys().size(), 3u);
  EXPECT_TRUE(c.playKeyframes(1.0));
  EXPECT_TRUE(c.playingKeyframes());
  EXPECT_FALSE(c.autopilotRunning());
  EXPECT_LT(glm::length(c.camera().position - l.path->at(10).position), 1e-9);
  for (int i = 0; i < 10 && c.playingKeyframes(); ++i) c.tick(0.3);
  EXPECT_FALSE(c.playingKeyframes());
  EXPECT_FALSE(c.ticking());
  EXPECT_EQ(c.mode(), NavigationMode::GuidedOnPath);
  EXPECT_NEAR(c.pathPosition(), 16.0, 0.5);
  // A move interrupts a playback; the mode goes on from the pose reached.
  c.playKeyframes(1.0);
  c.tick(0.5);
  c.move({0, 0, 2});
  EXPECT_FALSE(c.playingKeyframes());
  EXPECT_LT(glm::length(c.camera().position - l.path->at(c.pathPosition()).position), 1e-6);
  c.clearKeyframes();
  EXPECT_TRUE(c.keyframes().keys().empty());
  // Another path forgets the poses, the mode and the field.
  c.setPath(l.path);
  EXPECT_EQ(c.mode(), NavigationMode::Planned);
  EXPECT_EQ(c.clearance(), nullptr);
  EXPECT_EQ(c.pathPosition(), 0.0);
}

// A session opened: the flight as it was saved (pose exactly, direction, keyframes, mode); a
// guided mode before the clearance is there gives planned navigation with the pose, and false.
TEST(NavigationController, RestorePutsTheSavedFlightBack) {
  const ColonLumen& l = lumen();
  NavigationController saved;
  saved.setPath(l.path);
  saved.setClearance(l.clearance);
  saved.setMode(NavigationMode::GuidedSoft);
  for (double s : {8.0, 12.0}) {
    saved.jumpTo(s);
    saved.storeKeyframe();
  }
  saved.jumpTo(21);
  saved.reverse();
  saved.turn(0.2, -0.1, 0);  // a view the path alone would not give
  const Camera pose = saved.camera();
  const double s = saved.pathPosition();

  NavigationController c;
  std::vector<std::string> messages;
  c.setListener({nullptr, nullptr, [&](const std::string& m) { messages.push_back(m); }});
  EXPECT_FALSE(c.restore(pose, -1, NavigationMode::GuidedSoft, saved.keyframes().keys()));
  ASSERT_EQ(messages.size(), 1u) << "no path: refused with the reason";
  c.setPath(l.path);
  // No clearance yet: planned, the pose and keyframes restored all the same.
  EXPECT_FALSE(c.restore(pose, -1, NavigationMode::GuidedSoft, saved.keyframes().keys()));
  EXPECT_EQ(c.mode(), NavigationMode::Planned);
  EXPECT_LT(glm::length(c.camera().position - pose.position), 1e-9);
  EXPECT_LT(glm::length(c.camera().forward() - pose.forward()), 1e-9);
  EXPECT_EQ(c.direction(), -1);
  EXPECT_NEAR(c.pathPosition(), s, 1e-6);
  ASSERT_EQ(c.keyframes().keys().size(), 2u);
  EXPECT_LT(glm::length(c.keyframes().keys()[1].camera.position - l.path->at(12).position), 1e-9);
  // With the clearance the guided mode is back, the pose still exact.
  c.setClearance(l.clearance);
  EXPECT_TRUE(c.restore(pose, -1, NavigationMode::GuidedSoft, saved.keyframes().keys()));
  EXPECT_EQ(c.mode(), NavigationMode::GuidedSoft);
  EXPECT_LT(glm::length(c.camera().position - pose.position), 1e-9);
  EXPECT_LT(glm::length(c.camera().up() - pose.up()), 1e-9);
  // The flight goes on from there: a step along the path in the restored (backward) direction.
  c.stepAlongPath(2);
  EXPECT_NEAR(c.pathPosition(), s - 2, 0.3);
}
