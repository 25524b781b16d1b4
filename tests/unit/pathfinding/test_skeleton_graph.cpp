// Tests of the skeleton graph (modules/pathfinding/logic/SkeletonGraph.h): lumen radius map,
// voxel classification, graph extraction, pruning, loop breaking. Skeletons of phantoms come from
// the reference thinning; hand-drawn skeletons check the graph logic exactly.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <numbers>
#include <numeric>
#include <set>

#include "TubePhantom.h"
#include "viren/path/ReferenceThinning.h"
#include "viren/path/SkeletonGraph.h"

using namespace viren;
using namespace viren::path;
using namespace viren::path::test;

namespace {

/// A hand-drawn skeleton on a small oblique anisotropic grid.
struct Drawing {
  ImageGeometry g;
  std::vector<std::uint8_t> v;
  std::vector<float> radius;
  explicit Drawing(std::array<std::int64_t, 3> dims, float r = 3.0f)
      : g(obliqueGeometry(dims, {0.8, 0.9, 1.1})),
        v(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]), 0),
        radius(v.size(), r) {}
  std::int64_t idx(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i + g.dimensions[0] * (j + g.dimensions[1] * k);
  }
  void set(std::int64_t i, std::int64_t j, std::int64_t k) {
    v[static_cast<std::size_t>(idx(i, j, k))] = 1;
  }
  bool at(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return v[static_cast<std::size_t>(idx(i, j, k))];
  }
  /// Digital straight segment (26-connected), both ends included.
  void line(std::array<int, 3> a, std::array<int, 3> b) {
    const int n = std::max({std::abs(b[0] - a[0]), std::abs(b[1] - a[1]), std::abs(b[2] - a[2])});
    for (int s = 0; s <= n; ++s) {
      const double u = n ? double(s) / n : 0.0;
      set(std::lround(a[0] + u * (b[0] - a[0])), std::lround(a[1] + u * (b[1] - a[1])),
          std::lround(a[2] + u * (b[2] - a[2])));
    }
  }
  Vec3 world(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return g.indexToWorld({double(i), double(j), double(k)});
  }
  SkeletonGraph graph() const { return buildSkeletonGraph(v.data(), g, radius.data()); }
};

/// Pruning for skeletons of the reference thinning: on these oblique anisotropic grids it leaves
/// spurs from the axis to near the wall up to about 7 mm long; real branches here are 12 mm and
/// more.
const PruneOptions kReferencePrune{3.0, 10.0, {}};

int liveBranches(const SkeletonGraph& g) {
  int n = 0;
  for (const auto& b : g.branches) n += !b.removed;
  return n;
}

/// Cycle rank of the live graph: branches - nodes + components (0 for a forest).
int cycleRank(const SkeletonGraph& g) {
  std::vector<int> parent(g.nodes.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int x) {
    return parent[x] == x ? x : parent[x] = find(parent[x]);
  };
  int nodes = 0, comps = 0;
  for (std::size_t n = 0; n < g.nodes.size(); ++n) nodes += !g.nodes[n].removed;
  comps = nodes;
  for (const auto& b : g.branches) {
    if (b.removed) continue;
    const int ra = find(b.nodeA), rb = find(b.nodeB);
    if (ra != rb) {
      parent[ra] = rb;
      --comps;
    }
  }
  return liveBranches(g) - nodes + comps;
}

/// Mask, lumen radius and reference-thinning skeleton of a phantom.
struct Phantom {
  Volume mask;
  std::vector<float> radius;
  std::vector<std::uint8_t> skeleton;
  explicit Phantom(const ImageGeometry& g) : mask(g, ScalarType::UInt8) {}
  void finish() {
    const auto& g = mask.geometry();
    radius = lumenRadiusMm(mask.dataAs<std::uint8_t>(), g);
    const std::uint8_t* m = mask.dataAs<std::uint8_t>();
    skeleton.assign(m, m + g.voxelCount());
    referenceThinning(skeleton, {g.dimensions[0], g.dimensions[1], g.dimensions[2]});
  }
  SkeletonGraph graph() const {
    return buildSkeletonGraph(skeleton.data(), mask.geometry(), radius.data());
  }
  Vec3 w(double x, double y, double z) const {
    return gridFrameToWorld(mask.geometry(), {x, y, z});
  }
};

