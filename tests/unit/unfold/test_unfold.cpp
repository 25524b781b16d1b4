// The unfolded views against analytic volumes: a straight tube with a bump at a known arc length
// and angle (on an axis-aligned and on an oblique, anisotropic grid), a helical tube with a ridge
// that runs straight along it (the unfolding must not twist), an ellipsoid cavity whose six
// distances tell the cube's faces apart, and the threads, progress and cancel.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "viren/core/Error.h"
#include "viren/coverage/Unfold.h"
#include "viren/io/Phantoms.h"

namespace viren::coverage {
namespace {

/// A float volume with value(world) at every voxel centre.
Volume makeVolume(const ImageGeometry& g, const std::function<double(const Vec3&)>& value) {
  Volume v(g, ScalarType::Float32);
  float* p = v.dataAs<float>();
  const auto& d = g.dimensions;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        p[i + d[0] * (j + d[1] * k)] =
            static_cast<float>(value(g.indexToWorld({double(i), double(j), double(k)})));
  return v;
}

/// Air inside distance r of the wall's surface at `wallR`, tissue (40 HU) beyond, with a linear
/// 1 mm partial-volume ramp across it (so the trilinear level is sub-voxel).
double airWall(double r, double wallR) {
  return -1000 + 1040 * std::clamp(r - wallR + 0.5, 0.0, 1.0);
}

/// A grid of `dims` voxels of `spacing` centred on `centre`, rotated by `angle` about the axis
/// (1, 1, 1) when oblique.
ImageGeometry grid(std::array<std::int64_t, 3> dims, Vec3 spacing, Vec3 centre, bool oblique) {
  ImageGeometry g;
  g.dimensions = dims;
  g.spacing = spacing;
  if (oblique) {
    // Rotation by 0.5 rad about (1,1,1)/sqrt(3) (Rodrigues), then mirrored in x.
    const double a = 0.5, c = std::cos(a), s = std::sin(a), t = 1 - c, u = 1 / std::sqrt(3.0);
    g.direction = {-(c + u * u * t),     u * u * t - u * s, u * u * t + u * s,
                   -(u * u * t + u * s), c + u * u * t,     u * u * t - u * s,
                   -(u * u * t - u * s), u * u * t + u * s, c + u * u * t};
  }
  g.origin = {0, 0, 0};
  const Vec3 c = g.worldCenter();
  g.origin = sub(centre, c);
  return g;
}

double angleDiff(double a, double b) {
  double d = std::fmod(a - b, 2 * M_PI);
  if (d > M_PI) d -= 2 * M_PI;
  if (d < -M_PI) d += 2 * M_PI;
  return d;
}

struct BumpCase {
  bool oblique;
};

class StraightTube : public ::testing::TestWithParam<BumpCase> {};

// A straight tube (radius 10 mm) along an oblique world direction with a ball (radius 3.5 mm) on
// its wall at arc length 31 mm and 100 degrees from the frame's normal: the unfolded image's
// nearest wall is the ball's top, at the row of 31 mm and the column of 100 degrees, and the rest
// of the wall lies at 10 mm from the path.
TEST_P(StraightTube, BumpAppearsAtItsRowAndColumn) {
  const bool oblique = GetParam().oblique;
  const Vec3 axis = [] {
    const Vec3 a{0.3, -0.2, 1.0};
    return scale(a, 1 / norm(a));
  }();
  const Vec3 start = scale(axis, -30), end = scale(axis, 30);
  const nav::PathFrames path({start, end});
  const double sBump = 31, thetaBump = 100 * M_PI / 180, R = 10, ballR = 3.5;
  const nav::PathFrame f = path.at(sBump);
  const Vec3 n = nav::fromGlm(f.normal), b = nav::fromGlm(glm::cross(f.tangent, f.normal));
  const Vec3 dir = add(scale(n, std::cos(thetaBump)), scale(b, std::sin(thetaBump)));
  const Vec3 ball = add(nav::fromGlm(f.position), scale(dir, R));
  const Vec3 spacing = oblique ? Vec3{0.7, 0.9, 1.3} : Vec3{0.8, 0.8, 0.8};
  const std::array<std::int64_t, 3> dims =
      oblique ? std::array<std::int64_t, 3>{110, 86, 66} : std::array<std::int64_t, 3>{56, 56, 90};
  const ImageGeometry g = grid(dims, spacing, {0, 0, 0}, oblique);
  const Volume ct = makeVolume(g, [&](const Vec3& p) {
    const double along = dot(p, axis);
    const double r = norm(sub(p, scale(axis, along)));
    const double tube = airWall(r, R);
    const double inBall = airWall(ballR, distance(p, ball));  // tissue inside the ball
    return std::max(tube, inBall);
  });
  const int W = 180, H = 61;  // 1 mm per row over the 60 mm path
  const UnfoldImage img = unfoldCylindrical(ct, path, W, H);
  ASSERT_EQ(img.width, W);
  ASSERT_EQ(img.height, H);
  ASSERT_EQ(img.rowS.size(), static_cast<std::size_t>(H));
  EXPECT_NEAR(img.rowS.back(), 60, 1e-9);
  // Every ray meets the wall, at 10 mm (the level lies 0.12 mm inside the ramp's middle) except
  // on the ball.
  EXPECT_EQ(img.hitFraction(), 1.0);
  int bestR = -1, bestC = -1, onTube = 0, checked = 0, onBall = 0;
  double nearest = 1e9, rowSum = 0, colSum = 0;
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const Vec3 p = nav::fromGlm(path.at(img.rowS[r]).position);
      const double d = distance(img.hit(c, r), p);
      if (d < nearest) {
        nearest = d;
        bestR = r;
        bestC = c;
      }
      if (d < R - 1) {  // the ball stands out of the wall here
        ++onBall;
        rowSum += r;
        colSum += c;
      }
      if (distance(img.hit(c, r), ball) > ballR + 1.5) {
        ++checked;
        if (std::abs(d - (R - 0.12)) < 0.3) ++onTube;
      }
    }
  EXPECT_GT(checked, W * H / 2);
  EXPECT_GT(onTube, checked * 98 / 100);
  EXPECT_NEAR(nearest, R - ballR - 0.12, 0.4);
  // The ball's pixels are centred on its row and column (it spans about 6 rows and 36
  // columns); the nearest is its top.
  ASSERT_GT(onBall, 20);
  EXPECT_NEAR(rowSum / onBall, sBump, 0.5);
  EXPECT_NEAR(colSum / onBall, thetaBump / (2 * M_PI) * W, 0.5);
  EXPECT_NEAR(bestR, sBump, 1.01);
  EXPECT_NEAR(bestC, thetaBump / (2 * M_PI) * W, 3.01);
  // The shading: the ball's top faces the ray (bright), its flanks do not (darker).
  const auto shade = [&](int c, int r) {
    return img.rgb[(static_cast<std::size_t>(r) * W + c) * 3];
  };
  EXPECT_GT(shade(bestC, bestR), shade(bestC, bestR + 3) + 20);
}

INSTANTIATE_TEST_SUITE_P(Grids, StraightTube, ::testing::Values(BumpCase{false}, BumpCase{true}),
                         [](const auto& info) {
                           return info.param.oblique ? "ObliqueAnisotropic" : "AxisAligned";
                         });

// A helical tube (one turn, radius 20 mm, rise 8 mm per radian: torsion 0.017 per mm, so a
// Frenet frame turns by 2.3 rad about the tangent over its 135 mm) with a ridge 2 mm high that
// runs straight along it: straight in the sense of the rotation-minimising frame, transported
// here independently of PathFrames (small rotations of the normal taking each tangent to the
// next). The unfolded ridge stays in one column from end to end.
TEST(Unfold, HelixDoesNotTwist) {
  const double a = 20, c = 8, R = 8, ridgeAngle = 1.2, ridgeHalfWidth = 0.35, ridgeHeight = 2;
  auto helix = [&](double phi) { return Vec3{a * std::cos(phi), a * std::sin(phi), c * phi}; };
  auto tangentAt = [&](double phi) {
    const Vec3 t{-a * std::sin(phi), a * std::cos(phi), c};
    return scale(t, 1 / norm(t));
  };
  std::vector<Vec3> points;
  for (int k = 0; k <= 135; ++k) points.push_back(helix(2 * M_PI * k / 135));
  const nav::PathFrames path(points);
  // The rotation-minimising frame along a fine sampling (4000 steps), from the same start.
  const int fine = 4000;
  std::vector<Vec3> curve(fine + 1), normal(fine + 1), binormal(fine + 1);
  Vec3 nrm = nav::fromGlm(path.frames().front().normal);
  for (int k = 0; k <= fine; ++k) {
    const double phi = 2 * M_PI * k / fine;
    const Vec3 t = tangentAt(phi);
    if (k == 0) {
      nrm = sub(nrm, scale(t, dot(nrm, t)));
      nrm = scale(nrm, 1 / norm(nrm));
    } else {
      // Rotate nrm about t_prev x t by the angle between them (the minimal rotation).
      const Vec3 tp = tangentAt(2 * M_PI * (k - 1) / fine);
      const Vec3 ax = cross(tp, t);
      const double sa = norm(ax), ca = dot(tp, t);
      if (sa > 1e-12) {
        const Vec3 u = scale(ax, 1 / sa);
        nrm = add(add(scale(nrm, ca), scale(cross(u, nrm), sa)), scale(u, dot(u, nrm) * (1 - ca)));
      }
      nrm = sub(nrm, scale(t, dot(nrm, t)));
      nrm = scale(nrm, 1 / norm(nrm));
    }
    curve[k] = helix(phi);
    normal[k] = nrm;
    binormal[k] = cross(t, nrm);
  }
  // Splat the tube: every voxel near the curve keeps its nearest fine sample.
  const ImageGeometry g = grid({64, 64, 64}, {1, 1, 1}, {0, 0, c * M_PI}, false);
  std::vector<double> best(static_cast<std::size_t>(g.voxelCount()), 1e9);
  std::vector<int> sample(best.size(), -1);
  for (int k = 0; k <= fine; k += 2) {
    const Vec3 ci = g.worldToIndex(curve[k]);
    for (int dz = -12; dz <= 12; ++dz)
      for (int dy = -12; dy <= 12; ++dy)
        for (int dx = -12; dx <= 12; ++dx) {
          const std::int64_t i = std::lround(ci[0]) + dx, j = std::lround(ci[1]) + dy,
                             l = std::lround(ci[2]) + dz;
          if (i < 0 || j < 0 || l < 0 || i >= 64 || j >= 64 || l >= 64) continue;
          const std::size_t v = static_cast<std::size_t>(i + 64 * (j + 64 * l));
          const double d = distance(g.indexToWorld({double(i), double(j), double(l)}), curve[k]);
          if (d < best[v]) {
            best[v] = d;
            sample[v] = k;
          }
        }
  }
  Volume ct(g, ScalarType::Float32);
  float* p = ct.dataAs<float>();
  for (std::size_t v = 0; v < best.size(); ++v) {
    double value = 40;
    if (sample[v] >= 0) {
      const int k = sample[v];
      const std::int64_t i = static_cast<std::int64_t>(v % 64), j = (v / 64) % 64,
                         l = static_cast<std::int64_t>(v / (64 * 64));
      const Vec3 off = sub(g.indexToWorld({double(i), double(j), double(l)}), curve[k]);
      const double ang = std::atan2(dot(off, binormal[k]), dot(off, normal[k]));
      const double bump =
          ridgeHeight * std::max(0.0, 1 - std::abs(angleDiff(ang, ridgeAngle)) / ridgeHalfWidth);
      value = airWall(best[v], R - bump);
    }
    p[v] = static_cast<float>(value);
  }
  const int W = 120, H = 60;
  const UnfoldImage img = unfoldCylindrical(ct, path, W, H);
  const double expected = ridgeAngle / (2 * M_PI) * W;
  int rows = 0;
  double worst = 0;
  for (int r = H / 10; r < H - H / 10; ++r) {
    const Vec3 o = nav::fromGlm(path.at(img.rowS[r]).position);
    int bc = -1;
    double bd = 1e9;
    for (int col = 0; col < W; ++col)
      if (img.hasHit(col, r) && distance(img.hit(col, r), o) < bd) {
        bd = distance(img.hit(col, r), o);
        bc = col;
      }
    ASSERT_GE(bc, 0);
    double d = std::fmod(bc - expected + 1.5 * W, double(W)) - W / 2.0;
    worst = std::max(worst, std::abs(d));
    ++rows;
  }
  EXPECT_GT(rows, 40);
  // A frame twisting with the Frenet frame would carry the ridge 2.3 rad = 44 columns.
  EXPECT_LE(worst, 2.0);
}

// An ellipsoid cavity (semi-axes 25, 15, 10 mm along the frame's tangent, normal and binormal)
// around a path point shifted off its centre by (7, 2, 1) mm, on an oblique anisotropic grid:
// the centre of every face meets the wall along that face's direction at the distance the
// analytic volume has there (six different distances), so each face looks where it should.
TEST(Unfold, CubeFacesLookWhereTheyShould) {
  const Vec3 axis = [] {
    const Vec3 v{1, 0.4, 0.2};
    return scale(v, 1 / norm(v));
  }();
  const nav::PathFrames path({scale(axis, -20), scale(axis, 20)});
  const double s = 20;
  const nav::PathFrame f = path.at(s);
  const Vec3 t = nav::fromGlm(f.tangent), n = nav::fromGlm(f.normal), b = cross(t, n);
  const Vec3 origin = nav::fromGlm(f.position);
  const Vec3 centre = sub(origin, add(add(scale(t, 7), scale(n, 2)), scale(b, 1)));
  const double A = 25, B = 15, C = 10;
  const ImageGeometry g = grid({80, 70, 60}, {1.0, 0.9, 1.2}, centre, true);
  // The analytic value: air inside the ellipsoid, with the partial-volume ramp across its
  // surface in units of the smallest semi-axis.
  auto value = [&](const Vec3& p) {
    const Vec3 q = sub(p, centre);
    const double e = std::sqrt(std::pow(dot(q, t) / A, 2) + std::pow(dot(q, n) / B, 2) +
                               std::pow(dot(q, b) / C, 2));
    return airWall(e * C, C);
  };
  const Volume ct = makeVolume(g, value);
  // Where the analytic value crosses the air preset's wall level along a ray from the origin.
  auto wallDistance = [&](const Vec3& dir) {
    double lo = 0, hi = 40;
    for (int k = 0; k < 60; ++k) {
      const double mid = (lo + hi) / 2;
      (lumenWall(LumenPreset::Air).isWall(value(add(origin, scale(dir, mid)))) ? hi : lo) = mid;
    }
    return lo;
  };

  const int N = 32;
  const UnfoldImage img = unfoldCube(ct, path, s, N);
  ASSERT_EQ(img.width, 4 * N);
  ASSERT_EQ(img.height, 3 * N);
  struct Expect {
    CubeFace face;
    Vec3 dir;
    double dist;
  };
  const std::vector<Expect> cases = {{CubeFace::Front, t, wallDistance(t)},
                                     {CubeFace::Back, scale(t, -1), wallDistance(scale(t, -1))},
                                     {CubeFace::Up, n, wallDistance(n)},
                                     {CubeFace::Down, scale(n, -1), wallDistance(scale(n, -1))},
                                     {CubeFace::Right, b, wallDistance(b)},
                                     {CubeFace::Left, scale(b, -1), wallDistance(scale(b, -1))}};
  // Six different distances: a face looking elsewhere
  // meets the wall at another one.
  for (std::size_t i = 0; i < cases.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) ASSERT_GT(std::abs(cases[i].dist - cases[j].dist), 1.0);
  for (const Expect& e : cases) {
    const auto cell = cubeFaceCell(e.face);
    // The face's centre lies between pixels N/2 - 1 and N/2: average the four.
    Vec3 sum{0, 0, 0};
    for (int dy = -1; dy <= 0; ++dy)
      for (int dx = -1; dx <= 0; ++dx) {
        const int x = cell[0] * N + N / 2 + dx, y = cell[1] * N + N / 2 + dy;
        ASSERT_TRUE(img.hasHit(x, y));
        sum = add(sum, img.hit(x, y));
      }
    const Vec3 hit = scale(sum, 0.25);
    const Vec3 off = sub(hit, origin);
    // Along the face's direction, at the cavity's wall.
    EXPECT_GT(dot(off, e.dir) / norm(off), 0.999) << static_cast<int>(e.face);
    EXPECT_NEAR(norm(off), e.dist, 0.3) << static_cast<int>(e.face);
  }
  // The six unused cells stay empty; the used ones are all wall.
  EXPECT_FALSE(img.hasHit(0, 0));
  EXPECT_FALSE(img.hasHit(4 * N - 1, 3 * N - 1));
  EXPECT_NEAR(img.hitFraction(), 0.5, 1e-9);
  // Neighbouring faces share their edges: the front's top-centre ray and the up face's
  // bottom-centre ray are half a pixel from the edge on either side.
  CubeFace face{};
  Vec3 d1, d2, d3, d4;
  ASSERT_TRUE(cubeRay(f, N, N + N / 2, N, face, d1));
  EXPECT_EQ(face, CubeFace::Front);
  ASSERT_TRUE(cubeRay(f, N, N + N / 2, N - 1, face, d2));
  EXPECT_EQ(face, CubeFace::Up);
  EXPECT_LT(std::acos(std::min(1.0, dot(d1, d2))), 2.5 * M_PI / 2 / N);
  ASSERT_TRUE(cubeRay(f, N, 2 * N - 1, N + N / 2, face, d3));
  EXPECT_EQ(face, CubeFace::Front);
  ASSERT_TRUE(cubeRay(f, N, 2 * N, N + N / 2, face, d4));
  EXPECT_EQ(face, CubeFace::Right);
  EXPECT_LT(std::acos(std::min(1.0, dot(d3, d4))), 2.5 * M_PI / 2 / N);
  EXPECT_FALSE(cubeRay(f, N, 0, 0, face, d1));
}

// Two threads give the same image as one; progress reaches 1; a canceled run throws; bad sizes
// are refused.
TEST(Unfold, ThreadsProgressCancelAndSizes) {
  const nav::PathFrames path({{0, 0, -20}, {0, 0, 20}});
  const ImageGeometry g = grid({30, 30, 50}, {1, 1, 1}, {0, 0, 0}, false);
  const Volume ct = makeVolume(
      g, [](const Vec3& p) { return airWall(std::hypot(p[0], p[1]) + 0.5 * std::sin(p[2]), 9); });
  UnfoldOptions one;
  one.threads = 1;
  Progress progress;
  const UnfoldImage a = unfoldCylindrical(ct, path, 64, 41, one);
  const UnfoldImage b = unfoldCylindrical(ct, path, 64, 41, {}, progress.range());
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_DOUBLE_EQ(progress.fraction(), 1.0);
  Progress canceled;
  canceled.cancel();
  EXPECT_THROW(unfoldCylindrical(ct, path, 64, 41, {}, canceled.range()), Canceled);
  EXPECT_THROW(unfoldCube(ct, path, 0, 16, {}, canceled.range()), Canceled);
  EXPECT_THROW(unfoldCylindrical(ct, path, 3, 41), Error);
  EXPECT_THROW(unfoldCylindrical(ct, path, 64, 1), Error);
  EXPECT_THROW(unfoldCube(ct, path, 0, 2), Error);
  UnfoldOptions shortRays;
  shortRays.maxRayMm = 5;  // the wall lies 9 mm away: nothing is met
  EXPECT_EQ(unfoldCylindrical(ct, path, 16, 4, shortRays).hitFraction(), 0.0);
}

// The contrast preset: the lumen is bright (300 HU) and the wall below 150 HU.
TEST(Unfold, ContrastPreset) {
  const nav::PathFrames path({{0, 0, -15}, {0, 0, 15}});
  const ImageGeometry g = grid({30, 30, 40}, {1, 1, 1}, {0, 0, 0}, false);
  const Volume ct = makeVolume(g, [](const Vec3& p) {
    return 300 - 260 * std::clamp(std::hypot(p[0], p[1]) - 7 + 0.5, 0.0, 1.0);
  });
  UnfoldOptions o;
  o.preset = LumenPreset::Contrast;
  const UnfoldImage img = unfoldCylindrical(ct, path, 32, 8, o);
  EXPECT_EQ(img.hitFraction(), 1.0);
  // The level (150 HU) lies 0.077 mm inside the ramp's middle: r = 6.5 + 150/260.
  EXPECT_NEAR(std::hypot(img.hit(5, 4)[0], img.hit(5, 4)[1]), 6.5 + 150.0 / 260, 0.1);
  // With the air preset the bright lumen is wall already: every ray stops on the path.
  const UnfoldImage air = unfoldCylindrical(ct, path, 32, 8);
  EXPECT_NEAR(std::hypot(air.hit(5, 4)[0], air.hit(5, 4)[1]), 0, 1e-9);
}

}  // namespace
}  // namespace viren::coverage

