/// \file SkeletonGraph.cpp
/// Skeleton voxel classification, graph extraction, rasterizing and rooting, and the graph edits
/// that pruning shares (SkeletonGraphEdit.h). The dense lumen radius map is in
/// SkeletonGraphRadius.cpp, pruning and loop breaking in SkeletonGraphPruning.cpp.

#include "viren/path/SkeletonGraph.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "SkeletonGraphEdit.h"
#include "viren/core/ByteScan.h"
#include "viren/core/Error.h"

namespace viren::path {

namespace detail {

double polylineLength(const std::vector<Vec3>& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.size(); ++i) l += distance(p[i - 1], p[i]);
  return l;
}

void reverseBranch(SkeletonBranch& b) {
  std::swap(b.nodeA, b.nodeB);
  std::reverse(b.voxels.begin(), b.voxels.end());
  std::reverse(b.pointsMm.begin(), b.pointsMm.end());
  std::reverse(b.radiusMm.begin(), b.radiusMm.end());
  std::reverse(b.voxelPoints.begin(), b.voxelPoints.end());
  const int last = static_cast<int>(b.pointsMm.size()) - 1;
  for (int& p : b.voxelPoints) p = last - p;
}

// One occurrence only: a loop branch is listed twice at its node and each end detaches once.
void detach(SkeletonNode& n, int b) {
  auto it = std::find(n.branches.begin(), n.branches.end(), b);
  if (it != n.branches.end()) n.branches.erase(it);
}

void removeBranch(SkeletonGraph& g, int b) {
  SkeletonBranch& br = g.branches[static_cast<std::size_t>(b)];
  if (br.removed) return;
  br.removed = true;
  for (int n : {br.nodeA, br.nodeB}) {
    SkeletonNode& node = g.nodes[static_cast<std::size_t>(n)];
    detach(node, b);
    // A node left without branches would be a stray point of the graph; marking it removed keeps
    // the end-point and junction counts about the live graph only.
    if (node.branches.empty()) node.removed = true;
  }
}

// For a loop (nodeA == nodeB) the id goes into the node's list twice, so degree() counts the loop
// twice, as the graph's degree convention says.
int addBranch(SkeletonGraph& g, SkeletonBranch b) {
  b.lengthMm = polylineLength(b.pointsMm);
  const int id = static_cast<int>(g.branches.size());
  g.nodes[static_cast<std::size_t>(b.nodeA)].branches.push_back(id);
  g.nodes[static_cast<std::size_t>(b.nodeB)].branches.push_back(id);
  g.branches.push_back(std::move(b));
  return id;
}

bool mergeNode(SkeletonGraph& g, int n) {
  SkeletonNode& node = g.nodes[static_cast<std::size_t>(n)];
  if (node.removed || node.degree() != 2 || node.branches[0] == node.branches[1]) return false;
  const int i1 = node.branches[0], i2 = node.branches[1];
  // Copies, not references: reverseBranch must not touch the originals (they stay as removed
  // branches with mergedInto), and addBranch below may reallocate g.branches.
  SkeletonBranch b1 = g.branches[static_cast<std::size_t>(i1)];
  SkeletonBranch b2 = g.branches[static_cast<std::size_t>(i2)];
  if (b1.nodeB != n) reverseBranch(b1);  // b1 ends at n
  if (b2.nodeA != n) reverseBranch(b2);  // b2 starts at n
  SkeletonBranch m;
  m.nodeA = b1.nodeA;
  m.nodeB = b2.nodeB;
  m.voxels = b1.voxels;
  m.voxels.insert(m.voxels.end(), node.voxels.begin(), node.voxels.end());
  m.voxels.insert(m.voxels.end(), b2.voxels.begin(), b2.voxels.end());
  // Both polylines carry the node's position (b1's last point, b2's first): keep it once. The
  // node's voxels all map to that point.
  const int nodePoint = static_cast<int>(b1.pointsMm.size()) - 1;
  m.voxelPoints = b1.voxelPoints;
  m.voxelPoints.insert(m.voxelPoints.end(), node.voxels.size(), nodePoint);
  for (int p : b2.voxelPoints) m.voxelPoints.push_back(p + nodePoint);
  m.pointsMm = b1.pointsMm;
  m.pointsMm.insert(m.pointsMm.end(), b2.pointsMm.begin() + 1, b2.pointsMm.end());
  m.radiusMm = b1.radiusMm;
  m.radiusMm.insert(m.radiusMm.end(), b2.radiusMm.begin() + 1, b2.radiusMm.end());

  for (int b : {i1, i2}) {
    SkeletonBranch& old = g.branches[static_cast<std::size_t>(b)];
    old.removed = true;
    for (int e : {old.nodeA, old.nodeB}) detach(g.nodes[static_cast<std::size_t>(e)], b);
  }
  // addBranch only appends to g.branches and to node lists; g.nodes is not resized, so the `node`
  // reference is still valid here.
  const int id = addBranch(g, std::move(m));
  g.branches[static_cast<std::size_t>(i1)].mergedInto = id;
  g.branches[static_cast<std::size_t>(i2)].mergedInto = id;
  node.removed = true;
  node.branches.clear();
  return true;
}

}  // namespace detail

