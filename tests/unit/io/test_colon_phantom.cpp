// The "colon" phantom (modules/io/logic/Phantoms.h): an air-filled, tortuous, closed colon
// segment with haustral folds and polyps in a 40 HU wall and -100 HU fat, drawn from the layout
// colonLayout() returns, on straight, oblique and anisotropic grids.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

#include "viren/core/Error.h"
#include "viren/core/Volume.h"
#include "viren/io/Phantoms.h"

using namespace viren;

namespace {

Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 mul(const Vec3& a, double f) { return {a[0] * f, a[1] * f, a[2] * f}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

PhantomOptions colonOptions() {
  PhantomOptions o;
  o.kind = "colon";
  o.noiseHu = 0;
  return o;
}

/// Trilinear HU at a world point (fat outside the grid).
double hu(const Volume& v, const Vec3& w) {
  return v.sampleLinear(v.geometry().worldToIndex(w), -100);
}

/// Direction at `angle` around the curve at point q.
Vec3 around(const ColonLayout& c, std::size_t q, double angle) {
  return add(mul(c.frameNormal[q], std::cos(angle)), mul(c.frameBinormal[q], std::sin(angle)));
}

/// Distance from the curve point q along `dir` to the first point above -500 HU (0.05 mm steps).
double measuredRadius(const Volume& v, const ColonLayout& c, std::size_t q, const Vec3& dir) {
  for (double r = 0; r < 40; r += 0.05)
    if (hu(v, add(c.curveMm[q], mul(dir, r))) > -500) return r;
  return 40;
}

std::size_t pointAtArc(const ColonLayout& c, double arc) {
  std::size_t q = 0;
  while (q + 1 < c.arcMm.size() && c.arcMm[q] < arc) ++q;
  return q;
}

/// Distance from `p` to the segment [a, b].
double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = sub(b, a);
  const double t = std::clamp(dot(sub(p, a), ab) / dot(ab, ab), 0.0, 1.0);
  return norm(sub(p, add(a, mul(ab, t))));
}

/// True when the ray from the curve point q along dir (out to the fat) passes near a polyp.
bool nearPolyp(const ColonLayout& c, std::size_t q, const Vec3& dir) {
  const Vec3 end = add(c.curveMm[q], mul(dir, 30));
  for (const ColonPolyp& p : c.polyps)
    if (segmentDistance(p.centreMm, c.curveMm[q], end) < p.radiusMm + 1.5) return true;
  return false;
}

/// What the layout says is at world point p: -1000 air, 40 tissue, -100 fat, or 0 where p is
/// within `margin` mm of a boundary (not checked).
int expectedClass(const ColonLayout& c, const Vec3& p, double margin) {
  std::size_t best = 0;
  double d = 1e9;
  for (std::size_t q = 0; q < c.curveMm.size(); ++q) {
    const double e = norm(sub(p, c.curveMm[q]));
    if (e < d) d = e, best = q;
  }
  const Vec3 v = sub(p, c.curveMm[best]);
  const double theta = std::atan2(dot(v, c.frameBinormal[best]), dot(v, c.frameNormal[best]));
  double sdAir = d - colonLumenRadius(c, best, theta);
  for (const ColonPolyp& polyp : c.polyps)
    sdAir = std::max(sdAir, polyp.radiusMm - norm(sub(p, polyp.centreMm)));
  const double sdFat = d - c.radiusMm[best] - c.wallMm;
  if (std::abs(sdAir) < margin || std::abs(sdFat) < margin) return 0;
  if (sdAir < 0) return -1000;
  return sdFat < 0 ? 40 : -100;
}

/// The lumen's volume (ml) without folds and polyps: pi r^2 along the curve (a tube around a curve
/// whose curvature radius exceeds r) and the two half-ball caps.
double tubeMl(const ColonLayout& c) {
  double mm3 = 0;
  for (std::size_t q = 1; q < c.arcMm.size(); ++q) {
    const double r = (c.radiusMm[q] + c.radiusMm[q - 1]) / 2;
    mm3 += M_PI * r * r * (c.arcMm[q] - c.arcMm[q - 1]);
  }
  mm3 += 2 * M_PI / 3 * (std::pow(c.radiusMm.front(), 3) + std::pow(c.radiusMm.back(), 3));
  return mm3 / 1000;
}

int classOf(double value) {
  if (value < -900) return -1000;
  if (value > 30 && value < 50) return 40;
  if (value > -110 && value < -90) return -100;
  return 1;  // a mixture: wrong where a class is expected
}

}  // namespace

