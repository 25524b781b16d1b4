// NavigationController::drive, the velocity command of an input device (issue 17), in each
// mode on a straight tube (radius 5 mm along z, 60 mm, with an analytic clearance) and on one
// with a narrowing the guided camera cannot pass: planned and guided-on-path navigation move
// speed x dt along the path in the travel direction and turn the view freely; guided soft and
// manual flight move in camera axes, kept off the wall; a running autopilot stops; a refusal is
// reported at most once a second; a long dt is clamped; NaN and non-positive times are ignored.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "viren/nav/NavigationController.h"

using namespace viren;
using namespace viren::nav;

namespace {

constexpr double kLength = 60, kRadius = 5;

/// The tube's clearance: the distance to its wall (radius(z) - distance from the axis), where
/// radius(z) dips to `narrowMm` at z = 30 when `narrowMm` > 0.
class TubeClearance : public Clearance {
 public:
  explicit TubeClearance(double narrowMm = 0) : narrow_(narrowMm) {}
  double radius(double z) const {
    if (narrow_ <= 0) return kRadius;
    const double d = (z - 30) / 2;
    return kRadius - (kRadius - narrow_) * std::exp(-d * d);
  }
  double at(const dvec3& p) const override {
    return std::max(0.0, radius(p.z) - std::hypot(p.x, p.y));
  }

 private:
  double narrow_;
};

std::shared_ptr<const PathFrames> axis() {
  std::vector<Vec3> points;
  for (int i = 0; i <= 60; ++i) points.push_back({0, 0, double(i)});
  return std::make_shared<PathFrames>(points);
}

struct Drive : ::testing::Test {
  NavigationController c;
  std::vector<std::string> failures;
  int cameraChanges = 0;
  std::shared_ptr<const TubeClearance> clearance;

  void fly(NavigationMode mode, double s, double narrowMm = 0) {
    c.setPath(axis());
    clearance = std::make_shared<TubeClearance>(narrowMm);
    c.setClearance(clearance);
    c.setListener({[this] { ++cameraChanges; },
                   {},
                   [this](const std::string& why) { failures.push_back(why); }});
    c.setMode(mode);
    ASSERT_EQ(c.mode(), mode);
    c.jumpTo(s);
    ASSERT_NEAR(c.pathPosition(), s, 1e-9);
    failures.clear();
    cameraChanges = 0;
  }
  double angle(const dvec3& a, const dvec3& b) const {
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
  }
};

}  // namespace

TEST_F(Drive, GuidedOnPathMovesSpeedTimesDtAlongThePathInTheTravelDirection) {
  fly(NavigationMode::GuidedOnPath, 10);
  c.drive({0, 0, 20}, {0, 0, 0}, 0.25);  // 20 mm/s for 0.25 s
  EXPECT_NEAR(c.pathPosition(), 15, 1e-9);
  EXPECT_NEAR(c.camera().position.z, 15, 1e-9);
  EXPECT_NEAR(std::hypot(c.camera().position.x, c.camera().position.y), 0, 1e-9);
  c.drive({0, 0, -8}, {0, 0, 0}, 0.5);  // backwards
  EXPECT_NEAR(c.pathPosition(), 11, 1e-9);
  // Reversed: forward is towards the path's start now.
  c.reverse();
  c.drive({0, 0, 10}, {0, 0, 0}, 0.1);
  EXPECT_NEAR(c.pathPosition(), 10, 1e-9);
  // A sideways or vertical push is no move on the path, and no refusal either.
  c.drive({30, -30, 0}, {0, 0, 0}, 0.1);
  EXPECT_NEAR(c.pathPosition(), 10, 1e-9);
  EXPECT_NEAR(std::hypot(c.camera().position.x, c.camera().position.y), 0, 1e-9);
  EXPECT_TRUE(failures.empty());
  EXPECT_GT(cameraChanges, 0);
}