/// Straight tube of radius 4 mm, oblique to the grid axes; `stub` adds a short side bump.
Phantom straightTube(bool stub) {
  Phantom p(obliqueGeometry({64, 40, 40}));
  const Vec3 a = p.w(7, 7, 7), b = p.w(38, 21, 40);
  stampTube(p.mask, segment(a, b), 4.0);
  if (stub) {
    // From the axis point at t = 0.5 outwards (perpendicular in the grid frame: (14, -31, 0)).
    const Vec3 c = p.w(22.5, 14, 23.5);
    const double n = std::hypot(14.0, 31.0);
    const Vec3 e = p.w(22.5 + 4.5 * 14 / n, 14 - 4.5 * 31 / n, 23.5);
    stampTube(p.mask, segment(c, e, 500), 2.5);
  }
  p.finish();
  return p;
}

}  // namespace

// ----- Hand-drawn skeletons ----------------------------------------------------------------

TEST(SkeletonGraph, ClassifiesEndBranchJunctionAndIsolatedVoxels) {
  Drawing d({20, 20, 20});
  d.line({2, 5, 5}, {10, 5, 5});
  d.set(15, 15, 15);
  d.line({10, 10, 10}, {16, 10, 10});  // a T: junction voxels where the stem meets the bar
  d.line({13, 11, 10}, {13, 15, 10});
  const auto kind = classifySkeletonVoxels(d.v.data(), d.g.dimensions);
  auto k = [&](int i, int j, int l) { return kind[static_cast<std::size_t>(d.idx(i, j, l))]; };
  EXPECT_EQ(k(2, 5, 5), SkeletonVoxelKind::End);
  EXPECT_EQ(k(10, 5, 5), SkeletonVoxelKind::End);
  EXPECT_EQ(k(6, 5, 5), SkeletonVoxelKind::Branch);
  EXPECT_EQ(k(15, 15, 15), SkeletonVoxelKind::Isolated);
  EXPECT_EQ(k(13, 10, 10), SkeletonVoxelKind::Junction);
  EXPECT_EQ(k(13, 11, 10), SkeletonVoxelKind::Junction);
  EXPECT_EQ(k(13, 13, 10), SkeletonVoxelKind::Branch);
  EXPECT_EQ(k(0, 0, 0), SkeletonVoxelKind::None);
}

TEST(SkeletonGraph, LineAndIsolatedVoxelInWorldMm) {
  Drawing d({20, 12, 12});
  d.line({2, 5, 5}, {10, 5, 5});
  d.set(15, 9, 9);
  const SkeletonGraph g = d.graph();
  EXPECT_EQ(g.endPointCount(), 2);
  EXPECT_EQ(g.junctionCount(), 0);
  ASSERT_EQ(liveBranches(g), 1);
  EXPECT_EQ(g.voxelCount(), 10);
  const SkeletonBranch& b = g.branches[0];
  EXPECT_EQ(b.voxels.size(), 7u);
  ASSERT_EQ(b.pointsMm.size(), 9u);
  EXPECT_NEAR(b.lengthMm, 8 * 0.8, 1e-9);  // along i, spacing 0.8 mm
  EXPECT_NEAR(
      dist(b.pointsMm.front(), d.world(2, 5, 5)) * dist(b.pointsMm.front(), d.world(10, 5, 5)), 0.0,
      1e-9);  // starts at one of the end voxels
  EXPECT_EQ(b.radiusMm.size(), b.pointsMm.size());
  int isolated = 0;
  for (const auto& n : g.nodes) isolated += n.kind == SkeletonNode::Kind::Isolated;
  EXPECT_EQ(isolated, 1);
  // Two adjacent voxels: two end nodes and one branch without chain voxels.
  Drawing two({8, 8, 8});
  two.set(3, 3, 3);
  two.set(4, 4, 4);
  const SkeletonGraph g2 = two.graph();
  EXPECT_EQ(g2.endPointCount(), 2);
  ASSERT_EQ(liveBranches(g2), 1);
  EXPECT_TRUE(g2.branches[0].voxels.empty());
  EXPECT_NEAR(g2.branches[0].lengthMm, std::sqrt(0.8 * 0.8 + 0.9 * 0.9 + 1.1 * 1.1), 1e-9);
}

