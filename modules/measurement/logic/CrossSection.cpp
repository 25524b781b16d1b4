#include "viren/measure/CrossSection.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "PlaneAxes.h"
#include "viren/core/Error.h"
#include "viren/grid/DistanceTransform.h"
#include "viren/grid/FloodFill.h"

namespace viren::measure {

namespace {

constexpr double kLevel = 0.5;
constexpr double kPi = 3.14159265358979323846;

// Pixel labels of the sampled plane.
constexpr std::uint8_t kOutside = 0, kObject = 1, kRegion = 2;

/// The sampled square: pixel (i, j) lies at ((i - c) h, (j - c) h) mm in the plane, c = (n-1)/2.
struct PlaneGrid {
  int n = 0;
  double h = 0;
  std::vector<float> value;         // interpolated mask
  std::vector<std::uint8_t> label;  // kOutside / kObject / kRegion
  double c() const { return (n - 1) / 2.0; }
  Point2 at(double i, double j) const { return {(i - c()) * h, (j - c()) * h}; }
};

double smallestSpacing(const Volume& v) {
  const Vec3& s = v.geometry().spacing;
  return std::min({s[0], s[1], s[2]});
}

double largestSpacing(const Volume& v) {
  const Vec3& s = v.geometry().spacing;
  return std::max({s[0], s[1], s[2]});
}

void samplePlane(const LinearSampler& s, const CrossSection& cs, PlaneGrid& g) {
  // Stepping in index space: one matrix product per plane instead of one per pixel.
  const Vec3 ip = s.index(cs.pointMm);
  const Vec3 iu = s.indexOffset(scale(cs.uAxis, g.h));
  const Vec3 iv = s.indexOffset(scale(cs.vAxis, g.h));
  const double c = g.c();
  g.value.resize(static_cast<std::size_t>(g.n) * g.n);
  g.label.resize(g.value.size());
  for (int j = 0; j < g.n; ++j) {
    const Vec3 row = add(ip, scale(iv, j - c));
    for (int i = 0; i < g.n; ++i) {
      // The label is taken from the stored float, so that the outline's interpolation (which
      // reads the floats) never sees an inside and an outside pixel of the same value.
      const auto v = static_cast<float>(s.atIndex(add(row, scale(iu, i - c))));
      const std::size_t k = static_cast<std::size_t>(j) * g.n + i;
      g.value[k] = v;
      g.label[k] = v >= kLevel ? kObject : kOutside;
    }
  }
}

/// Gaussian smoothing of the sampled plane (separable, sigma in pixels). The 0.5 level of a
/// trilinearly interpolated binary mask follows the voxels' staircase; smoothing by about half
/// a voxel first makes the outline follow the boundary the voxels sample instead, which the
/// inscribed circle (it touches the innermost steps) and the perimeter need.
void smoothPlane(PlaneGrid& g, double sigmaPx) {
  if (!(sigmaPx > 0.25)) return;
  const int r = static_cast<int>(std::ceil(3 * sigmaPx));
  std::vector<double> w(2 * r + 1);
  double sum = 0;
  for (int k = -r; k <= r; ++k) sum += w[k + r] = std::exp(-0.5 * k * k / (sigmaPx * sigmaPx));
  for (double& x : w) x /= sum;
  const int n = g.n;
  std::vector<float> tmp(g.value.size());
  // Beyond the square the mask is taken as its border pixel (the square is larger than the
  // region, so its border is background or, truncated, the organ running on).
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double acc = 0;
      for (int k = -r; k <= r; ++k)
        acc += w[k + r] * g.value[static_cast<std::size_t>(j) * n + std::clamp(i + k, 0, n - 1)];
      tmp[static_cast<std::size_t>(j) * n + i] = static_cast<float>(acc);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double acc = 0;
      for (int k = -r; k <= r; ++k)
        acc += w[k + r] * tmp[static_cast<std::size_t>(std::clamp(j + k, 0, n - 1)) * n + i];
      const auto v = static_cast<float>(acc);
      g.value[static_cast<std::size_t>(j) * n + i] = v;
      g.label[static_cast<std::size_t>(j) * n + i] = v >= kLevel ? kObject : kOutside;
    }
}

/// The object pixel the region grows from: the centre, else the nearest object pixel within
/// `snapMm`; -1 when there is none.
std::int64_t startPixel(const PlaneGrid& g, double snapMm) {
  const int c = (g.n - 1) / 2;
  if (g.label[static_cast<std::size_t>(c) * g.n + c] == kObject)
    return static_cast<std::int64_t>(c) * g.n + c;
  const int r = static_cast<int>(std::ceil(snapMm / g.h));
  std::int64_t best = -1;
  double bestD = std::numeric_limits<double>::infinity();
  for (int j = std::max(0, c - r); j <= std::min(g.n - 1, c + r); ++j)
    for (int i = std::max(0, c - r); i <= std::min(g.n - 1, c + r); ++i) {
      const double d = std::hypot(i - c, j - c) * g.h;
      if (d <= snapMm && d < bestD && g.label[static_cast<std::size_t>(j) * g.n + i] == kObject)
        bestD = d, best = static_cast<std::int64_t>(j) * g.n + i;
    }
  return best;
}

bool regionTouchesBorder(const PlaneGrid& g) {
  for (int k = 0; k < g.n; ++k) {
    const std::size_t last = static_cast<std::size_t>(g.n - 1);
    if (g.label[k] == kRegion || g.label[last * g.n + k] == kRegion ||
        g.label[static_cast<std::size_t>(k) * g.n] == kRegion ||
        g.label[static_cast<std::size_t>(k) * g.n + last] == kRegion)
      return true;
  }
  return false;
}

/// Closed outlines of the region at the 0.5 level by marching squares, each segment oriented
/// with the region on its left, so outer loops run counter-clockwise and holes clockwise.
std::vector<std::vector<Point2>> traceOutlines(const PlaneGrid& g) {
  const int n = g.n;
  // Only the region's pixels keep their value: other object parts the plane cuts (a loop of
  // the colon beside this one) become background, so no outline is traced around them.
  auto field = [&](int i, int j) {
    const std::size_t k = static_cast<std::size_t>(j) * n + i;
    return g.label[k] == kObject ? 0.0 : static_cast<double>(g.value[k]);
  };
  auto inside = [&](int i, int j) {
    return g.label[static_cast<std::size_t>(j) * n + i] == kRegion;
  };
  // Edge ids: horizontal edge (i,j)-(i+1,j) = 2 (j n + i), vertical edge (i,j)-(i,j+1) = that + 1.
  auto hEdge = [n](int i, int j) { return 2 * (static_cast<std::int64_t>(j) * n + i); };
  auto vEdge = [n](int i, int j) { return 2 * (static_cast<std::int64_t>(j) * n + i) + 1; };
  auto edgePoint = [&](std::int64_t id) {
    const std::int64_t p = id / 2;
    const int i = static_cast<int>(p % n), j = static_cast<int>(p / n);
    const bool vertical = id % 2 == 1;
    const double a = field(i, j), b = vertical ? field(i, j + 1) : field(i + 1, j);
    const double t = b != a ? std::clamp((kLevel - a) / (b - a), 0.0, 1.0) : 0.5;
    return vertical ? g.at(i, j + t) : g.at(i + t, j);
  };
  std::unordered_map<std::int64_t, std::int64_t> next;  // segment start edge -> end edge
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      // Corners counter-clockwise a b c d and edge k from corner k to corner k+1.
      const bool in[4] = {inside(i, j), inside(i + 1, j), inside(i + 1, j + 1), inside(i, j + 1)};
      if (in[0] == in[1] && in[1] == in[2] && in[2] == in[3]) continue;
      const std::int64_t edge[4] = {hEdge(i, j), vEdge(i + 1, j), hEdge(i, j + 1), vEdge(i, j)};
      int exits[2], entries[2], ne = 0, nn = 0;
      for (int k = 0; k < 4; ++k) {
        if (in[k] && !in[(k + 1) % 4]) exits[ne++] = k;
        if (!in[k] && in[(k + 1) % 4]) entries[nn++] = k;
      }
      if (ne == 1) {
        next[edge[exits[0]]] = edge[entries[0]];
        continue;
      }
      // A saddle: the cell's centre value decides whether the two inside corners connect
      // (pair each exit with the next entry) or stay apart (with the previous one).
      const double centre =
          (field(i, j) + field(i + 1, j) + field(i + 1, j + 1) + field(i, j + 1)) / 4;
      const int shift = centre >= kLevel ? 1 : 3;
      for (int e = 0; e < 2; ++e) {
        const int want = (exits[e] + shift) % 4;
        next[edge[exits[e]]] = edge[want];
      }
    }
  std::vector<std::vector<Point2>> loops;
  while (!next.empty()) {
    const std::int64_t first = next.begin()->first;
    std::vector<Point2> loop;
    std::int64_t e = first;
    // Every edge point starts one segment and ends one, so each chain closes; the guard only
    // protects against a malformed field (NaN) leaving a chain open.
    for (std::size_t guard = 0, limit = next.size(); guard <= limit; ++guard) {
      const auto it = next.find(e);
      if (it == next.end()) break;
      loop.push_back(edgePoint(e));
      e = it->second;
      next.erase(it);
      if (e == first) break;
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  std::sort(loops.begin(), loops.end(),
            [](const auto& a, const auto& b) { return polygonArea(a) > polygonArea(b); });
  return loops;
}

double segmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0;
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

double outlineDistance(const Point2& p, const std::vector<std::vector<Point2>>& loops) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& l : loops)
    for (std::size_t k = 0; k < l.size(); ++k)
      best = std::min(best, segmentDistance(p, l[k], l[(k + 1) % l.size()]));
  return best;
}

