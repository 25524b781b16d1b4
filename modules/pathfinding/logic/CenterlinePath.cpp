/// \file CenterlinePath.cpp
/// The stages of the optimal path that do not depend on the thinning: mask preparation, snapping
/// to the object and to the skeleton, the shortest route on the skeleton graph, smoothing inside
/// the lumen and uniform resampling (Centerline.h).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>

#include "MaskLookup.h"
#include "viren/core/Error.h"
#include "viren/core/Vec3.h"
#include "viren/path/Centerline.h"
#include "viren/path/PathCentring.h"

namespace viren::path {

namespace {

// Stage timings for CenterlineResult::seconds; steady_clock so a wall-clock change cannot make a
// stage negative.
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// World LPS position in mm for error messages, one decimal: enough to find the point in a viewer.
std::string formatMm(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.1f, %.1f, %.1f) mm", p[0], p[1], p[2]);
  return buf;
}

/// Lumen radius at a world point from the radius map: the smallest radius(v) + |p - v| over the
/// 8 voxel centres v around p. Each term bounds the distance from p to the nearest background
/// centre (triangle inequality) and the smallest is tight where the wall lies beyond one of them;
/// unlike trilinear interpolation it does not flatten the ridge of the map on the axis of a tube.
/// Outside the grid the nearest voxels are used.
double radiusAtPoint(const LumenRadius& radiusMm, const ImageGeometry& g, const Vec3& pointMm) {
  const auto& d = g.dimensions;
  const Vec3 ci = g.worldToIndex(pointMm);
  std::int64_t i0[3];
  for (int a = 0; a < 3; ++a)
    // The lower corner of the 2x2x2 cell is clamped so that all eight corners are inside the grid,
    // which also gives the "nearest voxels" behaviour outside it.
    i0[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(ci[a])), 0,
                                     std::max<std::int64_t>(d[a] - 2, 0));
  double best = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 8; ++c) {
    std::int64_t idx[3];
    for (int a = 0; a < 3; ++a) idx[a] = std::min(i0[a] + ((c >> a) & 1), d[a] - 1);
    const std::int64_t vi = idx[0] + d[0] * (idx[1] + d[1] * idx[2]);
    const double r = radiusMm(vi);
    if (r == 0 && !radiusMm.isWall(vi)) continue;  // background beyond a cut face: no bound
    const Vec3 v = g.indexToWorld({double(idx[0]), double(idx[1]), double(idx[2])});
    best = std::min(best, r + distance(pointMm, v));
  }
  return std::isinf(best) ? 0.0 : best;
}

using detail::insideObject;  // MaskLookup.h: keeps the smoothed path inside the lumen

/// Points along a polyline from its first point, each exactly `step` mm (straight-line distance)
/// from the one before, so the spacing is uniform even where the polyline wiggles; the last point
/// of the polyline ends the result (a sample closer than 1 % of a step to it is replaced by it).
std::vector<Vec3> resamplePolyline(const std::vector<Vec3>& p, double step) {
  std::vector<Vec3> out;
  if (p.empty()) return out;
  out.push_back(p.front());
  // Only whole segments closer than `step` to the last sample are skipped; the sample itself is
  // found on the first segment that reaches out to `step`, so one segment can yield several
  // samples.
  Vec3 cur = p.front();  // last sample
  Vec3 a = p.front();    // where the search continues, on segment (i - 1, i)
  const double step2 = step * step;
  for (std::size_t i = 1; i < p.size();) {
    const Vec3& b = p[i];
    const Vec3 e{b[0] - cur[0], b[1] - cur[1], b[2] - cur[2]};
    if (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] < step2) {
      a = b;
      ++i;
      continue;
    }
    // |a + u (b - a) - cur| = step with |a - cur| < step <= |b - cur|: one root in (0, 1].
    const Vec3 dv{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const Vec3 f{a[0] - cur[0], a[1] - cur[1], a[2] - cur[2]};
    const double qa = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
    const double qb = 2 * (f[0] * dv[0] + f[1] * dv[1] + f[2] * dv[2]);
    const double qc = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] - step2;
    // Larger root of qa u^2 + qb u + qc = 0; qc < 0 makes the roots straddle 0, so the larger one
    // is the forward crossing. The clamp and the max(0, ...) only absorb rounding.
    const double u =
        std::clamp((-qb + std::sqrt(std::max(0.0, qb * qb - 4 * qa * qc))) / (2 * qa), 0.0, 1.0);
    cur = {a[0] + u * dv[0], a[1] + u * dv[1], a[2] + u * dv[2]};
    out.push_back(cur);
    a = cur;
  }
  if (out.size() > 1 && distance(out.back(), p.back()) < 0.01 * step)
    out.back() = p.back();
  else if (distance(out.back(), p.back()) > 0)
    out.push_back(p.back());
  return out;
}

