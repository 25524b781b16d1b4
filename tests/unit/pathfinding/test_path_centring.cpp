// Accuracy of the centred optimal path (issue 12, PathCentring.h) on small phantoms with known
// centerlines, through the whole pipeline (computeCenterline): tortuous and anisotropic, with
// ring constrictions (haustral folds), and on a coarse grid where the skeleton stops short of the
// ends. Each bound was checked to fail with centring off (CenterlineOptions::centringIterations
// 0, the path before issue 12); the numbers measured are printed.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "TubePhantom.h"
#include "viren/path/Centerline.h"
#include "viren/path/PathCentring.h"

using namespace viren;
using namespace viren::path;
using namespace viren::path::test;

namespace {

constexpr double kPi = std::numbers::pi;

struct Phantom {
  Volume mask;
  std::function<Vec3(double)> curve;
  double t0 = 0, t1 = 0, radius = 0;
  explicit Phantom(const ImageGeometry& g) : mask(g, ScalarType::UInt8) {}
};

struct Accuracy {
  double meanR = 0, maxR = 0;  // deviation from the curve, in units of the radius
  double lengthError = 0;      // path length / curve length - 1
  double covered = 0;          // fraction of the curve within r/2 of a path point
  bool inside = true;          // every path point in an object voxel
};

Accuracy measure(const char* name, const Phantom& p, const CenterlinePath& path) {
  const SampledCurve curve(p.curve, p.t0, p.t1, 4000);
  Accuracy a;
  const PathDeviation d = deviation(path.pointsMm, curve);
  a.meanR = d.meanMm / p.radius;
  a.maxR = d.maxMm / p.radius;
  a.lengthError = path.lengthMm / curve.length() - 1;
  std::size_t near = 0;
  for (const Vec3& c : curve.p) {
    double best = 1e300;
    for (const Vec3& q : path.pointsMm) best = std::min(best, dist(c, q));
    if (best <= 0.5 * p.radius) ++near;
  }
  a.covered = static_cast<double>(near) / static_cast<double>(curve.p.size());
  const ImageGeometry& g = p.mask.geometry();
  const std::uint8_t* m = p.mask.dataAs<std::uint8_t>();
  for (const Vec3& q : path.pointsMm) {
    const Index3 n = g.worldToNearestIndex(q);
    a.inside = a.inside && g.contains(n) &&
               m[n[0] + g.dimensions[0] * (n[1] + g.dimensions[1] * n[2])] != 0;
  }
  std::printf(
      "[ %s ] deviation mean %.1f %% r, max %.1f %% r, length %+.2f %%, covered %.1f %%%s\n", name,
      100 * a.meanR, 100 * a.maxR, 100 * a.lengthError, 100 * a.covered,
      a.inside ? "" : ", a point outside the lumen");
  return a;
}

CenterlinePath run(const Phantom& p, int centring = CenterlineOptions{}.centringIterations) {
  CenterlineOptions o;
  o.centringIterations = centring;
  return computeCenterline(p.mask, p.curve(p.t0), p.curve(p.t1), o).path;
}

/// A helix of 2.5 turns (radius 14 mm, pitch 24 mm) with a 4.5 mm lumen on the oblique grid of
/// 0.7 x 0.7 x 1.2 mm; the path runs between the curve's ends, inside the tube's closed caps.
Phantom helix() {
  Phantom p(obliqueGeometry({62, 62, 66}));
  const ImageGeometry g = p.mask.geometry();
  p.curve = [g](double t) {
    return gridFrameToWorld(
        g, {21.7 + 14 * std::cos(t), 21.7 + 14 * std::sin(t), 8 + 24 * t / (2 * kPi)});
  };
  p.t1 = 5 * kPi;
  p.radius = 4.5;
  stampTube(p.mask, SampledCurve(p.curve, p.t0, p.t1), p.radius);
  return p;
}

/// A tortuous tube (a sine wave in two planes) of radius 5 mm with ring constrictions to 60 % of
/// the radius every 14 mm, like the haustral folds of a colon, on a 1 mm grid.
Phantom folds() {
  ImageGeometry g;
  g.dimensions = {150, 60, 60};
  Phantom p(g);
  p.curve = [](double t) {
    return Vec3{10 + t, 30 + 12 * std::sin(2 * kPi * t / 45), 30 + 9 * std::cos(2 * kPi * t / 60)};
  };
  p.t1 = 130;
  p.radius = 5;
  stampTube(p.mask, SampledCurve(p.curve, p.t0, p.t1), [&](double t) {
    const double phase = std::fmod(t + 7, 14.0) - 7;  // a fold at t = 7, 21, 35, ...
    const bool ring = std::abs(phase) < 1.5 && t > 8 && t < p.t1 - 8;
    return p.radius * (ring ? 1 - 0.4 * 0.5 * (1 + std::cos(kPi * phase / 1.5)) : 1.0);
  });
  return p;
}

/// A curved tube of radius 7 mm on a coarse 2.8 x 2.8 x 4 mm grid (2.5 voxels in-plane, under 2
/// across the slices): the skeleton stops a few voxels short of the closed ends.
Phantom coarse() {
  ImageGeometry g;
  g.dimensions = {70, 30, 30};
  g.spacing = {2.8, 2.8, 4.0};
  Phantom p(g);
  p.curve = [](double t) {
    return Vec3{15 + t, 42 + 18 * std::sin(2 * kPi * t / 120),
                60 + 20 * std::sin(2 * kPi * t / 90)};
  };
  p.t1 = 160;
  p.radius = 7;
  stampTube(p.mask, SampledCurve(p.curve, p.t0, p.t1), p.radius);
  return p;
}

void expectAccurate(const Accuracy& a, double meanBound) {
  EXPECT_LE(a.meanR, meanBound);
  EXPECT_LE(a.maxR, 0.3);
  EXPECT_LE(std::abs(a.lengthError), 0.03);
  EXPECT_GE(a.covered, 0.999);
  EXPECT_TRUE(a.inside);
}

}  // namespace