using namespace detail;

namespace {

// Voxel indices throughout are linear, i + nx * (j + ny * k).
std::int64_t voxelCountOf(const Dims3& d) { return d[0] * d[1] * d[2]; }

/// Calls f(neighbour linear index) for the in-grid 26-neighbours of voxel `v`.
template <typename F>
void forEachNeighbour26(std::int64_t v, const Dims3& d, F&& f) {
  const std::int64_t nx = d[0], ny = d[1], nz = d[2];
  const std::int64_t i = v % nx, j = (v / nx) % ny, k = v / (nx * ny);
  for (int dz = -1; dz <= 1; ++dz) {
    const std::int64_t kk = k + dz;
    if (kk < 0 || kk >= nz) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      const std::int64_t jj = j + dy;
      if (jj < 0 || jj >= ny) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const std::int64_t ii = i + dx;
        if (ii < 0 || ii >= nx || (dx == 0 && dy == 0 && dz == 0)) continue;
        f(ii + nx * (jj + ny * kk));
      }
    }
  }
}

// World LPS position (mm) of a voxel centre, through the geometry's direction and spacing.
Vec3 voxelWorld(const ImageGeometry& g, std::int64_t v) {
  const std::int64_t nx = g.dimensions[0], ny = g.dimensions[1];
  return g.indexToWorld({static_cast<double>(v % nx), static_cast<double>((v / nx) % ny),
                         static_cast<double>(v / (nx * ny))});
}

/// Drops removed nodes and branches and renumbers (used once, right after building).
void compact(SkeletonGraph& g) {
  // Node lists of live nodes only hold live branches (removed ones are detached), so every entry
  // has a new index. mergedInto is set only on removed branches, which are dropped, and parent is
  // set later by orientFromRoot, so neither needs remapping.
  std::vector<int> nodeMap(g.nodes.size(), -1), branchMap(g.branches.size(), -1);
  SkeletonGraph out;
  out.geometry = g.geometry;
  for (std::size_t n = 0; n < g.nodes.size(); ++n) {
    if (g.nodes[n].removed) continue;
    nodeMap[n] = static_cast<int>(out.nodes.size());
    out.nodes.push_back(std::move(g.nodes[n]));
  }
  for (std::size_t b = 0; b < g.branches.size(); ++b) {
    if (g.branches[b].removed) continue;
    branchMap[b] = static_cast<int>(out.branches.size());
    SkeletonBranch br = std::move(g.branches[b]);
    br.nodeA = nodeMap[static_cast<std::size_t>(br.nodeA)];
    br.nodeB = nodeMap[static_cast<std::size_t>(br.nodeB)];
    out.branches.push_back(std::move(br));
  }
  for (auto& node : out.nodes)
    for (int& b : node.branches) b = branchMap[static_cast<std::size_t>(b)];
  g = std::move(out);
}

}  // namespace