TEST(ColonPhantom, LayoutIsTortuousLongAndInsideTheGrid) {
  const PhantomOptions o = colonOptions();
  const ColonLayout c = colonLayout(o);
  EXPECT_DOUBLE_EQ(c.scale, 1.0);  // the default grid: 127 x 127 x 142.5 mm
  ASSERT_GT(c.curveMm.size(), 300u);
  EXPECT_EQ(colonCentreCurve(o).size(), c.curveMm.size());
  const double length = c.arcMm.back();
  EXPECT_GT(length, 170);
  EXPECT_LT(length, 210);
  for (std::size_t q = 1; q < c.curveMm.size(); ++q)
    EXPECT_NEAR(norm(sub(c.curveMm[q], c.curveMm[q - 1])), 0.5, 0.05) << q;
  // Never parallel to a world (= grid) axis; about 60 degrees from z.
  for (std::size_t q = 0; q < c.tangent.size(); ++q) {
    const Vec3& t = c.tangent[q];
    EXPECT_LT(std::max({std::abs(t[0]), std::abs(t[1]), std::abs(t[2])}), 0.95) << q;
    const double fromZ = std::acos(std::abs(t[2])) * 180 / M_PI;
    EXPECT_GT(fromZ, 50) << q;
    EXPECT_LT(fromZ, 70) << q;
  }
  // Curvature radius (tangent turn over 4 mm) of 28 mm or more: the tube does not fold onto
  // itself.
  double minRadius = 1e9;
  for (std::size_t q = 4; q + 4 < c.tangent.size(); ++q) {
    const double turn = norm(sub(c.tangent[q + 4], c.tangent[q - 4]));
    minRadius = std::min(minRadius, (c.arcMm[q + 4] - c.arcMm[q - 4]) / std::max(turn, 1e-12));
  }
  EXPECT_GT(minRadius, 28);
  // Lumen radius 15-22 mm; folds every 22 mm; two polyps of 5 and 4 mm.
  const auto [rmin, rmax] = std::minmax_element(c.radiusMm.begin(), c.radiusMm.end());
  EXPECT_GE(*rmin, 15 - 1e-9);
  EXPECT_LE(*rmax, 22 + 1e-9);
  EXPECT_LT(*rmax - *rmin, 7.01);
  EXPECT_GT(*rmax - *rmin, 5);
  EXPECT_GE(c.foldArcMm.size(), 8u);
  ASSERT_EQ(c.polyps.size(), 2u);
  EXPECT_DOUBLE_EQ(c.polyps[0].radiusMm, 5);
  EXPECT_DOUBLE_EQ(c.polyps[1].radiusMm, 4);
  // The organ (lumen + wall + the end caps) stays inside the grid.
  const Volume v = makePhantom(o);
  const ImageGeometry& g = v.geometry();
  for (std::size_t q = 0; q < c.curveMm.size(); ++q) {
    const double reach = c.radiusMm[q] + c.wallMm + 1;
    for (const Vec3 dir : {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, -1, 0},
                           Vec3{0, 0, 1}, Vec3{0, 0, -1}}) {
      const Vec3 idx = g.worldToIndex(add(c.curveMm[q], mul(dir, reach)));
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(idx[a], 0) << q;
        EXPECT_LE(idx[a], g.dimensions[a] - 1) << q;
      }
    }
  }
  EXPECT_THROW(colonLayout([] {
                 PhantomOptions bad = colonOptions();
                 bad.dimensions = {1, 10, 10};
                 return bad;
               }()),
               Error);
}

