#include <gtest/gtest.h>

#include <cmath>

#include <vtkMatrix3x3.h>

#include "viren/core/ImageGeometry.h"
#include "viren/core/Volume.h"

using namespace viren;

namespace {
ImageGeometry obliqueGeometry() {
  ImageGeometry g;
  g.dimensions = {10, 20, 30};
  g.spacing = {0.7, 0.8, 1.25};
  g.origin = {-100.5, 20.25, 300};
  const double a = 30.0 * M_PI / 180.0;
  // Rotation about z by 30 degrees with the x axis mirrored.
  g.direction = {-std::cos(a), -std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1};
  return g;
}
}  // namespace

TEST(ImageGeometry, IdentityIndexToWorld) {
  ImageGeometry g;
  g.dimensions = {4, 5, 6};
  g.spacing = {0.5, 2, 3};
  g.origin = {1, 2, 3};
  const Vec3 w = g.indexToWorld({1, 2, 3});
  EXPECT_DOUBLE_EQ(w[0], 1.5);
  EXPECT_DOUBLE_EQ(w[1], 6);
  EXPECT_DOUBLE_EQ(w[2], 12);
}

TEST(ImageGeometry, ObliqueRoundTrip) {
  const ImageGeometry g = obliqueGeometry();
  for (Vec3 idx : {Vec3{0, 0, 0}, Vec3{9, 19, 29}, Vec3{1.5, 2.25, 7.75}, Vec3{-3, 40, 2}}) {
    const Vec3 w = g.indexToWorld(idx);
    const Vec3 back = g.worldToIndex(w);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(back[a], idx[a], 1e-9);
  }
}