namespace detail {

std::unordered_set<std::int64_t> liveVoxels(const SkeletonGraph& g) {
  std::unordered_set<std::int64_t> live;
  for (const auto& node : g.nodes)
    if (!node.removed) live.insert(node.voxels.begin(), node.voxels.end());
  for (const auto& b : g.branches)
    if (!b.removed) live.insert(b.voxels.begin(), b.voxels.end());
  return live;
}

int liveNeighbourCount(const SkeletonGraph& g, const std::unordered_set<std::int64_t>& live,
                       std::int64_t v) {
  const Dims3 d{g.geometry.dimensions[0], g.geometry.dimensions[1], g.geometry.dimensions[2]};
  int count = 0;
  forEachNeighbour26(v, d, [&](std::int64_t u) { count += live.count(u) != 0; });
  return count;
}

int trimNode(SkeletonGraph& g, int n, std::unordered_set<std::int64_t>& live) {
  SkeletonNode& node = g.nodes[static_cast<std::size_t>(n)];
  if (node.removed) return 0;
  int dropped = 0;
  // Peeling one voxel can leave its cluster neighbour with one neighbour (a stub two voxels
  // long), hence the repetition; a cluster is a few voxels, so the rescans cost nothing.
  for (bool changed = true; changed && node.voxels.size() > 1;) {
    changed = false;
    for (std::size_t q = 0; q < node.voxels.size() && node.voxels.size() > 1; ++q) {
      const std::int64_t v = node.voxels[q];
      if (liveNeighbourCount(g, live, v) != 1) continue;
      live.erase(v);
      node.voxels.erase(node.voxels.begin() + static_cast<std::ptrdiff_t>(q));
      --q;
      ++dropped;
      changed = true;
    }
  }
  // A node left with one branch is an end of the graph: a user finds an end as a voxel with one
  // neighbour, which a clump (a triangle of cluster voxels, each with two neighbours) does not
  // have. Only one voxel is needed, one that touches the branch; the rest connects nothing.
  if (node.degree() == 1 && node.voxels.size() > 1) {
    const std::unordered_set<std::int64_t> cluster(node.voxels.begin(), node.voxels.end());
    const Dims3 d{g.geometry.dimensions[0], g.geometry.dimensions[1], g.geometry.dimensions[2]};
    std::int64_t keep = -1;
    double best = std::numeric_limits<double>::infinity();
    for (std::int64_t v : node.voxels) {
      bool touches = false;
      forEachNeighbour26(
          v, d, [&](std::int64_t u) { touches = touches || (live.count(u) && !cluster.count(u)); });
      const double dist = distance(voxelWorld(g.geometry, v), node.positionMm);
      if (touches && dist < best) best = dist, keep = v;
    }
    if (keep >= 0) {
      for (std::int64_t v : node.voxels)
        if (v != keep) live.erase(v), ++dropped;
      node.voxels = {keep};
    }
  }
  if (dropped == 0) return 0;
  // The position is a voxel of the cluster (see addNode in buildSkeletonGraph): keep it one.
  bool positionKept = false;
  for (std::int64_t v : node.voxels)
    positionKept = positionKept || voxelWorld(g.geometry, v) == node.positionMm;
  if (!positionKept) {
    const Vec3 old = node.positionMm;
    double best = std::numeric_limits<double>::infinity();
    for (std::int64_t v : node.voxels) {
      const Vec3 p = voxelWorld(g.geometry, v);
      if (distance(p, old) < best) best = distance(p, old), node.positionMm = p;
    }
    // Branch polylines start and end at their nodes' positions.
    for (int bi : node.branches) {
      SkeletonBranch& b = g.branches[static_cast<std::size_t>(bi)];
      if (b.nodeA == n) b.pointsMm.front() = node.positionMm;
      if (b.nodeB == n) b.pointsMm.back() = node.positionMm;
      b.lengthMm = polylineLength(b.pointsMm);
    }
  }
  return dropped;
}

}  // namespace detail

