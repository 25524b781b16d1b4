// Tests of the optimal path (modules/pathfinding/logic/Centerline.h): mask preparation, snapping,
// the route on the skeleton graph, smoothing and resampling, the distance-transform method, the
// whole pipeline and PATH.json. Phantoms are tubes along analytic curves on an oblique grid with
// spacing 0.7 x 0.7 x 1.2 mm; the measured centredness and lengths are printed and recorded.

#include <gtest/gtest.h>

#include <QByteArray>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "TubePhantom.h"
#include "viren/core/Error.h"
#include "viren/path/Centerline.h"
#include "viren/path/ReferenceThinning.h"
#include "viren/path/Topology.h"

using namespace viren;
using namespace viren::path;
using namespace viren::path::test;

namespace {

constexpr double kPi = std::numbers::pi;

/// A phantom: prepared 0/1 mask, its lumen radius, the reference-thinning skeleton and the
/// analytic centerline with the start and end parameters of the path.
struct Case {
  Volume mask;
  std::vector<float> radius;
  std::vector<std::uint8_t> skeleton;
  std::function<Vec3(double)> curve;
  double tStart = 0, tEnd = 0, tubeRadius = 0;
  explicit Case(const ImageGeometry& g) : mask(g, ScalarType::UInt8) {}
  const ImageGeometry& g() const { return mask.geometry(); }
  const std::uint8_t* m() const { return mask.dataAs<std::uint8_t>(); }
  Vec3 w(double x, double y, double z) const { return gridFrameToWorld(g(), {x, y, z}); }
  Vec3 start() const { return curve(tStart); }
  Vec3 end() const { return curve(tEnd); }
  void finish() {
    radius = lumenRadiusMm(m(), g());
    skeleton.assign(m(), m() + g().voxelCount());
    referenceThinning(skeleton, {g().dimensions[0], g().dimensions[1], g().dimensions[2]});
  }
  /// Pruning for the reference thinning's spurs (see test_skeleton_graph.cpp, kReferencePrune).
  static CenterlineOptions options(double stepMm = 1.0) {
    CenterlineOptions o;
    o.prune = {3.0, 10.0, {}};
    o.stepMm = stepMm;
    return o;
  }
  CenterlineResult thinningPath(const CenterlineOptions& o = options()) const {
    return centerlineFromSkeleton(m(), radius.data(), skeleton.data(), g(), start(), end(), o);
  }
  CenterlinePath distancePath(double step = 1.0) const {
    return distanceTransformPath(m(), radius.data(), g(), start(), end(), {}, step);
  }
};

/// Helix of radius 12 mm and pitch 22 mm, two turns, tube radius 4 mm.
Case helix() {
  Case c(obliqueGeometry({55, 55, 46}));
  c.curve = [g = c.g()](double t) {
    return gridFrameToWorld(g, {19.25 + 12 * std::cos(t), 19.25 + 12 * std::sin(t), 5 + 3.5 * t});
  };
  c.tStart = 0.5;
  c.tEnd = 4 * kPi - 0.5;
  c.tubeRadius = 4.0;
  stampTube(c.mask, SampledCurve(c.curve, 0, 4 * kPi), c.tubeRadius);
  c.finish();
  return c;
}

/// Sinusoidal tube with folds: the centerline swings 6 mm either side over a 30 mm period and the
/// radius varies 3.5 +- 0.7 mm with a 10 mm period.
Case foldedTube() {
  Case c(obliqueGeometry({104, 42, 24}));
  c.curve = [g = c.g()](double t) {
    return gridFrameToWorld(g, {5 + t, 14.5 + 6 * std::sin(2 * kPi * t / 30), 14});
  };
  c.tStart = 2;
  c.tEnd = 60;
  c.tubeRadius = 3.5;
  stampTube(c.mask, SampledCurve(c.curve, 0, 62),
            [](double t) { return 3.5 + 0.7 * std::sin(2 * kPi * t / 10); });
  c.finish();
  return c;
}

/// Y bifurcation: stem radius 3.5 mm, arms 3 mm; the analytic curve runs up the stem and into
/// the left arm.
Case yBifurcation() {
  Case c(obliqueGeometry({64, 40, 40}));
  const Vec3 base = c.w(22, 14, 5), fork = c.w(22, 14, 22), left = c.w(9, 14, 41),
             right = c.w(35, 14, 41);
  stampTube(c.mask, segment(base, fork), 3.5);
  stampTube(c.mask, segment(fork, left), 3.0);
  stampTube(c.mask, segment(fork, right), 3.0);
  c.finish();
  c.curve = [=](double t) {
    const double stem = dist(base, fork), arm = dist(fork, left);
    const Vec3& a = t <= stem ? base : fork;
    const Vec3& b = t <= stem ? fork : left;
    const double u = t <= stem ? t / stem : std::min(1.0, (t - stem) / arm);
    return Vec3{a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])};
  };
  c.tStart = 3;
  c.tEnd = dist(base, fork) + dist(fork, left) - 3;
  c.tubeRadius = 3.0;
  return c;
}

