#include "viren/io/Phantoms.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "viren/core/Error.h"
#include "viren/core/Vec3.h"

namespace viren {

// The one list of kinds: makePhantom checks names against it and the CLI lists it.
std::vector<std::string> phantomKinds() { return {"head", "tube", "colon"}; }

namespace {
// The HU values below are typical CT values: air -1000, fat -100, soft tissue 30..60, bone
// about 1000.
double sq(double x) { return x * x; }

/// Tissue value at a point (mm, relative to the phantom centre, LPS axes).
double headValue(const Vec3& p) {
  const double x = p[0], y = p[1], z = p[2];
  // Outer head ellipsoid (semi-axes 70 x 85 x 60 mm), skull 6 mm thick.
  const double outer = sq(x / 70) + sq(y / 85) + sq(z / 60);
  if (outer > 1) return -1000;
  const double inner = sq(x / 64) + sq(y / 79) + sq(z / 54);
  double v = 40;  // scalp / face soft tissue
  if (inner > 1)
    v = 1000;  // skull
  else if (z > -5)
    v = 30;  // brain above the skull base
  // Two maxillary sinuses (anterior, inferior, either side of the midline).
  for (double side : {-1.0, 1.0})
    if (sq((x - side * 22) / 13) + sq((y + 45) / 15) + sq((z + 25) / 14) <= 1) v = -1000;
  // Nasal airway: a tube along y in the midline, from the front of the face backwards.
  if (sq(x / 6) + sq((z + 22) / 8) <= 1 && y < -20) v = -1000;
  return v;
}

/// A tube of radius 6 mm along a gentle S curve in z, in soft tissue.
double tubeValue(const Vec3& p, double halfZ) {
  const double t = p[2] / halfZ;  // -1..1
  const double cx = 18 * std::sin(t * M_PI), cy = 10 * std::sin(t * M_PI * 0.5);
  const double r2 = sq(p[0] - cx) + sq(p[1] - cy);
  if (r2 <= sq(6)) return -1000;
  if (r2 <= sq(9)) return 60;  // wall
  return 40;
}

// Bounds keep a typo from allocating gigabytes (2048^3 int16 is already 16 GiB) and keep the
// spacing in a range where mm-based parameters stay meaningful.
void checkSizes(const PhantomOptions& o) {
  for (int a = 0; a < 3; ++a) {
    if (o.dimensions[a] < 2 || o.dimensions[a] > 2048)
      throw Error("phantom dimensions must be between 2 and 2048 per axis");
    if (!(o.spacing[a] > 0.01 && o.spacing[a] < 100))
      throw Error("phantom spacing must be between 0.01 and 100 mm");
  }
}

/// The phantom's grid: `dimensions` and `spacing`, optionally rotated, centred on `origin`.
ImageGeometry phantomGeometry(const PhantomOptions& o) {
  ImageGeometry g;
  g.dimensions = o.dimensions;
  g.spacing = o.spacing;
  // Rotated 20 degrees about z and mirrored in x (determinant -1, see Phantoms.h): exercises both
  // the oblique and the mirrored geometry paths of readers, writers and renderers at once.
  if (o.oblique) {
    const double a = 20.0 * M_PI / 180.0;
    g.direction = {-std::cos(a), -std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1};
  }
  // Centre the grid on `origin` (the phantom's centre).
  // worldCenter depends on the origin: compute the centre for a zero origin first, then shift.
  g.origin = {0, 0, 0};
  const Vec3 c = g.worldCenter();
  g.origin = {o.origin[0] - c[0], o.origin[1] - c[1], o.origin[2] - c[2]};
  return g;
}

// --- colon --------------------------------------------------------------------------------------

/// The unit vector along `a`; +z for a zero vector (a degenerate tangent of the centre curve).
Vec3 unit(const Vec3& a) {
  const double n = norm(a);
  return n > 0 ? scale(a, 1 / n) : Vec3{0, 0, 1};
}

constexpr double kColonAir = -1000, kColonTissue = 40, kColonFat = -100;

/// Depth profile of a fold across its band: 1 at the crest, cos^2 down to 0 at +-width, so the
/// full width at half depth is `width`.
double foldBand(double delta, double width) {
  if (std::abs(delta) >= width) return 0;
  const double c = std::cos(M_PI * delta / (2 * width));
  return c * c;
}

/// Depth profile of a fold around the curve: a crescent of 240 degrees, deepest at its centre.
double foldCrescent(double delta) {
  delta = std::remainder(delta, 2 * M_PI);  // [-pi, pi]
  const double half = 2 * M_PI / 3;
  return std::abs(delta) < half ? std::cos(0.75 * delta) : 0;
}

/// HU of the colon phantom at world point `p`, whose nearest centre curve point is `i` at
/// distance `d`; `blend` is the width (mm) of the partial-volume transitions.
double colonValue(const ColonLayout& c, const Vec3& p, std::size_t i, double d, double blend) {
  const Vec3 v = sub(p, c.curveMm[i]);
  const double theta = std::atan2(dot(v, c.frameBinormal[i]), dot(v, c.frameNormal[i]));
  // Signed distance to the air (positive outside it): the lumen less the polyps.
  double sdAir = d - colonLumenRadius(c, i, theta);
  for (const ColonPolyp& polyp : c.polyps)
    sdAir = std::max(sdAir, polyp.radiusMm - norm(sub(p, polyp.centreMm)));
  const double air = std::clamp(0.5 - sdAir / blend, 0.0, 1.0);
  const double fat = std::clamp(0.5 + (d - (c.radiusMm[i] + c.wallMm)) / blend, 0.0, 1.0);
  return air * kColonAir + (1 - air) * ((1 - fat) * kColonTissue + fat * kColonFat);
}

/// The colon phantom's voxels (noise-free), nearest curve point per voxel by scattering every
/// curve point's distances into the voxels within reach of it.
void drawColon(const PhantomOptions& o, const ImageGeometry& g, std::vector<float>& hu) {
  const ColonLayout c = colonLayout(o);
  const auto& d = g.dimensions;
  const std::int64_t n = g.voxelCount();
  // Partial-volume transitions one voxel wide (the finest spacing), as a scanner's would be, so
  // that iso-surfaces and thresholds see smooth boundaries rather than a staircase.
  const double blend = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  double maxRadius = 0;
  for (double r : c.radiusMm) maxRadius = std::max(maxRadius, r);
  const double reach = maxRadius + c.wallMm + blend + 1;
  // Voxels beyond `reach` of every curve point keep nearest = -1 and become fat: they are too far
  // from the colon for any of its layers to reach them.
  std::vector<float> best(static_cast<std::size_t>(n), static_cast<float>(reach * reach));
  std::vector<std::int32_t> nearest(static_cast<std::size_t>(n), -1);
  // World step of one index along each grid axis (the direction is orthonormal here, so a ball
  // of radius `reach` lies within +-reach / spacing voxels of its centre on every axis).
  Vec3 step[3];
  for (int a = 0; a < 3; ++a)
    for (int r = 0; r < 3; ++r) step[a][r] = g.direction[r * 3 + a] * g.spacing[a];
  // Scattering from curve points (a bounding box per point) instead of searching the curve for
  // every voxel: the cost is points x box volume, far below voxels x points for a thin tube.
  for (std::size_t s = 0; s < c.curveMm.size(); ++s) {
    const Vec3 ci = g.worldToIndex(c.curveMm[s]);
    std::int64_t lo[3], hi[3];
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      const double r = reach / g.spacing[a];
      lo[a] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(ci[a] - r)));
      hi[a] = std::min<std::int64_t>(d[a] - 1, static_cast<std::int64_t>(std::floor(ci[a] + r)));
      empty |= lo[a] > hi[a];
    }
    if (empty) continue;
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
        // Offset (world mm) of voxel (lo[0], j, k) from the curve point.
        Vec3 rel = add(add(scale(step[0], lo[0] - ci[0]), scale(step[1], j - ci[1])),
                       scale(step[2], k - ci[2]));
        std::int64_t v = lo[0] + d[0] * (j + d[1] * k);
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i, ++v, rel = add(rel, step[0])) {
          const float d2 = static_cast<float>(dot(rel, rel));
          if (d2 < best[v]) {
            best[v] = d2;
            nearest[v] = static_cast<std::int32_t>(s);
          }
        }
      }
  }
  // Second pass: the value of each voxel from its nearest curve point, with the fold profile
  // evaluated at the voxel's angle around the curve.
  hu.assign(static_cast<std::size_t>(n), static_cast<float>(kColonFat));
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const std::int64_t v = i + d[0] * (j + d[1] * k);
        if (nearest[v] < 0) continue;
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        hu[v] = static_cast<float>(
            colonValue(c, w, static_cast<std::size_t>(nearest[v]), std::sqrt(best[v]), blend));
      }
}
}  // namespace