TEST(SkeletonGraph, HandDrawnYHasThreeEndsOneJunctionThreeBranches) {
  Drawing d({30, 30, 8});
  d.line({10, 10, 4}, {22, 10, 4});
  d.line({9, 11, 4}, {3, 17, 4});
  d.line({9, 9, 4}, {3, 3, 4});
  const SkeletonGraph g = d.graph();
  EXPECT_EQ(g.endPointCount(), 3);
  EXPECT_EQ(g.junctionCount(), 1);
  EXPECT_EQ(liveBranches(g), 3);
  EXPECT_EQ(g.voxelCount(), 13 + 7 + 7);
  // Every branch runs from the junction to an end, including both node positions.
  int j = -1;
  for (std::size_t n = 0; n < g.nodes.size(); ++n)
    if (g.nodes[n].degree() == 3) j = static_cast<int>(n);
  ASSERT_GE(j, 0);
  EXPECT_LT(dist(g.nodes[j].positionMm, d.world(10, 10, 4)), 1e-9);
  for (const auto& b : g.branches) {
    EXPECT_TRUE(b.nodeA == j || b.nodeB == j);
    EXPECT_LT(dist(b.pointsMm.front(), g.nodes[b.nodeA].positionMm), 1e-9);
    EXPECT_LT(dist(b.pointsMm.back(), g.nodes[b.nodeB].positionMm), 1e-9);
  }
  EXPECT_EQ(rasterizeSkeleton(g), d.v);
}

// A two-generation tree rooted at the stem's end: stem generation 0, the arms 1 with the stem
// as parent, a twig on one arm 2; every branch runs away from the root.
TEST(SkeletonGraph, OrientFromRootGivesParentsAndGenerations) {
  Drawing d({40, 30, 8});
  d.line({10, 10, 4}, {30, 10, 4});  // stem, root end at x = 30
  d.line({9, 11, 4}, {3, 17, 4});    // arm 1
  d.line({9, 9, 4}, {3, 3, 4});      // arm 2 ...
  d.line({6, 5, 4}, {6, 0, 4});      // ... with a twig at (6, 6)
  SkeletonGraph g = d.graph();
  ASSERT_EQ(g.junctionCount(), 2);
  orientFromRoot(g, d.world(30, 10, 4));
  ASSERT_GE(g.rootNode, 0);
  EXPECT_NEAR(g.nodes[static_cast<std::size_t>(g.rootNode)].positionMm[0], d.world(30, 10, 4)[0],
              1e-9);
  int gen[3] = {0, 0, 0};
  for (const auto& b : g.branches) {
    if (b.removed) continue;
    ASSERT_LE(b.generation, 2);
    ++gen[b.generation];
    EXPECT_EQ(b.nodeA == g.rootNode, b.parent < 0);
    if (b.parent >= 0) {  // starts where its parent ends
      const auto& p = g.branches[static_cast<std::size_t>(b.parent)];
      EXPECT_EQ(p.nodeB, b.nodeA);
      EXPECT_EQ(p.generation + 1, b.generation);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(p.pointsMm.back()[a], b.pointsMm.front()[a], 1e-9);
    }
  }
  EXPECT_EQ(gen[0], 1);
  EXPECT_EQ(gen[1], 2);
  EXPECT_EQ(gen[2], 2);  // the arm beyond the twig's junction and the twig
  // The widest end is the default root; with equal radii it is one of the ends.
  const Vec3 w = widestEndPosition(g);
  bool isEnd = false;
  for (const auto& n : g.nodes)
    if (!n.removed && n.degree() == 1 && n.positionMm == w) isEnd = true;
  EXPECT_TRUE(isEnd);
}

TEST(SkeletonGraph, ClosedLoopWithoutJunctionHasOneNodeAndOneBranch) {
  Drawing d({20, 20, 6});
  d.line({5, 5, 3}, {14, 5, 3});
  d.line({15, 6, 3}, {15, 14, 3});
  d.line({14, 15, 3}, {5, 15, 3});
  d.line({4, 14, 3}, {4, 6, 3});
  const SkeletonGraph g = d.graph();
  EXPECT_EQ(g.endPointCount(), 0);
  EXPECT_EQ(g.junctionCount(), 0);
  ASSERT_EQ(liveBranches(g), 1);
  EXPECT_EQ(g.branches[0].nodeA, g.branches[0].nodeB);
  EXPECT_EQ(g.voxelCount(), 38);
  EXPECT_EQ(cycleRank(g), 1);
  EXPECT_EQ(rasterizeSkeleton(g), d.v);
}

