#pragma once
/// \file SkeletonGraphEdit.h
/// The edits of a SkeletonGraph that building it and pruning it share (internal to the
/// pathfinding logic; defined in SkeletonGraph.cpp). Branches and nodes are never erased while a
/// graph is edited, only marked removed, so that indices held by the caller stay valid;
/// buildSkeletonGraph compacts once at the end.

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

}  // namespace viren::path::detail
