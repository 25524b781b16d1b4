// Segment statistics (SegmentStatistics.h) on a two-label phantom on an anisotropic grid: a ball
// (label 1, 40 HU) whose volume must be within 2 % of 4/3 pi r^3 and its surface area within 5 %
// of 4 pi r^2, and a box (label 2, alternating 0 and 100 HU: mean 50, SD 50) of exact voxel count
// and volume; the refusals (not uint8, another grid, no labels).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "viren/core/Error.h"
#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"
#include "viren/measure/SegmentStatistics.h"

using namespace viren;
using viren::measure::segmentStatistics;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadius = 12.0;

struct Phantom {
  ImageGeometry g;
  Volume labels, hu;
  Vec3 centre;
  Phantom() {
    g.dimensions = {56, 44, 34};
    g.spacing = {0.8, 0.9, 1.25};
    g.origin = {-10, 20, -5};
    labels = Volume(g, ScalarType::UInt8);
    hu = Volume(g, ScalarType::Int16);
    centre = g.indexToWorld({18, 21, 16});
    auto* l = labels.dataAs<std::uint8_t>();
    auto* h = hu.dataAs<std::int16_t>();
    std::int64_t n = 0;
    for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
      for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
        for (std::int64_t i = 0; i < g.dimensions[0]; ++i, ++n) {
          const Vec3 w = g.indexToWorld(
              {static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)});
          h[n] = -1000;
          if (distance(w, centre) <= kRadius) {
            l[n] = 1;
            h[n] = 40;
          } else if (i >= 40 && i < 50 && j >= 10 && j < 20 && k >= 10 && k < 20) {
            l[n] = 2;
            h[n] = static_cast<std::int16_t>(((i + j + k) % 2) * 100);
          }
        }
  }
};

}  // namespace

TEST(SegmentStatistics, BallAndBox) {
  const Phantom p;
  const auto s = segmentStatistics(p.labels, &p.hu);
  ASSERT_EQ(s.size(), 2u);

  const double voxelMl = 0.8 * 0.9 * 1.25 / 1000.0;
  const double volume = 4.0 / 3.0 * kPi * std::pow(kRadius, 3) / 1000.0;  // 7.238 ml
  const double area = 4 * kPi * kRadius * kRadius;                        // 1809.6 mm^2
  EXPECT_EQ(s[0].label, 1);
  EXPECT_DOUBLE_EQ(s[0].volumeMl, static_cast<double>(s[0].voxelCount) * voxelMl);
  EXPECT_NEAR(s[0].volumeMl / volume, 1.0, 0.02);
  EXPECT_NEAR(s[0].surfaceAreaMm2 / area, 1.0, 0.05);
  // A voxel-face count would be about 1.5 x the area: the test tells the two apart.
  EXPECT_TRUE(s[0].hasIntensity);
  EXPECT_DOUBLE_EQ(s[0].mean, 40.0);
  EXPECT_DOUBLE_EQ(s[0].sd, 0.0);
  EXPECT_DOUBLE_EQ(s[0].min, 40.0);
  EXPECT_DOUBLE_EQ(s[0].max, 40.0);
  std::printf(
      "ball r = %.1f mm: volume %.4f ml (truth %.4f, %+.2f %%), area %.1f mm2 (truth "
      "%.1f, %+.2f %%)\n",
      kRadius, s[0].volumeMl, volume, 100 * (s[0].volumeMl / volume - 1), s[0].surfaceAreaMm2, area,
      100 * (s[0].surfaceAreaMm2 / area - 1));

  EXPECT_EQ(s[1].label, 2);
  EXPECT_EQ(s[1].voxelCount, 1000);
  EXPECT_NEAR(s[1].volumeMl, 1000 * voxelMl, 1e-12);
  EXPECT_DOUBLE_EQ(s[1].mean, 50.0);
  EXPECT_DOUBLE_EQ(s[1].sd, 50.0);
  EXPECT_DOUBLE_EQ(s[1].min, 0.0);
  EXPECT_DOUBLE_EQ(s[1].max, 100.0);
  EXPECT_GT(s[1].surfaceAreaMm2, 0.0);
}

TEST(SegmentStatistics, WithoutIntensity) {
  const Phantom p;
  const auto s = segmentStatistics(p.labels);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_FALSE(s[0].hasIntensity);
  EXPECT_EQ(s[1].voxelCount, 1000);
}

TEST(SegmentStatistics, Refusals) {
  const Phantom p;
  EXPECT_THROW(segmentStatistics(p.hu), Error);  // int16 is no label map
  ImageGeometry other = p.g;
  other.spacing = {1, 1, 1};
  const Volume wrongGrid(other, ScalarType::Int16);
  EXPECT_THROW(segmentStatistics(p.labels, &wrongGrid), Error);
  const Volume empty(p.g, ScalarType::UInt8);
  EXPECT_THROW(segmentStatistics(empty), Error);
}