TEST(SkeletonGraph, PruneRemovesShortSpursRepeatedlyAndMerges) {
  Drawing d({40, 24, 6});
  d.line({2, 10, 3}, {34, 10, 3});
  // A spur whose tip forks into two twigs: both twigs go together (all the junction's branches but
  // one are spurs), then the spur, now terminal, goes in the next pass.
  d.line({18, 11, 3}, {18, 13, 3});
  d.line({17, 14, 3}, {17, 15, 3});
  d.line({19, 14, 3}, {20, 16, 3});
  SkeletonGraph g = d.graph();
  std::printf("spur drawing: %d ends %d junctions %d branches\n", g.endPointCount(),
              g.junctionCount(), liveBranches(g));
  ASSERT_EQ(g.endPointCount(), 4);
  ASSERT_EQ(g.junctionCount(), 2);
  const int removed = pruneSkeleton(g, {3.0, 6.0, {}});
  EXPECT_EQ(removed, 3);
  EXPECT_EQ(g.endPointCount(), 2);
  EXPECT_EQ(g.junctionCount(), 0);
  ASSERT_EQ(liveBranches(g), 1);
  const auto r = rasterizeSkeleton(g);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(2, 10, 3))], 1);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(34, 10, 3))], 1);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(20, 16, 3))], 0);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(17, 15, 3))], 0);
  // The merged main branch spans the whole line.
  for (const auto& b : g.branches) {
    if (b.removed) continue;
    EXPECT_NEAR(b.lengthMm, 32 * 0.8, 0.8);
  }
}

TEST(SkeletonGraph, PruneKeepsLongBranchesAndRespectsBothLimits) {
  Drawing d({40, 30, 6});
  d.line({2, 10, 3}, {34, 10, 3});
  d.line({18, 11, 3}, {18, 24, 3});  // about 14 x 0.9 mm: a real branch
  SkeletonGraph g = d.graph();
  EXPECT_EQ(pruneSkeleton(g, {2.0, 5.0, {}}), 0);
  EXPECT_EQ(g.endPointCount(), 3);
  EXPECT_EQ(g.junctionCount(), 1);
  // Shorter than minLengthMm but not than factor x radius (radius 3 mm, factor 1): kept.
  Drawing s({40, 24, 6});
  s.line({2, 10, 3}, {34, 10, 3});
  s.line({18, 11, 3}, {18, 14, 3});
  SkeletonGraph gs = s.graph();
  EXPECT_EQ(pruneSkeleton(gs, {1.0, 50.0, {}}), 0);
  EXPECT_EQ(pruneSkeleton(gs, {2.0, 1.0, {}}), 0);  // and the other way round
  EXPECT_EQ(pruneSkeleton(gs, {2.0, 5.0, {}}), 1);
  EXPECT_EQ(liveBranches(gs), 1);
}

TEST(SkeletonGraph, PruneNeverRemovesTheLastBranchOfAComponent) {
  // Three short arms (junction radius large): the shortest goes, the two longest stay as one.
  Drawing d({30, 30, 6}, 10.0f);
  d.line({10, 10, 3}, {14, 10, 3});
  d.line({9, 11, 3}, {6, 14, 3});
  d.line({9, 9, 3}, {8, 8, 3});
  SkeletonGraph g = d.graph();
  ASSERT_EQ(g.junctionCount(), 1);
  EXPECT_EQ(pruneSkeleton(g, {2.0, 50.0, {}}), 1);
  EXPECT_EQ(g.endPointCount(), 2);
  ASSERT_EQ(liveBranches(g), 1);
  const auto r = rasterizeSkeleton(g);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(8, 8, 3))], 0);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(14, 10, 3))], 1);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(6, 14, 3))], 1);
  // A single short segment stays.
  Drawing one({20, 8, 8}, 10.0f);
  one.line({3, 3, 3}, {6, 3, 3});
  SkeletonGraph g1 = one.graph();
  EXPECT_EQ(pruneSkeleton(g1, {2.0, 50.0, {}}), 0);
  EXPECT_EQ(liveBranches(g1), 1);
}

