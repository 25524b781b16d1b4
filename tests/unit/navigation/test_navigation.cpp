// Navigation logic (modules/navigation/logic): camera conversions, rotation-minimising frames
// along a helix and along paths parallel to each axis (the up vector never flips), autopilot,
// keyframes, and guided / manual navigation that never leave the lumen (property tests).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "viren/core/Error.h"
#include "viren/nav/Camera.h"
#include "viren/nav/Navigation.h"
#include "viren/nav/PathFrames.h"

using namespace viren;
using namespace viren::nav;

namespace {

constexpr double kPi = std::numbers::pi;

void expectNear(const dvec3& a, const dvec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

std::vector<std::array<double, 3>> helixPoints(double radius, double pitch, double turns, int n) {
  std::vector<std::array<double, 3>> p;
  for (int i = 0; i <= n; ++i) {
    const double t = 2 * kPi * turns * i / n;
    p.push_back({radius * std::cos(t), radius * std::sin(t), pitch * t / (2 * kPi)});
  }
  return p;
}

/// Largest angle (radians) between consecutive normals, and the smallest dot product.
struct Smoothness {
  double maxStep = 0, minDot = 1;
};
Smoothness smoothness(const PathFrames& f, double ds) {
  Smoothness s;
  PathFrame prev = f.at(0);
  for (double t = ds; t <= f.length(); t += ds) {
    const PathFrame cur = f.at(t);
    const double d = std::clamp(glm::dot(prev.normal, cur.normal), -1.0, 1.0);
    s.minDot = std::min(s.minDot, d);
    s.maxStep = std::max(s.maxStep, std::acos(d));
    EXPECT_NEAR(glm::dot(cur.normal, cur.tangent), 0.0, 1e-9);
    EXPECT_NEAR(glm::length(cur.normal), 1.0, 1e-9);
    prev = cur;
  }
  return s;
}

/// A helical tube mask (radius 4 mm on 0.8 x 0.8 x 1.2 mm voxels) and its centerline.
struct HelixTube {
  Volume mask;
  std::vector<std::array<double, 3>> centre;
  HelixTube() : mask(geometry(), ScalarType::UInt8) {
    for (int i = 0; i <= 600; ++i) {
      const double t = 2 * kPi * 1.5 * i / 600;
      centre.push_back({12 * std::cos(t), 12 * std::sin(t), 4 + 30 * t / (2 * kPi * 1.5)});
    }
    const ImageGeometry& g = mask.geometry();
    auto* m = mask.dataAs<std::uint8_t>();
    for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
      for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
        for (std::int64_t i = 0; i < g.dimensions[0]; ++i) {
          const Vec3 p = g.indexToWorld({double(i), double(j), double(k)});
          double best = 1e9;
          for (const auto& c : centre)
            best = std::min(best, std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]));
          if (best <= 4.0) m[i + g.dimensions[0] * (j + g.dimensions[1] * k)] = 1;
        }
  }
  static ImageGeometry geometry() {
    ImageGeometry g;
    g.dimensions = {44, 44, 32};
    g.spacing = {0.8, 0.8, 1.2};
    g.origin = {-17.2, -17.2, 0};
    return g;
  }
  bool inside(const dvec3& p) const {
    const ImageGeometry& g = mask.geometry();
    const Index3 n = g.worldToNearestIndex({p.x, p.y, p.z});
    return g.contains(n) &&
           mask.dataAs<std::uint8_t>()[n[0] + g.dimensions[0] * (n[1] + g.dimensions[1] * n[2])];
  }
};

}  // namespace

TEST(Camera, LookAtAxesAndRoundTrip) {
  const Camera c = Camera::lookAt({1, 2, 3}, {1, 2, 13}, {0, 1, 0});
  expectNear(c.forward(), {0, 0, 1}, 1e-12);
  expectNear(c.up(), {0, 1, 0}, 1e-12);
  expectNear(c.right(), {-1, 0, 0}, 1e-12);  // right = forward x up
  dvec3 eye, target, up;
  c.toLookAt(eye, target, up);
  const Camera d = Camera::lookAt(eye, target, up);
  EXPECT_NEAR(std::abs(glm::dot(c.orientation, d.orientation)), 1.0, 1e-12);
  EXPECT_THROW(Camera::lookAt({0, 0, 0}, {0, 0, 0}, {0, 1, 0}), Error);
  EXPECT_THROW(Camera::lookAt({0, 0, 0}, {0, 0, 5}, {0, 0, 1}), Error);
}

