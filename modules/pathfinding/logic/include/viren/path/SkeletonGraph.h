#pragma once
/// \file SkeletonGraph.h
/// The graph of a curve skeleton: voxels classified as end (one 26-neighbour), branch (two) or
/// junction (three or more); nodes are end points and clusters of 26-adjacent junction voxels;
/// branches are the voxel chains between nodes, with their length in world mm and the lumen
/// radius (exact Euclidean distance to the nearest background voxel of the mask, anisotropic
/// spacing) along them. Pruning removes short terminal branches; a tree can be extracted from a
/// chosen root (loops broken at their thinnest branch).

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "viren/core/ImageGeometry.h"
#include "viren/core/Progress.h"
#include "viren/path/LumenRadius.h"
#include "viren/path/Neighbourhood.h"

namespace viren::path {

enum class SkeletonVoxelKind : std::uint8_t {
  None = 0,
  End = 1,
  Branch = 2,
  Junction = 3,
  Isolated = 4
};

struct SkeletonNode {
  /// Loop: a voxel chosen on a closed loop without junction, so that the loop has a node.
  enum class Kind { End, Junction, Isolated, Loop };
  Kind kind = Kind::End;
  std::vector<std::int64_t>
      voxels;                 ///< linear grid indices (one for an end, a cluster for a junction)
  Vec3 positionMm{0, 0, 0};   ///< world LPS mm (the voxel nearest the voxels' mean)
  double radiusMm = 0;        ///< lumen radius at the node
  std::vector<int> branches;  ///< incident live branch indices (a loop's twice)
  bool removed = false;       ///< left without branches by pruning, or merged into a branch
  /// Degree in the live graph (a loop at the node counts twice).
  int degree() const { return static_cast<int>(branches.size()); }
};

struct SkeletonBranch {
  int nodeA = -1, nodeB = -1;  ///< node indices (equal for a closed loop without junction)
  std::vector<std::int64_t>
      voxels;  ///< chain from nodeA to nodeB, linear grid indices, nodes' voxels excluded
  std::vector<Vec3> pointsMm;  ///< world positions of nodeA, the chain, nodeB
  /// For each voxel, the index of its point in pointsMm: q + 1 for chain voxel q as built; the
  /// voxels of a node merged into the branch (mergeDegreeTwoNodes) share the node's one point.
  std::vector<int> voxelPoints;
  std::vector<double> radiusMm;  ///< lumen radius at each point
  double lengthMm = 0;           ///< polyline length of pointsMm
  bool removed = false;          ///< pruned or cut to make a tree, or merged
  /// When removed by merging two branches at a node of degree 2: the branch that now holds its
  /// points (otherwise -1).
  int mergedInto = -1;
  /// Tree structure after orientFromRoot: the branch one step closer to the root (-1 for a branch
  /// at the root or in a component without the root) and the generation (0 at the root, +1 per
  /// junction passed, as bronchi are counted from the trachea).
  int parent = -1;
  int generation = 0;
  double meanRadiusMm() const;  ///< mean of radiusMm (0 when empty)
};

struct SkeletonGraph {
  ImageGeometry geometry;
  std::vector<SkeletonNode> nodes;
  std::vector<SkeletonBranch> branches;
  int rootNode = -1;                ///< set by orientFromRoot
  std::int64_t voxelCount() const;  ///< skeleton voxels of the branches and nodes not removed
  int endPointCount() const;        ///< end nodes of the live graph
  int junctionCount() const;        ///< junction nodes of degree >= 3 in the live graph
};

/// Lumen radius map: for every voxel the Euclidean distance in mm from its centre to the nearest
/// background voxel centre of `mask` (outside the grid counts as background).
std::vector<float> lumenRadiusMm(const std::uint8_t* mask, const ImageGeometry& geometry,
                                 const Progress::Range& progress = nullProgress().range());
/// The same where only background voxels with index in [wallLo, wallHi] (inclusive; may reach
/// beyond the grid, whose outside is background) are walls: the dense twin of
/// LumenRadius::onDemand's wall region (a voxel without any wall gets its distance to the
/// region's edge).
std::vector<float> lumenRadiusMm(const std::uint8_t* mask, const ImageGeometry& geometry,
                                 const std::array<std::int64_t, 3>& wallLo,
                                 const std::array<std::int64_t, 3>& wallHi,
                                 const Progress::Range& progress = nullProgress().range());

/// Builds the graph of a 0/1 skeleton grid (dimensions from geometry). `radiusMm` is the mask's
/// lumen radius (LumenRadius.h: lumenRadiusMm's dense map, the on-demand field, or null = 0).
/// Junction clusters left with two branches (a clump on a curve) are merged away, so every node of
/// the result has degree 0 (isolated), 1 (end) or >= 3 (junction), except the node of a closed loop
/// without junction.
SkeletonGraph buildSkeletonGraph(const std::uint8_t* skeleton, const ImageGeometry& geometry,
                                 const LumenRadius& radiusMm);

/// Per-voxel classification of a skeleton grid.
std::vector<SkeletonVoxelKind> classifySkeletonVoxels(const std::uint8_t* skeleton,
                                                      const Dims3& dims);

struct PruneOptions {
  /// A terminal branch shorter than factor x the lumen radius at its junction ...
  /// (3: a bump on a noisy wall or a thin tube on anisotropic voxels leaves spurs up to about
  /// three radii long; measured on the phantoms and the chest CT airway, see NOTES.md)
  double factor = 3.0;
  /// ... and shorter than this many mm is removed, repeatedly until none is left (the cap keeps
  /// real short branches of wide organs).
  double minLengthMm = 20.0;
  /// Optional: true for the voxels where the organ leaves the scanned volume (its cut faces). A
  /// terminal branch whose tip lies there is the organ going on beyond the scan (the trachea at
  /// the top slice), not a spur, and is never pruned, however short. (The pipeline extrudes the
  /// object through the cut faces before thinning, so a cut face leaves no fork there.)
  std::function<bool(std::int64_t voxel)> onCutFace;
};
/// Prunes in place (marks branches removed, merges degree-2 nodes). Returns branches removed.
/// Only terminal branches whose other node has degree >= 3 are candidates, shortest first, so the
/// last branch of a component is never removed (of a star of short arms the two longest stay,
/// merged into one branch). The junction voxels that only joined a removed branch go with it, so
/// the rasterized skeleton has no one-voxel stubs: its voxels with one 26-neighbour are the
/// graph's end points (rasterEndPointCount == endPointCount).
int pruneSkeleton(SkeletonGraph& graph, const PruneOptions& options);

/// Breaks every loop of the live graph at its thinnest branch (smallest mean radius) so the graph
/// is a forest; returns the branches cut. The thinnest branches are found as those left out of a
/// maximum spanning forest by mean radius. A loop made of a single branch (a closed curve, or a
/// ring hanging at one junction) is opened at its thinnest voxel instead, which becomes a gap
/// between two new end nodes, so the ring's points stay in the graph (a voxel where both sides
/// are left with one 26-neighbour, so the grid shows the two ends). Nodes reduced to degree 2
/// are merged afterwards. `viren-cli skeleton` calls it only with --break-loops: the skeleton it
/// writes keeps the object's loops; the centerline's route graph is always made a tree.
int breakLoops(SkeletonGraph& graph);

/// Merges every live node of degree 2 whose two branches differ (joins the branches, the node's
/// voxels become chain voxels). Returns the nodes merged.
int mergeDegreeTwoNodes(SkeletonGraph& graph);

/// Makes the live graph a rooted tree (call after breakLoops): the root is the live node nearest
/// to `rootMm`; every branch reachable from it is reversed where needed so that it runs away
/// from the root (nodeA, pointsMm, radiusMm, voxels), and gets its parent branch and generation.
void orientFromRoot(SkeletonGraph& graph, const Vec3& rootMm);
/// The default root of a branching organ: the end node of the terminal branch with the largest
/// mean lumen radius (the trachea's end of an airway tree; a spur's tip can sit in a wide lumen,
/// its branch's mean radius is still small); the first live node when there is no end node.
Vec3 widestEndPosition(const SkeletonGraph& graph);

/// Writes the live graph's voxels (nodes and chains) into a 0/1 grid of the geometry's size.
std::vector<std::uint8_t> rasterizeSkeleton(const SkeletonGraph& graph);
/// End points as a user counts them in rasterizeSkeleton's grid: voxels of the live graph with
/// exactly one 26-neighbour in it (computed on the live voxels, without the grid). Pruning and
/// loop breaking keep this equal to endPointCount; the CLI reports this one, the written file's.
int rasterEndPointCount(const SkeletonGraph& graph);

}  // namespace viren::path
