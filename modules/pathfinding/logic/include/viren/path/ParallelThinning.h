#pragma once
/// \file ParallelThinning.h
/// Fully parallel 3D curve thinning after Ma and Sonka (CVIU 1996) with deletion templates of
/// classes A, B, C and D, and the VirEn variant (Vilanova, Koenig, Groeller): class D in a
/// separate sub-iteration, the orientation of the extended (two-voxel-thick) checks permuted at
/// each iteration, and a topology guard that re-checks simplicity against the points already
/// deleted in the same pass. See Templates.h for the templates.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/path/Neighbourhood.h"

namespace viren::path {

enum class ThinningVariant {
  /// Default: topology-preserving VirEn variant.
  Viren,
  /// The algorithm as published: all templates in one fully parallel pass, fixed orientation.
  MaSonka,
};
/// "viren" / "ma-sonka".
const char* thinningVariantName(ThinningVariant v);
/// Parses "viren" / "ma-sonka" (throws viren::Error with the accepted names otherwise).
ThinningVariant parseThinningVariant(const std::string& name);

struct ParallelThinningOptions {
  ThinningVariant variant = ThinningVariant::Viren;
  /// Keep end points (exactly one 26-neighbour) so curve ends do not shrink.
  bool keepEndPoints = true;
  /// Stop after this many iterations (0 = until stable).
  int maxIterations = 0;
  /// Worker threads for template matching (0 = hardware concurrency).
  int threads = 0;
};

struct ParallelThinningStats {
  int iterations = 0;
  std::int64_t objectVoxels = 0;
  std::int64_t skeletonVoxels = 0;
  /// Points deleted by each template class A, B, C, D.
  std::array<std::int64_t, 4> deletedByClass{};
  /// Candidates the topology guard kept (viren only; always 0 for ma-sonka).
  std::int64_t keptByTopologyGuard = 0;
};

/// Thins a byte grid in place (nonzero = object; result 0/1). Outside the grid is background.
/// Progress and cancel (viren::Canceled) between sub-iterations.
ParallelThinningStats parallelThinning(std::uint8_t* grid, const Dims3& dims,
                                       const ParallelThinningOptions& options = {},
                                       const Progress::Range& progress = nullProgress().range());
/// The same on a vector (its size must be the product of the dimensions).
ParallelThinningStats parallelThinning(std::vector<std::uint8_t>& grid, const Dims3& dims,
                                       const ParallelThinningOptions& options = {},
                                       const Progress::Range& progress = nullProgress().range());

/// Skeleton of a uint8 mask Volume (nonzero = object) as a 0/1 uint8 Volume, same geometry.
Volume parallelThinning(const Volume& mask, const ParallelThinningOptions& options = {},
                        const Progress::Range& progress = nullProgress().range(),
                        ParallelThinningStats* stats = nullptr);

}  // namespace viren::path
