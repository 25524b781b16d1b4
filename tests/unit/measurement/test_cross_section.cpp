// Cross-sections, the lumen profile and stenosis grading against analytic truth: circular and
// elliptical tubes and a Gaussian narrowing of known degree, on isotropic, anisotropic, oblique
// and mirrored grids. The errors are printed (the closing note's table) and asserted against the
// issue's aim: every diameter within one voxel and 5 %, the stenosis degree within 5 points.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "MeasurePhantoms.h"
#include "viren/core/Error.h"
#include "viren/measure/CrossSection.h"
#include "viren/measure/Profile.h"

namespace viren::measure {
namespace {

constexpr double kPi = 3.14159265358979323846;
using test::Grid;

double voxelSize(const Volume& v) {
  const Vec3& s = v.geometry().spacing;
  return std::max({s[0], s[1], s[2]});
}

// Both parts of the aim: within one (largest) voxel and within 5 % of the truth.
void expectDiameter(double measured, double truth, double voxel, const char* what) {
  EXPECT_LE(std::abs(measured - truth), voxel) << what << ": " << measured << " vs " << truth;
  EXPECT_LE(std::abs(measured - truth), 0.05 * truth)
      << what << ": " << measured << " vs " << truth;
}

class TubeGrids : public ::testing::TestWithParam<Grid> {};

TEST_P(TubeGrids, CircularTubeDiametersAreSubVoxel) {
  const double r = 7.3;
  const Volume mask = test::ellipticTube(
      test::phantomGeometry(GetParam(), 22, 40), [&](double) { return r; },
      [&](double) { return r; }, 18);
  const LumenProfile p = computeProfile(mask, {{0, 0, -12}, {0, 0, 12}}, {});
  ASSERT_EQ(p.samples.size(), 25u);
  double worst = 0, each[4] = {0, 0, 0, 0};
  for (const ProfileSample& s : p.samples) {
    const CrossSection& c = s.section;
    expectDiameter(c.equivalentDiameterMm, 2 * r, voxelSize(mask), "equivalent");
    expectDiameter(c.minDiameterMm, 2 * r, voxelSize(mask), "min Feret");
    expectDiameter(c.maxDiameterMm, 2 * r, voxelSize(mask), "max Feret");
    expectDiameter(c.inscribedDiameterMm, 2 * r, voxelSize(mask), "inscribed");
    EXPECT_NEAR(c.perimeterMm, 2 * kPi * r, 0.08 * 2 * kPi * r);
    const double d[4] = {c.equivalentDiameterMm, c.minDiameterMm, c.maxDiameterMm,
                         c.inscribedDiameterMm};
    for (int k = 0; k < 4; ++k) each[k] = std::max(each[k], std::abs(d[k] - 2 * r));
    worst = std::max({worst, each[0], each[1], each[2], each[3]});
  }
  std::printf(
      "[ measure  ] circle r=%.1f mm, %s grid (voxel %.2f mm): worst error equivalent %.3f, min "
      "Feret %.3f, max Feret %.3f, inscribed %.3f mm (worst %.2f voxel, %.1f %%)\n",
      r, test::gridName(GetParam()), voxelSize(mask), each[0], each[1], each[2], each[3],
      worst / voxelSize(mask), 100 * worst / (2 * r));
}

TEST_P(TubeGrids, EllipticalTubeFeretAndInscribedDiameters) {
  const double a = 11.3, b = 7.1;
  const Volume mask = test::ellipticTube(
      test::phantomGeometry(GetParam(), 30, 40), [&](double) { return a; },
      [&](double) { return b; }, 18);
  const LumenProfile p = computeProfile(mask, {{0, 0, -10}, {0, 0, 10}}, {});
  double worst = 0, each[3] = {0, 0, 0};
  for (const ProfileSample& s : p.samples) {
    const CrossSection& c = s.section;
    expectDiameter(c.maxDiameterMm, 2 * a, voxelSize(mask), "max Feret");
    expectDiameter(c.minDiameterMm, 2 * b, voxelSize(mask), "min Feret");
    expectDiameter(c.inscribedDiameterMm, 2 * b, voxelSize(mask), "inscribed");
    expectDiameter(c.equivalentDiameterMm, 2 * std::sqrt(a * b), voxelSize(mask), "equivalent");
    EXPECT_NEAR(c.areaMm2, kPi * a * b, 0.05 * kPi * a * b);
    // The calipers' end points are on the section, and the max caliper along the major axis x.
    const Vec3 m0 = c.toWorld(c.feret.maxCaliper[0]), m1 = c.toWorld(c.feret.maxCaliper[1]);
    EXPECT_NEAR(std::abs(m0[0] - m1[0]), 2 * a, voxelSize(mask));
    EXPECT_NEAR(distance(c.toWorld(c.feret.minCaliper[0]), c.toWorld(c.feret.minCaliper[1])),
                c.minDiameterMm, 1e-9);
    each[0] = std::max(each[0], std::abs(c.maxDiameterMm - 2 * a));
    each[1] = std::max(each[1], std::abs(c.minDiameterMm - 2 * b));
    each[2] = std::max(each[2], std::abs(c.inscribedDiameterMm - 2 * b));
    worst = std::max({worst, each[0], each[1], each[2]});
  }
  std::printf(
      "[ measure  ] ellipse %.1f x %.1f mm, %s grid: worst error max Feret %.3f, min Feret %.3f, "
      "inscribed %.3f mm (worst %.2f voxel)\n",
      a, b, test::gridName(GetParam()), each[0], each[1], each[2], worst / voxelSize(mask));
}

TEST_P(TubeGrids, GaussianStenosisDegreeAndPosition) {
  const double r = 7.3, depth = 0.5, sigma = 3, z0 = 4;
  auto radius = [&](double z) {
    return r * (1 - depth * std::exp(-(z - z0) * (z - z0) / (2 * sigma * sigma)));
  };
  const Volume mask =
      test::ellipticTube(test::phantomGeometry(GetParam(), 22, 64), radius, radius, 31);
  ProfileOptions o;
  o.stepMm = 0.5;
  const LumenProfile p = computeProfile(mask, {{0, 0, -26}, {0, 0, 26}}, o);
  ASSERT_EQ(p.stenoses.size(), 1u) << "one narrowing";
  const Stenosis& st = p.stenoses.front();
  EXPECT_NEAR(st.sMm, z0 + 26, 1.0);
  EXPECT_NEAR(st.pointMm[2], z0, 1.0);
  EXPECT_NEAR(st.diameterStenosisPercent, 100 * depth, 5.0);
  EXPECT_NEAR(st.areaStenosisPercent, 100 * (1 - (1 - depth) * (1 - depth)), 5.0);
  EXPECT_NEAR(st.referenceDiameterMm, 2 * r, voxelSize(mask));
  std::printf(
      "[ measure  ] Gaussian stenosis %.0f %% (area %.0f %%), %s grid: measured %.1f %% "
      "(area %.1f %%) at z=%.2f mm\n",
      100 * depth, 100 * (1 - (1 - depth) * (1 - depth)), test::gridName(GetParam()),
      st.diameterStenosisPercent, st.areaStenosisPercent, st.pointMm[2]);
}

INSTANTIATE_TEST_SUITE_P(Grids, TubeGrids,
                         ::testing::Values(Grid::Isotropic, Grid::Anisotropic, Grid::Oblique,
                                           Grid::ObliqueMirrored),
                         [](const auto& info) {
                           std::string n = test::gridName(info.param);
                           for (char& c : n) c = c == '-' ? '_' : c;
                           return n;
                         });

TEST(Stenosis, BelowThresholdIsNotReportedAndReferencePointsGradeBetweenThem) {
  const double r = 6;
  auto radius = [&](double z) { return r * (1 - 0.12 * std::exp(-z * z / 18)); };
  const Volume mask =
      test::ellipticTube(test::phantomGeometry(Grid::Isotropic, 20, 60), radius, radius, 29);
  ProfileOptions o;
  const LumenProfile p = computeProfile(mask, {{0, 0, -24}, {0, 0, 24}}, o);
  EXPECT_TRUE(p.stenoses.empty()) << "a 12 % narrowing is below the 20 % default";
  StenosisOptions user;
  user.referenceS = {10, 38};  // z = -14 and z = 14, healthy
  const std::vector<Stenosis> s = findStenoses(p.samples, user);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].pointMm[2], 0, 1.0);
  EXPECT_NEAR(s[0].diameterStenosisPercent, 12, 4.0);
  StenosisOptions low;
  low.minStenosisPercent = 8;
  EXPECT_EQ(findStenoses(p.samples, low).size(), 1u);
}