TEST(PathCentring, HelixOnAnObliqueAnisotropicGridIsCentredWithItsLength) {
  const Phantom p = helix();
  measure("helix, centring off", p, run(p, 0));
  expectAccurate(measure("helix", p, run(p)), 0.05);
}

TEST(PathCentring, TortuousTubeWithFoldsIsCentredWithItsLength) {
  const Phantom p = folds();
  measure("folds, centring off", p, run(p, 0));
  expectAccurate(measure("folds", p, run(p)), 0.05);
}

TEST(PathCentring, RouteOnACoarseGridReachesBothEnds) {
  const Phantom p = coarse();
  measure("coarse, centring off", p, run(p, 0));
  const CenterlinePath path = run(p);
  // 7 % of r is 0.18 of a 2.8 mm voxel.
  expectAccurate(measure("coarse", p, path), 0.07);
  EXPECT_LT(dist(path.pointsMm.front(), p.curve(p.t0)), 1e-6);
  EXPECT_LT(dist(path.pointsMm.back(), p.curve(p.t1)), 1e-6);
}

TEST(PathCentring, RouteIsExtendedOnlyBeyondItsEndsInsideTheObject) {
  ImageGeometry g;
  g.dimensions = {40, 20, 20};
  Volume mask(g, ScalarType::UInt8);
  stampTube(mask, segment({5, 10, 10}, {34, 10, 10}), 4);
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  const std::vector<Vec3> route{{10, 10, 10}, {20, 10, 10}, {28, 10, 10}};
  std::vector<Vec3> r = route;
  // Beyond the back end on the axis: extended; a point beside the end (90 degrees off the route's
  // direction) or outside the object is not a continuation.
  EXPECT_TRUE(extendRouteToPoint(r, {33, 10, 10}, false, m, g));
  EXPECT_EQ(r.back(), (Vec3{33, 10, 10}));
  r = route;
  EXPECT_FALSE(extendRouteToPoint(r, {28, 13, 10}, false, m, g));
  EXPECT_FALSE(extendRouteToPoint(r, {39, 10, 10}, false, m, g));
  EXPECT_TRUE(extendRouteToPoint(r, {6, 11, 10}, true, m, g));
  EXPECT_EQ(r.front(), (Vec3{6, 11, 10}));
  EXPECT_EQ(r.size(), 4u);
  // Within half a voxel of the end: the point replaces the end.
  EXPECT_TRUE(extendRouteToPoint(r, {28.3, 10, 10}, false, m, g));
  EXPECT_EQ(r.back(), (Vec3{28.3, 10, 10}));
  EXPECT_EQ(r.size(), 4u);
}
