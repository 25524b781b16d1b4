#pragma once
/// \file LinearSampler.h
/// Trilinear sampling of a volume at world points (LPS mm), for cross-sections, curved planar
/// reformation, ROI statistics (measurement) and the unfolded views' ray casting (coverage). The
/// world-to-index matrix is inverted once (direction and spacing, so oblique and mirrored grids
/// sample correctly); voxels beyond the grid count as
/// `outside`, so a mask's 0.5 level lies half a voxel beyond its last object voxel on every side,
/// the grid edge included.

#include <array>
#include <cstdint>

#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"

namespace viren::grid {

class LinearSampler {
 public:
  /// Samples `volume` (kept by reference: it must outlive the sampler), any scalar type.
  explicit LinearSampler(const Volume& volume, double outside = 0);
  /// The interpolated value at a world point: `outside` where every neighbour is beyond the grid,
  /// blended with `outside` within one voxel of the grid's edge.
  double at(const Vec3& worldMm) const;
  /// The continuous index of a world point.
  Vec3 index(const Vec3& worldMm) const;
  /// The index offset of a world displacement (mm): planes are sampled by stepping in index
  /// space, index(p + a u + b v) = index(p) + a indexOffset(u) + b indexOffset(v).
  Vec3 indexOffset(const Vec3& displacementMm) const;
  const Volume& volume() const { return volume_; }
  /// The interpolated value at a continuous index (as at()).
  double atIndex(const Vec3& index) const;

 private:
  template <typename T>
  double interpolate(const T* voxels, const Vec3& index) const;
  const Volume& volume_;
  double outside_;
  std::array<std::int64_t, 3> dims_;
  std::array<double, 9> m_{};  ///< world offset -> continuous index
  Vec3 origin_{};
};

}  // namespace viren::grid