TEST(SkeletonGraph, BreakLoopsCutsTheThinnestBranch) {
  // Two stems joined by a ring of two branches; the right-hand branch is thinner.
  Drawing d({44, 44, 6});
  d.line({10, 10, 3}, {2, 2, 3});
  d.line({30, 30, 3}, {38, 38, 3});
  d.line({11, 10, 3}, {29, 10, 3});  // bottom then right: thin
  d.line({30, 11, 3}, {30, 29, 3});
  d.line({10, 11, 3}, {10, 29, 3});  // left then top: thick
  d.line({11, 30, 3}, {29, 30, 3});
  for (int i = 12; i <= 29; ++i) d.radius[static_cast<std::size_t>(d.idx(i, 10, 3))] = 1.0f;
  for (int j = 11; j <= 28; ++j) d.radius[static_cast<std::size_t>(d.idx(30, j, 3))] = 1.0f;
  SkeletonGraph g = d.graph();
  ASSERT_EQ(cycleRank(g), 1);
  EXPECT_EQ(g.junctionCount(), 2);
  EXPECT_EQ(breakLoops(g), 1);
  EXPECT_EQ(cycleRank(g), 0);
  EXPECT_EQ(g.junctionCount(), 0);
  EXPECT_EQ(g.endPointCount(), 2);
  EXPECT_EQ(liveBranches(g), 1);
  const auto r = rasterizeSkeleton(g);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(20, 10, 3))], 0);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(30, 20, 3))], 0);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(10, 20, 3))], 1);
  EXPECT_EQ(r[static_cast<std::size_t>(d.idx(20, 30, 3))], 1);
}

// ----- Phantoms (oblique grid, spacing 0.7 x 0.7 x 1.2 mm) --------------------------------

TEST(SkeletonGraph, LumenRadiusIsTheDistanceToTheWallInMm) {
  // Everything object: the wall is outside the grid.
  Volume full(obliqueGeometry({6, 7, 5}), ScalarType::UInt8);
  std::fill_n(full.dataAs<std::uint8_t>(), full.geometry().voxelCount(), 1);
  const auto r = lumenRadiusMm(full.dataAs<std::uint8_t>(), full.geometry());
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 6; ++i) {
        const double e = std::min({std::min(i + 1, 6 - i) * 0.7, std::min(j + 1, 7 - j) * 0.7,
                                   std::min(k + 1, 5 - k) * 1.2});
        EXPECT_NEAR(r[static_cast<std::size_t>(i + 6 * (j + 7 * k))], e, 1e-5);
      }
  // Tube of radius 4 mm: about 4 mm on the axis (distance to the nearest background centre).
  const Phantom p = straightTube(false);
  const Vec3 c = p.w(22.5, 14, 23.5);
  const Index3 n = p.mask.geometry().worldToNearestIndex(c);
  const auto& d = p.mask.geometry().dimensions;
  const double rc = p.radius[static_cast<std::size_t>(n[0] + d[0] * (n[1] + d[1] * n[2]))];
  std::cout << "lumen radius on the axis of a 4 mm tube: " << rc << " mm\n";
  RecordProperty("axis_radius_mm", std::to_string(rc));
  EXPECT_NEAR(rc, 4.0, 0.6);
}

TEST(SkeletonGraph, StraightObliqueTubeIsOneBranch) {
  const Phantom p = straightTube(false);
  SkeletonGraph g = p.graph();
  const int endsBefore = g.endPointCount();
  const int removed = pruneSkeleton(g, kReferencePrune);
  std::printf(
      "straight tube: %d ends before pruning, %d branches pruned; %d ends %d junctions "
      "%lld voxels\n",
      endsBefore, removed, g.endPointCount(), g.junctionCount(),
      static_cast<long long>(g.voxelCount()));
  EXPECT_EQ(g.endPointCount(), 2);
  EXPECT_EQ(g.junctionCount(), 0);
  ASSERT_EQ(liveBranches(g), 1);
  for (const auto& b : g.branches) {
    if (b.removed) continue;
    // Axis 47.4 mm, the caps add up to 2 x 4 mm; the voxel chain is a staircase of 26-steps
    // that wanders a little off the axis, so it is longer than the axis (the path smoothing
    // takes that out, see test_centerline.cpp).
    const double axis = dist(p.w(7, 7, 7), p.w(38, 21, 40));
    std::printf("straight tube branch: %.2f mm (axis %.2f mm), mean radius %.2f mm\n", b.lengthMm,
                axis, b.meanRadiusMm());
    EXPECT_GT(b.lengthMm, axis - 4.0);
    EXPECT_LT(b.lengthMm, 1.3 * (axis + 8.0));
    EXPECT_NEAR(b.meanRadiusMm(), 4.0, 0.8);
  }
}

