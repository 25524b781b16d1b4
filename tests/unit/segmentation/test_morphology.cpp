// Morphology on anisotropic grids: hole filling (3D and per slice), dilate/erode/open/close with
// a ball of radius in mm, components, islands by mm^3, threshold, Dice, volume.
#include <gtest/gtest.h>

#include <random>

#include "SegTestHelpers.h"
#include "viren/core/Error.h"
#include "viren/seg/Morphology.h"

using namespace viren;
using namespace viren::seg;
using namespace viren::segtest;

namespace {
double sq(double x) { return x * x; }
}  // namespace

TEST(Morphology, CountsVolumeDiceThreshold) {
  const ImageGeometry g = testGrid(10, 10, 10, {0.5, 2, 3});
  Volume a = makeMask(g, [](auto i, auto, auto) { return i < 4 ? 1 : 0; });
  Volume b = makeMask(g, [](auto i, auto, auto) { return i >= 2 && i < 6 ? 7 : 0; });
  EXPECT_EQ(countVoxels(a), 400);
  EXPECT_EQ(countVoxels(b, 7), 400);
  EXPECT_EQ(countVoxels(b, 1), 0);
  EXPECT_NEAR(voxelVolumeMm3(g), 3.0, 1e-12);
  EXPECT_NEAR(volumeMl(a), 400 * 3.0 / 1000, 1e-12);
  EXPECT_NEAR(dice(a, b), 2.0 * 200 / 800, 1e-12);
  EXPECT_DOUBLE_EQ(dice(a, a), 1.0);
  const Volume empty(g, ScalarType::UInt8);
  EXPECT_DOUBLE_EQ(dice(empty, empty), 1.0);
  EXPECT_DOUBLE_EQ(dice(a, empty), 0.0);
  Volume img = makeImage(g, [](auto i, auto j, auto) { return static_cast<int>(i * 100 + j); });
  const Volume t = threshold(img, 200, 405);
  EXPECT_EQ(countVoxels(t), (10 + 10 + 6) * 10);  // i = 2, 3 all j; i = 4: j <= 5
  EXPECT_EQ(t.geometry(), g);
  // Not a uint8 mask.
  EXPECT_THROW(countVoxels(img), Error);
  EXPECT_THROW(dice(a, Volume(testGrid(5, 5, 5), ScalarType::UInt8)), Error);
}

TEST(Morphology, FillHoles3DAndPerSlice) {
  const ImageGeometry g = testGrid(30, 30, 30, {1, 1, 2});
  // A closed spherical shell: the inside is a hole.
  Volume shell = makeMask(g, [](auto i, auto j, auto k) {
    const double r = std::sqrt(sq(i - 15.0) + sq(j - 15.0) + sq(2 * (k - 15.0)));
    return r >= 8 && r <= 10;
  });
  Volume filled = fillHoles(shell);
  EXPECT_TRUE(at(filled, 15, 15, 15));
  EXPECT_FALSE(at(filled, 0, 0, 0));
  std::int64_t ball = 0;
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 30; ++i)
        ball += std::sqrt(sq(i - 15.0) + sq(j - 15.0) + sq(2 * (k - 15.0))) <= 10;
  EXPECT_EQ(countVoxels(filled), ball);
  // A tube along k, open at both ends: no 3D hole, but a 2D hole in every axial slice.
  Volume tube = makeMask(g, [](auto i, auto j, auto) {
    const double r = std::sqrt(sq(i - 15.0) + sq(j - 15.0));
    return r >= 5 && r <= 7;
  });
  EXPECT_EQ(countVoxels(fillHoles(tube)), countVoxels(tube));
  const Volume perSlice = fillHolesPerSlice(tube, 2);
  EXPECT_TRUE(at(perSlice, 15, 15, 3));
  EXPECT_FALSE(at(perSlice, 2, 2, 3));
  // Across another axis the rings are open slabs: nothing to fill.
  EXPECT_EQ(countVoxels(fillHolesPerSlice(tube, 0)), countVoxels(tube));
  // A cavity connected to the outside only through a diagonal gap is a hole for 6-connected
  // background, not for 26.
  Volume box = makeMask(testGrid(7, 7, 7), [](auto i, auto j, auto k) {
    const bool wall = i >= 1 && i <= 5 && j >= 1 && j <= 5 && k >= 1 && k <= 5 &&
                      !(i >= 2 && i <= 4 && j >= 2 && j <= 4 && k >= 2 && k <= 4);
    const bool cornerGap = (i == 5 && j == 5 && k == 5);
    return wall && !cornerGap;
  });
  // The corner voxel (5,5,5) is open but touches the cavity (4,4,4) only diagonally.
  EXPECT_TRUE(at(fillHoles(box, 6), 3, 3, 3));
  EXPECT_FALSE(at(fillHoles(box, 26), 3, 3, 3));
}