/// Where a skeleton voxel lies in the graph: a node, or point `point` of branch `branch`.
struct SkeletonLocation {
  int node = -1;
  int branch = -1;
  int point = -1;
};

// One of the 26 index steps with its length in mm, taken from the geometry so that anisotropic
// spacing (thick CT slices) and a direction matrix are both respected.
struct Neighbour26 {
  int dx, dy, dz;
  double mm;
};
std::vector<Neighbour26> neighbourSteps(const ImageGeometry& g) {
  std::vector<Neighbour26> steps;
  const Vec3 o = g.indexToWorld({0, 0, 0});
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        steps.push_back(
            {dx, dy, dz, distance(o, g.indexToWorld({double(dx), double(dy), double(dz)}))});
      }
  return steps;
}

/// Dijkstra through object voxels from `from` until a voxel of `located` is reached.
SkeletonLocation snapToSkeleton(const std::uint8_t* mask, const ImageGeometry& g,
                                const std::unordered_map<std::int64_t, SkeletonLocation>& located,
                                std::int64_t from, const Vec3& pointMm, const char* what,
                                const Progress::Range& progress) {
  const auto& d = g.dimensions;
  const std::int64_t nx = d[0], ny = d[1], nz = d[2];
  const std::vector<Neighbour26> steps = neighbourSteps(g);
  // A hash map rather than a grid-sized array: the search stops at the first skeleton voxel,
  // normally close by, and allocating a distance per voxel of a CT volume for each snap would cost
  // more than the search. Stale heap entries (a shorter distance was found later) are skipped when
  // popped.
  std::unordered_map<std::int64_t, double> dist;
  using Item = std::pair<double, std::int64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  dist[from] = 0;
  heap.push({0.0, from});
  std::int64_t pops = 0;
  while (!heap.empty()) {
    const auto [du, u] = heap.top();
    heap.pop();
    if (du > dist[u]) continue;
    // The first skeleton voxel popped is the nearest one along a path inside the object, which is
    // why this is a Dijkstra and not a nearest-in-space search: the nearest in space can be across
    // a wall, in a neighbouring loop of the organ.
    auto it = located.find(u);
    if (it != located.end()) return it->second;
    if ((++pops & 0xffff) == 0) progress.throwIfCanceled();
    const std::int64_t i = u % nx, j = (u / nx) % ny, k = u / (nx * ny);
    for (const auto& s : steps) {
      const std::int64_t ii = i + s.dx, jj = j + s.dy, kk = k + s.dz;
      if (ii < 0 || jj < 0 || kk < 0 || ii >= nx || jj >= ny || kk >= nz) continue;
      const std::int64_t v = ii + nx * (jj + ny * kk);
      if (!mask[v]) continue;
      const double dv = du + s.mm;
      auto [pos, inserted] = dist.try_emplace(v, dv);
      if (!inserted) {
        if (dv >= pos->second) continue;
        pos->second = dv;
      }
      heap.push({dv, v});
    }
  }
  throw Error(std::string(what) + " " + formatMm(pointMm) +
              ": no skeleton voxel can be reached from it inside the object");
}

}  // namespace

