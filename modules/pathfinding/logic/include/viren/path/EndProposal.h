#pragma once
/// \file EndProposal.h
/// Start and target of a path proposed from the skeleton, so a user need not find the two ends of
/// a colon or an airway on the slices first: the two end points of the skeleton that lie farthest
/// apart along it (the longest route the organ offers: rectum to caecum, trachea to the deepest
/// bronchus of the longest generation chain). Headless; the Centerline pane shows the proposal and
/// the user accepts it with one click.

#include <optional>

#include "viren/path/SkeletonGraph.h"

namespace viren::path {

struct ProposedEnds {
  Vec3 startMm{0, 0, 0};   ///< world LPS mm: a skeleton end voxel, inside the object
  Vec3 targetMm{0, 0, 0};  ///< world LPS mm: the other end
  /// Length along the skeleton between them (sum of branch lengths, mm): what a route on the
  /// graph between the two would measure, not the straight-line distance.
  double lengthMm = 0;
  int startNode = -1, targetNode = -1;  ///< node indices in the graph
};

/// The pair of live end nodes (degree 1, as endPointCount counts them) with the longest shortest
/// route between them along the live branches (lengthMm as weights; Dijkstra from every end node,
/// so a graph with loops is handled as well as a tree), over all connected components. Of the two,
/// the start is the end whose terminal branch has the larger mean lumen radius (the trachea's end
/// of an airway, as widestEndPosition chooses the root; the rectum of a colon). Nullopt when no
/// component has two end nodes (an empty graph, a single point, a closed ring).
std::optional<ProposedEnds> farthestEndPoints(const SkeletonGraph& graph);

}  // namespace viren::path