/// The largest inscribed circle: the exact distance transform of the region's pixels proposes
/// the few pixels nearest the maximum, the exact distance to the outline ranks them, and a
/// pattern search refines the best one below a pixel (the distance is flat near its maximum,
/// so a pixel-grid answer would lose up to 0.7 pixel of radius).
void inscribedCircle(const PlaneGrid& g, CrossSection& cs) {
  const std::size_t count = g.label.size();
  std::vector<std::uint8_t> feature(count);
  for (std::size_t k = 0; k < count; ++k) feature[k] = g.label[k] == kRegion ? 0 : 1;
  std::vector<float> d2(count);
  grid::squaredDistanceTransform(feature.data(), {g.n, g.n, 1}, {g.h, g.h, 1}, d2.data());
  float maxD2 = 0;
  for (std::size_t k = 0; k < count; ++k)
    if (feature[k] == 0) maxD2 = std::max(maxD2, d2[k]);
  const double cut = std::max(0.0, std::sqrt(maxD2) - 2 * g.h);
  std::vector<std::pair<float, std::size_t>> candidates;
  for (std::size_t k = 0; k < count; ++k)
    if (feature[k] == 0 && d2[k] >= cut * cut) candidates.emplace_back(d2[k], k);
  std::sort(candidates.begin(), candidates.end(), std::greater<>());
  if (candidates.size() > 64) candidates.resize(64);
  Point2 best{};
  double bestR = -1;
  for (const auto& c : candidates) {
    const Point2 p = g.at(static_cast<double>(c.second % g.n), static_cast<double>(c.second / g.n));
    const double r = outlineDistance(p, cs.contours);
    if (r > bestR) bestR = r, best = p;
  }
  if (bestR < 0) return;
  for (double step = g.h / 2; step > g.h / 64;) {
    bool moved = false;
    for (int k = 0; k < 8 && !moved; ++k) {
      const double a = k * kPi / 4;
      const Point2 q{best.x + step * std::cos(a), best.y + step * std::sin(a)};
      const double r = outlineDistance(q, cs.contours);
      if (r > bestR) bestR = r, best = q, moved = true;
    }
    if (!moved) step /= 2;
  }
  cs.inscribedCentre = best;
  cs.inscribedDiameterMm = 2 * bestR;
}