// The names used on the command line and in PATH.json's "method".
const char* centerlineMethodName(CenterlineMethod m) {
  return m == CenterlineMethod::Distance ? "distance" : "thinning";
}

CenterlineMethod parseCenterlineMethod(const std::string& name) {
  if (name == "thinning") return CenterlineMethod::Thinning;
  if (name == "distance") return CenterlineMethod::Distance;
  throw Error("unknown centerline method '" + name + "' (use thinning or distance)");
}

std::int64_t snapToObject(const std::uint8_t* mask, const ImageGeometry& g, const Vec3& pointMm,
                          const char* what) {
  const auto& d = g.dimensions;
  const Index3 n = g.worldToNearestIndex(pointMm);
  if (g.contains(n) && mask[n[0] + d[0] * (n[1] + d[1] * n[2])])
    return n[0] + d[0] * (n[1] + d[1] * n[2]);
  // Not in the object: search the object voxel with the nearest centre within one voxel diagonal
  // (mm). The box searched is that radius converted to voxels per axis, plus one voxel of margin.
  // A point farther away is a user error (a seed clicked outside the organ), not something to snap.
  const double diagonal = std::sqrt(g.spacing[0] * g.spacing[0] + g.spacing[1] * g.spacing[1] +
                                    g.spacing[2] * g.spacing[2]);
  const Vec3 ci = g.worldToIndex(pointMm);
  std::int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const double reach = diagonal / g.spacing[a] + 1;
    lo[a] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(ci[a] - reach)));
    hi[a] = std::min<std::int64_t>(d[a] - 1, static_cast<std::int64_t>(std::ceil(ci[a] + reach)));
  }
  std::int64_t best = -1;
  double bestMm = std::numeric_limits<double>::infinity();
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
        const std::int64_t v = i + d[0] * (j + d[1] * k);
        if (!mask[v]) continue;
        const double dm = distance(pointMm, g.indexToWorld({double(i), double(j), double(k)}));
        if (dm < bestMm) {
          bestMm = dm;
          best = v;
        }
      }
  if (best < 0 || bestMm > diagonal) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f", diagonal);
    throw Error(std::string(what) + " " + formatMm(pointMm) +
                " is outside the object: no object voxel within one voxel diagonal (" + buf +
                " mm)");
  }
  return best;
}