TEST(Morphology, DilatePointIsEllipsoidInVoxels) {
  const Vec3 sp{0.5, 1.0, 1.5};
  const ImageGeometry g = testGrid(31, 21, 15, sp);
  Volume point = makeMask(g, [](auto i, auto j, auto k) { return i == 15 && j == 10 && k == 7; });
  const double r = 3.0;
  const Volume d = dilate(point, r);
  std::int64_t expected = 0, wrong = 0;
  for (int k = 0; k < 15; ++k)
    for (int j = 0; j < 21; ++j)
      for (int i = 0; i < 31; ++i) {
        const bool in =
            sq((i - 15) * sp[0]) + sq((j - 10) * sp[1]) + sq((k - 7) * sp[2]) <= r * r + 1e-9;
        expected += in;
        wrong += in != (at(d, i, j, k) != 0);
      }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(countVoxels(d), expected);
  EXPECT_TRUE(at(d, 21, 10, 7));  // 6 voxels of 0.5 mm
  EXPECT_FALSE(at(d, 22, 10, 7));
  EXPECT_TRUE(at(d, 15, 13, 7));  // 3 voxels of 1 mm
  EXPECT_TRUE(at(d, 15, 10, 9));  // 2 voxels of 1.5 mm
  EXPECT_FALSE(at(d, 15, 10, 10));
  // Eroding the ellipsoid by the same radius leaves the centre.
  const Volume e = erode(d, r - 1e-3);
  EXPECT_TRUE(at(e, 15, 10, 7));
  EXPECT_LE(countVoxels(e), 7);
}

TEST(Morphology, OpenRemovesThinPlateKeepsBallOnAnisotropicGrid) {
  const Vec3 sp{0.6, 0.6, 2.0};
  const ImageGeometry g = testGrid(60, 60, 24, sp);
  auto world = [&](double i, double j, double k) { return Vec3{i * sp[0], j * sp[1], k * sp[2]}; };
  // A ball of radius 10 mm and a plate 1.2 mm thick (2 voxels) attached to it.
  Volume m = makeMask(g, [&](auto i, auto j, auto k) {
    const Vec3 w = world(i, j, k);
    const bool ball = dist(w, {15, 18, 24}) <= 10;
    const bool plate = w[0] >= 25 && w[0] < 34 && j >= 20 && j <= 21;
    return ball || plate;
  });
  const Volume ballOnly = makeMask(g, [&](auto i, auto j, auto k) {
    return dist(world(i, j, k), {15, 18, 24}) <= 10;
  });
  const Volume o = open(m, 2.0);
  EXPECT_EQ(o.geometry(), g);
  // The plate is gone, the ball is (nearly) intact.
  for (int k = 0; k < 24; ++k)
    for (int i = 0; i < 60; ++i)
      if (world(i, 0, k)[0] >= 27) {
        EXPECT_FALSE(at(o, i, 20, k)) << i << " " << k;
      }
  EXPECT_GE(dice(o, ballOnly), 0.97);
  // Erosion does not eat masks that touch the border: the outside counts as foreground.
  Volume slab = makeMask(g, [](auto, auto, auto k) { return k < 5; });
  EXPECT_EQ(countVoxels(erode(slab, 2.0)), 60 * 60 * 4);  // only the k = 4 side erodes (1 slice)
}

TEST(Morphology, CloseFillsNarrowGapNotWideOne) {
  const Vec3 sp{0.5, 0.5, 2.5};
  const ImageGeometry g = testGrid(80, 20, 10, sp);
  // Two blocks separated by a 1.5 mm gap (3 voxels) and a third one 6 mm further (12 voxels).
  Volume m = makeMask(g, [](auto i, auto j, auto k) {
    const bool inside = j >= 4 && j < 16 && k >= 2 && k < 8;
    return inside && (i < 20 || (i >= 23 && i < 40) || i >= 52);
  });
  const Volume c = close(m, 1.0);
  for (int i = 20; i < 23; ++i) EXPECT_TRUE(at(c, i, 10, 5)) << i;
  for (int i = 40; i < 52; ++i) EXPECT_FALSE(at(c, i, 10, 5)) << i;
  // Closing never removes foreground.
  const auto* a = m.dataAs<std::uint8_t>();
  const auto* b = c.dataAs<std::uint8_t>();
  for (std::int64_t n = 0; n < g.voxelCount(); ++n)
    if (a[n]) {
      ASSERT_TRUE(b[n]);
    }
  // Radius 0 is the identity.
  EXPECT_EQ(countVoxels(close(m, 0)), countVoxels(m));
}

