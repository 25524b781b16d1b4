#pragma once
/// \file ReferenceThinning.h
/// Reference sequential 3D thinning with the exact (26, 6) simple-point test. Slow but
/// topology-preserving by construction (one simple point is deleted at a time); the parallel
/// thinnings (Ma-Sonka, VirEn) are tested against it.
///
/// Each iteration runs six sub-iterations, one per border direction U, D, N, S, E, W (see
/// Neighbourhood.h). A sub-iteration collects the border points of its direction that are simple
/// and not end points, then deletes them one after the other, re-checking against the current
/// image that each is still simple and still not an end point. Iterations repeat until one
/// deletes nothing. While the object is thick, a candidate of direction d must also have its
/// opposite (-d) 6-neighbour in the object (see ReferenceThinning.cpp: otherwise a sub-iteration
/// eats two-voxel ribbons along their length); once that is stable, relaxed iterations without
/// the condition finish the job, so the result has no simple non-end point left. End points
/// (exactly one object 26-neighbour) are kept, so curve ends stay.

#include <cstdint>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/path/Neighbourhood.h"

namespace viren::path {

struct ThinningOptions {
  /// Keep end points (geometry preservation). Without it, a tube thins to a single voxel.
  bool keepEndPoints = true;
  /// Stop after this many iterations (0 = until stable).
  int maxIterations = 0;
};

struct ThinningStats {
  int iterations = 0;               ///< iterations run (the last one deletes nothing)
  std::int64_t objectVoxels = 0;    ///< object voxels of the input
  std::int64_t skeletonVoxels = 0;  ///< voxels left
};

/// Thins a byte grid in place (nonzero = object; the result is 0/1). Outside the grid counts as
/// background. Checks cancel between sub-iterations and about every 64k tests (throws
/// viren::Canceled). Progress is reported as the fraction of the object deleted so far relative to
/// the object minus a one-voxel-per-slab guess, so it is monotone but not linear in time.
ThinningStats referenceThinning(std::vector<std::uint8_t>& grid, const Dims3& dims,
                                const ThinningOptions& options = {},
                                const Progress::Range& progress = nullProgress().range());

/// The skeleton of a uint8 mask Volume (nonzero = object) as a 0/1 uint8 Volume with the same
/// geometry. Throws viren::Error for a mask that is not uint8 or is empty.
Volume referenceThinning(const Volume& mask, const ThinningOptions& options = {},
                         const Progress::Range& progress = nullProgress().range(),
                         ThinningStats* stats = nullptr);

}  // namespace viren::path