std::vector<Point2> convexHull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(), [](const Point2& a, const Point2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  if (p.size() < 3) return p;
  auto turn = [](const Point2& o, const Point2& a, const Point2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  // Andrew's monotone chain: lower hull then upper hull, counter-clockwise.
  std::vector<Point2> h(2 * p.size());
  std::size_t k = 0;
  for (const Point2& q : p) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], q) <= 0) --k;
    h[k++] = q;
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

Vec3 CrossSection::toWorld(const Point2& p) const {
  return add(pointMm, add(scale(uAxis, p.x), scale(vAxis, p.y)));
}

double polygonArea(const std::vector<Point2>& l) {
  double a = 0;
  for (std::size_t k = 0; k < l.size(); ++k) {
    const Point2& p = l[k];
    const Point2& q = l[(k + 1) % l.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return a / 2;
}

double polygonPerimeter(const std::vector<Point2>& l) {
  double s = 0;
  for (std::size_t k = 0; k < l.size(); ++k) {
    const Point2& p = l[k];
    const Point2& q = l[(k + 1) % l.size()];
    s += std::hypot(q.x - p.x, q.y - p.y);
  }
  return s;
}

Feret feretDiameters(const std::vector<Point2>& points) {
  Feret f;
  const std::vector<Point2> h = convexHull(points);
  if (h.size() < 2) return f;
  // Hulls of cross-sections have a few hundred points: the quadratic scans are cheaper than
  // the bookkeeping of rotating calipers and cannot miss an antipodal pair.
  for (std::size_t a = 0; a < h.size(); ++a)
    for (std::size_t b = a + 1; b < h.size(); ++b) {
      const double d = std::hypot(h[a].x - h[b].x, h[a].y - h[b].y);
      if (d > f.maxMm) f.maxMm = d, f.maxCaliper = {h[a], h[b]};
    }
  if (h.size() < 3) return f;
  // The minimum width of a convex polygon is attained with one caliper on an edge.
  f.minMm = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < h.size(); ++e) {
    const Point2& a = h[e];
    const Point2& b = h[(e + 1) % h.size()];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len <= 0) continue;
    const double nx = -(b.y - a.y) / len, ny = (b.x - a.x) / len;  // inward normal (CCW hull)
    double width = 0;
    Point2 far = a;
    for (const Point2& q : h) {
      const double d = (q.x - a.x) * nx + (q.y - a.y) * ny;
      if (d > width) width = d, far = q;
    }
    if (width < f.minMm) {
      f.minMm = width;
      f.minCaliper = {far, Point2{far.x - width * nx, far.y - width * ny}};
    }
  }
  if (!std::isfinite(f.minMm)) f.minMm = 0;
  return f;
}