TEST(SkeletonGraph, PruningRemovesAStubAndKeepsTheTube) {
  Phantom p = straightTube(true);
  const Vec3 stubTip =
      p.w(22.5 + 7.0 * 14 / std::hypot(14.0, 31.0), 14 - 7.0 * 31 / std::hypot(14.0, 31.0), 23.5);
  auto nearestEnd = [&](const SkeletonGraph& g) {
    double best = 1e9;
    for (const auto& n : g.nodes)
      if (!n.removed && n.degree() == 1) best = std::min(best, dist(n.positionMm, stubTip));
    return best;
  };
  SkeletonGraph g = p.graph();
  const int junctionsBefore = g.junctionCount();
  const double tipBefore = nearestEnd(g);
  const int removed = pruneSkeleton(g, kReferencePrune);
  std::printf(
      "tube with stub: %d junctions before pruning, end %.1f mm from the stub tip; %d "
      "branches pruned; %d ends %d junctions, nearest end %.1f mm from the stub tip\n",
      junctionsBefore, tipBefore, removed, g.endPointCount(), g.junctionCount(), nearestEnd(g));
  EXPECT_GE(junctionsBefore, 1);
  EXPECT_LT(tipBefore, 4.0);  // the stub has its skeleton branch
  EXPECT_GE(removed, 1);
  EXPECT_EQ(g.endPointCount(), 2);
  EXPECT_EQ(g.junctionCount(), 0);
  EXPECT_EQ(liveBranches(g), 1);
  EXPECT_GT(nearestEnd(g), 15.0);  // what is left ends at the tube's ends
}

TEST(SkeletonGraph, YBifurcationHasThreeEndsOneJunctionThreeBranches) {
  Phantom p(obliqueGeometry({64, 40, 40}));
  stampTube(p.mask, segment(p.w(22, 14, 5), p.w(22, 14, 22)), 3.5);
  stampTube(p.mask, segment(p.w(22, 14, 22), p.w(9, 14, 41)), 3.0);
  stampTube(p.mask, segment(p.w(22, 14, 22), p.w(35, 14, 41)), 3.0);
  p.finish();
  SkeletonGraph g = p.graph();
  const int endsBefore = g.endPointCount();
  const int removed = pruneSkeleton(g, kReferencePrune);
  std::printf("Y: %d ends before pruning, %d pruned; %d ends %d junctions %d branches\n",
              endsBefore, removed, g.endPointCount(), g.junctionCount(), liveBranches(g));
  EXPECT_EQ(g.endPointCount(), 3);
  EXPECT_EQ(g.junctionCount(), 1);
  EXPECT_EQ(liveBranches(g), 3);
  for (const auto& b : g.branches)
    if (!b.removed) {
      std::printf("  branch %.1f mm\n", b.lengthMm);
      EXPECT_GT(b.lengthMm, 12.0);
    }
  EXPECT_EQ(breakLoops(g), 0);
  EXPECT_EQ(liveBranches(g), 3);
}

TEST(SkeletonGraph, BreakLoopsTurnsATorusIntoATree) {
  Phantom p(obliqueGeometry({66, 66, 22}));
  const SampledCurve ring(
      [&](double t) { return p.w(23 + 14 * std::cos(t), 23 + 14 * std::sin(t), 13); }, 0,
      2 * std::numbers::pi, 4000);
  stampTube(p.mask, ring, 4.5);
  p.finish();
  SkeletonGraph g = p.graph();
  pruneSkeleton(g, kReferencePrune);
  std::printf("torus: after pruning %d ends %d junctions %d branches, cycle rank %d\n",
              g.endPointCount(), g.junctionCount(), liveBranches(g), cycleRank(g));
  EXPECT_EQ(cycleRank(g), 1);
  EXPECT_EQ(g.endPointCount(), 0);
  const std::int64_t voxels = g.voxelCount();
  EXPECT_EQ(breakLoops(g), 1);
  EXPECT_EQ(cycleRank(g), 0);
  EXPECT_EQ(g.endPointCount(), 2);
  EXPECT_EQ(g.junctionCount(), 0);
  EXPECT_EQ(liveBranches(g), 1);
  EXPECT_EQ(g.voxelCount(), voxels - 1);  // opened at one voxel
  for (const auto& b : g.branches) {
    if (b.removed) continue;
    EXPECT_GT(b.lengthMm, 0.9 * 2 * std::numbers::pi * 14);
  }
}
