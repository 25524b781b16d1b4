#pragma once
/// \file SkeletonGraphEdit.h
/// The edits of a SkeletonGraph that building it and pruning it share (internal to the
/// pathfinding logic; defined in SkeletonGraph.cpp). Branches and nodes are never erased while a
/// graph is edited, only marked removed, so that indices held by the caller stay valid;
/// buildSkeletonGraph compacts once at the end.

#include <cstdint>
#include <unordered_set>
#include <vector>

#include "viren/core/Vec3.h"
#include "viren/path/SkeletonGraph.h"

namespace viren::path::detail {

using viren::distance;  ///< Euclidean distance of two world positions (mm), from core's Vec3.h.
/// Length of a polyline (mm).
double polylineLength(const std::vector<Vec3>& p);
/// Reverses a branch in place: its nodes, voxels, points, radii and voxel-to-point map.
void reverseBranch(SkeletonBranch& b);
/// Removes one occurrence of branch `b` from the incident list of node `n`.
void detach(SkeletonNode& n, int b);
/// Marks branch `b` removed and detaches it from its nodes; nodes left without branches are
/// removed too.
void removeBranch(SkeletonGraph& g, int b);
/// Appends a branch (its length computed here) and registers it with its nodes (twice at one
/// node for a loop). Returns its index.
int addBranch(SkeletonGraph& g, SkeletonBranch b);
/// Joins the two different branches at node `n` (degree 2) into a new branch. Returns false when
/// `n` does not qualify (degree other than 2, or both ends of one loop branch).
bool mergeNode(SkeletonGraph& g, int n);
/// The voxels of the live graph (nodes and chains), for the edits that look at the written grid.
std::unordered_set<std::int64_t> liveVoxels(const SkeletonGraph& g);
/// Number of 26-neighbours of voxel `v` in `live` (the grid of g.geometry).
int liveNeighbourCount(const SkeletonGraph& g, const std::unordered_set<std::int64_t>& live,
                       std::int64_t v);
/// Drops from the voxel cluster of node `n` the voxels left dangling after branches of the node
/// were removed: repeatedly, a cluster voxel with exactly one 26-neighbour in `live` goes (from
/// `live` too), while the cluster keeps more than one voxel. Such a voxel served only a removed
/// branch; left in, it would be written as a one-voxel stub, an end point that the graph does not
/// have. It connects nothing, so dropping it changes neither the graph nor the topology. When the
/// node's position voxel goes, the position moves to the nearest voxel kept and the incident
/// branches' end points with it. A node left with one branch (an end) keeps a single voxel, one
/// next to its branch, so that the written grid has the end point too. Returns the voxels dropped.
int trimNode(SkeletonGraph& g, int n, std::unordered_set<std::int64_t>& live);

}  // namespace viren::path::detail