struct Measured {
  PathDeviation dev;
  double analyticMm = 0;
};

Measured measure(const char* name, const Case& c, const CenterlinePath& p) {
  const SampledCurve analytic(c.curve, c.tStart - 1.0, c.tEnd + 1.0);
  Measured m;
  m.dev = deviation(p.pointsMm, analytic);
  m.analyticMm = SampledCurve(c.curve, c.tStart, c.tEnd).length();
  std::printf(
      "[ %s ] %zu points, length %.2f mm (analytic %.2f, %+.2f %%), deviation mean %.3f mm "
      "(%.3f r) max %.3f mm (%.3f r)\n",
      name, p.pointsMm.size(), p.lengthMm, m.analyticMm,
      100 * (p.lengthMm - m.analyticMm) / m.analyticMm, m.dev.meanMm, m.dev.meanMm / c.tubeRadius,
      m.dev.maxMm, m.dev.maxMm / c.tubeRadius);
  ::testing::Test::RecordProperty(std::string(name) + "_length_mm", std::to_string(p.lengthMm));
  ::testing::Test::RecordProperty(std::string(name) + "_analytic_mm", std::to_string(m.analyticMm));
  ::testing::Test::RecordProperty(std::string(name) + "_mean_dev_mm", std::to_string(m.dev.meanMm));
  ::testing::Test::RecordProperty(std::string(name) + "_max_dev_mm", std::to_string(m.dev.maxMm));
  return m;
}

void expectUniformStep(const CenterlinePath& p, double step) {
  ASSERT_GE(p.pointsMm.size(), 3u);
  double len = 0;
  for (std::size_t i = 1; i < p.pointsMm.size(); ++i) {
    const double s = dist(p.pointsMm[i - 1], p.pointsMm[i]);
    len += s;
    if (i + 1 < p.pointsMm.size())
      EXPECT_NEAR(s, step, 0.01 * step) << "segment " << i;
    else
      EXPECT_LE(s, step * 1.01 + 1e-9);
  }
  EXPECT_NEAR(len, p.lengthMm, 1e-6);
  EXPECT_EQ(p.radiusMm.size(), p.pointsMm.size());
}

void expectCentred(const Case& c, const Measured& m) {
  EXPECT_LT(m.dev.meanMm, 0.25 * c.tubeRadius);
  EXPECT_LT(m.dev.maxMm, 0.6 * c.tubeRadius);
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Canceled&) {
    return "canceled";
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

}  // namespace

// ----- Method thinning (skeleton of the reference thinning) --------------------------------