TEST_F(Drive, PlannedAndGuidedTurnTheViewFreelyAndKeepTheTurnAlongThePath) {
  for (NavigationMode m : {NavigationMode::Planned, NavigationMode::GuidedOnPath}) {
    SCOPED_TRACE(static_cast<int>(m));
    fly(m, 20);
    const dvec3 tangent(0, 0, 1);
    EXPECT_LT(angle(c.camera().forward(), tangent), 1e-9);
    c.drive({0, 0, 0}, {0.4, 0, 0}, 0.5);  // yaw 0.2 rad to the left
    EXPECT_NEAR(angle(c.camera().forward(), tangent), 0.2, 1e-9);
    EXPECT_NEAR(c.pathPosition(), 20, 1e-9) << "a turn does not move";
    c.drive({0, 0, 0}, {0, -0.3, 0}, 0.5);  // and pitch down 0.15 rad
    EXPECT_GT(angle(c.camera().forward(), tangent), 0.2);
    const double turned = angle(c.camera().forward(), tangent);
    // Forward: along the path (the forward component), the turn carried along.
    c.drive({0, 0, 10}, {0, 0, 0}, 0.5);
    EXPECT_NEAR(c.pathPosition(), 25, 1e-9);
    EXPECT_NEAR(angle(c.camera().forward(), tangent), turned, 1e-9);
    EXPECT_TRUE(failures.empty());
  }
}

TEST_F(Drive, GuidedSoftMovesInCameraAxesAndStaysOffTheWall) {
  fly(NavigationMode::GuidedSoft, 20);
  c.drive({10, 0, 0}, {0, 0, 0}, 0.1);  // 1 mm to the right
  const dvec3 p = c.camera().position;
  EXPECT_GT(std::hypot(p.x, p.y), 0.3) << "off the path";
  EXPECT_LT(std::hypot(p.x, p.y), 1.0 + 1e-9) << "pulled back towards it";
  // Held against the wall for two seconds of 20 ms ticks: never closer than the minimum.
  for (int i = 0; i < 100; ++i) {
    c.drive({40, 0, 5}, {0, 0, 0}, 0.02);
    ASSERT_GE(clearance->at(c.camera().position), c.minClearanceMm() - 1e-9) << i;
  }
  EXPECT_GT(c.camera().position.z, 20) << "the forward part moved on";
}

TEST_F(Drive, ManualFlightHasSixDegreesOfFreedomAndStopsAtTheWall) {
  fly(NavigationMode::Manual, 20);
  ASSERT_TRUE(c.collision());
  const Camera start = c.camera();
  c.drive({0, 10, 0}, {0, 0, 0}, 0.2);  // 2 mm up (camera axes)
  EXPECT_NEAR(glm::length(c.camera().position - (start.position + 2.0 * start.up())), 0, 1e-9);
  c.drive({0, 0, 0}, {0, 0, 1}, 0.1);  // roll 0.1 rad
  EXPECT_NEAR(angle(c.camera().up(), start.up()), 0.1, 1e-9);
  EXPECT_LT(angle(c.camera().forward(), start.forward()), 1e-9);
  // Far to the right: stopped at the wall, with the minimum clearance, and told once.
  c.drive({0, 0, 0}, {0, 0, -1}, 0.1);  // roll back
  for (int i = 0; i < 50; ++i) c.drive({50, 0, 0}, {0, 0, 0}, 0.05);
  EXPECT_GE(clearance->at(c.camera().position), c.minClearanceMm() - 1e-9);
  EXPECT_LT(clearance->at(c.camera().position), c.minClearanceMm() + 0.3) << "at the wall";
  ASSERT_EQ(failures.size(), 1u) << "at most one message a second";
  EXPECT_NE(failures[0].find("wall"), std::string::npos) << failures[0];
  // After a second the device still held there is told again.
  std::this_thread::sleep_for(std::chrono::milliseconds(1050));
  c.drive({50, 0, 0}, {0, 0, 0}, 0.05);
  EXPECT_EQ(failures.size(), 2u);
  // Without collision the camera flies through the wall.
  c.setCollision(false);
  for (int i = 0; i < 10; ++i) c.drive({50, 0, 0}, {0, 0, 0}, 0.05);
  EXPECT_GT(std::hypot(c.camera().position.x, c.camera().position.y), kRadius);
}