CenterlinePath smoothAndResample(const std::vector<Vec3>& rawMm, const std::uint8_t* mask,
                                 const LumenRadius& radiusMm, const ImageGeometry& g, double stepMm,
                                 double window, const PathCentring& centring) {
  // Written as !(x > 0) so that NaN is rejected too.
  if (!(stepMm > 0)) throw Error("the path step must be positive");
  CenterlinePath path;
  if (rawMm.empty()) return path;
  auto radiusAt = [&](const Vec3& p) { return radiusAtPoint(radiusMm, g, p); };
  const double minSpacing = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  // The raw route is a chain of voxel centres; resampling it first at a fine step h (well below a
  // voxel and below the output step) makes the window below a number of samples proportional to a
  // length in mm, and lets the lumen check work at sub-voxel resolution.
  const double h = std::min(0.25 * minSpacing, 0.5 * stepMm);
  const std::vector<Vec3> fine = resamplePolyline(rawMm, h);
  const std::size_t n = fine.size();

  std::vector<Vec3> smooth = fine;
  if (n > 2 && window > 0) {
    // Half-width (in fine samples) of the window at each point, from the local radius; shrunk
    // near the ends so that the window stays symmetric and the ends stay where they are.
    std::vector<double> r(n);
    std::vector<std::size_t> k(n);
    for (std::size_t i = 0; i < n; ++i) {
      r[i] = radiusAt(fine[i]);
      // The radius is floored at one voxel so that a point next to the wall (radius near 0) still
      // gets some smoothing of the staircase.
      k[i] = static_cast<std::size_t>(std::lround(0.5 * window * std::max(r[i], minSpacing) / h));
      k[i] = std::min({k[i], i, n - 1 - i});
    }
    // Two passes of the moving average (a triangular kernel): the voxel staircase is damped
    // much more than by one pass of twice the width, with less shrinking of real bends.
    // Each pass uses prefix sums, so a window costs O(1) per point whatever its width.
    std::vector<Vec3> prefix(n + 1);
    for (int pass = 0; pass < 2; ++pass) {
      prefix[0] = {0, 0, 0};
      for (std::size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a) prefix[i + 1][a] = prefix[i][a] + smooth[i][a];
      for (std::size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a)
          smooth[i][a] =
              (prefix[i + k[i] + 1][a] - prefix[i - k[i]][a]) / static_cast<double>(2 * k[i] + 1);
    }
    // Stay inside the lumen: pull each point back towards the raw one while it would leave the
    // object or come closer to the wall than half the local radius.
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = fine[i];
      const Vec3 q = smooth[i];
      smooth[i] = p;
      // Falls back to the raw point (t = 0), which lies on the skeleton and so inside the object.
      for (double t : {1.0, 0.75, 0.5, 0.25}) {
        const Vec3 x{p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])};
        if (insideObject(mask, g, x) && radiusAt(x) >= 0.5 * r[i]) {
          smooth[i] = x;
          break;
        }
      }
    }
  }
  // The moving average above only damps the staircase (and cuts bends); centring then puts each
  // point in the middle of its cross-section (PathCentring.h).
  if (centring.iterations > 0) smooth = centrePolyline(smooth, mask, radiusMm, g, centring);
  path.pointsMm = resamplePolyline(smooth, stepMm);
  // A resampled point lies on the straight segment between two smoothed samples, which can cut a
  // corner of the wall where neighbouring samples were pulled back by different amounts (and the
  // raw route itself can, next to the centroid of a curved junction cluster): move such a point
  // towards the nearest raw sample inside the object until it is inside.
  std::vector<char> fineInside;
  for (Vec3& p : path.pointsMm) {
    if (insideObject(mask, g, p)) continue;
    if (fineInside.empty()) {
      fineInside.resize(n);
      for (std::size_t i = 0; i < n; ++i) fineInside[i] = insideObject(mask, g, fine[i]);
    }
    std::size_t nearest = n;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const double d = distance(p, fine[i]);
      if (fineInside[i] && d < best) best = d, nearest = i;
    }
    if (nearest == n) continue;  // no raw sample inside (cannot happen for a skeleton route)
    const Vec3 raw = fine[nearest];
    Vec3 moved = raw;
    for (double t : {0.25, 0.5, 0.75}) {  // keep as much of the smoothing as stays inside
      const Vec3 x{p[0] + t * (raw[0] - p[0]), p[1] + t * (raw[1] - p[1]),
                   p[2] + t * (raw[2] - p[2])};
      if (insideObject(mask, g, x)) {
        moved = x;
        break;
      }
    }
    p = moved;
  }
  // Radii and length are taken from the final points, so they describe the path that is returned.
  path.radiusMm.reserve(path.pointsMm.size());
  for (const Vec3& p : path.pointsMm) path.radiusMm.push_back(radiusAt(p));
  for (std::size_t i = 1; i < path.pointsMm.size(); ++i)
    path.lengthMm += distance(path.pointsMm[i - 1], path.pointsMm[i]);
  return path;
}