TEST(Centerline, HelixPathIsCentredAndHasTheAnalyticLength) {
  const Case c = helix();
  const auto t0 = std::chrono::steady_clock::now();
  const CenterlineResult r = c.thinningPath();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Measured m = measure("helix_thinning", c, r.path);
  std::printf("  graph/prune/path: %.4f s; skeleton %lld voxels, %d ends, %d junctions\n", s,
              static_cast<long long>(r.skeleton.voxelCount()), r.skeleton.endPointCount(),
              r.skeleton.junctionCount());
  expectCentred(c, m);
  EXPECT_NEAR(r.path.lengthMm, m.analyticMm, 0.05 * m.analyticMm);
  expectUniformStep(r.path, 1.0);
  EXPECT_LT(dist(r.path.pointsMm.front(), c.start()), 2.0);
  EXPECT_LT(dist(r.path.pointsMm.back(), c.end()), 2.0);
  double meanRadius = 0;
  for (double x : r.path.radiusMm) meanRadius += x / static_cast<double>(r.path.radiusMm.size());
  std::printf("  mean radius along the path %.2f mm (tube 4 mm)\n", meanRadius);
  EXPECT_NEAR(meanRadius, 4.0, 0.7);
  ASSERT_EQ(r.seconds.size(), 3u);
  EXPECT_EQ(r.seconds[0].first, "graph");
  EXPECT_EQ(r.seconds[1].first, "prune");
  EXPECT_EQ(r.seconds[2].first, "path");
  // The pruned, loop-free skeleton of a helix is one branch.
  EXPECT_EQ(r.skeleton.endPointCount(), 2);
  EXPECT_EQ(r.skeleton.junctionCount(), 0);
  // A finer step gives the same curve.
  const CenterlineResult rf = c.thinningPath(Case::options(0.4));
  expectUniformStep(rf.path, 0.4);
  EXPECT_NEAR(rf.path.lengthMm, r.path.lengthMm, 0.01 * r.path.lengthMm);
  // Reversed start and end: the same length.
  const CenterlineResult rr = centerlineFromSkeleton(c.m(), c.radius.data(), c.skeleton.data(),
                                                     c.g(), c.end(), c.start(), Case::options());
  EXPECT_NEAR(rr.path.lengthMm, r.path.lengthMm, 0.01 * r.path.lengthMm);
  EXPECT_LT(dist(rr.path.pointsMm.front(), r.path.pointsMm.back()), 1e-6);
}

TEST(Centerline, FoldedSinusoidalTubePathStaysCentred) {
  const Case c = foldedTube();
  const CenterlineResult r = c.thinningPath();
  const Measured m = measure("folded_thinning", c, r.path);
  expectCentred(c, m);
  EXPECT_NEAR(r.path.lengthMm, m.analyticMm, 0.05 * m.analyticMm);
  expectUniformStep(r.path, 1.0);
  // Every point is inside the object and at least a quarter of the local radius from the wall.
  for (std::size_t i = 0; i < r.path.pointsMm.size(); ++i) {
    const Index3 n = c.g().worldToNearestIndex(r.path.pointsMm[i]);
    ASSERT_TRUE(c.g().contains(n));
    EXPECT_EQ(c.m()[n[0] + c.g().dimensions[0] * (n[1] + c.g().dimensions[1] * n[2])], 1);
    EXPECT_GT(r.path.radiusMm[i], 1.5);
  }
}

TEST(Centerline, PathThroughAYBifurcationFollowsTheArms) {
  // Start on the stem 3 mm above its end, stop on the left arm 3 mm before its end.
  const Case c = yBifurcation();
  const CenterlineResult r = c.thinningPath();
  const Measured m = measure("y_thinning", c, r.path);
  EXPECT_EQ(r.skeleton.junctionCount(), 1);
  EXPECT_EQ(r.skeleton.endPointCount(), 3);
  // The medial axis rounds the fork: allow a little more than on smooth tubes there.
  EXPECT_LT(m.dev.meanMm, 0.25 * c.tubeRadius);
  EXPECT_LT(m.dev.maxMm, 0.8 * c.tubeRadius);
  EXPECT_NEAR(r.path.lengthMm, m.analyticMm, 0.06 * m.analyticMm);
  // Never into the right arm (its tip is the grid point (35, 14, 41)).
  const Vec3 right = c.w(35, 14, 41);
  for (const Vec3& p : r.path.pointsMm) EXPECT_GT(dist(p, right), 15.0);
}

// The whole pipeline as `viren-cli centerline` runs it (viren thinning, default pruning) on the
// anisotropic oblique phantoms: centred, the analytic length, and no spurious end point left.
TEST(Centerline, DefaultPipelineOnThePhantomsIsCentredWithoutSpuriousEnds) {
  struct Item {
    const char* name;
    Case c;
    int ends;  // true end points of the organ
  };
  Item items[] = {{"pipeline_helix", helix(), 2},
                  {"pipeline_folded", foldedTube(), 2},
                  {"pipeline_y", yBifurcation(), 3}};
  for (Item& it : items) {
    const CenterlineResult r = computeCenterline(it.c.mask, it.c.start(), it.c.end());
    const Measured m = measure(it.name, it.c, r.path);
    std::printf("  %s: %d end points, %d junctions after pruning (%d expected ends)\n", it.name,
                r.skeleton.endPointCount(), r.skeleton.junctionCount(), it.ends);
    EXPECT_EQ(r.skeleton.endPointCount(), it.ends) << it.name;
    EXPECT_LT(m.dev.meanMm, 0.25 * it.c.tubeRadius) << it.name;
    EXPECT_LT(m.dev.maxMm, 0.8 * it.c.tubeRadius) << it.name;
    EXPECT_NEAR(r.path.lengthMm, m.analyticMm, 0.05 * m.analyticMm) << it.name;
    expectUniformStep(r.path, 1.0);
  }
}