TEST(CrossSection, KeepsOnlyTheRegionOfThePathPoint) {
  // Two parallel tubes 20 mm apart: the plane through one must not measure the other.
  const ImageGeometry g = test::phantomGeometry(Grid::Isotropic, 48, 30);
  Volume mask(g, ScalarType::UInt8);
  std::uint8_t* p = mask.dataAs<std::uint8_t>();
  const auto& d = g.dimensions;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        const bool a = std::hypot(w[0] + 10, w[1]) <= 5, b = std::hypot(w[0] - 10, w[1]) <= 7;
        p[i + d[0] * (j + d[1] * k)] = a || b ? 1 : 0;
      }
  const LinearSampler s(mask);
  const CrossSection c = measureCrossSection(s, {-10, 0, 0}, {0, 0, 1}, {1, 0, 0});
  ASSERT_TRUE(c.inObject);
  EXPECT_NEAR(c.equivalentDiameterMm, 10, 0.5);
  EXPECT_EQ(c.contours.size(), 1u);
}

TEST(Profile, RefusesAPathOutsideTheObject) {
  const Volume mask = test::ellipticTube(
      test::phantomGeometry(Grid::Isotropic, 20, 40), [](double) { return 5.0; },
      [](double) { return 5.0; }, 18);
  try {
    computeProfile(mask, {{0, 0, -10}, {9, 0, 10}}, {});  // ends 4 mm outside the wall
    FAIL() << "a path leaving the object must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("leaves the mask's object"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(computeProfile(mask, {{0, 0, 0}, {0, 0, 0}}, {}), Error);
  ProfileOptions zero;
  zero.stepMm = 0;
  EXPECT_THROW(computeProfile(mask, {{0, 0, -5}, {0, 0, 5}}, zero), Error);
}

TEST(Feret, RectangleAndTriangleAreExact) {
  const Feret f = feretDiameters({{0, 0}, {4, 0}, {4, 3}, {0, 3}, {2, 1}});
  EXPECT_NEAR(f.maxMm, 5, 1e-12);
  EXPECT_NEAR(f.minMm, 3, 1e-12);
  EXPECT_NEAR(polygonArea({{0, 0}, {4, 0}, {4, 3}, {0, 3}}), 12, 1e-12);
  EXPECT_NEAR(polygonArea({{0, 0}, {0, 3}, {4, 3}, {4, 0}}), -12, 1e-12);
  EXPECT_NEAR(polygonPerimeter({{0, 0}, {4, 0}, {4, 3}, {0, 3}}), 14, 1e-12);
  // Equilateral triangle of side 2: width = its height sqrt(3).
  const Feret t = feretDiameters({{0, 0}, {2, 0}, {1, std::sqrt(3.0)}});
  EXPECT_NEAR(t.minMm, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(t.maxMm, 2, 1e-12);
}

TEST(Profile, JsonAndCsvHoldTheContractFields) {
  const Volume mask = test::ellipticTube(
      test::phantomGeometry(Grid::Isotropic, 20, 30), [](double) { return 5.0; },
      [](double) { return 5.0; }, 14);
  const LumenProfile p = computeProfile(mask, {{0, 0, -5}, {0, 0, 5}}, {});
  const std::string j = profileToJson(p);
  for (const char* key :
       {"\"length_mm\"", "\"samples\"", "\"stenoses\"", "\"s_mm\"", "\"point_mm\"", "\"tangent\"",
        "\"area_mm2\"", "\"perimeter_mm\"", "\"equivalent_diameter_mm\"", "\"min_diameter_mm\"",
        "\"max_diameter_mm\"", "\"inscribed_diameter_mm\""})
    EXPECT_NE(j.find(key), std::string::npos) << key;
  const std::string csv = profileToCsv(p);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "s_mm,point_mm_x,point_mm_y,point_mm_z,tangent_x,tangent_y,tangent_z,area_mm2,"
            "perimeter_mm,equivalent_diameter_mm,min_diameter_mm,max_diameter_mm,"
            "inscribed_diameter_mm");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 11);
}

}  // namespace
}  // namespace viren::measure
