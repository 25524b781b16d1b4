// Curved planar reformation against analytic volumes: a linear ramp (value = a . world + b) is
// reproduced exactly by trilinear interpolation, so every pixel of a CPR must equal the ramp at
// the world point the pixel claims to show (CprImage::worldAt), on an oblique anisotropic grid.

#include <gtest/gtest.h>

#include <cmath>

#include "viren/core/Error.h"
#include "viren/measure/Cpr.h"

namespace viren::measure {
namespace {

const Vec3 kRamp{1.0, 2.0, -0.5};

// A float volume holding the ramp on a rotated, anisotropic grid around the world origin.
Volume rampVolume() {
  ImageGeometry g;
  g.dimensions = {90, 90, 70};
  g.spacing = {0.9, 0.8, 1.25};
  const double a = 0.4;
  g.direction = {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  const Vec3 half{89 * 0.9 / 2, 89 * 0.8 / 2, 69 * 1.25 / 2};
  const Vec3 r = matVec(g.direction, half);
  g.origin = {-r[0], -r[1], -r[2]};
  Volume v(g, ScalarType::Float32);
  float* p = v.dataAs<float>();
  for (std::int64_t k = 0; k < 70; ++k)
    for (std::int64_t j = 0; j < 90; ++j)
      for (std::int64_t i = 0; i < 90; ++i)
        p[i + 90 * (j + 90 * k)] =
            static_cast<float>(dot(kRamp, g.indexToWorld({double(i), double(j), double(k)})));
  return v;
}

std::vector<Vec3> arcPath() {
  std::vector<Vec3> p;
  for (int k = 0; k <= 60; ++k) {
    const double t = -0.6 + 1.2 * k / 60;
    p.push_back({25 * std::sin(t), 4 * t, 25 * std::cos(t) - 20});
  }
  return p;
}

void expectPixelsShowTheirWorldPoints(const Volume& v, const CprImage& img) {
  int checked = 0;
  for (int r = 0; r < img.rows; r += 7)
    for (int c = 0; c < img.columns; c += 5) {
      const Vec3 w = img.worldAt(c, r);
      const Vec3 idx = v.geometry().worldToIndex(w);
      bool inside = true;
      for (int a = 0; a < 3; ++a)
        inside = inside && idx[a] >= 0 && idx[a] <= v.geometry().dimensions[a] - 1;
      if (!inside) continue;
      EXPECT_NEAR(img.at(c, r), dot(kRamp, w), 1e-3) << "row " << r << " column " << c;
      ++checked;
    }
  EXPECT_GT(checked, 50);
}

TEST(Cpr, StraightenedRowsAreArcLengthAndColumnsCrossThePath) {
  const Volume v = rampVolume();
  const std::vector<Vec3> path = arcPath();
  CprOptions o;
  o.widthMm = 20;
  o.spacingMm = 0.5;
  const CprImage img = curvedPlanarReformation(v, path, o);
  EXPECT_EQ(img.columns, 41);
  double length = 0;
  for (std::size_t k = 1; k < path.size(); ++k) length += distance(path[k - 1], path[k]);
  EXPECT_EQ(img.rows, static_cast<int>(std::floor(length / 0.5)) + 1);
  expectPixelsShowTheirWorldPoints(v, img);
  // The centre column is the path; the sampling direction is across the path.
  for (int r = 0; r < img.rows; r += 10) {
    EXPECT_NEAR(img.pathColumn[r], 20, 1e-12);
    EXPECT_NEAR(img.rowS[r], r * 0.5, 1e-9);
    EXPECT_LT(distance(img.worldAt(20, r), img.rowPointMm[r]), 1e-9);
  }
  // Rotating by 90 degrees turns the sampling direction about the tangent.
  o.angleDeg = 90;
  const CprImage turned = curvedPlanarReformation(v, path, o);
  for (int r = 0; r < img.rows; r += 10)
    EXPECT_NEAR(dot(img.rowDirection[r], turned.rowDirection[r]), 0, 1e-9);
  expectPixelsShowTheirWorldPoints(v, turned);
}

TEST(Cpr, StretchedKeepsOneDirectionAndTheCurvesLength) {
  const Volume v = rampVolume();
  const std::vector<Vec3> path = arcPath();
  CprOptions o;
  o.mode = CprMode::Stretched;
  o.widthMm = 16;
  o.spacingMm = 0.5;
  o.angleDeg = 30;
  const CprImage img = curvedPlanarReformation(v, path, o);
  expectPixelsShowTheirWorldPoints(v, img);
  const Vec3 dir = img.rowDirection.front();
  for (int r = 0; r < img.rows; ++r) ASSERT_LT(distance(img.rowDirection[r], dir), 1e-12);
  // The path's pixel in each row is the path point, and the path's length in the image (rows
  // across the direction, columns along it) is its length in the world.
  double imageLength = 0;
  for (int r = 0; r < img.rows; ++r) {
    EXPECT_LT(distance(img.worldAt(img.pathColumn[r], r), img.rowPointMm[r]), 1e-9);
    if (r > 0) imageLength += 0.5 * std::hypot(1.0, img.pathColumn[r] - img.pathColumn[r - 1]);
  }
  EXPECT_NEAR(imageLength, img.rowS.back(), 0.02 * img.rowS.back());
}

TEST(Cpr, RefusesBadParameters) {
  const Volume v = rampVolume();
  CprOptions o;
  o.widthMm = 0;
  EXPECT_THROW(curvedPlanarReformation(v, arcPath(), o), Error);
  o.widthMm = 10;
  o.spacingMm = 1e-4;  // 64 million pixels and more
  o.widthMm = 1000;
  EXPECT_THROW(curvedPlanarReformation(v, arcPath(), o), Error);
  EXPECT_THROW(curvedPlanarReformation(v, {{0, 0, 0}}, CprOptions{}), Error);
  EXPECT_THROW(parseCprMode("curved"), Error);
  EXPECT_EQ(parseCprMode("stretched"), CprMode::Stretched);
}

}  // namespace
}  // namespace viren::measure