double SkeletonBranch::meanRadiusMm() const {
  if (radiusMm.empty()) return 0;
  return std::accumulate(radiusMm.begin(), radiusMm.end(), 0.0) /
         static_cast<double>(radiusMm.size());
}

std::int64_t SkeletonGraph::voxelCount() const {
  std::int64_t n = 0;
  for (const auto& node : nodes)
    if (!node.removed) n += static_cast<std::int64_t>(node.voxels.size());
  for (const auto& b : branches)
    if (!b.removed) n += static_cast<std::int64_t>(b.voxels.size());
  return n;
}

int SkeletonGraph::endPointCount() const {
  int n = 0;
  for (const auto& node : nodes) n += !node.removed && node.degree() == 1;
  return n;
}

int SkeletonGraph::junctionCount() const {
  int n = 0;
  for (const auto& node : nodes) n += !node.removed && node.degree() >= 3;
  return n;
}

std::vector<SkeletonVoxelKind> classifySkeletonVoxels(const std::uint8_t* skeleton,
                                                      const Dims3& dims) {
  const std::int64_t n = voxelCountOf(dims);
  std::vector<SkeletonVoxelKind> kind(static_cast<std::size_t>(std::max<std::int64_t>(n, 0)),
                                      SkeletonVoxelKind::None);
  for (std::int64_t v = 0; v < n; ++v) {
    if (!skeleton[v]) continue;
    int count = 0;
    forEachNeighbour26(v, dims, [&](std::int64_t u) { count += skeleton[u] != 0; });
    // The kind is the number of 26-neighbours on the skeleton: 0, 1, 2 or more.
    kind[static_cast<std::size_t>(v)] = count == 0   ? SkeletonVoxelKind::Isolated
                                        : count == 1 ? SkeletonVoxelKind::End
                                        : count == 2 ? SkeletonVoxelKind::Branch
                                                     : SkeletonVoxelKind::Junction;
  }
  return kind;
}

