// Region growing: accuracy on a noisy branching airway phantom, connectivity, leak guard in mm on
// anisotropic and oblique grids, bounding box, seed errors, confidence connected, cancel.
#include <gtest/gtest.h>

#include <iostream>

#include "SegTestHelpers.h"
#include "viren/core/Error.h"
#include "viren/seg/Morphology.h"
#include "viren/seg/RegionGrower.h"

using namespace viren;
using namespace viren::seg;
using namespace viren::segtest;

TEST(RegionGrower, NoisyAirwayPhantomDiceAboveNinetyFive) {
  const Phantom p = airwayPhantom(45);
  GrowOptions o;
  o.lower = -1100;
  o.upper = -480;
  const Volume mask = growConnectedThreshold(p.image, {p.seed}, o);
  EXPECT_EQ(mask.scalarType(), ScalarType::UInt8);
  EXPECT_EQ(mask.geometry(), p.image.geometry());
  const double d = dice(mask, p.truth);
  std::cout << "[ airway phantom ] noise 45 HU, 6-connected [-1100, -480]: Dice " << d << ", "
            << countVoxels(mask) << " voxels (truth " << countVoxels(p.truth) << "), "
            << volumeMl(mask) << " ml\n";
  EXPECT_GE(d, 0.95);
  // Values are only 0 and 1.
  EXPECT_EQ(countVoxels(mask), countVoxels(mask, 1));

  o.connectivity = 26;
  const Volume m26 = growConnectedThreshold(p.image, {p.seed}, o);
  const double d26 = dice(m26, p.truth);
  std::cout << "[ airway phantom ] 26-connected: Dice " << d26 << "\n";
  EXPECT_GE(d26, 0.95);
  EXPECT_GE(countVoxels(m26), countVoxels(mask));
}

TEST(RegionGrower, NoisyAirwayPhantomOnObliqueAnisotropicGrid) {
  ImageGeometry g = testGrid(70, 64, 80, {0.9, 0.75, 1.4}, {10, -20, -52});
  g.direction = obliqueDirection(25);
  // Put the centre of the grid on the world origin, where the phantom is.
  const Vec3 c = g.worldCenter();
  for (int r = 0; r < 3; ++r) g.origin[r] -= c[r];
  const Phantom p = airwayPhantom(50, 11, &g);
  GrowOptions o;
  o.lower = -1100;
  o.upper = -480;
  const Volume mask = growConnectedThreshold(p.image, {p.seed}, o);
  const double d = dice(mask, p.truth);
  std::cout << "[ airway phantom ] oblique anisotropic grid, noise 50 HU: Dice " << d << "\n";
  EXPECT_GE(d, 0.95);
}

TEST(RegionGrower, ConfidenceConnectedOnAirwayPhantom) {
  const Phantom p = airwayPhantom(45);
  const ConfidenceResult r = growConfidenceConnected(p.image, {p.seed}, 2.5, 4, 1, 6);
  const double d = dice(r.mask, p.truth);
  std::cout << "[ airway phantom ] confidence connected (2.5, 4 iterations): range [" << r.lower
            << ", " << r.upper << "], mean " << r.mean << ", sd " << r.stddev << ", Dice " << d
            << "\n";
  EXPECT_LT(r.lower, -1000);
  EXPECT_GT(r.upper, -1000);
  EXPECT_LT(r.upper, -600);  // never reaches soft tissue
  EXPECT_GE(d, 0.80);
  // Everything in the mask lies inside the range it reports.
  const auto* img = p.image.dataAs<std::int16_t>();
  const auto* m = r.mask.dataAs<std::uint8_t>();
  for (std::int64_t i = 0; i < p.image.geometry().voxelCount(); ++i)
    if (m[i]) {
      ASSERT_TRUE(img[i] >= r.lower && img[i] <= r.upper) << i;
    }
  // A wider multiplier takes in more of the partial-volume wall.
  const ConfidenceResult wide = growConfidenceConnected(p.image, {p.seed}, 6.0, 4, 1, 6);
  std::cout << "[ airway phantom ] confidence connected (6.0): range [" << wide.lower << ", "
            << wide.upper << "], Dice " << dice(wide.mask, p.truth) << "\n";
  EXPECT_GT(countVoxels(wide.mask), countVoxels(r.mask));
}