TEST(ColonPhantom, AirAlongTheCurveWallAroundItFatOutside) {
  const PhantomOptions o = colonOptions();
  const auto t0 = std::chrono::steady_clock::now();
  const Volume v = makePhantom(o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("colon phantom 128 x 128 x 96: %.3f s\n", seconds);
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  EXPECT_EQ(v.metadata().modality, "CT");
  const ColonLayout c = colonLayout(o);
  const ImageGeometry& g = v.geometry();
  for (std::size_t q = 0; q < c.curveMm.size(); ++q) {
    const Index3 n = g.worldToNearestIndex(c.curveMm[q]);
    ASSERT_TRUE(g.contains(n)) << q;
    EXPECT_EQ(v.valueAt(n[0], n[1], n[2]), -1000) << q;
  }
  // Around the curve (every 5 mm, 8 directions): air inside, wall at the middle of the wall
  // (just outside the lumen, which the folds narrow), fat beyond, wherever the layout says so:
  // checked at the voxel centre nearest to each probe, unless it lies within 0.6 voxel of a
  // boundary (the partial-volume band is one voxel wide).
  int air = 0, wall = 0, fat = 0;
  for (std::size_t q = 0; q < c.curveMm.size(); q += 10)
    for (int a = 0; a < 8; ++a) {
      const Vec3 dir = around(c, q, a * M_PI / 4);
      for (double r : {c.radiusMm[q] - 7, c.radiusMm[q] + c.wallMm / 2, c.radiusMm[q] + 7}) {
        const Index3 n = g.worldToNearestIndex(add(c.curveMm[q], mul(dir, r)));
        ASSERT_TRUE(g.contains(n));
        const Vec3 x = g.indexToWorld({double(n[0]), double(n[1]), double(n[2])});
        const int expected = expectedClass(c, x, 0.6);
        if (expected == 0) continue;
        EXPECT_EQ(v.valueAt(n[0], n[1], n[2]), expected)
            << "point " << q << " angle " << a << " r " << r;
        air += expected == -1000;
        wall += expected == 40;
        fat += expected == -100;
      }
    }
  EXPECT_GT(air, 250);  // of 312 probes each
  EXPECT_GT(wall, 250);
  EXPECT_GT(fat, 250);
  // The grid's faces are fat only.
  const auto& d = g.dimensions;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        if (i != 0 && j != 0 && k != 0 && i != d[0] - 1 && j != d[1] - 1 && k != d[2] - 1) continue;
        ASSERT_EQ(v.valueAt(i, j, k), -100) << i << " " << j << " " << k;
      }
}

TEST(ColonPhantom, LumenIsOneClosedObjectFromEndToEnd) {
  const PhantomOptions o = colonOptions();
  const Volume v = makePhantom(o);
  const ColonLayout c = colonLayout(o);
  const ImageGeometry& g = v.geometry();
  const auto& d = g.dimensions;
  const std::int64_t n = g.voxelCount();
  const auto* p = v.dataAs<std::int16_t>();
  std::vector<std::uint8_t> reached(static_cast<std::size_t>(n), 0);
  std::int64_t airVoxels = 0;
  for (std::int64_t i = 0; i < n; ++i) airVoxels += p[i] < -500;
  // Flood (6-connected) through voxels below -500 HU from the first curve point.
  const Index3 s = g.worldToNearestIndex(c.curveMm.front());
  std::deque<Index3> queue{s};
  reached[s[0] + d[0] * (s[1] + d[1] * s[2])] = 1;
  std::int64_t count = 0;
  bool touchesFace = false;
  while (!queue.empty()) {
    const Index3 x = queue.front();
    queue.pop_front();
    ++count;
    for (int a = 0; a < 3; ++a) touchesFace |= x[a] == 0 || x[a] == d[a] - 1;
    for (int a = 0; a < 3; ++a)
      for (int step : {-1, 1}) {
        Index3 y = x;
        y[a] += step;
        if (!g.contains(y)) continue;
        const std::int64_t iy = y[0] + d[0] * (y[1] + d[1] * y[2]);
        if (reached[iy] || p[iy] >= -500) continue;
        reached[iy] = 1;
        queue.push_back(y);
      }
  }
  for (std::size_t q = 0; q < c.curveMm.size(); ++q) {
    const Index3 x = g.worldToNearestIndex(c.curveMm[q]);
    ASSERT_TRUE(reached[x[0] + d[0] * (x[1] + d[1] * x[2])]) << "curve point " << q;
  }
  EXPECT_FALSE(touchesFace);    // closed at both ends
  EXPECT_EQ(count, airVoxels);  // one object: every air voxel is in the lumen
  const double ml = count * g.spacing[0] * g.spacing[1] * g.spacing[2] / 1000;
  // The tube without folds (about 240 ml); the folds take some 6 ml, the polyps under 1 ml.
  const double tube = tubeMl(c);
  std::printf("colon lumen: %.1f ml (tube without folds %.1f ml), %.1f mm long\n", ml, tube,
              c.arcMm.back());
  EXPECT_GT(ml, tube - 12);
  EXPECT_LT(ml, tube - 2);
  // The caps: beyond either end of the curve, past the radius, there is wall.
  for (bool last : {false, true}) {
    const std::size_t q = last ? c.curveMm.size() - 1 : 0;
    const Vec3 out = mul(c.tangent[q], last ? 1 : -1);
    EXPECT_LT(hu(v, add(c.curveMm[q], mul(out, c.radiusMm[q] - 2))), -900);
    EXPECT_NEAR(hu(v, add(c.curveMm[q], mul(out, c.radiusMm[q] + c.wallMm / 2))), 40, 15);
  }
}

