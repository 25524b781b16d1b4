#pragma once
/// \file LumenRadius.h
/// The lumen radius at a voxel: the exact Euclidean distance in mm (anisotropic spacing) from its
/// centre to the nearest background voxel centre of the mask, outside the grid counting as
/// background. Either a view of a dense map (lumenRadiusMm in SkeletonGraph.h, the whole grid's
/// exact EDT; the distance method needs it everywhere), or evaluated on demand: the nearest
/// background voxel of an object voxel is always a background voxel 6-adjacent to the object
/// (a step towards the query along any axis where they differ is closer), so the on-demand field
/// indexes only those boundary voxels in buckets and answers each query exactly by a ring search.
/// The thinning method needs radii only along the skeleton and the path, a few thousand queries,
/// so it does not pay for a full EDT of a CT-sized grid (3.4 s of a 5.4 s centerline before).

#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "viren/core/ImageGeometry.h"

namespace viren::path {

class LumenRadius {
 public:
  /// Zero everywhere.
  LumenRadius() = default;
  /// A view of a dense map (one float per voxel, mm), or zero everywhere for nullptr. Implicit on
  /// purpose: functions taking a LumenRadius accept lumenRadiusMm(...).data().
  LumenRadius(const float* denseMm) : dense_(denseMm) {}  // NOLINT(google-explicit-constructor)
  /// On-demand exact field of a byte mask (nonzero = object) on `geometry`'s grid. The mask must
  /// outlive the field. Queries are cached; not thread-safe.
  static LumenRadius onDemand(const std::uint8_t* mask, const ImageGeometry& geometry);
  /// The same where only background voxels with index in [wallLo, wallHi] (inclusive, this grid's
  /// index space; may reach outside the grid) are walls. The centerline pipeline passes the
  /// original grid of a cropped and padded mask: where an organ leaves the scanned volume (the
  /// trachea at the top slice, a tube cut by the field of view) the volume's edge is not a wall, so
  /// the radius there is the organ's and the fork that the cut face leaves in the skeleton is
  /// pruned like any other spur. A voxel without any wall in reach gets its distance to the edge
  /// of [wallLo, wallHi].
  static LumenRadius onDemand(const std::uint8_t* mask, const ImageGeometry& geometry,
                              const std::array<std::int64_t, 3>& wallLo,
                              const std::array<std::int64_t, 3>& wallHi);

  /// Radius in mm at voxel `v` (linear index); 0 for a background voxel.
  float operator()(std::int64_t v) const;
  /// True when voxel `v` is background that counts as a wall (false for object voxels and for
  /// background outside the wall region, e.g. beyond a cut face).
  bool isWall(std::int64_t v) const;

 private:
  struct Sparse;
  const float* dense_ = nullptr;
  std::shared_ptr<Sparse> sparse_;
};

}  // namespace viren::path