TEST(Morphology, LargestComponentAndIslandsByVolume) {
  const ImageGeometry g = testGrid(40, 20, 20, {0.5, 0.5, 2.0});  // 0.5 mm^3 voxels
  Volume m = makeMask(g, [](auto i, auto j, auto k) {
    const bool big = i < 10 && j < 10 && k < 10;                                 // 1000 voxels
    const bool mid = i >= 20 && i < 23 && j >= 2 && j < 5 && k >= 2 && k < 5;    // 27
    const bool small = i >= 30 && i < 32 && j >= 2 && j < 4 && k >= 2 && k < 4;  // 8
    const bool diag = i == 10 && j == 10 && k == 10;  // corner-touches the big cube
    return big || mid || small || diag;
  });
  EXPECT_EQ(countVoxels(keepLargestComponent(m, 6)), 1000);
  EXPECT_EQ(countVoxels(keepLargestComponent(m, 26)), 1001);
  EXPECT_EQ(componentSizes(m, 6), (std::vector<std::int64_t>{1000, 27, 8, 1}));
  EXPECT_EQ(componentSizes(m, 26), (std::vector<std::int64_t>{1001, 27, 8}));
  // 27 voxels = 13.5 mm^3, 8 voxels = 4 mm^3.
  EXPECT_EQ(countVoxels(removeIslandsSmallerThan(m, 5.0, 6)), 1000 + 27);
  EXPECT_EQ(countVoxels(removeIslandsSmallerThan(m, 4.0, 6)), 1000 + 27 + 8);
  EXPECT_EQ(countVoxels(removeIslandsSmallerThan(m, 14.0, 26)), 1001);
  EXPECT_EQ(countVoxels(keepLargestComponent(Volume(g, ScalarType::UInt8))), 0);
}

TEST(Morphology, DistanceTransformMatchesBruteForce) {
  const Dims3 d{13, 9, 7};
  const Vec3 sp{0.7, 1.3, 2.1};
  std::mt19937 rng(3);
  std::vector<std::uint8_t> f(13 * 9 * 7);
  for (auto& x : f) x = (rng() % 23) == 0;
  std::vector<float> out(f.size());
  squaredDistanceTransform(f.data(), d, sp, out.data());
  for (int k = 0; k < 7; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 13; ++i) {
        double best = kFarSquared;
        for (int c = 0; c < 7; ++c)
          for (int b = 0; b < 9; ++b)
            for (int a = 0; a < 13; ++a)
              if (f[a + 13 * (b + 9 * c)])
                best =
                    std::min(best, sq((a - i) * sp[0]) + sq((b - j) * sp[1]) + sq((c - k) * sp[2]));
        ASSERT_NEAR(out[i + 13 * (j + 9 * k)], best, 1e-3 * (1 + best))
            << i << " " << j << " " << k;
      }
}

TEST(Morphology, DilateErodeMatchBruteForceForSmallAndLargeBalls) {
  // Small balls widen runs row by row, large ones go through the distance transform: both must
  // give the exact ball (voxel centres within the radius, 1e-5 relative slack).
  const Vec3 sp{0.5, 0.6, 0.7};
  const ImageGeometry g = testGrid(24, 20, 16, sp);
  std::mt19937 rng(5);
  Volume sparse = makeMask(g, [&](auto, auto, auto) { return rng() % 97 == 0; });
  Volume dense = makeMask(g, [&](auto, auto, auto) { return rng() % 13 != 0; });
  const std::int64_t n = g.voxelCount();
  auto pos = [&](std::int64_t idx) {
    return Vec3{double(idx % 24) * sp[0], double((idx / 24) % 20) * sp[1],
                double(idx / 480) * sp[2]};
  };
  for (double r : {1.2, 6.0}) {
    const double r2 = r * r * (1 + 1e-5);
    const Volume dl = dilate(sparse, r), er = erode(dense, r);
    const auto* s = sparse.dataAs<std::uint8_t>();
    const auto* de = dense.dataAs<std::uint8_t>();
    std::int64_t wrongD = 0, wrongE = 0;
    for (std::int64_t p = 0; p < n; ++p) {
      bool nearFg = false, nearBg = false;
      const Vec3 a = pos(p);
      for (std::int64_t q = 0; q < n && !(nearFg && nearBg); ++q) {
        const Vec3 b = pos(q);
        const double dd = sq(a[0] - b[0]) + sq(a[1] - b[1]) + sq(a[2] - b[2]);
        if (dd > r2) continue;
        nearFg |= s[q] != 0;
        nearBg |= de[q] == 0;
      }
      wrongD += nearFg != (dl.dataAs<std::uint8_t>()[p] != 0);
      wrongE += (de[p] && !nearBg) != (er.dataAs<std::uint8_t>()[p] != 0);
    }
    EXPECT_EQ(wrongD, 0) << "dilate r=" << r;
    EXPECT_EQ(wrongE, 0) << "erode r=" << r;
  }
}