TEST(ColonPhantom, HaustralFoldsNarrowTheLumenInSemiLunarBands) {
  const PhantomOptions o = colonOptions();
  const Volume v = makePhantom(o);
  const ColonLayout c = colonLayout(o);
  int checked = 0;
  for (std::size_t f = 0; f < c.foldArcMm.size(); ++f) {
    const std::size_t q = pointAtArc(c, c.foldArcMm[f]);
    const Vec3 dir = around(c, q, c.foldAngleRad[f]);
    const double atFold = measuredRadius(v, c, q, dir);
    EXPECT_NEAR(atFold, colonLumenRadius(c, q, c.foldAngleRad[f]), 0.8) << "fold " << f;
    EXPECT_NEAR(c.radiusMm[q] - atFold, c.foldDepthMm, 0.8) << "fold " << f;
    // The same direction 7 mm before and after the crest: the lumen is 4-6 mm wider.
    for (double offset : {-7.0, 7.0}) {
      const std::size_t qb = pointAtArc(c, c.foldArcMm[f] + offset);
      const Vec3 dirB = around(c, qb, c.foldAngleRad[f]);
      if (nearPolyp(c, qb, dirB)) continue;
      const double between = measuredRadius(v, c, qb, dirB);
      EXPECT_NEAR(between, c.radiusMm[qb], 0.8) << "fold " << f << " offset " << offset;
      EXPECT_NEAR(between - atFold, c.foldDepthMm + c.radiusMm[qb] - c.radiusMm[q], 1.0)
          << "fold " << f;
      ++checked;
    }
    // Semi-lunar: opposite the deepest point the fold is absent.
    const Vec3 opposite = around(c, q, c.foldAngleRad[f] + M_PI);
    if (!nearPolyp(c, q, opposite)) {
      EXPECT_NEAR(measuredRadius(v, c, q, opposite), c.radiusMm[q], 0.8) << "fold " << f;
    }
  }
  EXPECT_GE(checked, 12);
}

TEST(ColonPhantom, PolypsSitOnTheWallAndProtrudeIntoTheLumen) {
  const PhantomOptions o = colonOptions();
  const Volume v = makePhantom(o);
  const ColonLayout c = colonLayout(o);
  for (const ColonPolyp& polyp : c.polyps) {
    const std::size_t q = pointAtArc(c, polyp.arcMm);
    EXPECT_NEAR(hu(v, polyp.centreMm), 40, 5);
    // Towards the polyp the lumen ends 1.3 radii early; 90 degrees away it does not.
    const double r = measuredRadius(v, c, q, polyp.direction);
    EXPECT_NEAR(r, c.radiusMm[q] - 1.3 * polyp.radiusMm, 0.8);
    const double theta = std::atan2(dot(polyp.direction, c.frameBinormal[q]),
                                    dot(polyp.direction, c.frameNormal[q]));
    EXPECT_NEAR(measuredRadius(v, c, q, around(c, q, theta + M_PI / 2)), c.radiusMm[q], 0.8);
    // Air around the tip, tissue from the tip to the wall (attached, no gap).
    EXPECT_LT(hu(v, sub(polyp.centreMm, mul(polyp.direction, polyp.radiusMm + 1.5))), -900);
    for (double t = -polyp.radiusMm + 2; t <= 0.3 * polyp.radiusMm + c.wallMm - 2; t += 0.25)
      EXPECT_GT(hu(v, add(polyp.centreMm, mul(polyp.direction, t))), 0) << t;
  }
}