// A tube leaving the scanned volume at both ends (cut by the grid's faces, anisotropic voxels):
// the skeleton reaches each face on the axis, without the fork a flat cut face leaves, and the
// radius there is the tube's.
TEST(Centerline, TubeCutByTheVolumeReachesBothFacesOnTheAxis) {
  ImageGeometry g;
  g.dimensions = {40, 40, 36};
  g.spacing = {0.8, 0.8, 1.5};
  g.origin = {-16, -16, 0};
  Volume mask(g, ScalarType::UInt8);
  const double r = 6.0;
  auto axis = [](double z) { return Vec3{2.0 * std::sin(z / 20.0), 0.0, z}; };
  for (std::int64_t k = 0; k < 36; ++k)
    for (std::int64_t j = 0; j < 40; ++j)
      for (std::int64_t i = 0; i < 40; ++i) {
        const Vec3 p = g.indexToWorld({double(i), double(j), double(k)});
        const Vec3 c = axis(p[2]);
        if (std::hypot(p[0] - c[0], p[1] - c[1]) <= r)
          mask.dataAs<std::uint8_t>()[i + 40 * (j + 40 * k)] = 1;
      }
  const double zTop = 35 * 1.5;
  const CenterlineResult res = computeCenterline(mask, axis(0), axis(zTop));
  std::printf(
      "cut tube: %d ends, %d junctions, path %.1f mm, ends at z %.2f and %.2f, off axis "
      "%.2f and %.2f mm, radius %.2f and %.2f mm\n",
      res.skeleton.endPointCount(), res.skeleton.junctionCount(), res.path.lengthMm,
      res.path.pointsMm.front()[2], res.path.pointsMm.back()[2],
      std::hypot(res.path.pointsMm.front()[0] - axis(res.path.pointsMm.front()[2])[0],
                 res.path.pointsMm.front()[1]),
      std::hypot(res.path.pointsMm.back()[0] - axis(res.path.pointsMm.back()[2])[0],
                 res.path.pointsMm.back()[1]),
      res.path.radiusMm.front(), res.path.radiusMm.back());
  EXPECT_EQ(res.skeleton.endPointCount(), 2);
  EXPECT_EQ(res.skeleton.junctionCount(), 0);
  for (const Vec3& p : {res.path.pointsMm.front(), res.path.pointsMm.back()}) {
    const Vec3 c = axis(p[2]);
    EXPECT_LT(std::hypot(p[0] - c[0], p[1] - c[1]), 1.0);  // on the axis
  }
  EXPECT_LT(res.path.pointsMm.front()[2], 1.6);        // at the bottom face
  EXPECT_GT(res.path.pointsMm.back()[2], zTop - 1.6);  // at the top face
  EXPECT_GT(res.path.radiusMm.front(), 0.8 * r);       // the face is not a wall
  EXPECT_GT(res.path.radiusMm.back(), 0.8 * r);
}

