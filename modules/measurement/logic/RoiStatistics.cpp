#include "viren/measure/RoiStatistics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "viren/core/Error.h"
#include "viren/core/Vec3.h"

namespace viren::measure {

namespace {

// Crossing number with the half-open rule (an edge counts when it straddles the horizontal line
// through the point, lower end included, upper excluded), so a voxel centre on a shared edge or
// vertex is counted once and a polygon's winding does not matter.
bool insidePolygon(const std::vector<std::array<double, 2>>& poly, double x, double y) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a[1] > y) != (b[1] > y)) {
      const double xc = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
      if (x < xc) inside = !inside;
    }
  }
  return inside;
}

}  // namespace

RoiStatistics roiStatistics(const Volume& volume, const MeasurementData& roi) {
  if (roi.kind != MeasurementKind::ClosedContour && roi.kind != MeasurementKind::Ellipse)
    throw Error("ROI statistics need a closed contour or an ellipse, not a " +
                measurementKindName(roi.kind));
  if (const std::string why = measurementProblem(roi); !why.empty()) throw Error(why);

  RoiStatistics r;
  // The plane (origin c, unit normal n, in-plane axes u, v), the test "inside in the plane" and
  // the world points that bound the region (for the index box to scan).
  Vec3 c{}, n{}, u{}, v{};
  std::vector<std::array<double, 2>> poly;
  std::vector<Vec3> bounds;
  double ea = 0, eb = 0;
  const bool ellipse = roi.kind == MeasurementKind::Ellipse;
  if (ellipse) {
    const EllipseGeometry e = ellipseGeometry(roi.pointsMm);
    c = e.centre;
    n = e.normal;
    u = e.u;
    v = e.v;
    ea = e.a;
    eb = e.b;
    r.areaMm2 = ellipseAreaMm2(e.a, e.b);
    r.perimeterMm = ellipsePerimeterMm(e.a, e.b);
    for (double su : {-1.0, 1.0})
      for (double sv : {-1.0, 1.0})
        bounds.push_back(add(c, add(scale(u, su * ea), scale(v, sv * eb))));
  } else {
    const PolygonPlane p = polygonPlane(roi.pointsMm);
    if (!p.valid) throw Error("the contour encloses no area (its points lie on a line)");
    c = p.centroid;
    n = p.normal;
    u = p.u;
    v = p.v;
    r.areaMm2 = polygonAreaMm2(roi.pointsMm);
    r.perimeterMm = polygonPerimeterMm(roi.pointsMm);
    for (const Vec3& q : roi.pointsMm) {
      const Vec3 d = sub(q, c);
      poly.push_back({dot(d, u), dot(d, v)});
      bounds.push_back(q);
    }
  }

  const ImageGeometry& g = volume.geometry();
  // Half the voxel's extent along the normal: the projection of the voxel box (spacing along
  // each grid axis) on n. An axial plane on an axial grid gets half the slice spacing.
  double half = 0;
  for (int axis = 0; axis < 3; ++axis)
    half += 0.5 * g.spacing[axis] * std::abs(dot(g.axisDirection(axis), n));

  // The index box of the region's bounds moved by +-half along the normal (the slab's corners).
  std::array<std::int64_t, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<std::int64_t>::max());
  hi.fill(-1);
  for (const Vec3& q : bounds)
    for (double s : {-1.0, 1.0}) {
      const Vec3 idx = g.worldToIndex(add(q, scale(n, s * half)));
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(idx[a])) throw Error("the ROI lies outside any reachable index");
        // Clamped before the conversion so a far-away ROI cannot overflow the integer.
        const double cl = std::clamp(idx[a], -1.0, static_cast<double>(g.dimensions[a]));
        lo[a] = std::min(lo[a], static_cast<std::int64_t>(std::floor(cl)));
        hi[a] = std::max(hi[a], static_cast<std::int64_t>(std::ceil(cl)));
      }
    }
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max<std::int64_t>(lo[a], 0);
    hi[a] = std::min<std::int64_t>(hi[a], g.dimensions[a] - 1);
  }

  // Welford's running mean and variance: one pass, no cancellation for HU values around 1000.
  double mean = 0, m2 = 0;
  double mn = std::numeric_limits<double>::infinity(), mx = -mn;
  std::int64_t count = 0;
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
        const Vec3 w = g.indexToWorld(
            {static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)});
        const Vec3 d = sub(w, c);
        const double h = dot(d, n);
        // Half-open slab: a plane exactly between two slices takes one of them, not both.
        if (!(h > -half && h <= half)) continue;
        const double x = dot(d, u), y = dot(d, v);
        const bool in =
            ellipse ? (x / ea) * (x / ea) + (y / eb) * (y / eb) <= 1.0 : insidePolygon(poly, x, y);
        if (!in) continue;
        const double value = volume.valueAt(i, j, k);
        if (!std::isfinite(value)) continue;
        ++count;
        const double delta = value - mean;
        mean += delta / static_cast<double>(count);
        m2 += delta * (value - mean);
        mn = std::min(mn, value);
        mx = std::max(mx, value);
      }
  r.voxelCount = count;
  if (count == 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.mean = r.sd = r.min = r.max = nan;
  } else {
    r.mean = mean;
    r.sd = std::sqrt(m2 / static_cast<double>(count));
    r.min = mn;
    r.max = mx;
  }
  return r;
}

}  // namespace viren::measure