std::vector<Vec3> skeletonRoute(const SkeletonGraph& graph, const std::uint8_t* mask,
                                const Vec3& startMm, const Vec3& endMm,
                                const Progress::Range& progress) {
  const ImageGeometry& g = graph.geometry;
  const std::int64_t startVoxel = snapToObject(mask, g, startMm, "start point");
  const std::int64_t endVoxel = snapToObject(mask, g, endMm, "end point");

  // Every skeleton voxel of the live graph, keyed by linear voxel index, with where it sits in the
  // graph. Branch voxels map to a point of the branch's polyline (voxelPoints), since a junction
  // cluster is one node but many voxels.
  std::unordered_map<std::int64_t, SkeletonLocation> located;
  for (std::size_t n = 0; n < graph.nodes.size(); ++n)
    if (!graph.nodes[n].removed)
      for (std::int64_t v : graph.nodes[n].voxels) located[v] = {static_cast<int>(n), -1, -1};
  for (std::size_t b = 0; b < graph.branches.size(); ++b)
    if (!graph.branches[b].removed)
      for (std::size_t q = 0; q < graph.branches[b].voxels.size(); ++q)
        located[graph.branches[b].voxels[q]] = {-1, static_cast<int>(b),
                                                graph.branches[b].voxelPoints[q]};
  if (located.empty()) throw Error("the skeleton is empty");

  const SkeletonLocation s =
      // Start and end are snapped independently, each with its own share of the progress range.
      snapToSkeleton(mask, g, located, startVoxel, startMm, "start point", progress.sub(0.0, 0.2));
  const SkeletonLocation t =
      snapToSkeleton(mask, g, located, endVoxel, endMm, "end point", progress.sub(0.2, 0.4));

  // Arc length (mm) from the branch's first point to each of its points.
  auto cumulative = [&](int b) {
    const auto& p = graph.branches[static_cast<std::size_t>(b)].pointsMm;
    std::vector<double> c(p.size(), 0.0);
    for (std::size_t i = 1; i < p.size(); ++i) c[i] = c[i - 1] + distance(p[i - 1], p[i]);
    return c;
  };
  // Points q0..q1 of branch b (either direction), inclusive.
  auto branchPoints = [&](int b, int q0, int q1, std::vector<Vec3>& out) {
    const auto& p = graph.branches[static_cast<std::size_t>(b)].pointsMm;
    if (q0 <= q1)
      for (int q = q0; q <= q1; ++q) out.push_back(p[static_cast<std::size_t>(q)]);
    else
      for (int q = q0; q >= q1; --q) out.push_back(p[static_cast<std::size_t>(q)]);
  };
  // Index of the last point of branch b (the nodeB end).
  auto lastPoint = [&](int b) {
    return static_cast<int>(graph.branches[static_cast<std::size_t>(b)].pointsMm.size()) - 1;
  };

  // Both snapped to the same node: the route is that single point; centerlineFromSkeleton rejects
  // it.
  if (s.node >= 0 && s.node == t.node)
    return {graph.nodes[static_cast<std::size_t>(s.node)].positionMm};

  // Dijkstra over nodes. A node reached from the start's partial branch has fromNode -1 and
  // side 0 (start point towards point 0, nodeA) or 1 (towards the last point, nodeB).
  const double inf = std::numeric_limits<double>::infinity();
  struct Pred {
    int branch = -1, fromNode = -1, side = -1;
  };
  std::vector<double> dist(graph.nodes.size(), inf);
  std::vector<Pred> pred(graph.nodes.size());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  std::vector<double> startCum;
  if (s.node >= 0) {
    dist[static_cast<std::size_t>(s.node)] = 0;
    heap.push({0.0, s.node});
  } else {
    const SkeletonBranch& b = graph.branches[static_cast<std::size_t>(s.branch)];
    startCum = cumulative(s.branch);
    const double toA = startCum[static_cast<std::size_t>(s.point)];
    const double toB = startCum.back() - toA;
    dist[static_cast<std::size_t>(b.nodeA)] = toA;
    pred[static_cast<std::size_t>(b.nodeA)] = {s.branch, -1, 0};
    if (toB < dist[static_cast<std::size_t>(b.nodeB)]) {
      dist[static_cast<std::size_t>(b.nodeB)] = toB;
      pred[static_cast<std::size_t>(b.nodeB)] = {s.branch, -1, 1};
    }
    heap.push({dist[static_cast<std::size_t>(b.nodeA)], b.nodeA});
    heap.push({dist[static_cast<std::size_t>(b.nodeB)], b.nodeB});
  }
  // Edge weights are branch lengths in mm; self loops (nodeA == nodeB) never shorten a route and
  // are skipped. Removed branches are ignored, so pruned spurs are not routed through.
  while (!heap.empty()) {
    const auto [du, u] = heap.top();
    heap.pop();
    if (du > dist[static_cast<std::size_t>(u)]) continue;
    for (int b : graph.nodes[static_cast<std::size_t>(u)].branches) {
      const SkeletonBranch& br = graph.branches[static_cast<std::size_t>(b)];
      if (br.removed || br.nodeA == br.nodeB) continue;
      const int v = br.nodeA == u ? br.nodeB : br.nodeA;
      const double dv = du + br.lengthMm;
      if (dv < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = dv;
        pred[static_cast<std::size_t>(v)] = {b, u, -1};
        heap.push({dv, v});
      }
    }
  }
  progress.throwIfCanceled();

  // Best way to the target: through a node, or along the start's own branch.
  double best = inf;
  int entryNode = -1, entrySide = -1;  // side 0: enter t's branch at nodeA, 1: at nodeB
  bool direct = false;
  std::vector<double> endCum;
  if (t.node >= 0) {
    best = dist[static_cast<std::size_t>(t.node)];
    entryNode = t.node;
  } else {
    const SkeletonBranch& b = graph.branches[static_cast<std::size_t>(t.branch)];
    endCum = cumulative(t.branch);
    const double fromA = endCum[static_cast<std::size_t>(t.point)];
    const double viaA = dist[static_cast<std::size_t>(b.nodeA)] + fromA;
    const double viaB = dist[static_cast<std::size_t>(b.nodeB)] + (endCum.back() - fromA);
    if (viaA <= viaB) {
      best = viaA;
      entryNode = b.nodeA;
      entrySide = 0;
    } else {
      best = viaB;
      entryNode = b.nodeB;
      entrySide = 1;
    }
    if (s.branch == t.branch) {
      const double along = std::abs(startCum[static_cast<std::size_t>(s.point)] - fromA);
      if (along <= best) {
        best = along;
        direct = true;
      }
    }
  }
  if (!(best < inf))
    throw Error("end point " + formatMm(endMm) + " is not connected to the start point " +
                formatMm(startMm) + " inside the object");

  std::vector<Vec3> route;
  if (direct) {
    branchPoints(s.branch, s.point, t.point, route);
    return route;
  }
  // Node sequence from the start side to the entry node.
  // Walk the predecessors back to the node reached first from the start (fromNode -1), then put
  // them in start-to-end order.
  std::vector<int> chain;
  for (int v = entryNode; v >= 0; v = pred[static_cast<std::size_t>(v)].fromNode)
    chain.push_back(v);
  std::reverse(chain.begin(), chain.end());
  const Pred& first = pred[static_cast<std::size_t>(chain.front())];
  if (s.node >= 0)
    route.push_back(graph.nodes[static_cast<std::size_t>(s.node)].positionMm);
  else
    branchPoints(s.branch, s.point, first.side == 0 ? 0 : lastPoint(s.branch), route);
  for (std::size_t c = 1; c < chain.size(); ++c) {
    const Pred& p = pred[static_cast<std::size_t>(chain[c])];
    const SkeletonBranch& br = graph.branches[static_cast<std::size_t>(p.branch)];
    std::vector<Vec3> pts;
    if (br.nodeA == p.fromNode)
      branchPoints(p.branch, 0, lastPoint(p.branch), pts);
    else
      branchPoints(p.branch, lastPoint(p.branch), 0, pts);
    // The branch's first point is the node already at the end of the route; skip it so no point
    // repeats at the joins.
    route.insert(route.end(), pts.begin() + 1, pts.end());
  }
  if (t.node < 0) {
    std::vector<Vec3> pts;
    branchPoints(t.branch, entrySide == 0 ? 0 : lastPoint(t.branch), t.point, pts);
    route.insert(route.end(), pts.begin() + 1, pts.end());
  }
  progress.setFraction(1.0);
  return route;
}