TEST(Camera, YawPitchRollRoundTripAndSenses) {
  const Camera ref = Camera::lookAt({0, 0, 0}, {0, 0, -1}, {0, 1, 0});  // camera axes = world
  Camera c = ref;
  c.yaw(0.3);
  EXPECT_LT(c.forward().x, 0);  // positive yaw turns left
  c = ref;
  c.pitch(0.2);
  EXPECT_GT(c.forward().y, 0);  // positive pitch looks up
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int i = 0; i < 200; ++i) {
    const YawPitchRoll in{u(rng), u(rng), u(rng)};
    Camera x = ref;
    x.orientation = Camera::fromYawPitchRoll(ref.orientation, in);
    const YawPitchRoll out = x.yawPitchRoll(ref.orientation);
    EXPECT_NEAR(out.yaw, in.yaw, 1e-9);
    EXPECT_NEAR(out.pitch, in.pitch, 1e-9);
    EXPECT_NEAR(out.roll, in.roll, 1e-9);
  }
}

TEST(PathFrames, HelixFramesAreSmoothAndTwistFree) {
  const PathFrames f(helixPoints(12, 22, 3, 900));
  const Smoothness s = smoothness(f, 0.25);
  std::printf("helix: max normal change %.4f rad per 0.25 mm, min dot %.6f\n", s.maxStep, s.minDot);
  EXPECT_GT(s.minDot, 0.999);
  // Rotation-minimising: the normal's rotation about the tangent between frames is ~0.
  const auto& fr = f.frames();
  for (std::size_t i = 1; i < fr.size(); ++i) {
    const dvec3 b0 = glm::cross(fr[i - 1].tangent, fr[i - 1].normal);
    EXPECT_LT(std::abs(glm::dot(fr[i].normal, b0)), 0.02) << i;
  }
}

TEST(PathFrames, PathsParallelToEachAxisNeverFlip) {
  const dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const dvec3& a : axes) {
    // Straight along the axis, then an L turn, a stretch parallel to another axis and back.
    const dvec3 b = std::abs(a.z) > 0.5 ? dvec3(1, 0, 0) : dvec3(0, 0, 1);
    std::vector<std::array<double, 3>> p;
    dvec3 x(5, -3, 2);
    for (int i = 0; i < 40; ++i, x += a) p.push_back(fromGlm(x));
    for (int i = 0; i < 20; ++i) {  // quarter circle of radius 10
      const double t = 0.5 * kPi * (i + 1) / 20;
      p.push_back(fromGlm(x + 10.0 * std::sin(t) * a + 10.0 * (1 - std::cos(t)) * b));
    }
    x = toGlm(p.back());
    for (int i = 1; i < 40; ++i) p.push_back(fromGlm(x + double(i) * b));
    for (int i = 1; i < 40; ++i)
      p.push_back(fromGlm(x + 39.0 * b + double(i) * a));  // parallel to a again
    const PathFrames f(p);
    // The last corner is a sharp 90 degree kink: the frame turns with the tangent over the two
    // 1 mm segments beside it (about 9 degrees per 0.2 mm), never more, never back.
    const Smoothness s = smoothness(f, 0.2);
    EXPECT_GT(s.minDot, 0.98) << "axis " << a.x << " " << a.y << " " << a.z;
    // On the straight stretches the normal does not move at all.
    const PathFrame f0 = f.at(1.0), f1 = f.at(35.0);
    EXPECT_NEAR(glm::dot(f0.normal, f1.normal), 1.0, 1e-9);
    // The camera looks along the path, up = normal; backwards it looks the other way.
    const Camera c = f.cameraAt(10.0), back = f.cameraAt(10.0, -1);
    expectNear(c.forward(), a, 1e-9);
    expectNear(back.forward(), -a, 1e-9);
    expectNear(c.up(), back.up(), 1e-9);
  }
  EXPECT_THROW(PathFrames({{0, 0, 0}, {0, 0, 0}}), Error);
}

TEST(Autopilot, RunsForwardBackwardAndStopsAtTheEnds) {
  auto f = std::make_shared<PathFrames>(helixPoints(12, 22, 1, 300));
  Autopilot ap(f);
  ap.setSpeed(20);
  ap.play();
  ap.advance(0.5);
  EXPECT_NEAR(ap.position(), 10.0, 1e-9);
  ap.reverse();
  ap.advance(0.25);
  EXPECT_NEAR(ap.position(), 5.0, 1e-9);
  ap.advance(10);  // runs into the start and stops there
  EXPECT_EQ(ap.position(), 0.0);
  EXPECT_FALSE(ap.playing());
  ap.setDirection(1);
  ap.step(3);  // a step works while paused
  EXPECT_NEAR(ap.position(), 3.0, 1e-9);
  ap.pause();
  ap.advance(1);
  EXPECT_NEAR(ap.position(), 3.0, 1e-9);
  expectNear(ap.camera().position, f->at(3).position, 1e-9);
  EXPECT_THROW(ap.setSpeed(-1), Error);
}

