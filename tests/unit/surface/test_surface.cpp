// Surface extraction (modules/surface/logic): area and volume of a ball on an anisotropic
// oblique grid against the analytic values, world placement, labels, reduction, smoothing,
// decimation, export and re-import in every format, bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include <vtkPolyData.h>

#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/surface/Surface.h"

using namespace viren;
using namespace viren::surface;

namespace {

constexpr double kPi = std::numbers::pi;

/// A ball of radius r mm centred at `centre` (world) on an oblique 0.8 x 0.7 x 1.3 mm grid,
/// label value `value`, plus a small cube of label 2 away from it.
Volume ballMask(double r, const Vec3& centre, std::uint8_t value = 1) {
  ImageGeometry g;
  g.dimensions = {60, 64, 40};
  g.spacing = {0.8, 0.7, 1.3};
  const double a = 0.4;
  g.direction = {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  g.origin = {-20, -25, -24};
  Volume m(g, ScalarType::UInt8);
  auto* p = m.dataAs<std::uint8_t>();
  for (std::int64_t k = 0; k < 40; ++k)
    for (std::int64_t j = 0; j < 64; ++j)
      for (std::int64_t i = 0; i < 60; ++i) {
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        const double d = std::hypot(w[0] - centre[0], w[1] - centre[1], w[2] - centre[2]);
        if (d <= r) p[i + 60 * (j + 64 * k)] = value;
        if (i >= 2 && i < 6 && j >= 2 && j < 6 && k >= 2 && k < 6) p[i + 60 * (j + 64 * k)] = 2;
      }
  return m;
}

Vec3 centroid(vtkPolyData* mesh) {
  Vec3 c{0, 0, 0};
  const vtkIdType n = mesh->GetNumberOfPoints();
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    mesh->GetPoint(i, p);
    for (int a = 0; a < 3; ++a) c[a] += p[a] / static_cast<double>(n);
  }
  return c;
}

}  // namespace

TEST(Surface, BallAreaVolumeAndWorldPlacement) {
  const double r = 10;
  const Vec3 centre{3, -2, 2};
  const Volume m = ballMask(r, centre);
  SurfaceOptions o;
  o.label = 1;
  const SurfaceResult s = extractSurface(m, o);
  const double area = 4 * kPi * r * r, volume = 4.0 / 3.0 * kPi * r * r * r / 1000.0;
  std::printf(
      "ball r 10 mm: %lld triangles, area %.1f mm2 (analytic %.1f), volume %.3f ml "
      "(analytic %.3f)\n",
      static_cast<long long>(s.triangles), s.areaMm2, area, s.volumeMl, volume);
  EXPECT_NEAR(s.areaMm2, area, 0.04 * area);
  EXPECT_NEAR(s.volumeMl, volume, 0.04 * volume);
  const Vec3 c = centroid(s.mesh);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(c[a], centre[a], 0.3);
  // Every point about r from the centre (smoothed voxel surface).
  for (vtkIdType i = 0; i < s.mesh->GetNumberOfPoints(); i += 7) {
    double p[3];
    s.mesh->GetPoint(i, p);
    EXPECT_NEAR(std::hypot(p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]), r, 1.0);
  }
  // Index space: the same mesh before the matrix, same measures.
  o.indexSpace = true;
  const SurfaceResult si = extractSurface(m, o);
  EXPECT_NEAR(si.areaMm2, s.areaMm2, 1e-6 * s.areaMm2);
  EXPECT_NEAR(centroid(si.mesh)[2], (centre[2] - m.geometry().origin[2]) / 1.3, 0.3);
}

TEST(Surface, ReductionSmoothingAndDecimationKeepTheShape) {
  const Volume m = ballMask(10, {3, -2, 2});
  SurfaceOptions o;
  o.label = 1;
  const SurfaceResult full = extractSurface(m, o);
  o.reduction = 2;
  const SurfaceResult half = extractSurface(m, o);
  o.reduction = 1;
  o.decimation = 0.8;
  const SurfaceResult dec = extractSurface(m, o);
  o.decimation = 0;
  o.smoothingIterations = 0;
  const SurfaceResult raw = extractSurface(m, o);
  std::printf(
      "triangles: full %lld, reduction 2 %lld, decimated 80 %% %lld; area raw %.1f vs "
      "smoothed %.1f mm2\n",
      static_cast<long long>(full.triangles), static_cast<long long>(half.triangles),
      static_cast<long long>(dec.triangles), raw.areaMm2, full.areaMm2);
  EXPECT_LT(half.triangles, full.triangles / 2);
  EXPECT_LT(dec.triangles, full.triangles / 3);
  EXPECT_NEAR(half.volumeMl, full.volumeMl, 0.06 * full.volumeMl);
  EXPECT_NEAR(dec.volumeMl, full.volumeMl, 0.03 * full.volumeMl);
  EXPECT_GT(raw.areaMm2, full.areaMm2 * 1.03);  // the voxel steps add area
}

TEST(Surface, LabelsAndBadInput) {
  const Volume m = ballMask(6, {3, -2, 2}, 3);
  SurfaceOptions o;
  o.label = 2;  // the small cube
  const SurfaceResult cube = extractSurface(m, o);
  EXPECT_GT(cube.volumeMl, 0.0);
  EXPECT_LT(cube.volumeMl, 0.15);  // 4 x 4 x 4 voxels of 0.73 mm^3 = 0.047 ml, rounded corners
  o.label = 0;                     // everything
  EXPECT_GT(extractSurface(m, o).volumeMl, extractSurface(m, {3}).volumeMl);
  o.label = 7;
  EXPECT_THROW(extractSurface(m, o), Error);
  o.label = 0;
  o.decimation = 0.99;
  EXPECT_THROW(extractSurface(m, o), Error);
  Volume empty(m.geometry(), ScalarType::UInt8);
  EXPECT_THROW(extractSurface(empty), Error);
}

TEST(Surface, ExportAndReimportEveryFormat) {
  const auto dir = viren::test::scratchDir("surface");
  const SurfaceResult s = extractSurface(ballMask(8, {0, 0, 0}), {1});
  for (const char* ext : {"stl", "obj", "ply", "vtp"}) {
    const std::string path = (dir / (std::string("ball.") + ext)).string();
    writeSurface(s.mesh, path);
    const auto back = readSurface(path);
    EXPECT_EQ(back->GetNumberOfPolys(), s.mesh->GetNumberOfPolys()) << ext;
    const Vec3 a = centroid(s.mesh), b = centroid(back);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], 0.05) << ext;
  }
  EXPECT_THROW(writeSurface(s.mesh, (dir / "ball.xyz").string()), Error);
  EXPECT_THROW(writeSurface(s.mesh, "/nonexistent-dir/ball.stl"), Error);
}
