/// \file SkeletonGraphPruning.cpp
/// Pruning of short terminal branches (spurs), loop breaking and the merging of nodes left with
/// two branches: the edits that make a thinning's raw skeleton graph a tree of the organ's real
/// branches (see docs/ARCHITECTURE.md, "Pathfinding module: skeleton graph and path").

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <unordered_set>
#include <utility>
#include <vector>

#include "SkeletonGraphEdit.h"
#include "viren/path/SkeletonGraph.h"

namespace viren::path {

using namespace detail;

// One pass is enough: a merge adds a branch, not a node, and leaves the degree of every other
// node as it was.
int mergeDegreeTwoNodes(SkeletonGraph& graph) {
  int merged = 0;
  for (std::size_t n = 0; n < graph.nodes.size(); ++n)
    merged += mergeNode(graph, static_cast<int>(n));
  return merged;
}

int pruneSkeleton(SkeletonGraph& graph, const PruneOptions& options) {
  int removed = 0;
  // Merge first so a chain broken by a clump of junction voxels counts as one branch, with its
  // whole length, when it is compared with the limits.
  mergeDegreeTwoNodes(graph);
  while (true) {
    // Candidates: terminal branches (one end of degree 1, the other of degree >= 3) shorter than
    // both limits.
    std::vector<std::pair<double, int>> candidates;
    for (std::size_t b = 0; b < graph.branches.size(); ++b) {
      const SkeletonBranch& br = graph.branches[b];
      // Loops are never spurs (they have no tip); breakLoops deals with them.
      if (br.removed || br.nodeA == br.nodeB) continue;
      const SkeletonNode& a = graph.nodes[static_cast<std::size_t>(br.nodeA)];
      const SkeletonNode& c = graph.nodes[static_cast<std::size_t>(br.nodeB)];
      const SkeletonNode* junction = nullptr;
      if (a.degree() == 1 && c.degree() >= 3) junction = &c;
      if (c.degree() == 1 && a.degree() >= 3) junction = &a;
      if (!junction) continue;
      const SkeletonNode& tip = junction == &c ? a : c;
      bool cut = false;
      // The organ leaving the scan is not a spur: its tip on a cut face keeps the branch.
      if (options.onCutFace)
        for (std::int64_t v : tip.voxels) cut = cut || options.onCutFace(v);
      if (!cut && br.lengthMm < options.factor * junction->radiusMm &&
          br.lengthMm < options.minLengthMm)
        candidates.push_back({br.lengthMm, static_cast<int>(b)});
    }
    if (candidates.empty()) break;
    // Judge the spurs of a junction together: all of them go, so a fork whose arms are all spurs
    // but one (the two short arms a cut face leaves at a tube's end) becomes an end point on the
    // axis instead of keeping its longest spur as the tube's end; where every branch of the
    // junction is a spur (the whole component is a small star) the two longest stay, as one
    // branch through it.
    std::map<int, std::vector<std::pair<double, int>>> byJunction;
    for (const auto& [length, b] : candidates) {
      const SkeletonBranch& br = graph.branches[static_cast<std::size_t>(b)];
      const int j =
          graph.nodes[static_cast<std::size_t>(br.nodeA)].degree() == 1 ? br.nodeB : br.nodeA;
      byJunction[j].push_back({length, b});
    }
    int removedNow = 0;
    std::vector<int> trimmed;  // junctions that lost spurs
    for (auto& [j, spurs] : byJunction) {
      // Shortest first, so when two must stay it is the two longest.
      std::sort(spurs.begin(), spurs.end());
      const int degree = graph.nodes[static_cast<std::size_t>(j)].degree();
      std::size_t count = spurs.size();
      if (static_cast<int>(count) >= degree) count = count >= 2 ? count - 2 : 0;  // keep two
      for (std::size_t i = 0; i < count; ++i) {
        removeBranch(graph, spurs[i].second);
        ++removedNow;
      }
      if (count > 0) trimmed.push_back(j);
    }
    // A junction cluster's voxels next to a removed spur served only the spur; left in the
    // cluster they are written as one-voxel stubs (end points the graph does not have), and a
    // merge below would make them chain voxels of the branch through the junction.
    if (!trimmed.empty()) {
      std::unordered_set<std::int64_t> live = liveVoxels(graph);
      for (int j : trimmed) trimNode(graph, j, live);
    }
    removed += removedNow;
    mergeDegreeTwoNodes(graph);
    // Removing spurs lowers junction degrees, the merges join the branches left, and the longer
    // branches so formed may expose new terminal branches: repeat until nothing changes.
    if (removedNow == 0) break;
  }
  return removed;
}

int breakLoops(SkeletonGraph& graph) {
  mergeDegreeTwoNodes(graph);
  std::vector<int> parent(graph.nodes.size());
  std::iota(parent.begin(), parent.end(), 0);
  // Union-find over nodes with path halving (Kruskal's algorithm, heaviest first).
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  };
  // Maximum spanning forest by mean radius: a branch closing a cycle is the thinnest of it.
  std::vector<int> order;
  for (std::size_t b = 0; b < graph.branches.size(); ++b)
    if (!graph.branches[b].removed) order.push_back(static_cast<int>(b));
  std::vector<double> meanRadius(graph.branches.size(), 0.0);
  for (int b : order)
    meanRadius[static_cast<std::size_t>(b)] =
        graph.branches[static_cast<std::size_t>(b)].meanRadiusMm();
  // Stable so that equal radii keep index order and the result does not depend on the sort.
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    return meanRadius[static_cast<std::size_t>(x)] > meanRadius[static_cast<std::size_t>(y)];
  });
  std::vector<int> cut, selfLoops;
  for (int b : order) {
    const SkeletonBranch& br = graph.branches[static_cast<std::size_t>(b)];
    if (br.nodeA == br.nodeB) {
      selfLoops.push_back(b);
      continue;
    }
    const int ra = find(br.nodeA), rb = find(br.nodeB);
    if (ra == rb)
      cut.push_back(b);
    else
      parent[static_cast<std::size_t>(ra)] = rb;
  }
  // The spanning forest keeps every component connected, so cutting the rest breaks the cycles
  // without splitting an organ's tree.
  for (int b : cut) removeBranch(graph, b);
  // As after pruning: cluster voxels that only joined a cut branch would be written as stubs.
  if (!cut.empty()) {
    std::unordered_set<std::int64_t> live = liveVoxels(graph);
    for (int b : cut)
      for (int n : {graph.branches[static_cast<std::size_t>(b)].nodeA,
                    graph.branches[static_cast<std::size_t>(b)].nodeB})
        trimNode(graph, n, live);
  }

  // Single-branch loops: open at the thinnest point that stands for one chain voxel, which is
  // dropped; the points on either side become end nodes.
  for (int b : selfLoops) {
    const SkeletonBranch loop = graph.branches[static_cast<std::size_t>(b)];
    const int points = static_cast<int>(loop.pointsMm.size());
    std::vector<int> voxelsAt(static_cast<std::size_t>(points), 0);
    for (int p : loop.voxelPoints) ++voxelsAt[static_cast<std::size_t>(p)];
    // The voxel of each point that stands for exactly one chain voxel (-1 for the others).
    std::vector<std::int64_t> voxelOf(static_cast<std::size_t>(points), -1);
    for (std::size_t q = 0; q < loop.voxels.size(); ++q)
      if (voxelsAt[static_cast<std::size_t>(loop.voxelPoints[q])] == 1)
        voxelOf[static_cast<std::size_t>(loop.voxelPoints[q])] = loop.voxels[q];
    std::unordered_set<std::int64_t> live = liveVoxels(graph);
    // Whether the voxels on either side of point p are end points of the grid once p's voxel is
    // gone: where the digital curve turns a corner they can still be 26-neighbours of each other
    // (or of the curve beyond), and the written skeleton would have fewer end points than the
    // graph.
    auto opensCleanly = [&](int p) {
      const std::int64_t before = voxelOf[static_cast<std::size_t>(p - 1)],
                         after = voxelOf[static_cast<std::size_t>(p + 1)];
      if (before < 0 || after < 0) return false;
      live.erase(voxelOf[static_cast<std::size_t>(p)]);
      const bool clean = liveNeighbourCount(graph, live, before) == 1 &&
                         liveNeighbourCount(graph, live, after) == 1;
      live.insert(voxelOf[static_cast<std::size_t>(p)]);
      return clean;
    };
    int cutPoint = -1;
    // Only points that stand for exactly one chain voxel (not a merged junction cluster), and not
    // next to the loop's node, so that both halves keep at least one point besides the node's.
    // The thinnest point that opens the loop into two grid end points; failing that (a loop of a
    // few voxels), the thinnest point.
    for (bool clean : {true, false}) {
      for (int p = 2; p + 2 < points; ++p)
        if (voxelsAt[static_cast<std::size_t>(p)] == 1 && (!clean || opensCleanly(p)) &&
            (cutPoint < 0 || loop.radiusMm[static_cast<std::size_t>(p)] <
                                 loop.radiusMm[static_cast<std::size_t>(cutPoint)]))
          cutPoint = p;
      if (cutPoint >= 0) break;
    }
    const int node = loop.nodeA;
    removeBranch(graph, b);
    // The loop was perhaps the node's only branch: the node stays (inside the opened curve, or
    // alone where a loop of a few voxels is dropped).
    graph.nodes[static_cast<std::size_t>(node)].removed = false;
    if (cutPoint < 0) continue;
    auto endNode = [&](int p) {
      SkeletonNode e;
      e.kind = SkeletonNode::Kind::End;
      for (std::size_t q = 0; q < loop.voxels.size(); ++q)
        if (loop.voxelPoints[q] == p) e.voxels.push_back(loop.voxels[q]);
      e.positionMm = loop.pointsMm[static_cast<std::size_t>(p)];
      e.radiusMm = loop.radiusMm[static_cast<std::size_t>(p)];
      graph.nodes.push_back(std::move(e));
      return static_cast<int>(graph.nodes.size()) - 1;
    };
    // Points [p0, p1] of the loop as a branch from node a to node c.
    auto half = [&](int a, int c, int p0, int p1) {
      SkeletonBranch h;
      h.nodeA = a;
      h.nodeB = c;
      for (std::size_t q = 0; q < loop.voxels.size(); ++q)
        if (loop.voxelPoints[q] > p0 && loop.voxelPoints[q] < p1) {
          h.voxels.push_back(loop.voxels[q]);
          h.voxelPoints.push_back(loop.voxelPoints[q] - p0);
        }
      h.pointsMm.assign(loop.pointsMm.begin() + p0, loop.pointsMm.begin() + p1 + 1);
      h.radiusMm.assign(loop.radiusMm.begin() + p0, loop.radiusMm.begin() + p1 + 1);
      addBranch(graph, std::move(h));
    };
    // The loop's node is at both ends of its polyline (points 0 and points - 1); the first half
    // runs from it to the point before the cut, the second from the point after the cut back to it.
    const int e1 = endNode(cutPoint - 1), e2 = endNode(cutPoint + 1);
    half(node, e1, 0, cutPoint - 1);
    half(e2, node, cutPoint + 1, points - 1);
  }
  mergeDegreeTwoNodes(graph);
  return static_cast<int>(cut.size() + selfLoops.size());
}

}  // namespace viren::path