TEST(Keyframes, InterpolateThroughTheKeysSmoothly) {
  std::vector<Keyframe> keys;
  for (int i = 0; i < 4; ++i) {
    Camera c = Camera::lookAt({10.0 * i, 0, 0}, {10.0 * i + 1, 0, 0}, {0, 0, 1});
    c.yaw(0.4 * i);
    keys.push_back({double(i), c});
  }
  for (int i = 0; i < 4; ++i) {
    const Camera c = interpolateKeyframes(keys, i);
    expectNear(c.position, keys[i].camera.position, 1e-9);
    EXPECT_NEAR(std::abs(glm::dot(c.orientation, keys[i].camera.orientation)), 1.0, 1e-9);
  }
  // Halfway: position on the straight line of equally spaced keys, yaw halfway.
  const Camera h = interpolateKeyframes(keys, 1.5);
  expectNear(h.position, {15, 0, 0}, 1e-9);
  EXPECT_NEAR(h.yawPitchRoll(keys[0].camera.orientation).yaw, 0.6, 1e-6);
  EXPECT_THROW(interpolateKeyframes({}, 0), Error);
}

TEST(GuidedNavigation, OnPathFollowsThePathAndTurnsFreely) {
  const HelixTube tube;
  auto path = std::make_shared<PathFrames>(tube.centre);
  auto lumen = std::make_shared<MaskClearance>(tube.mask);
  GuidedNavigator nav(path, lumen);
  const double s0 = nav.pathPosition();
  nav.alongPath(20);
  EXPECT_NEAR(nav.pathPosition(), s0 + 20, 1e-9);
  expectNear(nav.camera().position, path->at(s0 + 20).position, 1e-9);
  nav.turn(0.5, 0.2);
  const dvec3 view = nav.camera().forward();
  EXPECT_LT(glm::dot(view, path->at(nav.pathPosition()).tangent), 0.95);  // looks aside
  nav.move({3, 0, 5});  // only the part along the path counts
  expectNear(nav.camera().position, path->at(nav.pathPosition()).position, 1e-9);
  nav.recentre();
  EXPECT_NEAR(glm::dot(nav.camera().forward(), path->at(nav.pathPosition()).tangent), 1.0, 1e-9);
}

// A clearance field that is wide only within `wideMm` of a point: a path whose only point that
// keeps the minimum clearance is its last one.
struct ClearanceNear : Clearance {
  dvec3 at_;
  double wideMm;
  ClearanceNear(dvec3 p, double w) : at_(p), wideMm(w) {}
  double at(const dvec3& p) const override { return glm::distance(p, at_) <= wideMm ? 5.0 : 0.1; }
};

TEST(GuidedNavigation, StartsAtTheLastPointWhenOnlyItKeepsTheClearance) {
  // 10.3 mm long: the half-millimetre search steps (0, 0.5, ... 10.0) never land on the end.
  auto path = std::make_shared<PathFrames>(std::vector<Vec3>{{0, 0, 0}, {10.3, 0, 0}});
  auto nearEnd = std::make_shared<ClearanceNear>(dvec3(10.3, 0, 0), 0.1);
  GuidedNavigator nav(path, nearEnd);
  EXPECT_NEAR(nav.pathPosition(), path->length(), 1e-9);
  // And where no point keeps it, the reason.
  auto nowhere = std::make_shared<ClearanceNear>(dvec3(50, 0, 0), 0.1);
  EXPECT_THROW(GuidedNavigator(path, nowhere), Error);
}