// A hollow ball whose shell has a small hole: handle closing seals the hole, and the cavity it
// makes is filled too, so the object is solid and its skeleton is not a closed surface.
TEST(Centerline, ClosingThatSealsAHoleIsFollowedByCavityFilling) {
  ImageGeometry g;
  g.dimensions = {30, 30, 30};
  Volume mask(g, ScalarType::UInt8);
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 30; ++i) {
        const double d = std::hypot(i - 14.5, j - 14.5, k - 14.5);
        const bool hole = std::hypot(i - 14.5, j - 14.5) < 1.6 && k > 14;
        if (d <= 12 && d >= 8 && !hole) mask.dataAs<std::uint8_t>()[i + 30 * (j + 30 * k)] = 1;
      }
  CenterlineOptions o;
  o.preparation.closeHandlesMm = 3.0;
  const Volume prepared = prepareCenterlineMask(mask, o.preparation);
  const auto t = analyseTopology(prepared.dataAs<std::uint8_t>(), {30, 30, 30});
  EXPECT_EQ(t.cavities, 0);
  EXPECT_EQ(t.components, 1);
  const SkeletonGraph sk = computeSkeleton(mask, o);
  std::printf("sealed shell: skeleton %lld voxels, %d ends\n",
              static_cast<long long>(sk.voxelCount()), sk.endPointCount());
  EXPECT_LT(sk.voxelCount(), 60);  // a point or short curve, not the 500-voxel closed surface
}

TEST(Centerline, PointsOutsideTheObjectAreRejectedWithTheirPosition) {
  const Case c = foldedTube();
  const Vec3 outside = c.w(40, 36, 14);  // 15 mm beside the tube
  const std::string e1 = errorOf([&] {
    centerlineFromSkeleton(c.m(), c.radius.data(), c.skeleton.data(), c.g(), outside, c.end());
  });
  std::printf("start outside: %s\n", e1.c_str());
  EXPECT_TRUE(contains(e1, "start point")) << e1;
  EXPECT_TRUE(contains(e1, "outside the object")) << e1;
  char xyz[64];
  std::snprintf(xyz, sizeof xyz, "(%.1f, %.1f, %.1f) mm", outside[0], outside[1], outside[2]);
  EXPECT_TRUE(contains(e1, xyz)) << e1;
  const std::string e2 =
      errorOf([&] { distanceTransformPath(c.m(), c.radius.data(), c.g(), c.start(), outside); });
  EXPECT_TRUE(contains(e2, "end point")) << e2;
  // Just beside the wall (less than a voxel diagonal) snaps to the object.
  const Vec3 wall = c.w(5 + 30, 14.5 + 6 * std::sin(2 * kPi), 14 + 3.5 + 0.2);
  EXPECT_NO_THROW(snapToObject(c.m(), c.g(), wall, "start point"));
  // Far outside the grid.
  EXPECT_TRUE(contains(errorOf([&] {
                         snapToObject(c.m(), c.g(), {1e4, 0, 0}, "end point");
                       }),
                       "end point (10000.0, 0.0, 0.0) mm is outside the object"));
}

TEST(Centerline, DisconnectedTubesAreRejected) {
  Case c(obliqueGeometry({60, 40, 24}));
  const Vec3 a0 = c.w(5, 10, 14), a1 = c.w(37, 10, 14), b0 = c.w(5, 28, 14), b1 = c.w(37, 28, 14);
  stampTube(c.mask, segment(a0, a1), 3.5);
  stampTube(c.mask, segment(b0, b1), 3.5);
  c.finish();
  const Vec3 s = c.w(10, 10, 14), e = c.w(30, 28, 14);
  const std::string e1 = errorOf(
      [&] { centerlineFromSkeleton(c.m(), c.radius.data(), c.skeleton.data(), c.g(), s, e); });
  std::printf("disconnected (thinning): %s\n", e1.c_str());
  EXPECT_TRUE(contains(e1, "not connected")) << e1;
  EXPECT_TRUE(contains(e1, "end point")) << e1;
  const std::string e2 =
      errorOf([&] { distanceTransformPath(c.m(), c.radius.data(), c.g(), s, e); });
  std::printf("disconnected (distance): %s\n", e2.c_str());
  EXPECT_TRUE(contains(e2, "not connected")) << e2;
  // Within one tube both work.
  EXPECT_NO_THROW(
      centerlineFromSkeleton(c.m(), c.radius.data(), c.skeleton.data(), c.g(), s, c.w(30, 10, 14)));
}