TEST_F(Drive, TheGuidedCameraStopsBeforeANarrowingAndAtThePathsEnd) {
  fly(NavigationMode::GuidedOnPath, 20, 0.2);  // 0.2 mm of radius at z = 30: impassable
  for (int i = 0; i < 40; ++i) c.drive({0, 0, 20}, {0, 0, 0}, 0.05);
  EXPECT_LT(c.pathPosition(), 30);
  EXPECT_GT(c.pathPosition(), 25);
  EXPECT_GE(clearance->at(c.camera().position), c.minClearanceMm());
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_NE(failures[0].find("wall"), std::string::npos) << failures[0];
  // Planned navigation at the end of a clear path: the end, said once.
  failures.clear();
  fly(NavigationMode::Planned, kLength - 1);
  for (int i = 0; i < 5; ++i) c.drive({0, 0, 10}, {0, 0, 0}, 0.2);
  EXPECT_NEAR(c.pathPosition(), kLength, 1e-9);
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_NE(failures[0].find("end of the path"), std::string::npos) << failures[0];
}

TEST_F(Drive, AMovingCommandStopsTheAutopilotAndAKeyframePlayback) {
  fly(NavigationMode::Planned, 10);
  c.toggleAutopilot();
  ASSERT_TRUE(c.autopilotRunning());
  c.drive({0, 0, 0}, {0, 0, 0}, 0.1);  // nothing asked: the autopilot runs on
  EXPECT_TRUE(c.autopilotRunning());
  c.drive({0, 0, 0}, {0.2, 0, 0}, 0.1);  // a turn: the autopilot flies on under it
  EXPECT_TRUE(c.autopilotRunning());
  c.drive({5, 0, 0}, {0, 0, 0}, 0.1);  // a sideways push is no move on the path
  EXPECT_TRUE(c.autopilotRunning());
  c.drive({0, 0, 2}, {0, 0, 0}, 0.1);  // a move along the path takes over
  EXPECT_FALSE(c.autopilotRunning());
  const double stoppedAt = c.pathPosition();
  c.tick(0.5);
  EXPECT_NEAR(c.pathPosition(), stoppedAt, 1e-9) << "stopped";
  c.storeKeyframe();
  c.jumpTo(30);
  c.storeKeyframe();
  ASSERT_TRUE(c.playKeyframes(1.0));
  c.tick(0.25);
  ASSERT_TRUE(c.playingKeyframes());
  c.drive({0, 0, 4}, {0, 0, 0}, 0.5);
  EXPECT_FALSE(c.playingKeyframes());
  EXPECT_FALSE(c.ticking());
}

TEST_F(Drive, ALongTickIsClampedAndBadValuesAreIgnored) {
  fly(NavigationMode::GuidedOnPath, 10);
  c.drive({0, 0, 10}, {0, 0, 0}, 5.0);  // a stalled loop: as if 0.5 s
  EXPECT_NEAR(c.pathPosition(), 10 + 10 * NavigationController::kMaxTickSeconds, 1e-9);
  const Camera before = c.camera();
  const int changes = cameraChanges;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  c.drive({0, 0, 10}, {0, 0, 0}, nan);
  c.drive({0, 0, 10}, {0, 0, 0}, 0);
  c.drive({0, 0, 10}, {0, 0, 0}, -0.1);
  c.drive({nan, 0, 10}, {0, 0, 0}, 0.1);
  c.drive({0, 0, 10}, {0, inf, 0}, 0.1);
  c.drive({0, 0, 0}, {0, 0, 0}, 0.1);
  EXPECT_EQ(c.camera().position, before.position);
  EXPECT_EQ(c.camera().orientation, before.orientation);
  EXPECT_EQ(cameraChanges, changes) << "nothing announced";
  EXPECT_TRUE(failures.empty());
  // Without a path nothing happens either.
  NavigationController none;
  none.drive({0, 0, 10}, {1, 0, 0}, 0.1);
  EXPECT_EQ(none.camera().position, dvec3(0.0));
}