TEST(ImageGeometry, ObliqueKnownVoxel) {
  const ImageGeometry g = obliqueGeometry();
  // Voxel (1,0,0) is one x-spacing along the first column of D.
  const Vec3 w = g.indexToWorld({1, 0, 0});
  EXPECT_NEAR(w[0], -100.5 - 0.7 * std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(w[1], 20.25 - 0.7 * std::sin(M_PI / 6), 1e-12);
  EXPECT_NEAR(w[2], 300, 1e-12);
  const Vec3 wk = g.indexToWorld({0, 0, 2});
  EXPECT_NEAR(wk[2], 302.5, 1e-12);
}

TEST(ImageGeometry, NearestIndexAndContains) {
  const ImageGeometry g = obliqueGeometry();
  const Vec3 w = g.indexToWorld({3.4, 7.6, 12.5001});
  const Index3 n = g.worldToNearestIndex(w);
  EXPECT_EQ(n, (Index3{3, 8, 13}));
  EXPECT_TRUE(g.contains(n));
  EXPECT_FALSE(g.contains({10, 0, 0}));
  EXPECT_FALSE(g.contains({0, -1, 0}));
  EXPECT_TRUE(g.containsContinuous({-0.5, 19.5, 0}));
  EXPECT_FALSE(g.containsContinuous({-0.51, 0, 0}));
}

TEST(ImageGeometry, ValidateRejectsBadGeometry) {
  ImageGeometry g = obliqueGeometry();
  EXPECT_EQ(g.validate(), "");
  g.spacing[1] = 0;
  EXPECT_NE(g.validate(), "");
  g = obliqueGeometry();
  g.dimensions[2] = 0;
  EXPECT_NE(g.validate(), "");
  g = obliqueGeometry();
  g.direction[0] = 2;
  EXPECT_NE(g.validate(), "");
  g.orthonormalizeDirection();
  EXPECT_EQ(g.validate(), "");
}

TEST(ImageGeometry, OrientationCode) {
  ImageGeometry g;
  g.dimensions = {1, 1, 1};
  EXPECT_EQ(orientationCode(g), "LPS");
  g.direction = {-1, 0, 0, 0, -1, 0, 0, 0, 1};
  EXPECT_EQ(orientationCode(g), "RAS");
  g.direction = {1, 0, 0, 0, 0, -1, 0, 1, 0};  // j -> S, k -> A
  EXPECT_EQ(orientationCode(g), "LSA");
  EXPECT_EQ(g.gridAxisClosestTo(2), 1);
}

TEST(ImageGeometry, InverseOfSingularThrows) {
  EXPECT_THROW(inverse(Mat3{1, 2, 3, 2, 4, 6, 0, 0, 1}), std::invalid_argument);
  const Mat3 m{2, 0, 0, 0, 4, 0, 1, 0, 1};
  const Mat3 id = matMul(m, inverse(m));
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(id[i], (i % 4 == 0) ? 1 : 0, 1e-12);
}

TEST(Volume, AllocatesAndSamples) {
  ImageGeometry g = obliqueGeometry();
  Volume v(g, ScalarType::Int16);
  auto* p = v.dataAs<std::int16_t>();
  for (std::int64_t k = 0; k < 30; ++k)
    for (std::int64_t j = 0; j < 20; ++j)
      for (std::int64_t i = 0; i < 10; ++i)
        p[i + 10 * (j + 20 * k)] = std::int16_t(i + 2 * j + 3 * k);
  EXPECT_EQ(v.byteSize(), 10u * 20 * 30 * 2);
  EXPECT_DOUBLE_EQ(v.valueAt(2, 3, 4), 2 + 6 + 12);
  EXPECT_NEAR(v.sampleLinear({2.5, 3, 4}, -1), 20.5, 1e-12);
  EXPECT_DOUBLE_EQ(v.sampleLinear({-2, 0, 0}, -1000), -1000);
  EXPECT_DOUBLE_EQ(v.sampleNearest({2.4, 3.6, 4}, 0), 2 + 8 + 12);
  auto [mn, mx] = v.range();
  EXPECT_DOUBLE_EQ(mn, 0);
  EXPECT_DOUBLE_EQ(mx, 9 + 38 + 87);
  // The vtkImageData carries the same geometry (VTK 9 direction matrix included).
  double o[3];
  v.image()->GetOrigin(o);
  EXPECT_DOUBLE_EQ(o[0], g.origin[0]);
  EXPECT_NEAR(v.image()->GetDirectionMatrix()->GetElement(0, 0), g.direction[0], 1e-15);
  Volume c = v.clone();
  c.dataAs<std::int16_t>()[0] = 77;
  EXPECT_EQ(v.dataAs<std::int16_t>()[0], 0);
}

TEST(Volume, RejectsEmptyGrid) {
  ImageGeometry g;
  g.dimensions = {0, 1, 1};
  EXPECT_THROW(Volume(g, ScalarType::UInt8), std::exception);
}

TEST(Volume, RangeIsOfTheFiniteValuesAndNonFiniteVoxelsAreCounted) {
  ImageGeometry g;
  g.dimensions = {4, 2, 1};
  for (ScalarType t : {ScalarType::Float32, ScalarType::Float64}) {
    Volume v(g, t);
    const double nan = std::nan(""), inf = INFINITY;
    const double values[8] = {nan, 3, -inf, 7, inf, -2, nan, 5};
    for (int i = 0; i < 8; ++i) {
      if (t == ScalarType::Float32)
        v.dataAs<float>()[i] = static_cast<float>(values[i]);
      else
        v.dataAs<double>()[i] = values[i];
    }
    EXPECT_EQ(v.range(), (std::pair<double, double>(-2, 7)));  // NaN first: no poisoned minmax
    EXPECT_EQ(v.nonFiniteCount(), 4);
    // No finite voxel at all: {0, 0}.
    Volume all(g, t);
    for (int i = 0; i < 8; ++i) {
      if (t == ScalarType::Float32)
        all.dataAs<float>()[i] = NAN;
      else
        all.dataAs<double>()[i] = NAN;
    }
    EXPECT_EQ(all.range(), (std::pair<double, double>(0, 0)));
    EXPECT_EQ(all.nonFiniteCount(), 8);
  }
  Volume ints(g, ScalarType::Int16);
  ints.dataAs<std::int16_t>()[3] = -7;
  EXPECT_EQ(ints.range(), (std::pair<double, double>(-7, 0)));
  EXPECT_EQ(ints.nonFiniteCount(), 0);
}