TEST(Centerline, StartAndTargetOnTheSamePointAreRejected) {
  // Issue 10: the same point (or two points snapping to one skeleton voxel) gave a one-point
  // path with success, which render, flythrough and the workstation then refuse.
  const Case c = foldedTube();
  const Vec3 p = c.curve(30);
  const Vec3 near = c.w(5 + 30 + 0.3, 14.5 + 6 * std::sin(2 * kPi), 14 + 0.2);  // same voxel
  for (const Vec3& target : {p, near}) {
    const std::string e1 = errorOf([&] {
      centerlineFromSkeleton(c.m(), c.radius.data(), c.skeleton.data(), c.g(), p, target);
    });
    std::printf("same point (thinning): %s\n", e1.c_str());
    EXPECT_TRUE(contains(e1,
                         "start and target are the same point (after snapping to the "
                         "centerline"))
        << e1;
    EXPECT_TRUE(contains(e1, "no path to compute")) << e1;
    const std::string e2 =
        errorOf([&] { distanceTransformPath(c.m(), c.radius.data(), c.g(), p, p); });
    EXPECT_TRUE(contains(e2, "start and target are the same point")) << e2;
  }
  // The whole pipeline (what viren-cli centerline and the Centerline pane call), both methods.
  CenterlineOptions o;
  EXPECT_TRUE(contains(errorOf([&] { computeCenterline(c.mask, p, p, o); }),
                       "start and target are the same point"));
  o.method = CenterlineMethod::Distance;
  EXPECT_TRUE(contains(errorOf([&] { computeCenterline(c.mask, p, p, o); }),
                       "start and target are the same point"));
  // A short but real path still works: two points at least.
  const CenterlineResult r =
      centerlineFromSkeleton(c.m(), c.radius.data(), c.skeleton.data(), c.g(), p, c.curve(36));
  EXPECT_GE(r.path.pointsMm.size(), 2u);
}

// ----- Method distance ----------------------------------------------------------------------

TEST(Centerline, DistanceMethodOnTheHelixIsCentredWithASimilarLength) {
  const Case c = helix();
  const auto t0 = std::chrono::steady_clock::now();
  const CenterlinePath d = c.distancePath();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Measured m = measure("helix_distance", c, d);
  std::printf("  distance path: %.4f s\n", s);
  expectCentred(c, m);
  EXPECT_NEAR(d.lengthMm, m.analyticMm, 0.05 * m.analyticMm);
  expectUniformStep(d, 1.0);
  const CenterlineResult t = c.thinningPath();
  std::printf("  thinning %.2f mm vs distance %.2f mm (%+.2f %%)\n", t.path.lengthMm, d.lengthMm,
              100 * (d.lengthMm - t.path.lengthMm) / t.path.lengthMm);
  EXPECT_NEAR(d.lengthMm, t.path.lengthMm, 0.05 * t.path.lengthMm);
  const Case f = foldedTube();
  const Measured mf = measure("folded_distance", f, f.distancePath());
  expectCentred(f, mf);
}

TEST(Centerline, PipelineCanBeCanceled) {
  const Case c = foldedTube();
  Progress p;
  p.cancel();
  Volume m = c.mask.clone();
  CenterlineOptions o;
  o.method = CenterlineMethod::Distance;
  EXPECT_EQ(errorOf([&] { computeCenterline(m, c.start(), c.end(), o, p.range()); }), "canceled");
}

// ----- Preparation, whole pipeline, JSON -----------------------------------------------------

TEST(Centerline, PreparationAcceptsAnyScalarTypeAndFillsCavities) {
  ImageGeometry g = obliqueGeometry({20, 20, 16});
  Volume v(g, ScalarType::Int16);
  auto* p = v.dataAs<std::int16_t>();
  const Vec3 centre = gridFrameToWorld(g, {7, 7, 9.6});
  for (std::int64_t k = 0; k < 16; ++k)
    for (std::int64_t j = 0; j < 20; ++j)
      for (std::int64_t i = 0; i < 20; ++i) {
        const double r = dist(g.indexToWorld({double(i), double(j), double(k)}), centre);
        p[i + 20 * (j + 20 * k)] = r <= 6 && r > 2.5 ? -1000 : 0;  // hollow ball
      }
  const Volume filled = prepareCenterlineMask(v);
  EXPECT_EQ(filled.scalarType(), ScalarType::UInt8);
  EXPECT_TRUE(filled.geometry() == g);
  const Index3 n = g.worldToNearestIndex(centre);
  EXPECT_EQ(filled.dataAs<std::uint8_t>()[n[0] + 20 * (n[1] + 20 * n[2])], 1);
  MaskPreparation keep;
  keep.fillCavities = false;
  const Volume open = prepareCenterlineMask(v, keep);
  EXPECT_EQ(open.dataAs<std::uint8_t>()[n[0] + 20 * (n[1] + 20 * n[2])], 0);
  // NaN is background; an all-zero mask is an error.
  Volume f(g, ScalarType::Float32);
  f.dataAs<float>()[5] = std::nanf("");
  EXPECT_TRUE(contains(errorOf([&] { prepareCenterlineMask(f); }), "no object voxels"));
  EXPECT_TRUE(contains(errorOf([&] { prepareCenterlineMask(Volume()); }), "empty"));
}