TEST(ColonPhantom, ObliqueAnisotropicGridsSampleTheSameWorldColon) {
  PhantomOptions a = colonOptions();
  a.dimensions = {100, 90, 80};
  a.spacing = {1.3, 1.45, 1.9};
  a.origin = {12, -30, 40};
  PhantomOptions b = a;
  b.oblique = true;
  const Volume va = makePhantom(a), vb = makePhantom(b);
  EXPECT_LT(determinant(vb.geometry().direction), 0);  // rotated and mirrored
  const ColonLayout ca = colonLayout(a), cb = colonLayout(b);
  ASSERT_EQ(ca.curveMm.size(), cb.curveMm.size());
  EXPECT_NEAR(ca.scale, 99 * 1.3 / 127, 1e-12);  // the narrowest extent sets the scale
  Vec3 mean{0, 0, 0};
  for (std::size_t q = 0; q < ca.curveMm.size(); ++q) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ca.curveMm[q][k], cb.curveMm[q][k], 1e-9);
    mean = add(mean, mul(ca.curveMm[q], 1.0 / ca.curveMm.size()));
  }
  // The helix winds about the vertical through the origin.
  EXPECT_NEAR(mean[0], 12, 3);
  EXPECT_NEAR(mean[1], -30, 3);
  EXPECT_NEAR(mean[2], 40, 1);
  for (const Volume* v : {&va, &vb}) {
    for (std::size_t q = 0; q < ca.curveMm.size(); q += 5) {
      const Vec3 idx = v->geometry().worldToIndex(ca.curveMm[q]);
      ASSERT_TRUE(v->geometry().containsContinuous(idx)) << q;
      EXPECT_LT(v->sampleLinear(idx, 0), -900) << q;
    }
    // World points around the curve: the class the layout gives, on both grids.
    int checked = 0;
    for (std::size_t q = 0; q < ca.curveMm.size(); q += 17)
      for (int k = 0; k < 6; ++k)
        for (double r : {0.5, 0.85, 1.05, 1.3}) {
          const Vec3 p =
              add(ca.curveMm[q], mul(around(ca, q, k * 1.1 + q * 0.01), r * ca.radiusMm[q]));
          const int expected = expectedClass(ca, p, 2.2);  // > one voxel diagonal + blend
          if (expected == 0) continue;
          EXPECT_EQ(classOf(hu(*v, p)), expected) << q << " " << k << " " << r;
          ++checked;
        }
    EXPECT_GT(checked, 300);
  }
  // The lumen's volume in ml does not depend on the grid's orientation.
  auto airMl = [](const Volume& v) {
    std::int64_t n = 0;
    for (std::int64_t i = 0; i < v.geometry().voxelCount(); ++i)
      n += v.dataAs<std::int16_t>()[i] < -500;
    const Vec3& s = v.geometry().spacing;
    return n * s[0] * s[1] * s[2] / 1000;
  };
  const double mlA = airMl(va), mlB = airMl(vb);
  EXPECT_NEAR(mlA, mlB, 0.02 * mlA);
  EXPECT_GT(mlA, tubeMl(ca) - 12);
  EXPECT_LT(mlA, tubeMl(ca) - 2);
}

TEST(ColonPhantom, NoiseFollowsTheSeed) {
  PhantomOptions o = colonOptions();
  o.dimensions = {64, 64, 72};
  o.spacing = {2, 2, 2};
  o.noiseHu = 20;
  const Volume a = makePhantom(o), b = makePhantom(o);
  o.seed = 7;
  const Volume c = makePhantom(o);
  const std::int64_t n = a.geometry().voxelCount();
  const auto *pa = a.dataAs<std::int16_t>(), *pb = b.dataAs<std::int16_t>(),
             *pc = c.dataAs<std::int16_t>();
  EXPECT_TRUE(std::equal(pa, pa + n, pb));
  EXPECT_FALSE(std::equal(pa, pa + n, pc));
  // The grid's faces are fat: mean -100 HU, standard deviation 20 HU.
  double sum = 0, sum2 = 0;
  int count = 0;
  for (std::int64_t j = 0; j < 64; ++j)
    for (std::int64_t i = 0; i < 64; ++i) {
      const double x = a.valueAt(i, j, 0);
      sum += x;
      sum2 += x * x;
      ++count;
    }
  const double mean = sum / count, sd = std::sqrt(sum2 / count - mean * mean);
  EXPECT_NEAR(mean, -100, 2);
  EXPECT_NEAR(sd, 20, 2);
}

TEST(ColonPhantom, UnknownKindNamesTheKinds) {
  PhantomOptions o;
  o.kind = "liver";
  try {
    makePhantom(o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("colon"), std::string::npos) << e.what();
  }
  const auto kinds = phantomKinds();
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "colon"), kinds.end());
}

TEST(ColonPhantom, FineGridTiming) {
  PhantomOptions o = colonOptions();
  o.dimensions = {160, 160, 180};
  o.spacing = {0.8, 0.8, 0.8};
  o.noiseHu = 20;
  const auto t0 = std::chrono::steady_clock::now();
  const Volume v = makePhantom(o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("colon phantom 160 x 160 x 180 at 0.8 mm: %.3f s\n", seconds);
  const ColonLayout c = colonLayout(o);
  EXPECT_NEAR(c.scale, 1.0, 0.01);
  EXPECT_LT(hu(v, c.curveMm[c.curveMm.size() / 2]), -900);
}
