#include "viren/path/ReferenceThinning.h"

#include <algorithm>
#include <cstring>

#include "viren/core/Error.h"
#include "viren/grid/BinaryMorphology.h"

namespace viren::path {

// The yardstick the parallel thinnings are tested against: it deletes one simple point at a time,
// so topology preservation holds by construction and needs no proof; speed is not a goal.
ThinningStats referenceThinning(std::vector<std::uint8_t>& grid, const Dims3& dims,
                                const ThinningOptions& options, const Progress::Range& progress) {
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  if (nx <= 0 || ny <= 0 || nz <= 0 || static_cast<std::int64_t>(grid.size()) != nx * ny * nz)
    throw Error("referenceThinning: the grid size does not match its dimensions");

  // Copy into a grid padded with one background voxel on every side: no bounds checks below.
  const Dims3 pd{nx + 2, ny + 2, nz + 2};
  std::vector<std::uint8_t> pad(static_cast<std::size_t>(pd[0] * pd[1] * pd[2]), 0);
  std::vector<std::int64_t> object;  // padded linear indices of the current object voxels
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i)
        if (grid[i + nx * (j + ny * k)]) {
          const std::int64_t p = (i + 1) + pd[0] * ((j + 1) + pd[1] * (k + 1));
          pad[p] = 1;
          object.push_back(p);
        }
  const auto off = neighbourOffsets(pd);

  ThinningStats stats;
  stats.objectVoxels = static_cast<std::int64_t>(object.size());
  // Progress estimate only: most of a tubular object is removed; the fraction is capped at 1.
  const double expectedDeleted = std::max<double>(1.0, 0.95 * static_cast<double>(object.size()));
  std::int64_t deletedTotal = 0;
  std::int64_t tests = 0;

  // The exact (26, 6) simple-point test on every candidate, unlike the templates of the parallel
  // thinnings; end points are kept so that curve ends do not shrink.
  auto deletable = [&](std::int64_t p) {
    const Mask27 m = packNeighbourhood(pad.data() + p, off);
    if (options.keepEndPoints && isEndPoint(m)) return false;
    return isSimplePoint(m);
  };

  // One iteration = six directional sub-iterations. `strict`: a point is a candidate of direction
  // d only when its opposite 6-neighbour (-d) is object, i.e. the object is at least two voxels
  // thick along d there. Without it, a sub-iteration could eat a two-voxel-wide ribbon along its
  // length (every ribbon point is a d-border point and each becomes simple once its predecessor
  // is gone), so a straight cylinder would shrink to a couple of voxels. When strict iterations
  // are stable, one relaxed iteration removes what is left (simple points with no such direction,
  // e.g. on diagonal staircases); strict iterations resume when it deleted anything.
  std::vector<std::int64_t> candidates;
  auto iterate = [&](bool strict) {
    bool changed = false;
    ++stats.iterations;
    for (BorderDirection d : kBorderDirections) {
      progress.throwIfCanceled();
      const std::int64_t dirOff = off[borderNeighbourBit(d)];
      auto isCandidate = [&](std::int64_t p) {
        if (pad[p + dirOff]) return false;             // not a border point of direction d
        if (strict && !pad[p - dirOff]) return false;  // one voxel thick along d
        return deletable(p);
      };
      candidates.clear();
      // The candidate list is collected against the image at the start of the sub-iteration, then
      // each point is re-tested just before its deletion (below).
      for (std::int64_t p : object) {
        if ((++tests & 0xFFFF) == 0) progress.throwIfCanceled();
        if (isCandidate(p)) candidates.push_back(p);
      }
      // Sequential deletion: each point is re-checked against the image as it is now. Its
      // d-neighbour stays background (deleting never adds object), so it is still a border point.
      bool passChanged = false;
      for (std::int64_t p : candidates) {
        if ((++tests & 0xFFFF) == 0) progress.throwIfCanceled();
        if (isCandidate(p)) {
          pad[p] = 0;
          ++deletedTotal;
          passChanged = true;
        }
      }
      if (passChanged)
        object.erase(std::remove_if(object.begin(), object.end(),
                                    [&](std::int64_t p) { return pad[p] == 0; }),
                     object.end());
      changed = changed || passChanged;
      progress.setFraction(std::min(1.0, static_cast<double>(deletedTotal) / expectedDeleted));
    }
    return changed;
  };
  auto mayIterate = [&] {
    return options.maxIterations <= 0 || stats.iterations < options.maxIterations;
  };
  // Strict iterations until stable, then one relaxed iteration; when the relaxed one deleted
  // something the strict ones run again.
  while (mayIterate()) {
    while (mayIterate() && iterate(true)) {
    }
    if (!mayIterate() || !iterate(false)) break;
  }

  // Copy the interior of the padded grid back row by row (the padding is always background).
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      std::memcpy(grid.data() + nx * (j + ny * k),
                  pad.data() + 1 + pd[0] * ((j + 1) + pd[1] * (k + 1)),
                  static_cast<std::size_t>(nx));
  stats.skeletonVoxels = static_cast<std::int64_t>(object.size());
  progress.setFraction(1.0);
  return stats;
}

Volume referenceThinning(const Volume& mask, const ThinningOptions& options,
                         const Progress::Range& progress, ThinningStats* stats) {
  grid::requireMask(mask, "mask");
  const auto& g = mask.geometry();
  const Dims3 dims{g.dimensions[0], g.dimensions[1], g.dimensions[2]};
  const std::uint8_t* src = mask.dataAs<std::uint8_t>();
  std::vector<std::uint8_t> grid(src, src + g.voxelCount());
  const ThinningStats s = referenceThinning(grid, dims, options, progress);
  if (stats) *stats = s;
  Volume out(g, ScalarType::UInt8);
  std::memcpy(out.dataAs<std::uint8_t>(), grid.data(), grid.size());
  out.metadata() = mask.metadata();
  out.metadata().seriesDescription = "skeleton (reference thinning)";
  return out;
}

}  // namespace viren::path