TEST(Centerline, PipelineOnAnInt16HelixMaskWithBothMethods) {
  const Case c = helix();
  Volume mask(c.g(), ScalarType::Int16);
  for (std::int64_t v = 0; v < c.g().voxelCount(); ++v)
    mask.dataAs<std::int16_t>()[v] = c.m()[v] ? 1000 : 0;

  CenterlineOptions o;
  const CenterlineResult r = computeCenterline(mask, c.start(), c.end(), o);
  const Measured m = measure("helix_pipeline_thinning", c, r.path);
  expectCentred(c, m);
  EXPECT_NEAR(r.path.lengthMm, m.analyticMm, 0.05 * m.analyticMm);
  const char* names[] = {"prepare", "distance_map", "thinning", "graph", "prune", "path"};
  ASSERT_EQ(r.seconds.size(), 6u);
  std::printf("  seconds:");
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(r.seconds[i].first, names[i]);
    EXPECT_GE(r.seconds[i].second, 0.0);
    std::printf(" %s %.4f", r.seconds[i].first.c_str(), r.seconds[i].second);
  }
  std::printf(
      "\n  parallel thinning: %d iterations, %lld skeleton voxels; graph %d ends %d "
      "junctions\n",
      r.thinningStats.iterations, static_cast<long long>(r.thinningStats.skeletonVoxels),
      r.skeleton.endPointCount(), r.skeleton.junctionCount());
  EXPECT_EQ(r.method, CenterlineMethod::Thinning);
  EXPECT_EQ(r.variant, ThinningVariant::Viren);
  EXPECT_GT(r.thinningStats.skeletonVoxels, 0);

  o.method = CenterlineMethod::Distance;
  const CenterlineResult d = computeCenterline(mask, c.start(), c.end(), o);
  const Measured md = measure("helix_pipeline_distance", c, d.path);
  expectCentred(c, md);
  ASSERT_EQ(d.seconds.size(), 4u);
  EXPECT_EQ(d.seconds[0].first, "prepare");
  EXPECT_EQ(d.seconds[1].first, "distance_map");
  EXPECT_EQ(d.seconds[2].first, "thinning");  // 0: the method does not thin
  EXPECT_EQ(d.seconds[2].second, 0.0);
  EXPECT_EQ(d.seconds[3].first, "path");
  EXPECT_EQ(d.skeleton.voxelCount(), 0);
  EXPECT_NEAR(d.path.lengthMm, r.path.lengthMm, 0.05 * r.path.lengthMm);

  // The skeleton alone.
  ParallelThinningStats st;
  const SkeletonGraph sk = computeSkeleton(mask, {}, nullProgress().range(), &st);
  EXPECT_EQ(sk.voxelCount(), r.skeleton.voxelCount());
  EXPECT_EQ(st.skeletonVoxels, r.thinningStats.skeletonVoxels);

  // Start outside: the error comes before the thinning.
  EXPECT_TRUE(
      contains(errorOf([&] { computeCenterline(mask, c.w(1, 1, 1), c.end()); }), "start point"));
}