// Everything about the colon in world LPS mm, deterministic for given options (no random
// numbers), so that tests can compare a segmentation or a path with the layout.
ColonLayout colonLayout(const PhantomOptions& o) {
  checkSizes(o);
  const ImageGeometry g = phantomGeometry(o);
  Vec3 extent;
  for (int a = 0; a < 3; ++a) extent[a] = (g.dimensions[a] - 1) * g.spacing[a];
  ColonLayout c;
  // Scale factor: the design sizes (mm) are for a grid of 127 x 127 x 142.5 mm extent; smaller or
  // larger grids shrink or grow the whole colon so that it always fits.
  const double s = std::min({extent[0] / 127, extent[1] / 127, extent[2] / 142.5});
  c.scale = s;
  c.foldDepthMm = 5 * s;
  c.foldWidthMm = 3 * s;
  c.wallMm = 3 * s;
  const double zEnd = extent[2] / 2 - 27 * s;  // the curve's end points are at z = +-zEnd
  // Relative to the phantom centre (origin); t = 0..1 from the lower end to the upper one.
  auto at = [&](double t) -> Vec3 {
    const double phi = -M_PI / 2 + 2 * M_PI * t;
    const double a = s * (26 + 3 * std::sin(3 * M_PI * t));
    const double u = t + 0.03 * std::sin(2 * M_PI * t);
    return {o.origin[0] + a * std::cos(phi), o.origin[1] + a * std::sin(phi),
            o.origin[2] + zEnd * (2 * u - 1)};
  };
  // Fine parameter samples, then points at equal arc steps of about 0.5 mm (finer on fine grids).
  const int fine = 20000;
  std::vector<double> arcT(fine + 1, 0.0);
  Vec3 prev = at(0);
  for (int f = 1; f <= fine; ++f) {
    const Vec3 p = at(double(f) / fine);
    arcT[f] = arcT[f - 1] + norm(sub(p, prev));
    prev = p;
  }
  const double length = arcT[fine];
  const double h = std::min(0.5, 0.5 * std::min({g.spacing[0], g.spacing[1], g.spacing[2]}));
  const auto points = static_cast<std::size_t>(std::ceil(length / h)) + 1;
  int f = 0;
  // Inverts the arc-length table by a forward scan (targets increase, so `f` only moves
  // forward) and interpolates linearly within a fine step.
  for (std::size_t q = 0; q < points; ++q) {
    const double target = length * double(q) / double(points - 1);
    while (f < fine - 1 && arcT[f + 1] < target) ++f;
    const double span = arcT[f + 1] - arcT[f];
    const double frac = span > 0 ? std::clamp((target - arcT[f]) / span, 0.0, 1.0) : 0.0;
    c.curveMm.push_back(at((f + frac) / fine));
    c.arcMm.push_back(target);
    c.radiusMm.push_back(s * (18.5 + 3.5 * std::sin(3 * M_PI * target / length + 0.3)));
  }
  // Tangents, and rotation-minimising frames by double reflection (Wang et al. 2008).
  const std::size_t m = c.curveMm.size();
  // Central differences (one-sided at the ends).
  for (std::size_t q = 0; q < m; ++q)
    c.tangent.push_back(unit(sub(c.curveMm[std::min(q + 1, m - 1)], c.curveMm[q ? q - 1 : 0])));
  const Vec3 z{0, 0, 1};
  // The first frame normal: +z projected onto the plane normal to the first tangent.
  Vec3 r = unit(sub(z, scale(c.tangent[0], dot(z, c.tangent[0]))));
  for (std::size_t q = 0; q < m; ++q) {
    if (q > 0) {
      const Vec3 v1 = sub(c.curveMm[q], c.curveMm[q - 1]);
      const double c1 = dot(v1, v1);
      if (c1 > 0) {
        const Vec3 rL = sub(r, scale(v1, 2 / c1 * dot(v1, r)));
        const Vec3 tL = sub(c.tangent[q - 1], scale(v1, 2 / c1 * dot(v1, c.tangent[q - 1])));
        const Vec3 v2 = sub(c.tangent[q], tL);
        const double c2 = dot(v2, v2);
        r = c2 > 1e-20 ? sub(rL, scale(v2, 2 / c2 * dot(v2, rL))) : rL;
      }
      r = unit(sub(r, scale(c.tangent[q], dot(r, c.tangent[q]))));  // against drift
    }
    c.frameNormal.push_back(r);
    c.frameBinormal.push_back(cross(c.tangent[q], r));
  }
  // Haustral folds every 22 mm, each turned by 120 degrees from the one before.
  for (int k = 0;; ++k) {
    const double a = s * (14 + 22 * k);
    if (a > length - 14 * s) break;
    c.foldArcMm.push_back(a);
    c.foldAngleRad.push_back(std::remainder(0.5 + k * 2 * M_PI / 3, 2 * M_PI));
  }
  // Two polyps halfway between folds 2 and 3 and between folds 5 and 6.
  const struct {
    double arc, radius, angle;
  } polyps[] = {{s * (14 + 22 * 2.5), 5 * s, 3.5}, {s * (14 + 22 * 5.5), 4 * s, 1.0}};
  // The polyp centre lies just inside the wall (radius - 0.3 polyp radius), so the polyp
  // protrudes into the lumen as a sessile bump and stays attached to the wall.
  for (const auto& pp : polyps) {
    std::size_t q = 0;
    while (q + 1 < m && c.arcMm[q] < pp.arc) ++q;
    ColonPolyp polyp;
    polyp.radiusMm = pp.radius;
    polyp.arcMm = c.arcMm[q];
    polyp.direction = unit(add(scale(c.frameNormal[q], std::cos(pp.angle)),
                               scale(c.frameBinormal[q], std::sin(pp.angle))));
    polyp.centreMm = add(c.curveMm[q], scale(polyp.direction, c.radiusMm[q] - 0.3 * pp.radius));
    c.polyps.push_back(polyp);
  }
  return c;
}

