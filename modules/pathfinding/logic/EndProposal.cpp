#include "viren/path/EndProposal.h"

#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace viren::path {

namespace {

/// Mean radius of the live terminal branch at end node `n` (0 when it has none).
double terminalRadius(const SkeletonGraph& g, int n) {
  for (int b : g.nodes[n].branches)
    if (!g.branches[b].removed) return g.branches[b].meanRadiusMm();
  return 0;
}

/// Shortest route lengths (mm) from node `from` to every node along the live branches.
std::vector<double> routeLengths(const SkeletonGraph& g, int from) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(g.nodes.size(), inf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  d[from] = 0;
  q.push({0, from});
  while (!q.empty()) {
    const auto [dn, n] = q.top();
    q.pop();
    if (dn > d[n]) continue;  // a stale entry: n was reached shorter meanwhile
    for (int bi : g.nodes[n].branches) {
      const SkeletonBranch& b = g.branches[bi];
      if (b.removed || b.nodeA == b.nodeB) continue;  // a loop at n leads nowhere else
      const int m = b.nodeA == n ? b.nodeB : b.nodeA;
      if (m < 0 || g.nodes[m].removed) continue;
      if (dn + b.lengthMm < d[m]) {
        d[m] = dn + b.lengthMm;
        q.push({d[m], m});
      }
    }
  }
  return d;
}

}  // namespace

std::optional<ProposedEnds> farthestEndPoints(const SkeletonGraph& graph) {
  std::vector<int> ends;
  for (int n = 0; n < static_cast<int>(graph.nodes.size()); ++n) {
    const SkeletonNode& node = graph.nodes[n];
    if (!node.removed && node.degree() == 1) ends.push_back(n);
  }
  std::optional<ProposedEnds> best;
  // Every end node's distances: a few hundred end nodes in an airway tree, each Dijkstra over a
  // graph of as many nodes, a fraction of the thinning's time.
  for (std::size_t a = 0; a < ends.size(); ++a) {
    const std::vector<double> d = routeLengths(graph, ends[a]);
    for (std::size_t b = a + 1; b < ends.size(); ++b) {
      const double l = d[ends[b]];
      if (l == std::numeric_limits<double>::infinity()) continue;  // another component
      if (!best || l > best->lengthMm) {
        best = ProposedEnds{};
        best->lengthMm = l;
        best->startNode = ends[a];
        best->targetNode = ends[b];
      }
    }
  }
  if (!best) return std::nullopt;
  if (terminalRadius(graph, best->targetNode) > terminalRadius(graph, best->startNode))
    std::swap(best->startNode, best->targetNode);
  best->startMm = graph.nodes[best->startNode].positionMm;
  best->targetMm = graph.nodes[best->targetNode].positionMm;
  return best;
}

}  // namespace viren::path
