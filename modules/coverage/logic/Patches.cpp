/// \file Patches.cpp
/// The unseen patches (unseen triangles connected through shared edges) and, for each, the
/// camera on the path that sees most of it.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "Parallel.h"
#include "viren/core/Error.h"
#include "viren/coverage/Coverage.h"
#include "viren/nav/PathFrames.h"

namespace viren::coverage {

namespace {

struct UnionFind {
  std::vector<std::int32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::int32_t find(std::int32_t x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      auto& p = parent[static_cast<std::size_t>(x)];
      p = parent[static_cast<std::size_t>(p)];
      x = p;
    }
    return x;
  }
  void unite(std::int32_t a, std::int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[static_cast<std::size_t>(a)] = b;  // the smaller id is the root
  }
};

// Area of the sorted `patch` triangles that the sorted `visible` ids hold.
double sharedArea(const WallMesh& wall, const std::vector<std::int32_t>& patch,
                  const std::vector<std::int32_t>& visible) {
  double area = 0;
  auto a = patch.begin();
  auto b = visible.begin();
  while (a != patch.end() && b != visible.end()) {
    if (*a < *b) {
      ++a;
    } else if (*b < *a) {
      ++b;
    } else {
      area += wall.areaMm2[static_cast<std::size_t>(*a)];
      ++a;
      ++b;
    }
  }
  return area;
}

}  // namespace

std::vector<Patch> unseenPatches(const WallMesh& wall, const std::vector<std::uint8_t>& seen) {
  if (seen.size() != wall.size())
    throw Error("the seen map has " + std::to_string(seen.size()) + " triangles, the wall " +
                std::to_string(wall.size()));
  // Unseen triangles of area 0 (degenerate) belong to no patch: they add no area.
  auto unseen = [&](std::size_t t) { return seen[t] == 0 && wall.areaMm2[t] > 0; };
  std::vector<std::pair<std::uint64_t, std::int32_t>> edges;
  for (std::size_t t = 0; t < wall.size(); ++t) {
    if (!unseen(t)) continue;
    const auto& tri = wall.triangles[t];
    for (int e = 0; e < 3; ++e) {
      auto a = static_cast<std::uint32_t>(tri[e]);
      auto b = static_cast<std::uint32_t>(tri[(e + 1) % 3]);
      if (a > b) std::swap(a, b);
      edges.emplace_back((static_cast<std::uint64_t>(a) << 32) | b, static_cast<std::int32_t>(t));
    }
  }
  std::sort(edges.begin(), edges.end());
  UnionFind sets(wall.size());
  for (std::size_t i = 1; i < edges.size(); ++i)
    if (edges[i].first == edges[i - 1].first) sets.unite(edges[i].second, edges[i - 1].second);

  std::vector<std::int32_t> patchOf(wall.size(), -1);
  std::vector<Patch> patches;
  for (std::size_t t = 0; t < wall.size(); ++t) {
    if (!unseen(t)) continue;
    const std::int32_t root = sets.find(static_cast<std::int32_t>(t));
    std::int32_t& index = patchOf[static_cast<std::size_t>(root)];
    if (index < 0) {
      index = static_cast<std::int32_t>(patches.size());
      patches.emplace_back();
    }
    Patch& p = patches[static_cast<std::size_t>(index)];
    p.triangles.push_back(static_cast<std::int32_t>(t));
    const double a = wall.areaMm2[t];
    p.areaMm2 += a;
    p.centroidMm = add(p.centroidMm, scale(wall.centroids[t], a));
  }
  for (Patch& p : patches) p.centroidMm = scale(p.centroidMm, 1 / p.areaMm2);
  // Patches were created in the order of their first triangle: a stable sort keeps that order
  // among equal areas.
  std::stable_sort(patches.begin(), patches.end(),
                   [](const Patch& a, const Patch& b) { return a.areaMm2 > b.areaMm2; });
  return patches;
}