std::vector<Vec3> colonCentreCurve(const PhantomOptions& o) { return colonLayout(o).curveMm; }

// Folds narrow the lumen: the deepest fold profile among the folds near arc position i wins
// (they do not add where two bands overlap).
double colonLumenRadius(const ColonLayout& c, std::size_t i, double theta) {
  double fold = 0;
  for (std::size_t f = 0; f < c.foldArcMm.size(); ++f) {
    const double b = foldBand(c.arcMm[i] - c.foldArcMm[f], c.foldWidthMm);
    if (b > 0) fold = std::max(fold, b * foldCrescent(theta - c.foldAngleRad[f]));
  }
  return c.radiusMm[i] - c.foldDepthMm * fold;
}

ImageGeometry phantomGrid(const PhantomOptions& o) {
  checkSizes(o);
  return phantomGeometry(o);
}

// Noise is drawn in voxel order from a seeded mt19937, so a phantom is reproducible for a seed
// on every platform (std::normal_distribution's algorithm is the library's, though). Values
// are clamped to -1024..3071, the range a 12-bit CT stores, before rounding to int16.
Volume makePhantom(const PhantomOptions& o) {
  checkSizes(o);
  bool known = false;
  for (const auto& k : phantomKinds()) known |= k == o.kind;
  if (!known) throw Error("unknown phantom '" + o.kind + "' (have: head, tube, colon)");

  const ImageGeometry g = phantomGeometry(o);
  Volume v(g, ScalarType::Int16);
  auto* p = v.dataAs<std::int16_t>();
  const auto& d = g.dimensions;
  const double halfZ = (d[2] - 1) * g.spacing[2] / 2;
  std::vector<float> colon;
  if (o.kind == "colon") drawColon(o, g, colon);
  std::mt19937 rng(o.seed);
  // A normal distribution needs a positive deviation; with --noise 0 it is never sampled.
  std::normal_distribution<double> noise(0.0, o.noiseHu > 0 ? o.noiseHu : 1.0);
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const std::int64_t n = i + d[0] * (j + d[1] * k);
        double val;
        if (!colon.empty()) {
          val = colon[n];
        } else {
          const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
          const Vec3 rel{w[0] - o.origin[0], w[1] - o.origin[1], w[2] - o.origin[2]};
          val = o.kind == "head" ? headValue(rel) : tubeValue(rel, halfZ);
        }
        if (o.noiseHu > 0) val += noise(rng);
        p[n] = static_cast<std::int16_t>(std::lround(std::clamp(val, -1024.0, 3071.0)));
      }
  v.metadata().modality = "CT";
  v.metadata().seriesDescription = "Synthetic " + o.kind + " phantom";
  v.metadata().sourceFormat = "phantom";
  return v;
}

}  // namespace viren