CrossSection measureCrossSection(const LinearSampler& mask, const Vec3& pointMm,
                                 const Vec3& tangent, const Vec3& uHint,
                                 const CrossSectionOptions& o) {
  CrossSection cs;
  cs.pointMm = pointMm;
  const double tl = norm(tangent);
  if (!(tl > 0)) throw Error("cross-section: the path's tangent is zero");
  cs.tangent = scale(tangent, 1 / tl);
  // A hint along the tangent: any axis across it will do.
  cs.uAxis = detail::unitAcross(uHint, cs.tangent);
  cs.vAxis = cross(cs.tangent, cs.uAxis);

  const Volume& volume = mask.volume();
  const double h0 = o.pixelMm > 0 ? o.pixelMm : smallestSpacing(volume) / 2;
  const double snapMm = norm(volume.geometry().spacing);
  const double sigmaMm = o.smoothingMm >= 0 ? o.smoothingMm : largestSpacing(volume) / 2;
  double half = std::min(o.initialHalfWidthMm > 0 ? o.initialHalfWidthMm : 16.0, o.maxHalfWidthMm);
  PlaneGrid g;
  for (;;) {
    g.h = h0;
    g.n = 2 * static_cast<int>(std::ceil(half / h0)) + 1;
    if (g.n > o.maxPixels) {
      g.n = o.maxPixels | 1;
      g.h = 2 * half / (g.n - 1);
    }
    samplePlane(mask, cs, g);
    smoothPlane(g, sigmaMm / g.h);
    const std::int64_t start = startPixel(g, snapMm);
    if (start < 0) return cs;  // not in the object: inObject stays false
    grid::floodFill(g.label.data(), {g.n, g.n, 1}, {start}, kObject, kRegion, 6);
    if (!regionTouchesBorder(g)) break;
    if (half >= o.maxHalfWidthMm) {
      // The plane runs along the organ: close the outline at the square's border.
      cs.truncated = true;
      for (int k = 0; k < g.n; ++k) {
        const std::size_t last = static_cast<std::size_t>(g.n - 1);
        for (const std::size_t idx :
             {static_cast<std::size_t>(k), last * g.n + k, static_cast<std::size_t>(k) * g.n,
              static_cast<std::size_t>(k) * g.n + last})
          if (g.label[idx] == kRegion) g.label[idx] = kOutside, g.value[idx] = 0;
      }
      break;
    }
    half = std::min(2 * half, o.maxHalfWidthMm);
  }
  cs.inObject = true;
  cs.contours = traceOutlines(g);
  if (cs.contours.empty()) return cs;
  for (const auto& l : cs.contours) {
    cs.areaMm2 += polygonArea(l);
    cs.perimeterMm += polygonPerimeter(l);
  }
  cs.areaMm2 = std::max(0.0, cs.areaMm2);
  cs.equivalentDiameterMm = 2 * std::sqrt(cs.areaMm2 / kPi);
  cs.feret = feretDiameters(cs.contours.front());
  cs.minDiameterMm = cs.feret.minMm;
  cs.maxDiameterMm = cs.feret.maxMm;
  inscribedCircle(g, cs);
  return cs;
}

}  // namespace viren::measure