CenterlineResult centerlineFromSkeleton(const std::uint8_t* mask, const LumenRadius& radiusMm,
                                        const std::uint8_t* skeleton, const ImageGeometry& geometry,
                                        const Vec3& startMm, const Vec3& endMm,
                                        const CenterlineOptions& options,
                                        const Progress::Range& progress) {
  CenterlineResult result;
  result.method = CenterlineMethod::Thinning;
  result.variant = options.thinning.variant;
  // Fail early on points outside the object.
  // This is before the graph is built, which can take a while on a large skeleton.
  snapToObject(mask, geometry, startMm, "start point");
  snapToObject(mask, geometry, endMm, "end point");

  // The stages that cannot say how far they are show a busy bar with their message; each one's
  // end is reported as a fraction.
  auto t0 = Clock::now();
  progress.setBusy("Skeleton graph");
  result.skeleton = buildSkeletonGraph(skeleton, geometry, radiusMm);
  result.seconds.push_back({"graph", secondsSince(t0)});
  progress.setFraction(0.2);
  progress.throwIfCanceled();

  t0 = Clock::now();
  progress.setBusy("Pruning the skeleton");
  // Loops first: the branches a cut leaves terminal are then pruned like any other spur.
  if (options.breakLoops) breakLoops(result.skeleton);
  if (options.pruneEnabled) pruneSkeleton(result.skeleton, options.prune);
  orientFromRoot(result.skeleton, startMm);  // the start is the root (e.g. the trachea)
  result.seconds.push_back({"prune", secondsSince(t0)});
  progress.setFraction(0.3);
  progress.throwIfCanceled();

  t0 = Clock::now();
  progress.setBusy("Route through the skeleton");
  std::vector<Vec3> route =
      skeletonRoute(result.skeleton, mask, startMm, endMm, progress.sub(0.3, 0.9));
  // Start and target on the same skeleton voxel (the same point, or two points that snap to
  // one): a one-point "path" that render, flythrough and the workstation refuse.
  if (route.size() < 2 || route.front() == route.back())
    throw Error("start and target are the same point (after snapping to the centerline at " +
                formatMm(route.empty() ? startMm : route.front()) +
                "): no path to compute; pick a target farther along the organ");
  progress.setBusy("Smoothing and resampling the path");
  PathCentring centring;
  centring.iterations = options.centringIterations;
  if (centring.iterations > 0) {
    // The skeleton ends a radius or more short of a lumen's closed ends (several voxels on a
    // coarse grid): reach the requested points when they lie beyond those ends, and keep them
    // fixed while centring, since they are where the user asked the path to start and end.
    centring.fixFirst = extendRouteToPoint(route, startMm, true, mask, geometry);
    centring.fixLast = extendRouteToPoint(route, endMm, false, mask, geometry);
  }
  // The window is in units of the local radius (CenterlineOptions::smoothingWindow).
  result.path = smoothAndResample(route, mask, radiusMm, geometry, options.stepMm,
                                  options.smoothingWindow, centring);
  if (result.path.pointsMm.size() < 2)
    throw Error("the path from " + formatMm(startMm) + " to " + formatMm(endMm) +
                " has fewer than two points: no path to compute");
  result.seconds.push_back({"path", secondsSince(t0)});
  progress.setFraction(1.0);
  return result;
}

}  // namespace viren::path