namespace {

// The camera at path frame `fr` looking at `target` (up: the frame's normal made orthogonal,
// else its tangent); false where the target is at the camera or the up is degenerate.
bool lookingAt(const nav::PathFrame& fr, const Vec3& target, double fov, CameraPose& pose) {
  const Vec3 eye = nav::fromGlm(fr.position);
  Vec3 dir = sub(target, eye);
  const double len = norm(dir);
  if (!(len > 1e-6)) return false;
  dir = scale(dir, 1 / len);
  for (const Vec3& axis : {nav::fromGlm(fr.normal), nav::fromGlm(fr.tangent)}) {
    const Vec3 up = sub(axis, scale(dir, dot(axis, dir)));
    if (norm(up) < 1e-6) continue;
    pose.positionMm = eye;
    pose.forward = dir;
    pose.up = scale(up, 1 / norm(up));
    pose.fieldOfViewDeg = fov;
    return true;
  }
  return false;
}

// The best view of one patch among the candidate frames (see findBestViews).
void bestView(const VisibilityRenderer& renderer, const std::vector<nav::PathFrame>& frames,
              Patch& patch, const BestViewOptions& options) {
  const WallMesh& wall = renderer.wall();
  const Vec3& target = patch.centroidMm;
  // The path positions within the viewing distance of the patch (or the nearest one).
  std::vector<std::size_t> near;
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double d = distance(nav::fromGlm(frames[i].position), target);
    if (d < best) {
      best = d;
      nearest = i;
    }
    if (d <= options.criteria.maxDistanceMm && d > 1e-6) near.push_back(i);
  }
  if (near.empty()) near.push_back(nearest);
  if (near.size() > static_cast<std::size_t>(options.maxCandidates)) {
    std::vector<std::size_t> thinned;
    const auto m = static_cast<std::size_t>(options.maxCandidates);
    for (std::size_t k = 0; k < m; ++k) thinned.push_back(near[k * near.size() / m]);
    near = std::move(thinned);
  }
  // Candidates compared on a searchSize buffer; the winner rendered again at `size` (its
  // visible set is what visiting it shows). Without any area seen: the best-facing one.
  const int search =
      options.searchSize > 0 ? std::min(options.searchSize, options.size) : options.size;
  double bestArea = -1, bestFacing = -1;
  std::size_t chosen = near.size();
  CameraPose chosenPose;
  for (std::size_t c = 0; c < near.size(); ++c) {
    CameraPose pose;
    if (!lookingAt(frames[near[c]], target, options.fieldOfViewDeg, pose)) continue;
    const double area = sharedArea(
        wall, patch.triangles, renderer.visibleTriangles(pose, search, search, options.criteria));
    double facing = 0;
    for (const std::int32_t t : patch.triangles)
      facing += wall.areaMm2[static_cast<std::size_t>(t)] *
                std::abs(dot(wall.normals[static_cast<std::size_t>(t)], pose.forward));
    if (area > bestArea || (area == bestArea && area == 0 && facing > bestFacing)) {
      bestArea = area;
      bestFacing = facing;
      chosen = c;
      chosenPose = pose;
    }
  }
  if (chosen == near.size()) return;
  patch.hasView = true;
  patch.view = chosenPose;
  patch.viewArcMm = frames[near[chosen]].s;
  patch.viewVisible =
      renderer.visibleTriangles(chosenPose, options.size, options.size, options.criteria);
  patch.viewSeenAreaMm2 = sharedArea(wall, patch.triangles, patch.viewVisible);
}

}  // namespace

void findBestViews(const VisibilityRenderer& renderer, const nav::PathFrames& path,
                   std::vector<Patch>& patches, const BestViewOptions& options,
                   const Progress::Range& progress, int count) {
  if (options.candidateStepMm <= 0 || options.maxCandidates < 1 || options.size < 8)
    throw Error("best views need a candidate step above 0, candidates and an id buffer >= 8 px");
  if (options.threads < 0 || options.threads > 64) throw Error("threads must be 0 to 64");
  const std::size_t todo =
      count < 0 ? patches.size() : std::min(patches.size(), static_cast<std::size_t>(count));
  const double length = path.length();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / options.candidateStepMm)));
  std::vector<nav::PathFrame> frames;
  frames.reserve(static_cast<std::size_t>(steps) + 1);
  for (int i = 0; i <= steps; ++i) frames.push_back(path.at(length * i / steps));

  // The patches shared out over the threads (each patch's view is independent of the others).
  const unsigned threads = todo < 2 ? 1U : threadCount(options.threads);
  parallelFor(todo, threads, progress,
              [&](std::size_t pi, unsigned) { bestView(renderer, frames, patches[pi], options); });
}

}  // namespace viren::coverage
