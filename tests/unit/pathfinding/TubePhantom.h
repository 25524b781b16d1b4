#pragma once
// Shared by the skeleton graph and centerline tests: tube phantoms along analytic curves given in
// world mm, rasterised on an oblique grid with anisotropic spacing, and the measures of a path
// against the analytic centerline.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "viren/core/ImageGeometry.h"
#include "viren/core/Volume.h"

namespace viren::path::test {

/// A grid of `dims` voxels of `spacing` mm, rotated about two axes (not a multiple of 90 degrees)
/// and shifted, so that grid axes and world axes differ.
inline ImageGeometry obliqueGeometry(const std::array<std::int64_t, 3>& dims,
                                     const Vec3& spacing = {0.7, 0.7, 1.2}) {
  ImageGeometry g;
  g.dimensions = dims;
  g.spacing = spacing;
  const double a = 0.45, b = 0.3;  // radians about z, then about x
  const Mat3 rz{std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  const Mat3 rx{1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b)};
  g.direction = matMul(rx, rz);
  g.origin = {-31.5, 17.25, 102.0};
  return g;
}

/// World position of a point given in mm in the grid's own frame (axes along i, j, k, origin at
/// voxel 0): world = origin + D * local.
inline Vec3 gridFrameToWorld(const ImageGeometry& g, const Vec3& local) {
  const Vec3 r = matVec(g.direction, local);
  return {g.origin[0] + r[0], g.origin[1] + r[1], g.origin[2] + r[2]};
}

inline double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// A curve in world mm, t in [t0, t1], finely sampled.
struct SampledCurve {
  std::vector<Vec3> p;
  std::vector<double> t;
  SampledCurve(const std::function<Vec3(double)>& f, double t0, double t1, int samples = 20000) {
    for (int s = 0; s <= samples; ++s) {
      t.push_back(t0 + (t1 - t0) * s / samples);
      p.push_back(f(t.back()));
    }
  }
  /// Arc length between parameters ta <= tb.
  double length(double ta, double tb) const {
    double l = 0;
    for (std::size_t i = 1; i < p.size(); ++i)
      if (t[i - 1] >= ta && t[i] <= tb) l += dist(p[i - 1], p[i]);
    return l;
  }
  double length() const { return length(t.front(), t.back()); }
  /// Distance from x to the polyline.
  double distanceTo(const Vec3& x) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < p.size(); ++i) {
      const Vec3& a = p[i - 1];
      const Vec3& b = p[i];
      const Vec3 ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const double l2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
      double u =
          l2 > 0 ? ((x[0] - a[0]) * ab[0] + (x[1] - a[1]) * ab[1] + (x[2] - a[2]) * ab[2]) / l2 : 0;
      u = std::clamp(u, 0.0, 1.0);
      best = std::min(best, dist(x, {a[0] + u * ab[0], a[1] + u * ab[1], a[2] + u * ab[2]}));
    }
    return best;
  }
};

/// Sets to `value` every voxel whose centre lies within radius(t) mm of the curve point c(t)
/// (union of balls centred on samples at most 0.05 mm apart).
inline void stampTube(Volume& mask, const SampledCurve& c,
                      const std::function<double(double)>& radius, std::uint8_t value = 1) {
  const ImageGeometry& g = mask.geometry();
  std::uint8_t* m = mask.dataAs<std::uint8_t>();
  const auto& d = g.dimensions;
  std::vector<std::size_t> centres{0};
  for (std::size_t i = 1; i < c.p.size(); ++i)
    if (dist(c.p[i], c.p[centres.back()]) >= 0.05 || i + 1 == c.p.size()) centres.push_back(i);
  for (std::size_t s : centres) {
    const Vec3& w = c.p[s];
    const double r = radius(c.t[s]);
    const Vec3 ci = g.worldToIndex(w);
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max<std::int64_t>(0, std::int64_t(std::floor(ci[a] - r / g.spacing[a] - 1)));
      hi[a] =
          std::min<std::int64_t>(d[a] - 1, std::int64_t(std::ceil(ci[a] + r / g.spacing[a] + 1)));
    }
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
          if (dist(g.indexToWorld({double(i), double(j), double(k)}), w) <= r)
            m[i + d[0] * (j + d[1] * k)] = value;
  }
}
inline void stampTube(Volume& mask, const SampledCurve& c, double radiusMm,
                      std::uint8_t value = 1) {
  stampTube(
      mask, c, [radiusMm](double) { return radiusMm; }, value);
}

/// Straight segment a-b in world mm as a curve, t in [0, 1].
inline SampledCurve segment(const Vec3& a, const Vec3& b, int samples = 2000) {
  return SampledCurve(
      [=](double t) {
        return Vec3{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
      },
      0, 1, samples);
}

/// Centredness of a path against an analytic centerline.
struct PathDeviation {
  double meanMm = 0, maxMm = 0;
};
inline PathDeviation deviation(const std::vector<Vec3>& path, const SampledCurve& c) {
  PathDeviation dv;
  for (const Vec3& p : path) {
    const double e = c.distanceTo(p);
    dv.meanMm += e;
    dv.maxMm = std::max(dv.maxMm, e);
  }
  if (!path.empty()) dv.meanMm /= static_cast<double>(path.size());
  return dv;
}

}  // namespace viren::path::test
