#pragma once
/// \file Topology.h
/// Topological invariants of a binary voxel object for (26, 6) connectivity, to check that a
/// thinning keeps the topology: 26-components of the object, cavities (6-components of the
/// background not connected to the outside of the grid), and the Euler characteristic of the
/// union of closed unit cubes (which is the right complex for 26-connected objects with
/// 6-connected background). Tunnels (handles, loops of a curve skeleton) follow as
/// b1 = components + cavities - euler.

#include <cstdint>

#include "viren/path/Neighbourhood.h"

namespace viren::path {

struct TopologySummary {
  std::int64_t voxels = 0;
  std::int64_t components = 0;  ///< b0: 26-connected object components
  std::int64_t cavities = 0;    ///< b2: enclosed 6-connected background components
  std::int64_t euler = 0;       ///< V - E + F - C of the closed cube complex
  std::int64_t tunnels() const { return components + cavities - euler; }  ///< b1
  bool operator==(const TopologySummary& o) const {
    return components == o.components && cavities == o.cavities && euler == o.euler;
  }
};

/// Invariants of a byte grid (nonzero = object, outside the grid = background). Works on the
/// object's bounding box; costs O(box voxels) time and a padded copy of the box in memory.
TopologySummary analyseTopology(const std::uint8_t* grid, const Dims3& dims);

}  // namespace viren::path
