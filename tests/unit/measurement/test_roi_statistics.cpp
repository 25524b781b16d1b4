// ROI statistics (RoiStatistics.h) on phantoms of known content: a 100 HU cylinder in 0 HU cut by
// axial contours (inside: mean 100, SD 0, the exact voxel count; around it: the mean and SD of
// the disc's share), the one-slice slab (a contour 0.4 mm off a slice takes that slice, 0.6 mm
// off the next one), an ellipse whose voxel count matches its area, and an oblique circle through
// a ball on a rotated anisotropic grid (mean exactly the ball's, count within 10 % of area x slab
// thickness / voxel volume).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "viren/core/Error.h"
#include "viren/core/Measurement.h"
#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"
#include "viren/measure/RoiStatistics.h"

using namespace viren;
using viren::measure::roiStatistics;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// An int16 volume with value(world centre) per voxel.
Volume phantom(const ImageGeometry& g, const std::function<double(const Vec3&)>& value) {
  Volume v(g, ScalarType::Int16);
  auto* p = v.dataAs<std::int16_t>();
  std::int64_t n = 0;
  for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
    for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
      for (std::int64_t i = 0; i < g.dimensions[0]; ++i)
        p[n++] = static_cast<std::int16_t>(value(g.indexToWorld(
            {static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)})));
  return v;
}

/// 64 x 64 x 21 voxels of 1 mm; voxel centres at half-integer x and y, integer z (-10..10).
ImageGeometry axialGrid() {
  ImageGeometry g;
  g.dimensions = {64, 64, 21};
  g.origin = {-31.5, -31.5, -10};
  return g;
}

MeasurementData square(double half, double z) {
  MeasurementData d;
  d.kind = MeasurementKind::ClosedContour;
  d.pointsMm = {{-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}};
  return d;
}

bool inDisc(const Vec3& w) { return w[0] * w[0] + w[1] * w[1] <= 100.0; }

}  // namespace

TEST(RoiStatistics, ContourInsideTheDisc) {
  const Volume v = phantom(axialGrid(), [](const Vec3& w) { return inDisc(w) ? 100 : 0; });
  const auto r = roiStatistics(v, square(6, 0));
  // Centres -5.5 .. 5.5: 12 x 12 in the one slice at z = 0.
  EXPECT_EQ(r.voxelCount, 144);
  EXPECT_DOUBLE_EQ(r.mean, 100.0);
  EXPECT_DOUBLE_EQ(r.sd, 0.0);
  EXPECT_DOUBLE_EQ(r.min, 100.0);
  EXPECT_DOUBLE_EQ(r.max, 100.0);
  EXPECT_NEAR(r.areaMm2, 144.0, 1e-9);
  EXPECT_NEAR(r.perimeterMm, 48.0, 1e-9);
}

TEST(RoiStatistics, ContourAroundTheDisc) {
  const Volume v = phantom(axialGrid(), [](const Vec3& w) { return inDisc(w) ? 100 : 0; });
  // The disc's voxels in one slice, counted on the phantom's own rule.
  int disc = 0;
  for (int j = 0; j < 30; ++j)
    for (int i = 0; i < 30; ++i) disc += inDisc({-14.5 + i, -14.5 + j, 0}) ? 1 : 0;
  ASSERT_GT(disc, 300);  // about pi * 100
  const auto r = roiStatistics(v, square(15, 0));
  EXPECT_EQ(r.voxelCount, 900);
  const double p = disc / 900.0;
  EXPECT_NEAR(r.mean, 100.0 * p, 1e-9);
  EXPECT_NEAR(r.sd, 100.0 * std::sqrt(p * (1 - p)), 1e-9);
  EXPECT_DOUBLE_EQ(r.min, 0.0);
  EXPECT_DOUBLE_EQ(r.max, 100.0);
  EXPECT_NEAR(r.areaMm2, 900.0, 1e-9);
}

TEST(RoiStatistics, TakesTheSliceWithinHalfAVoxel) {
  // Slice z = 0 holds 100, z = 1 holds -500, every other slice -1000.
  const Volume v = phantom(axialGrid(), [](const Vec3& w) {
    if (std::abs(w[2]) < 0.01) return 100.0;
    if (std::abs(w[2] - 1) < 0.01) return -500.0;
    return -1000.0;
  });
  const auto near = roiStatistics(v, square(6, 0.4));
  EXPECT_EQ(near.voxelCount, 144);
  EXPECT_DOUBLE_EQ(near.mean, 100.0);
  const auto next = roiStatistics(v, square(6, 0.6));
  EXPECT_EQ(next.voxelCount, 144);
  EXPECT_DOUBLE_EQ(next.mean, -500.0);
  // Exactly between two slices: one of them, never both.
  EXPECT_EQ(roiStatistics(v, square(6, 0.5)).voxelCount, 144);
  // Beyond the grid: nothing covered.
  const auto outside = roiStatistics(v, square(6, 40));
  EXPECT_EQ(outside.voxelCount, 0);
  EXPECT_TRUE(std::isnan(outside.mean));
}

