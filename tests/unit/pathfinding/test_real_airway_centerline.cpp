// The bronchial tree of a real chest CT (../shared/data/chest_airway_ct; skipped with a message
// where the data is absent): the airway grown from the trachea seed on the top slice, its pruned
// skeleton tree, and the path from the trachea into the deepest bronchus of the tree.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <queue>

#include "TestData.h"
#include "viren/io/NiftiFormat.h"
#include "viren/path/Centerline.h"
#include "viren/seg/Morphology.h"
#include "viren/seg/RegionGrower.h"

using namespace viren;
using namespace viren::path;

namespace {

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

TEST(RealAirwayCenterline, PrunedTreeAndPathFromTracheaIntoASmallBronchus) {
  VIREN_REQUIRE_SHARED_DATA(path, "chest_airway_ct/chest_ct.nii.gz");
  const Volume ct = io::NiftiReader().read(path.string(), nullProgress().range());
  // The seed the segmentation test finds on the top slice (trachea, -1009 HU) and the airway
  // range of the data's README.
  const Vec3 seed{-7.16, -153.66, 742.70};
  seg::GrowOptions grow;
  grow.lower = -1100;
  grow.upper = -930;
  const Volume airway = seg::growConnectedThreshold(ct, {seed}, grow);

  // The skeleton tree: cavities filled, handles up to 1.5 mm closed (a region grown on noisy CT
  // has 44 of them here; the closing leaves 1, see NOTES.md), loops broken, pruned.
  CenterlineOptions options;
  options.preparation.closeHandlesMm = 1.5;
  const SkeletonGraph tree = computeSkeleton(airway, options);
  int liveNodes = 0, liveBranches = 0;
  for (const auto& n : tree.nodes) liveNodes += !n.removed;
  for (const auto& b : tree.branches) liveBranches += !b.removed;
  std::cout << "[ airway ] skeleton " << tree.voxelCount() << " voxels, " << tree.endPointCount()
            << " end points, " << tree.junctionCount() << " junctions, " << liveBranches
            << " branches\n";
  EXPECT_GE(tree.endPointCount(), 10);  // a bronchial tree, not a tube
  EXPECT_GE(tree.junctionCount(), 5);
  // A tree: one component, so branches = nodes - 1 (no loop left).
  EXPECT_EQ(liveBranches, liveNodes - 1);
  // Rooted at its widest end (the trachea at the top slice): generation 0 is the trachea and
  // generation 1 the two main bronchi.
  ASSERT_GE(tree.rootNode, 0);
  const Vec3 root = tree.nodes[static_cast<std::size_t>(tree.rootNode)].positionMm;
  std::cout << "[ airway ] root (" << root[0] << ", " << root[1] << ", " << root[2] << ") mm\n";
  EXPECT_LT(dist(root, seed), 15.0);
  int generation[3] = {0, 0, 0};
  for (const auto& b : tree.branches)
    if (!b.removed && b.generation < 3) ++generation[b.generation];
  std::cout << "[ airway ] branches of generation 0, 1, 2: " << generation[0] << ", "
            << generation[1] << ", " << generation[2] << "\n";
  EXPECT_EQ(generation[0], 1);
  EXPECT_EQ(generation[1], 2);

  // Target: the end node farthest from the trachea along the tree.
  int startNode = -1;
  double best = 1e30;
  for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
    const auto& n = tree.nodes[i];
    if (n.removed) continue;
    const double d = dist(n.positionMm, seed);
    if (d < best) best = d, startNode = static_cast<int>(i);
  }
  ASSERT_GE(startNode, 0);
  std::map<int, double> far{{startNode, 0.0}};
  std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>>
      q;
  q.push({0.0, startNode});
  while (!q.empty()) {
    const auto [d, n] = q.top();
    q.pop();
    if (d > far[n]) continue;
    for (int bi : tree.nodes[static_cast<std::size_t>(n)].branches) {
      const auto& b = tree.branches[static_cast<std::size_t>(bi)];
      if (b.removed) continue;
      const int o = b.nodeA == n ? b.nodeB : b.nodeA;
      const double nd = d + b.lengthMm;
      if (!far.count(o) || nd < far[o]) {
        far[o] = nd;
        q.push({nd, o});
      }
    }
  }
  int target = -1;
  for (const auto& [n, d] : far)
    if (tree.nodes[static_cast<std::size_t>(n)].degree() == 1 && (target < 0 || d > far[target]))
      target = n;
  ASSERT_GE(target, 0);
  const Vec3 end = tree.nodes[static_cast<std::size_t>(target)].positionMm;

  const CenterlineResult r = computeCenterline(airway, seed, end, options);
  ASSERT_GE(r.path.pointsMm.size(), 2u);
  std::cout << "[ airway ] path from (" << seed[0] << ", " << seed[1] << ", " << seed[2] << ") to ("
            << end[0] << ", " << end[1] << ", " << end[2] << ") mm: " << r.path.lengthMm
            << " mm, radius " << r.path.radiusMm.front() << " mm at the start, "
            << r.path.radiusMm.back() << " mm at the end\n";
  EXPECT_GT(r.path.lengthMm, 80.0);  // trachea, main and lobar bronchus, segmental branches
  EXPECT_LT(r.path.lengthMm, 300.0);
  EXPECT_LT(dist(r.path.pointsMm.front(), seed), 8.0);
  EXPECT_LT(dist(r.path.pointsMm.back(), end), 3.0);
  EXPECT_GT(r.path.radiusMm.front(), 4.0);  // trachea
  EXPECT_LT(r.path.radiusMm.back(), 3.0);   // a small bronchus
  // Every path point inside the airway as the pipeline prepared it.
  const Volume filled = prepareCenterlineMask(airway, options.preparation);
  const ImageGeometry& g = filled.geometry();
  int outside = 0;
  for (std::size_t i = 0; i < r.path.pointsMm.size(); ++i) {
    const Index3 v = g.worldToNearestIndex(r.path.pointsMm[i]);
    ASSERT_TRUE(g.contains(v));
    if (!filled.dataAs<std::uint8_t>()[v[0] + g.dimensions[0] * (v[1] + g.dimensions[1] * v[2])]) {
      ++outside;
      std::cout << "  outside: point " << i << " of " << r.path.pointsMm.size() << "\n";
    }
  }
  EXPECT_EQ(outside, 0);
}