TEST(RegionGrower, ConfidenceConnectedFollowsItkInitialStatistics) {
  // Seed neighbourhood 3x3x3 of values 0..26 (plus a constant elsewhere): ITK's initial range is
  // mean +- m * sd of those 27 samples.
  const ImageGeometry g = testGrid(9, 9, 9);
  Volume img = makeImage(g, [](auto i, auto j, auto k) {
    if (i >= 3 && i <= 5 && j >= 3 && j <= 5 && k >= 3 && k <= 5)
      return static_cast<int>((i - 3) + 3 * (j - 3) + 9 * (k - 3));
    return 1000;
  });
  const ConfidenceResult r = growConfidenceConnected(img, {{4, 4, 4}}, 1.0, 0, 1, 6);
  double mean = 13, var = 0;
  for (int v = 0; v < 27; ++v) var += (v - mean) * (v - mean);
  var /= 26;
  EXPECT_NEAR(r.lower, mean - std::sqrt(var), 1e-9);
  EXPECT_NEAR(r.upper, mean + std::sqrt(var), 1e-9);
  EXPECT_EQ(r.iterationsRun, 0);
  // Values 5..21 are inside [13 - 7.94, 13 + 7.94] and 6-connected through the centre voxel.
  std::int64_t expected = 0;
  for (int v = 0; v < 27; ++v) expected += (v >= r.lower && v <= r.upper);
  EXPECT_EQ(countVoxels(r.mask), expected);
}

TEST(RegionGrower, ConfidenceConnectedConstantRegionStopsEarly) {
  const ImageGeometry g = testGrid(20, 20, 20);
  Volume img = makeImage(g, [](auto i, auto, auto) { return i < 10 ? -1000 : 50; });
  const ConfidenceResult r = growConfidenceConnected(img, {{3, 10, 10}}, 2.5, 4, 1, 6);
  EXPECT_EQ(countVoxels(r.mask), 10 * 20 * 20);
  EXPECT_EQ(r.iterationsRun, 0);  // the region has no variance: nothing to re-estimate
  EXPECT_DOUBLE_EQ(r.lower, -1000);
}

TEST(RegionGrower, SixVersusTwentySixOnDiagonalOnlyConnection) {
  // Two 3x3x3 air cubes touching only at one corner.
  const ImageGeometry g = testGrid(12, 12, 12);
  Volume img = makeImage(g, [](auto i, auto j, auto k) {
    const bool a = i >= 2 && i <= 4 && j >= 2 && j <= 4 && k >= 2 && k <= 4;
    const bool b = i >= 5 && i <= 7 && j >= 5 && j <= 7 && k >= 5 && k <= 7;
    return a || b ? -1000 : 0;
  });
  GrowOptions o;
  o.lower = -1100;
  o.upper = -500;
  o.connectivity = 6;
  EXPECT_EQ(countVoxels(growConnectedThreshold(img, {{3, 3, 3}}, o)), 27);
  o.connectivity = 26;
  EXPECT_EQ(countVoxels(growConnectedThreshold(img, {{3, 3, 3}}, o)), 54);
  // An edge-only contact (two voxels shared along a line) also needs 26.
  Volume edge = makeImage(g, [](auto i, auto j, auto k) {
    const bool a = i >= 2 && i <= 4 && j >= 2 && j <= 4 && k >= 2 && k <= 4;
    const bool b = i >= 5 && i <= 7 && j >= 5 && j <= 7 && k >= 2 && k <= 4;
    return a || b ? -1000 : 0;
  });
  o.connectivity = 6;
  EXPECT_EQ(countVoxels(growConnectedThreshold(edge, {{3, 3, 3}}, o)), 27);
  o.connectivity = 26;
  EXPECT_EQ(countVoxels(growConnectedThreshold(edge, {{3, 3, 3}}, o)), 54);
}