SkeletonGraph buildSkeletonGraph(const std::uint8_t* skeleton, const ImageGeometry& geometry,
                                 const LumenRadius& radiusMm) {
  const Dims3 d{geometry.dimensions[0], geometry.dimensions[1], geometry.dimensions[2]};
  // The skeleton voxels in index order (a CT-sized grid holds a few thousand: rows are skipped
  // eight bytes at a time), and their kinds.
  std::vector<std::int64_t> voxelsInOrder;
  {
    const std::int64_t total = voxelCountOf(d);
    for (std::int64_t v = 0; v < total; ++v) {
      const std::int64_t next = firstNonZeroByte(skeleton + v, total - v);
      if (next < 0) break;
      v += next;
      voxelsInOrder.push_back(v);
    }
  }
  // Kinds in a hash map rather than a grid-sized array: the skeleton is sparse, and a full
  // per-voxel array would cost as much memory as the mask itself.
  std::unordered_map<std::int64_t, SkeletonVoxelKind> kind;
  kind.reserve(voxelsInOrder.size() * 2);
  for (std::int64_t v : voxelsInOrder) {
    int count = 0;
    forEachNeighbour26(v, d, [&](std::int64_t u) { count += skeleton[u] != 0; });
    kind[v] = count == 0   ? SkeletonVoxelKind::Isolated
              : count == 1 ? SkeletonVoxelKind::End
              : count == 2 ? SkeletonVoxelKind::Branch
                           : SkeletonVoxelKind::Junction;
  }
  SkeletonGraph g;
  g.geometry = geometry;
  // For the on-demand field each call is an exact ring search (cached); it is asked only for
  // skeleton voxels, which is the point of not computing a dense map for the thinning method.
  auto radiusAt = [&](std::int64_t v) { return static_cast<double>(radiusMm(v)); };
  auto kindAt = [&](std::int64_t v) {
    const auto it = kind.find(v);
    return it == kind.end() ? SkeletonVoxelKind::None : it->second;
  };

  // Nodes: end and isolated voxels, and 26-connected clusters of junction voxels.
  std::unordered_map<std::int64_t, int> nodeOf;
  auto addNode = [&](SkeletonNode::Kind k, std::vector<std::int64_t> voxels) {
    SkeletonNode node;
    node.kind = k;
    node.voxels = std::move(voxels);
    Vec3 sum{0, 0, 0};
    for (std::int64_t v : node.voxels) {
      const Vec3 p = voxelWorld(geometry, v);
      for (int a = 0; a < 3; ++a) sum[a] += p[a];
      // A junction's radius is the largest over its cluster: pruning compares a spur's length with
      // factor x this radius, the lumen where the branches meet.
      node.radiusMm = std::max(node.radiusMm, radiusAt(v));
      nodeOf[v] = static_cast<int>(g.nodes.size());
    }
    // The cluster voxel nearest to the cluster's centroid: a voxel of the skeleton, so inside
    // the object (the centroid of a curved cluster can lie in the background).
    Vec3 centroid;
    for (int a = 0; a < 3; ++a) centroid[a] = sum[a] / static_cast<double>(node.voxels.size());
    double best = std::numeric_limits<double>::infinity();
    for (std::int64_t v : node.voxels) {
      const Vec3 p = voxelWorld(geometry, v);
      const double d = (p[0] - centroid[0]) * (p[0] - centroid[0]) +
                       (p[1] - centroid[1]) * (p[1] - centroid[1]) +
                       (p[2] - centroid[2]) * (p[2] - centroid[2]);
      if (d < best) best = d, node.positionMm = p;
    }
    g.nodes.push_back(std::move(node));
  };
  for (std::int64_t v : voxelsInOrder) {
    const SkeletonVoxelKind k = kindAt(v);
    if (k == SkeletonVoxelKind::End) {
      addNode(SkeletonNode::Kind::End, {v});
    } else if (k == SkeletonVoxelKind::Isolated) {
      addNode(SkeletonNode::Kind::Isolated, {v});
    } else if (k == SkeletonVoxelKind::Junction && !nodeOf.count(v)) {
      std::vector<std::int64_t> cluster{v};
      // Breadth-first over the 26-connected junction voxels; -1 marks a voxel as taken before its
      // node index is known (addNode sets it).
      nodeOf[v] = -1;  // claimed
      for (std::size_t q = 0; q < cluster.size(); ++q)
        forEachNeighbour26(cluster[q], d, [&](std::int64_t u) {
          if (kindAt(u) == SkeletonVoxelKind::Junction && !nodeOf.count(u)) {
            nodeOf[u] = -1;
            cluster.push_back(u);
          }
        });
      addNode(SkeletonNode::Kind::Junction, std::move(cluster));
    }
  }

  // Branches: from every node voxel, follow each unvisited chain of branch voxels (exactly two
  // neighbours each) to the node where it ends; node voxels adjacent to another node's voxel give
  // a branch without chain voxels.
  std::unordered_set<std::int64_t> visited;  // branch voxels already in a chain
  // directLinks: node pairs already joined by a chainless branch, so two adjacent clusters touching
  // through several voxel pairs get one branch, not one per pair.
  std::set<std::pair<int, int>> directLinks;
  auto isNodeVoxel = [&](std::int64_t v) { return nodeOf.count(v) != 0; };
  // Builds a branch a -> b through `chain`; its polyline starts and ends at the nodes' positions,
  // so consecutive branches of a route share their junction point.
  auto pointBranch = [&](int a, int b, const std::vector<std::int64_t>& chain) {
    SkeletonBranch br;
    br.nodeA = a;
    br.nodeB = b;
    br.voxels = chain;
    for (std::size_t q = 0; q < chain.size(); ++q)
      br.voxelPoints.push_back(static_cast<int>(q + 1));
    br.pointsMm.push_back(g.nodes[static_cast<std::size_t>(a)].positionMm);
    br.radiusMm.push_back(g.nodes[static_cast<std::size_t>(a)].radiusMm);
    for (std::int64_t v : chain) {
      br.pointsMm.push_back(voxelWorld(geometry, v));
      br.radiusMm.push_back(radiusAt(v));
    }
    br.pointsMm.push_back(g.nodes[static_cast<std::size_t>(b)].positionMm);
    br.radiusMm.push_back(g.nodes[static_cast<std::size_t>(b)].radiusMm);
    addBranch(g, std::move(br));
  };
  // Follows the chain that leaves node voxel `from` (of node `start`) through branch voxel
  // `first`: a branch voxel has two neighbours, one of them is where the chain came from.
  auto trace = [&](int start, std::int64_t from, std::int64_t first) {
    std::vector<std::int64_t> chain{first};
    visited.insert(first);
    std::int64_t prev = from, cur = first;
    while (true) {
      std::int64_t next = -1;
      forEachNeighbour26(cur, d, [&](std::int64_t u) {
        if (next >= 0 || u == prev || !skeleton[u]) return;
        if (!isNodeVoxel(u) && visited.count(u)) return;
        next = u;
      });
      if (next < 0) {
        // Not reached for a proper branch voxel; end the chain at its start node.
        pointBranch(start, start, chain);
        return;
      }
      if (isNodeVoxel(next)) {
        pointBranch(start, nodeOf.at(next), chain);
        return;
      }
      visited.insert(next);
      chain.push_back(next);
      prev = cur;
      cur = next;
    }
  };
  // Only the nodes built so far: the loop nodes are added (and traced) below.
  const int initialNodes = static_cast<int>(g.nodes.size());
  for (int a = 0; a < initialNodes; ++a) {
    const std::vector<std::int64_t> voxels = g.nodes[static_cast<std::size_t>(a)].voxels;
    for (std::int64_t v : voxels)
      forEachNeighbour26(v, d, [&](std::int64_t u) {
        if (!skeleton[u]) return;
        if (!isNodeVoxel(u)) {
          if (!visited.count(u)) trace(a, v, u);
          return;
        }
        const int b = nodeOf.at(u);
        if (b == a) return;
        if (directLinks.insert({std::min(a, b), std::max(a, b)}).second) pointBranch(a, b, {});
      });
  }
  // Closed loops without junction: every voxel has two neighbours. One voxel becomes the node.
  for (std::int64_t v : voxelsInOrder) {
    if (kindAt(v) != SkeletonVoxelKind::Branch || visited.count(v) || isNodeVoxel(v)) continue;
    addNode(SkeletonNode::Kind::Loop, {v});
    const int loopNode = static_cast<int>(g.nodes.size()) - 1;
    std::int64_t first = -1;
    forEachNeighbour26(v, d, [&](std::int64_t u) {
      if (first < 0 && skeleton[u]) first = u;
    });
    // The trace goes round the loop and ends back at v, the loop node: one branch with
    // nodeA == nodeB.
    if (first >= 0 && !isNodeVoxel(first) && !visited.count(first)) trace(loopNode, v, first);
  }

  // Clumps of junction voxels on a curve (degree 2) are not junctions of the graph.
  // Merging and the graph edits only mark nodes and branches removed; compaction drops them once,
  // so the graph returned has no removed entries.
  mergeDegreeTwoNodes(g);
  compact(g);
  return g;
}

