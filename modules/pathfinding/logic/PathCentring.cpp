/// \file PathCentring.cpp
/// Centring of the path in the lumen's cross-sections and extension of the route to the requested
/// end points (PathCentring.h).

#include "viren/path/PathCentring.h"

#include <algorithm>
#include <cmath>

#include "MaskLookup.h"
#include "viren/core/Vec3.h"

namespace viren::path {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Mask value at a continuous index, trilinear between the eight voxel centres around it (0 or 1
/// each, outside the grid 0). Its 0.5 level set lies between the object's and the background's
/// voxel centres, which is where a binary mask puts the wall; locating it along a ray at sub-voxel
/// precision is what makes the centroid finer than the voxel grid.
double occupancy(const std::uint8_t* mask, const ImageGeometry& g, const Vec3& ci) {
  const auto& d = g.dimensions;
  std::int64_t i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double fl = std::floor(ci[a]);
    i0[a] = static_cast<std::int64_t>(fl);
    f[a] = ci[a] - fl;
  }
  double v = 0;
  for (int c = 0; c < 8; ++c) {
    std::int64_t idx[3];
    double w = 1;
    bool in = true;
    for (int a = 0; a < 3; ++a) {
      const int bit = (c >> a) & 1;
      idx[a] = i0[a] + bit;
      w *= bit ? f[a] : 1 - f[a];
      in = in && idx[a] >= 0 && idx[a] < d[a];
    }
    if (in && w > 0 && mask[idx[0] + d[0] * (idx[1] + d[1] * idx[2])]) v += w;
  }
  return v;
}

using detail::insideObject;  // MaskLookup.h, as the smoothing uses it

/// Radius at the nearest voxel centre (0 outside the grid): a cheap bound for the rays' reach.
double nearestRadius(const LumenRadius& radius, const ImageGeometry& g, const Vec3& pointMm) {
  const Index3 n = g.worldToNearestIndex(pointMm);
  if (!g.contains(n)) return 0;
  return radius(n[0] + g.dimensions[0] * (n[1] + g.dimensions[1] * n[2]));
}

/// Points at uniform arc length `step` along a polyline, first and last kept: the tangential
/// re-parametrisation after each round (centring moves points sideways by different amounts, so
/// their spacing drifts; a chain of unevenly spaced points would bias the next tangents).
std::vector<Vec3> resampleArcLength(const std::vector<Vec3>& p, double step) {
  if (p.size() < 2) return p;
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + distance(p[i - 1], p[i]);
  const double total = s.back();
  if (!(total > 0)) return {p.front(), p.back()};
  const auto count = static_cast<std::size_t>(std::max(1.0, std::round(total / step)));
  std::vector<Vec3> out;
  out.reserve(count + 1);
  std::size_t seg = 1;
  for (std::size_t k = 0; k <= count; ++k) {
    const double target = total * static_cast<double>(k) / static_cast<double>(count);
    while (seg + 1 < p.size() && s[seg] < target) ++seg;
    const double len = s[seg] - s[seg - 1];
    const double u = len > 0 ? std::clamp((target - s[seg - 1]) / len, 0.0, 1.0) : 0.0;
    out.push_back(add(p[seg - 1], scale(sub(p[seg], p[seg - 1]), u)));
  }
  out.front() = p.front();
  out.back() = p.back();
  return out;
}

/// Area centroid (world mm) of the cross-section of the lumen in the plane through `p` normal to
/// `t` (unit): `kRays` rays from p to the wall (0.5 level of the trilinear mask, marched a voxel
/// at a time and refined by bisection to 1/64 voxel), the star polygon of the hits, its centroid.
/// Sets `regular` to false for a section that is not a tube's: a ray without wall within `reach` (a
/// plane cutting along the lumen), or chords through p (opposite rays together) more than twice
/// longer than others (the elongated section across a junction, whose centroid lies between the
/// branches and would fold the path back on itself there); the caller then keeps the point where it
/// is. Chords rather than rays: through a point half a radius off the axis of a round tube the rays
/// differ threefold but the chords only by 15 %, and those are the points that most need centring.
/// `clear` is a distance from p within which the mask is certainly 1 (the march starts there).
Vec3 sectionCentroid(const std::uint8_t* mask, const ImageGeometry& g, const Vec3& p, const Vec3& t,
                     double clear, double reach, double march, bool& regular) {
  // 16 rays: with 32 the phantoms of tools/compare_paths.py are centred no better (mean 0.4-2.5 %
  // of r against 0.6-2.6 %) for twice the time (0.11 s instead of 0.06 s on the CT-sized tube).
  constexpr int kRays = 16;
  // An orthonormal basis (e1, e2) of the normal plane.
  const Vec3 helper = std::abs(t[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 e1 = cross(t, helper);
  e1 = scale(e1, 1 / norm(e1));
  const Vec3 e2 = cross(t, e1);
  // The index mapping is affine, so a ray is a straight line in index space too.
  const Vec3 c0 = g.worldToIndex(p);
  const Vec3 o = g.worldToIndex({0, 0, 0});
  auto indexDir = [&](const Vec3& w) { return sub(g.worldToIndex(w), o); };
  const Vec3 i1 = indexDir(e1), i2 = indexDir(e2);
  double xs[kRays], ys[kRays];
  double rays[kRays];
  regular = true;
  for (int k = 0; k < kRays; ++k) {
    const double a = 2 * kPi * k / kRays, ca = std::cos(a), sa = std::sin(a);
    const Vec3 di = add(scale(i1, ca), scale(i2, sa));
    auto at = [&](double rho) { return occupancy(mask, g, add(c0, scale(di, rho))); };
    double lo = std::min(clear, reach), hi = reach;
    // `clear` comes from the lumen radius, which does not count the grid's cut faces as walls
    // (LumenRadius.h) while the mask ends there: a start outside the object restarts at p.
    if (lo > 0 && at(lo) < 0.5) lo = 0;
    for (double rho = lo + march; rho < reach + march; rho += march) {
      const double r = std::min(rho, reach);
      if (at(r) < 0.5) {
        hi = r;
        break;
      }
      lo = r;
    }
    if (hi > lo && at(hi) < 0.5)
      for (int b = 0; b < 6; ++b) {
        const double mid = 0.5 * (lo + hi);
        (at(mid) < 0.5 ? hi : lo) = mid;
      }
    const double rho = 0.5 * (lo + hi);
    if (!(hi > lo)) regular = false;  // no wall within reach
    rays[k] = rho;
    xs[k] = rho * ca;
    ys[k] = rho * sa;
  }
  static_assert(kRays % 2 == 0, "opposite rays make the chords");
  double shortest = 2 * reach, longest = 0;
  for (int k = 0; k < kRays / 2; ++k) {
    shortest = std::min(shortest, rays[k] + rays[k + kRays / 2]);
    longest = std::max(longest, rays[k] + rays[k + kRays / 2]);
  }
  if (longest > 2 * shortest) regular = false;
  // Shoelace centroid of the star polygon (vertices in angular order around p).
  double area2 = 0, cx = 0, cy = 0;
  for (int k = 0; k < kRays; ++k) {
    const int n = (k + 1) % kRays;
    const double w = xs[k] * ys[n] - xs[n] * ys[k];
    area2 += w;
    cx += (xs[k] + xs[n]) * w;
    cy += (ys[k] + ys[n]) * w;
  }
  if (!(area2 > 0)) return p;
  cx /= 3 * area2;
  cy /= 3 * area2;
  return add(p, add(scale(e1, cx), scale(e2, cy)));
}

/// One pass of Taubin's lambda|mu smoothing over the free points: a Laplacian step (lambda > 0)
/// followed by an inflating one (mu < -lambda) removes the sub-voxel jitter of the centroids while
/// leaving the low frequencies, bends included, in place; a plain moving average would pull each
/// bend towards its inner side and shorten the path.
void taubin(std::vector<Vec3>& p, bool fixFirst, bool fixLast) {
  const std::size_t n = p.size();
  if (n < 3) return;
  for (double f : {0.5, -0.53}) {
    std::vector<Vec3> q = p;
    for (std::size_t i = 1; i + 1 < n; ++i)
      q[i] = add(p[i], scale(sub(scale(add(p[i - 1], p[i + 1]), 0.5), p[i]), f));
    // Free ends follow their neighbour's displacement so that they do not lag behind.
    if (!fixFirst) q[0] = add(p[0], sub(q[1], p[1]));
    if (!fixLast) q[n - 1] = add(p[n - 1], sub(q[n - 2], p[n - 2]));
    p.swap(q);
  }
}

}  // namespace

std::vector<Vec3> centrePolyline(const std::vector<Vec3>& pointsMm, const std::uint8_t* mask,
                                 const LumenRadius& radiusMm, const ImageGeometry& g,
                                 const PathCentring& centring) {
  if (centring.iterations <= 0 || pointsMm.size() < 2) return pointsMm;
  const double voxel = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  const double diagonal = norm(g.spacing);
  // A point every quarter of the typical radius, at least a voxel apart: finer gains nothing (the
  // sections of neighbouring points overlap in the same voxels) and costs time (with one point
  // per voxel, centring took 0.3 s of the CT-sized colon's 1.3 m path); a bend of the lumen has a
  // radius of a few lumen radii, which chords of r/4 follow to within r/100.
  std::vector<Vec3> p = resampleArcLength(pointsMm, voxel);
  // Every 8th point is enough for a median, and each radius is a ring search of the on-demand
  // field.
  std::vector<double> radii;
  for (std::size_t i = 0; i < p.size(); i += 8) radii.push_back(nearestRadius(radiusMm, g, p[i]));
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  const double step = std::max(voxel, 0.25 * radii[radii.size() / 2]);
  if (step > voxel) p = resampleArcLength(pointsMm, step);
  if (p.size() < 3) return p;
  for (int it = 0; it < centring.iterations; ++it) {
    std::vector<double> r(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      r[i] = std::max(nearestRadius(radiusMm, g, p[i]), voxel);
    std::vector<Vec3> q = p;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if ((i == 0 && centring.fixFirst) || (i + 1 == p.size() && centring.fixLast)) continue;
      // Tangent from a chord of about half a radius on each side: long enough to see through the
      // voxel staircase, short enough to follow the bends.
      const auto span = static_cast<std::size_t>(std::max(1.0, std::round(0.5 * r[i] / step)));
      const std::size_t a = i >= span ? i - span : 0, b = std::min(p.size() - 1, i + span);
      Vec3 t = sub(p[b], p[a]);
      const double tl = norm(t);
      if (!(tl > 0)) continue;
      t = scale(t, 1 / tl);
      // The reach: twice the largest radius within two radii along the path. A point beside a
      // fold (a ring constriction) is close to the wall ahead of it but not in its section, so its
      // own radius would clip the section; the neighbours' radii see past the fold.
      const auto w = static_cast<std::size_t>(std::ceil(2 * r[i] / step));
      double rmax = r[i];
      for (std::size_t j = i >= w ? i - w : 0; j <= std::min(p.size() - 1, i + w); ++j)
        rmax = std::max(rmax, r[j]);
      // The march along the rays starts where the mask is certainly 1: closer to p than its
      // distance to the nearest background voxel centre (at least the nearest voxel's radius less
      // the way to that voxel's centre) less one cell diagonal (the trilinear value at x is 1
      // when all eight voxels around x are object). This skips most of the lumen: the march
      // was 90 % of the centring's time on the CT-sized tube.
      const Index3 nv = g.worldToNearestIndex(p[i]);
      const double clear =
          nearestRadius(radiusMm, g, p[i]) -
          distance(p[i], g.indexToWorld({double(nv[0]), double(nv[1]), double(nv[2])})) - diagonal;
      bool regular = true;
      const Vec3 c =
          sectionCentroid(mask, g, p[i], t, std::max(0.0, clear), 2 * rmax + voxel, voxel, regular);
      // The inside guarantee: a centroid outside the object (a section that is not convex, e.g.
      // a crescent at a junction) is not taken. A move by more than the lumen's radius around the
      // point (its own radius is small when the skeleton put it next to the wall) means the
      // section is not that of the lumen around the point either.
      if (regular && distance(c, p[i]) <= rmax && insideObject(mask, g, c)) q[i] = c;
    }
    taubin(q, centring.fixFirst, centring.fixLast);
    // Smoothing may move a point across the wall where the lumen is a voxel or two wide; such a
    // point goes back to its centroid (inside by the check above) or its position before.
    for (std::size_t i = 0; i < q.size(); ++i)
      if (!insideObject(mask, g, q[i])) q[i] = p[i];
    p = resampleArcLength(q, step);
  }
  return p;
}

bool extendRouteToPoint(std::vector<Vec3>& route, const Vec3& pointMm, bool atFront,
                        const std::uint8_t* mask, const ImageGeometry& g) {
  if (route.empty() || !insideObject(mask, g, pointMm)) return false;
  const double voxel = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  const Vec3 end = atFront ? route.front() : route.back();
  const Vec3 gap = sub(pointMm, end);
  const double gapMm = norm(gap);
  // Within half a voxel the point is the route's end: it replaces it, so that the path still
  // starts (ends) exactly where asked and the point is kept while centring.
  if (gapMm <= 0.5 * voxel) {
    (atFront ? route.front() : route.back()) = pointMm;
    return true;
  }
  // The route's outward direction at this end: from a point a few voxels (or half the gap) back.
  const double back = std::max(3 * voxel, 0.5 * gapMm);
  Vec3 inner = end;
  double along = 0;
  for (std::size_t k = 1; k < route.size() && along < back; ++k) {
    const Vec3& a = atFront ? route[k - 1] : route[route.size() - k];
    const Vec3& b = atFront ? route[k] : route[route.size() - 1 - k];
    along += distance(a, b);
    inner = b;
  }
  const Vec3 out = sub(end, inner);
  const double outMm = norm(out);
  // Within 75 degrees of the outward direction: on a coarse grid the skeleton's last voxels wander
  // sideways (60 degrees missed the start of the coarse test phantom), while a point beside the
  // route's end (a seed off the axis in the middle of the lumen) is not beyond it. A route of one
  // point has no direction: any point in the lumen is beyond it.
  if (outMm > 0 && dot(out, gap) < 0.26 * outMm * gapMm) return false;
  const int steps = static_cast<int>(std::ceil(gapMm / (0.25 * voxel)));
  for (int s = 1; s < steps; ++s)
    if (!insideObject(mask, g, add(end, scale(gap, double(s) / steps)))) return false;
  if (atFront)
    route.insert(route.begin(), pointMm);
  else
    route.push_back(pointMm);
  return true;
}

}  // namespace viren::path