TEST(RegionGrower, LeakGuardStopsLeakThroughSmallHole) {
  // A spherical cavity (radius 10 mm) with a one-voxel channel through its wall to a large outer
  // air region that starts 17 mm from the centre.
  const ImageGeometry g = testGrid(64, 40, 40, {1, 1, 1}, {-20, -20, -20});
  auto world = [&](auto i, auto j, auto k) {
    return g.indexToWorld({double(i), double(j), double(k)});
  };
  Volume img = makeImage(g, [&](auto i, auto j, auto k) {
    const Vec3 w = world(i, j, k);
    const bool cavity = dist(w, {0, 0, 0}) <= 10;
    const bool channel = w[0] >= 0 && w[0] <= 17 && w[1] == 0 && w[2] == 0;
    const bool outer = w[0] >= 17;
    return cavity || channel || outer ? -1000 : 40;
  });
  GrowOptions o;
  o.lower = -1100;
  o.upper = -500;
  auto outerCount = [&](const Volume& m) {
    std::int64_t n = 0;
    for (std::int64_t k = 0; k < 40; ++k)
      for (std::int64_t j = 0; j < 40; ++j)
        for (std::int64_t i = 0; i < 64; ++i) n += at(m, i, j, k) && world(i, j, k)[0] >= 17;
    return n;
  };
  const Volume leak = growConnectedThreshold(img, {{0, 0, 0}}, o);
  EXPECT_GT(outerCount(leak), 10000);  // without a guard it floods the outer region
  o.maxDistanceMm = 15;
  const Volume guarded = growConnectedThreshold(img, {{0, 0, 0}}, o);
  EXPECT_EQ(outerCount(guarded), 0);
  // The whole cavity is still there.
  std::int64_t cavity = 0, cavityIn = 0;
  for (std::int64_t k = 0; k < 40; ++k)
    for (std::int64_t j = 0; j < 40; ++j)
      for (std::int64_t i = 0; i < 64; ++i)
        if (dist(world(i, j, k), {0, 0, 0}) <= 10) {
          ++cavity;
          cavityIn += at(guarded, i, j, k);
        }
  EXPECT_EQ(cavityIn, cavity);
  EXPECT_EQ(countVoxels(guarded), cavity + 5);  // plus the channel voxels at 11..15 mm
}

TEST(RegionGrower, LeakGuardIsEuclideanMillimetresOnAnisotropicObliqueGrid) {
  ImageGeometry g = testGrid(41, 31, 21, {0.5, 1.0, 2.5}, {3, -7, 11});
  g.direction = obliqueDirection(30);
  Volume img = makeImage(g, [](auto, auto, auto) { return -1000; });
  const Vec3 seedWorld = g.indexToWorld({20, 15, 10});
  GrowOptions o;
  o.lower = -1100;
  o.upper = -500;
  o.maxDistanceMm = 8;
  for (int conn : {6, 26}) {
    o.connectivity = conn;
    const Volume m = growConnectedThreshold(img, {seedWorld}, o);
    std::int64_t inside = 0, wrong = 0;
    for (std::int64_t k = 0; k < 21; ++k)
      for (std::int64_t j = 0; j < 31; ++j)
        for (std::int64_t i = 0; i < 41; ++i) {
          const bool expect =
              dist(g.indexToWorld({double(i), double(j), double(k)}), seedWorld) <= 8 + 1e-6;
          inside += expect;
          wrong += expect != (at(m, i, j, k) != 0);
        }
    EXPECT_EQ(wrong, 0) << conn;
    EXPECT_EQ(countVoxels(m), inside);
    // Reach: 16 voxels along i (0.5 mm), 8 along j (1 mm), 3 along k (2.5 mm).
    EXPECT_TRUE(at(m, 36, 15, 10));
    EXPECT_FALSE(at(m, 37, 15, 10));
    EXPECT_TRUE(at(m, 20, 23, 10));
    EXPECT_FALSE(at(m, 20, 24, 10));
    EXPECT_TRUE(at(m, 20, 15, 13));
    EXPECT_FALSE(at(m, 20, 15, 14));
  }
}

TEST(RegionGrower, SeveralSeedsGrowSeveralRegions) {
  const ImageGeometry g = testGrid(30, 10, 10);
  Volume img = makeImage(g, [](auto i, auto, auto) { return (i < 10 || i >= 20) ? -1000 : 0; });
  GrowOptions o;
  o.lower = -1100;
  o.upper = -500;
  EXPECT_EQ(countVoxels(growConnectedThreshold(img, {{2, 5, 5}}, o)), 1000);
  EXPECT_EQ(countVoxels(growConnectedThreshold(img, {{2, 5, 5}, {25, 5, 5}}, o)), 2000);
  // With a leak guard each seed has its own sphere.
  o.maxDistanceMm = 2;
  const Volume m = growConnectedThreshold(img, {{5, 5, 5}, {25, 5, 5}}, o);
  EXPECT_EQ(countVoxels(m), 2 * 33);  // lattice points within 2 of a point: 33
}