// Out-of-range indices are ignored rather than trusted: a graph read from a file or moved onto a
// different grid might hold some.
std::vector<std::uint8_t> rasterizeSkeleton(const SkeletonGraph& graph) {
  std::vector<std::uint8_t> grid(static_cast<std::size_t>(graph.geometry.voxelCount()), 0);
  auto set = [&](std::int64_t v) {
    if (v >= 0 && v < static_cast<std::int64_t>(grid.size())) grid[static_cast<std::size_t>(v)] = 1;
  };
  for (const auto& node : graph.nodes)
    if (!node.removed)
      for (std::int64_t v : node.voxels) set(v);
  for (const auto& b : graph.branches)
    if (!b.removed)
      for (std::int64_t v : b.voxels) set(v);
  return grid;
}

int rasterEndPointCount(const SkeletonGraph& graph) {
  const std::unordered_set<std::int64_t> live = liveVoxels(graph);
  int n = 0;
  for (std::int64_t v : live) n += liveNeighbourCount(graph, live, v) == 1;
  return n;
}

void orientFromRoot(SkeletonGraph& graph, const Vec3& rootMm) {
  // Squared distances are enough to find the nearest live node.
  graph.rootNode = -1;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    const SkeletonNode& n = graph.nodes[i];
    if (n.removed) continue;
    const double dx = n.positionMm[0] - rootMm[0], dy = n.positionMm[1] - rootMm[1],
                 dz = n.positionMm[2] - rootMm[2];
    const double d = dx * dx + dy * dy + dz * dz;
    if (d < best) best = d, graph.rootNode = static_cast<int>(i);
  }
  for (SkeletonBranch& b : graph.branches) b.parent = -1, b.generation = 0;
  if (graph.rootNode < 0) return;
  std::vector<char> seen(graph.branches.size(), 0);
  // Breadth first from the root: (node, branch it was reached through).
  std::vector<std::pair<int, int>> queue{{graph.rootNode, -1}};
  std::vector<char> nodeSeen(graph.nodes.size(), 0);
  nodeSeen[static_cast<std::size_t>(graph.rootNode)] = 1;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const auto [node, via] = queue[q];
    for (int bi : graph.nodes[static_cast<std::size_t>(node)].branches) {
      SkeletonBranch& b = graph.branches[static_cast<std::size_t>(bi)];
      if (b.removed || seen[static_cast<std::size_t>(bi)]) continue;
      seen[static_cast<std::size_t>(bi)] = 1;
      // Same as detail::reverseBranch.
      if (b.nodeA != node) {  // make it run away from the root
        std::swap(b.nodeA, b.nodeB);
        std::reverse(b.pointsMm.begin(), b.pointsMm.end());
        std::reverse(b.radiusMm.begin(), b.radiusMm.end());
        std::reverse(b.voxels.begin(), b.voxels.end());
        const int last = static_cast<int>(b.pointsMm.size()) - 1;
        std::reverse(b.voxelPoints.begin(), b.voxelPoints.end());
        for (int& vp : b.voxelPoints) vp = last - vp;
      }
      b.parent = via;
      // Branches in a component without the root are not reached and keep parent -1 and generation
      // 0.
      b.generation = via < 0 ? 0 : graph.branches[static_cast<std::size_t>(via)].generation + 1;
      const int other = b.nodeB;
      if (other >= 0 && !nodeSeen[static_cast<std::size_t>(other)]) {
        nodeSeen[static_cast<std::size_t>(other)] = 1;
        queue.push_back({other, bi});
      }
    }
  }
}

// Mean radius of the branch rather than the radius at the end node: a spur's tip can sit in a
// wide lumen (see SkeletonGraph.h).
Vec3 widestEndPosition(const SkeletonGraph& graph) {
  const SkeletonNode* best = nullptr;
  double bestRadius = -1;
  for (const SkeletonNode& n : graph.nodes) {
    if (n.removed || n.degree() != 1) continue;  // an end (also a junction pruned to one)
    for (int bi : n.branches) {
      const SkeletonBranch& b = graph.branches[static_cast<std::size_t>(bi)];
      if (b.removed || b.meanRadiusMm() <= bestRadius) continue;
      bestRadius = b.meanRadiusMm();
      best = &n;
    }
  }
  if (best) return best->positionMm;
  for (const SkeletonNode& n : graph.nodes)
    if (!n.removed) return n.positionMm;
  return {0, 0, 0};
}

}  // namespace viren::path