namespace viren::coverage {
namespace {

/// The colon phantom's curve point nearest to arc length `s` (its index).
std::size_t curveIndex(const ColonLayout& l, double s) {
  const auto it = std::lower_bound(l.arcMm.begin(), l.arcMm.end(), s);
  return std::min(static_cast<std::size_t>(it - l.arcMm.begin()), l.arcMm.size() - 1);
}

/// The unfolded image's column of world direction `d` at the path frame `f`.
double columnOf(const nav::PathFrame& f, const Vec3& d, int width) {
  const Vec3 n = nav::fromGlm(f.normal), b = nav::fromGlm(glm::cross(f.tangent, f.normal));
  double a = std::atan2(dot(d, b), dot(d, n));
  if (a < 0) a += 2 * M_PI;
  return a / (2 * M_PI) * width;
}

// The colon phantom (96 x 96 x 72 voxels, noise 20 HU) unfolded along its centre curve: both
// polyps stand out of the wall at their arc length and angle, and every haustral fold narrows
// the lumen at its arc length and deepest angle, while the wall half way between folds lies at
// the lumen's radius.
TEST(Unfold, ColonPhantomShowsFoldsAndPolyps) {
  PhantomOptions o;
  o.kind = "colon";
  o.dimensions = {96, 96, 72};
  const Volume ct = makePhantom(o);
  const ColonLayout l = colonLayout(o);
  const nav::PathFrames path(l.curveMm);
  const double L = path.length();
  const int W = 180, H = static_cast<int>(std::lround(L)) + 1;  // 2 degrees, 1 mm
  const UnfoldImage img = unfoldCylindrical(ct, path, W, H);
  EXPECT_GT(img.hitFraction(), 0.99);
  auto rowOf = [&](double s) { return static_cast<int>(std::lround(s / L * (H - 1))); };
  auto depth = [&](int c, int r) {
    const int cc = ((c % W) + W) % W;
    return distance(img.hit(cc, r), nav::fromGlm(path.at(img.rowS[r]).position));
  };
  ASSERT_EQ(l.polyps.size(), 2u);
  for (const ColonPolyp& p : l.polyps) {
    const int r0 = rowOf(p.arcMm);
    const double c0 = columnOf(path.at(p.arcMm), p.direction, W);
    // The nearest wall within +-10 rows and +-20 columns is the polyp's top.
    double best = 1e9;
    int br = -1, bc = -1;
    for (int r = std::max(0, r0 - 10); r <= std::min(H - 1, r0 + 10); ++r)
      for (int c = static_cast<int>(c0) - 20; c <= static_cast<int>(c0) + 20; ++c)
        if (depth(c, r) < best) {
          best = depth(c, r);
          br = r;
          bc = c;
        }
    const double radius = l.radiusMm[curveIndex(l, p.arcMm)];
    EXPECT_LT(best, radius - p.radiusMm) << "polyp at " << p.arcMm;
    EXPECT_NEAR(br, r0, 3) << "polyp at " << p.arcMm;
    EXPECT_NEAR(bc, c0, 4) << "polyp at " << p.arcMm;
  }
  ASSERT_GE(l.foldArcMm.size(), 5u);
  for (std::size_t k = 0; k < l.foldArcMm.size(); ++k) {
    const std::size_t i = curveIndex(l, l.foldArcMm[k]);
    const Vec3 d = add(scale(l.frameNormal[i], std::cos(l.foldAngleRad[k])),
                       scale(l.frameBinormal[i], std::sin(l.foldAngleRad[k])));
    const int c = static_cast<int>(std::lround(columnOf(path.at(l.foldArcMm[k]), d, W)));
    const int r = rowOf(l.foldArcMm[k]);
    // The fold's crest: at least half its depth inside the lumen's radius.
    double crest = 1e9;
    for (int dr = -2; dr <= 2; ++dr) crest = std::min(crest, depth(c, r + dr));
    EXPECT_LT(crest, l.radiusMm[i] - l.foldDepthMm / 2) << "fold at " << l.foldArcMm[k];
    // Half way to the next fold the wall is back at the radius (within 1.5 mm).
    const double mid = l.foldArcMm[k] + 11 * l.scale;
    if (mid < L - 15 * l.scale) {
      EXPECT_NEAR(depth(c, rowOf(mid)), l.radiusMm[curveIndex(l, mid)], 1.5)
          << "between folds at " << mid;
    }
  }
}

}  // namespace
}  // namespace viren::coverage