TEST(RoiStatistics, EllipseCountMatchesItsArea) {
  const Volume v = phantom(axialGrid(), [](const Vec3& w) { return inDisc(w) ? 100 : 0; });
  MeasurementData e;
  e.kind = MeasurementKind::Ellipse;
  e.pointsMm = {{0.2, -0.3, 0}, {8.2, -0.3, 0}, {0.2, 4.7, 0}};  // a = 8, b = 5 inside the disc
  const auto r = roiStatistics(v, e);
  EXPECT_NEAR(r.areaMm2, 40 * kPi, 1e-9);
  EXPECT_NEAR(r.perimeterMm, 41.38628, 1e-4);  // Ramanujan for a = 8, b = 5
  EXPECT_DOUBLE_EQ(r.mean, 100.0);
  // One voxel centre per mm^2 of the slice: the count is the area to a few per cent.
  EXPECT_NEAR(static_cast<double>(r.voxelCount), 40 * kPi, 0.06 * 40 * kPi);
  std::printf("ellipse a = 8, b = 5 mm: %lld voxels of 1 mm2 for %.2f mm2 (%+.2f %%)\n",
              static_cast<long long>(r.voxelCount), 40 * kPi,
              100 * (static_cast<double>(r.voxelCount) / (40 * kPi) - 1));
}

TEST(RoiStatistics, ObliqueCircleThroughABallOnARotatedAnisotropicGrid) {
  ImageGeometry g;
  g.dimensions = {60, 56, 30};
  g.spacing = {0.8, 0.9, 1.6};
  // Rotation about a tilted axis: no grid axis along a world axis.
  const double c = std::cos(0.5), s = std::sin(0.5), c2 = std::cos(0.3), s2 = std::sin(0.3);
  g.direction = {c, -s * c2, s * s2, s, c * c2, -c * s2, 0, s2, c2};
  g.origin = {0, 0, 0};
  const Vec3 centre = g.indexToWorld({29.5, 27.5, 14.5});
  const Volume v =
      phantom(g, [&](const Vec3& w) { return distance(w, centre) <= 15 ? 100 : -1000; });
  // A circle of radius 8 about the centre in the plane with normal n (oblique to every axis).
  const Vec3 u = scale(Vec3{1, 1, 1}, 1 / std::sqrt(3.0));
  const Vec3 w = scale(Vec3{1, -1, 0}, 1 / std::sqrt(2.0));
  MeasurementData e;
  e.kind = MeasurementKind::Ellipse;
  e.pointsMm = {centre, add(centre, scale(u, 8)), add(centre, scale(w, 8))};
  const auto r = roiStatistics(v, e);
  EXPECT_DOUBLE_EQ(r.mean, 100.0);
  EXPECT_DOUBLE_EQ(r.sd, 0.0);
  const Vec3 n = cross(u, w);
  double thickness = 0;  // the slab: the voxel's extent along n
  for (int a = 0; a < 3; ++a) thickness += g.spacing[a] * std::abs(dot(g.axisDirection(a), n));
  const double expected = 64 * kPi * thickness / (0.8 * 0.9 * 1.6);
  EXPECT_NEAR(static_cast<double>(r.voxelCount), expected, 0.1 * expected);
  std::printf("oblique circle r = 8 mm: %lld voxels, area x slab / voxel volume %.1f (%+.2f %%)\n",
              static_cast<long long>(r.voxelCount), expected,
              100 * (static_cast<double>(r.voxelCount) / expected - 1));
}

TEST(RoiStatistics, RefusesWhatIsNoRoi) {
  const Volume v = phantom(axialGrid(), [](const Vec3&) { return 0.0; });
  MeasurementData ruler;
  ruler.kind = MeasurementKind::Ruler;
  ruler.pointsMm = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(roiStatistics(v, ruler), Error);
  MeasurementData line;
  line.kind = MeasurementKind::ClosedContour;
  line.pointsMm = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_THROW(roiStatistics(v, line), Error);
  MeasurementData two = square(5, 0);
  two.pointsMm.resize(2);
  EXPECT_THROW(roiStatistics(v, two), Error);
}