TEST(Centerline, JsonFollowsTheContract) {
  const Case c = foldedTube();
  CenterlineResult r = c.thinningPath();
  r.seconds.insert(r.seconds.begin(), std::make_pair(std::string("thinning"), 0.25));
  const std::string json = centerlineToJson(r);
  QJsonParseError err;
  const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(json), &err);
  ASSERT_EQ(err.error, QJsonParseError::NoError) << err.errorString().toStdString();
  const QJsonObject o = doc.object();
  const QJsonArray pts = o["points_mm"].toArray();
  ASSERT_EQ(pts.size(), static_cast<int>(r.path.pointsMm.size()));
  EXPECT_NEAR(pts[3].toArray()[1].toDouble(), r.path.pointsMm[3][1], 1e-4);
  EXPECT_EQ(o["radius_mm"].toArray().size(), pts.size());
  EXPECT_NEAR(o["length_mm"].toDouble(), r.path.lengthMm, 1e-4);
  EXPECT_EQ(o["method"].toString().toStdString(), "thinning");
  EXPECT_EQ(o["variant"].toString().toStdString(), "viren");
  const QJsonObject sk = o["skeleton"].toObject();
  EXPECT_EQ(sk["voxels"].toInt(), r.skeleton.voxelCount());
  EXPECT_EQ(sk["end_points"].toInt(), r.skeleton.endPointCount());
  EXPECT_EQ(sk["junctions"].toInt(), r.skeleton.junctionCount());
  int live = 0;
  for (const auto& b : r.skeleton.branches) live += !b.removed;
  ASSERT_EQ(sk["branches"].toArray().size(), live);
  const QJsonObject b0 = sk["branches"].toArray()[0].toObject();
  EXPECT_GT(b0["points_mm"].toArray().size(), 2);
  EXPECT_GT(b0["length_mm"].toDouble(), 0.0);
  const QJsonObject sec = o["seconds"].toObject();
  EXPECT_DOUBLE_EQ(sec["thinning"].toDouble(), 0.25);
  EXPECT_TRUE(sec.contains("graph") && sec.contains("prune") && sec.contains("path"));
  // The distance method: empty skeleton, still valid.
  CenterlineResult d;
  d.method = CenterlineMethod::Distance;
  d.variant = ThinningVariant::MaSonka;
  d.path = c.distancePath();
  const QJsonObject od =
      QJsonDocument::fromJson(QByteArray::fromStdString(centerlineToJson(d))).object();
  EXPECT_EQ(od["method"].toString().toStdString(), "distance");
  EXPECT_EQ(od["variant"].toString().toStdString(), "ma-sonka");
  EXPECT_EQ(od["skeleton"].toObject()["branches"].toArray().size(), 0);
}

TEST(Centerline, MethodNames) {
  EXPECT_EQ(parseCenterlineMethod("thinning"), CenterlineMethod::Thinning);
  EXPECT_EQ(parseCenterlineMethod("distance"), CenterlineMethod::Distance);
  EXPECT_STREQ(centerlineMethodName(CenterlineMethod::Distance), "distance");
  EXPECT_TRUE(contains(errorOf([] { parseCenterlineMethod("astar"); }), "thinning or distance"));
}

// Timing of the distance method on a full-size mask (not run by default: about 1 GB of memory).
// Run with --gtest_also_run_disabled_tests --gtest_filter='*LargeMask*'.
TEST(Centerline, DISABLED_DistanceMethodOnALargeMask) {
  ImageGeometry g;
  g.dimensions = {512, 512, 400};
  g.spacing = {0.7, 0.7, 1.0};
  Volume mask(g, ScalarType::UInt8);
  // A tube of radius 12 voxels (8.4 mm) winding through the volume.
  const SampledCurve curve(
      [&](double t) {
        return g.indexToWorld({256 + 150 * std::sin(t * 2 * kPi * 1.5),
                               256 + 150 * std::cos(t * 2 * kPi), 30 + 340 * t});
      },
      0, 1, 40000);
  stampTube(mask, curve, 8.4);
  const Vec3 s = curve.p[400], e = curve.p[39600];
  for (auto method : {CenterlineMethod::Distance, CenterlineMethod::Thinning}) {
    CenterlineOptions o;
    o.method = method;
    o.preparation.fillCavities = false;
    const auto t0 = std::chrono::steady_clock::now();
    const CenterlineResult r = computeCenterline(mask, s, e, o);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ 512x512x400 %s ] %.2f s, length %.1f mm, deviation mean %.3f max %.3f mm;",
                centerlineMethodName(method), sec, r.path.lengthMm,
                deviation(r.path.pointsMm, curve).meanMm, deviation(r.path.pointsMm, curve).maxMm);
    for (const auto& [name, t] : r.seconds) std::printf(" %s %.2f", name.c_str(), t);
    std::printf("\n");
  }
}