TEST(RegionGrower, BoundingBoxInWorldAndIndexUnits) {
  const ImageGeometry g = testGrid(20, 20, 20, {0.5, 0.5, 2}, {-5, -5, -20});
  Volume img = makeImage(g, [](auto, auto, auto) { return -1000; });
  GrowOptions o;
  o.lower = -1100;
  o.upper = -500;
  o.boundingBox = GrowBox{{-2, -3, -10}, {1, 0, -4}, GrowBox::Units::World};
  const Volume m = growConnectedThreshold(img, {{0, -1, -6}}, o);
  // i: x = -5 + 0.5 i in [-2, 1] -> i 6..12 (7); j: -5 + 0.5 j in [-3, 0] -> 4..10 (7);
  // k: -20 + 2 k in [-10, -4] -> 5..8 (4).
  EXPECT_EQ(countVoxels(m), 7 * 7 * 4);
  EXPECT_TRUE(at(m, 6, 4, 5));
  EXPECT_TRUE(at(m, 12, 10, 8));
  EXPECT_FALSE(at(m, 13, 10, 8));
  o.boundingBox = GrowBox{{2, 3, 4}, {5, 6, 7}, GrowBox::Units::Index};
  const Volume mi = growConnectedThreshold(img, {g.indexToWorld({3, 4, 5})}, o);
  EXPECT_EQ(countVoxels(mi), 64);
  // A seed outside the box is an error that names it.
  try {
    growConnectedThreshold(img, {g.indexToWorld({10, 10, 10})}, o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bounding box"), std::string::npos) << e.what();
  }
}

TEST(RegionGrower, FillHolesOption) {
  // An air ball with a soft-tissue nodule inside: fillHoles takes the nodule into the region.
  const ImageGeometry g = testGrid(30, 30, 30);
  Volume img = makeImage(g, [](auto i, auto j, auto k) {
    const double r =
        std::sqrt(double((i - 15) * (i - 15) + (j - 15) * (j - 15) + (k - 15) * (k - 15)));
    return r <= 10 && r > 3 ? -1000 : 40;
  });
  GrowOptions o;
  o.lower = -1100;
  o.upper = -500;
  const Volume plain = growConnectedThreshold(img, {{15, 15, 22}}, o);
  o.fillHoles = true;
  const Volume filled = growConnectedThreshold(img, {{15, 15, 22}}, o);
  EXPECT_FALSE(at(plain, 15, 15, 15));
  EXPECT_TRUE(at(filled, 15, 15, 15));
  const Volume nodule = threshold(
      makeImage(g,
                [](auto i, auto j, auto k) {
                  return (i - 15) * (i - 15) + (j - 15) * (j - 15) + (k - 15) * (k - 15) <= 9 ? 1
                                                                                              : 0;
                }),
      1, 1);
  EXPECT_EQ(countVoxels(filled) - countVoxels(plain), countVoxels(nodule));
  EXPECT_FALSE(at(filled, 0, 0, 0));  // tissue outside the ball touches the border: no hole
}

TEST(RegionGrower, SeedOutsideVolumeOrRangeIsAnErrorNamingTheSeed) {
  const ImageGeometry g = testGrid(10, 10, 10, {1, 1, 1}, {0, 0, 0});
  Volume img = makeImage(g, [](auto i, auto, auto) { return i < 5 ? -1000 : 40; });
  GrowOptions o;
  o.lower = -1100;
  o.upper = -500;
  try {
    growConnectedThreshold(img, {{2, 2, 2}, {50, 2, 2}}, o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("seed 2"), std::string::npos) << m;
    EXPECT_NE(m.find("(50, 2, 2)"), std::string::npos) << m;
    EXPECT_NE(m.find("outside the volume"), std::string::npos) << m;
  }
  try {
    growConnectedThreshold(img, {{7, 3, 4}}, o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("seed 1"), std::string::npos) << m;
    EXPECT_NE(m.find("voxel (7, 3, 4)"), std::string::npos) << m;
    EXPECT_NE(m.find("value 40"), std::string::npos) << m;
    EXPECT_NE(m.find("[-1100, -500]"), std::string::npos) << m;
  }
  EXPECT_THROW(growConnectedThreshold(img, {}, o), Error);
  o.connectivity = 18;
  EXPECT_THROW(growConnectedThreshold(img, {{2, 2, 2}}, o), Error);
  o.connectivity = 6;
  o.lower = 0;
  o.upper = -10;
  EXPECT_THROW(growConnectedThreshold(img, {{2, 2, 2}}, o), Error);
  EXPECT_THROW(growConfidenceConnected(img, {{-20, 2, 2}}), Error);
}

TEST(RegionGrower, FloatAndUnsignedImages) {
  const ImageGeometry g = testGrid(10, 10, 10);
  Volume f(g, ScalarType::Float32);
  auto* p = f.dataAs<float>();
  for (std::int64_t i = 0; i < 1000; ++i) p[i] = (i % 10) < 5 ? 0.25f : 0.75f;
  GrowOptions o;
  o.lower = 0.25;  // inclusive, exact float value
  o.upper = 0.5;
  EXPECT_EQ(countVoxels(growConnectedThreshold(f, {{1, 1, 1}}, o)), 500);
  Volume u(g, ScalarType::UInt16);
  auto* q = u.dataAs<std::uint16_t>();
  for (std::int64_t i = 0; i < 1000; ++i) q[i] = (i % 10) < 3 ? 100 : 60000;
  o.lower = -5;  // below the type's range
  o.upper = 100.5;
  EXPECT_EQ(countVoxels(growConnectedThreshold(u, {{1, 1, 1}}, o)), 300);
}

TEST(RegionGrower, CancelThrows) {
  const Phantom p = airwayPhantom(10);
  Progress progress;
  progress.cancel();
  GrowOptions o;
  o.lower = -1100;
  o.upper = -480;
  EXPECT_THROW(growConnectedThreshold(p.image, {p.seed}, o, progress.range()), Canceled);
  Progress ok;
  growConnectedThreshold(p.image, {p.seed}, o, ok.range());
  EXPECT_DOUBLE_EQ(ok.fraction(), 1.0);
}

TEST(RegionGrower, NonFiniteVoxelsNeverJoinAndASeedOnOneIsRefused) {
  // 10 x 10 x 10 float voxels of 100; the plane k = 5 NaN, voxel (2, 2, 2) +inf, (7, 7, 2) -inf.
  ImageGeometry g;
  g.dimensions = {10, 10, 10};
  Volume v(g, ScalarType::Float32);
  float* p = v.dataAs<float>();
  std::fill(p, p + 1000, 100.0f);
  for (int n = 0; n < 100; ++n) p[500 + n] = NAN;
  p[2 + 10 * (2 + 10 * 2)] = INFINITY;
  p[7 + 10 * (7 + 10 * 2)] = -INFINITY;
  GrowOptions o;
  o.lower = -1e30;
  o.upper = 1e30;
  o.connectivity = 26;
  const Volume m = growConnectedThreshold(v, {{1, 1, 1}}, o);
  EXPECT_EQ(countVoxels(m), 500 - 2);  // below the NaN plane, without the infinities
  // Infinite limits too: an upper limit of +inf does not take the +inf voxel in.
  GrowOptions inf = o;
  inf.lower = -INFINITY;
  inf.upper = INFINITY;
  EXPECT_EQ(countVoxels(growConnectedThreshold(v, {{1, 1, 1}}, inf)), 500 - 2);
  // Confidence connected beside the NaN plane and the infinities: finite statistics.
  const ConfidenceResult c = growConfidenceConnected(v, {{2, 2, 4}}, 2.5, 3, 2, 6, 0);
  EXPECT_EQ(countVoxels(c.mask), 500 - 2);
  EXPECT_DOUBLE_EQ(c.mean, 100);
  EXPECT_DOUBLE_EQ(c.lower, 100);
  // Seeds on a NaN or infinite voxel.
  for (const Vec3& seed : {Vec3{3, 3, 5}, Vec3{2, 2, 2}}) {
    try {
      growConnectedThreshold(v, {seed}, o);
      ADD_FAILURE() << "seed on a non-finite voxel accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("not a finite number"), std::string::npos) << e.what();
    }
    EXPECT_THROW(growConfidenceConnected(v, {seed}, 2.5, 3, 1, 6, 0), Error);
  }
}