// Property test: no sequence of user inputs puts the camera outside the lumen, in any mode.
TEST(GuidedNavigation, NoInputSequenceLeavesTheLumen) {
  const HelixTube tube;
  auto path = std::make_shared<PathFrames>(tube.centre);
  auto lumen = std::make_shared<MaskClearance>(tube.mask);
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> step(-8, 8), angle(-0.8, 0.8);
  std::uniform_int_distribution<int> pick(0, 3);
  int inputs = 0;
  for (auto mode : {GuidedNavigator::Mode::OnPath, GuidedNavigator::Mode::Soft}) {
    GuidedNavigator::Options o;
    o.mode = mode;
    o.minClearanceMm = 1.0;
    GuidedNavigator nav(path, lumen, o);
    ManualNavigator manual(nav.camera(), lumen, 1.0, true);
    for (int i = 0; i < 3000; ++i, ++inputs) {
      const int what = pick(rng);
      if (what == 0) nav.alongPath(step(rng));
      if (what == 1) nav.move({step(rng), step(rng), step(rng)});
      if (what == 2) nav.turn(angle(rng), angle(rng), angle(rng));
      if (what == 3 && i % 50 == 0) nav.recentre();
      manual.move({step(rng), step(rng), step(rng)});
      manual.turn(angle(rng), angle(rng), angle(rng));
      ASSERT_TRUE(tube.inside(nav.camera().position)) << "guided input " << i;
      ASSERT_GE(lumen->at(nav.camera().position), 1.0 - 1e-9) << "guided input " << i;
      ASSERT_TRUE(tube.inside(manual.camera().position)) << "manual input " << i;
    }
  }
  std::printf("%d random inputs per navigator, camera always inside the lumen\n", inputs);
  // Without collision the manual camera may leave.
  ManualNavigator free(Camera::looking(toGlm(tube.centre[100]), {0, 0, 1}, {1, 0, 0}), lumen, 1.0,
                       false);
  free.move({0, 0, 50});
  EXPECT_FALSE(tube.inside(free.camera().position));
}

TEST(Clearance, CropToTheLumenGivesTheDistancesOfTheWholeGrid) {
  // The helix tube's mask placed in a grid three times as wide (with a direction matrix): the
  // clearance keeps only the lumen's box, and must equal the tight grid's everywhere.
  const HelixTube tube;
  const ImageGeometry& g = tube.mask.geometry();
  ImageGeometry big = g;
  big.dimensions = {3 * g.dimensions[0], 3 * g.dimensions[1], g.dimensions[2] + 10};
  big.origin = {g.origin[0] - g.dimensions[0] * g.spacing[0],
                g.origin[1] - g.dimensions[1] * g.spacing[1], g.origin[2] - 5 * g.spacing[2]};
  Volume wide(big, ScalarType::UInt8);
  for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
    for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
      for (std::int64_t i = 0; i < g.dimensions[0]; ++i)
        wide.dataAs<std::uint8_t>()[(i + g.dimensions[0]) +
                                    big.dimensions[0] *
                                        ((j + g.dimensions[1]) + big.dimensions[1] * (k + 5))] =
            tube.mask.dataAs<std::uint8_t>()[i + g.dimensions[0] * (j + g.dimensions[1] * k)];
  const MaskClearance tight(tube.mask), cropped(wide);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int inside = 0;
  for (int n = 0; n < 4000; ++n) {
    const dvec3 p{-20 + 40 * u(rng), -20 + 40 * u(rng), -2 + 42 * u(rng)};
    const double a = tight.at(p), b = cropped.at(p);
    inside += a > 0;
    // Equal, except that the tight grid's edge is a wall the wide grid does not have (the helix
    // touches z = 0 and the top of the tight grid).
    if (p.z > 2 && p.z < 36) {
      EXPECT_NEAR(a, b, 1e-4) << p.x << "," << p.y << "," << p.z;
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_EQ(cropped.at({100, 100, 100}), 0.0);  // far outside the box
}

TEST(GuidedNavigation, JumpToKeepsTheViewRelativeToThePath) {
  const HelixTube tube;
  auto path = std::make_shared<PathFrames>(tube.centre);
  auto lumen = std::make_shared<MaskClearance>(tube.mask);
  GuidedNavigator g(path, lumen);
  g.turn(0.4, 0.0);  // look 0.4 rad to the left of the path
  g.jumpTo(0.6 * path->length());
  EXPECT_NEAR(g.pathPosition(), 0.6 * path->length(), 1e-6);
  const Camera frame = path->cameraAt(g.pathPosition());
  EXPECT_NEAR(std::acos(std::clamp(glm::dot(g.camera().forward(), frame.forward()), -1.0, 1.0)),
              0.4, 1e-6);
  // setOrientation: the view turns, the position stays.
  const dvec3 before = g.camera().position;
  g.setOrientation(frame.orientation);
  expectNear(g.camera().forward(), frame.forward(), 1e-9);
  expectNear(g.camera().position, before, 1e-12);
  g.alongPath(2.0);
  expectNear(g.camera().forward(), path->cameraAt(g.pathPosition()).forward(), 1e-6);
}
