#pragma once
/// \file Contour.h
/// Editing a label mask on one slice: filling a drawn polygon and painting with a round brush.
/// Every edit can collect the voxels it changed (index, value before, value after), so the GUI's
/// undo stores diffs rather than copies of the volume.

#include <array>
#include <cstdint>
#include <vector>

#include "viren/core/Volume.h"

namespace viren::seg {

/// One voxel an edit changed: linear index (i + nx*(j + ny*k)) and its value before and after.
struct ChangedVoxel {
  std::int64_t index;
  std::uint8_t before, after;
};

/// The two in-slice grid axes of a slice across `axis`, in increasing order: axis 2 (k) ->
/// (0, 1) = (i, j); axis 1 -> (0, 2) = (i, k); axis 0 -> (1, 2) = (j, k).
std::array<int, 2> sliceAxes(int axis);

/// Fills a polygon on slice `sliceIndex` across grid axis `axis` with `value`. Vertices are
/// continuous voxel indices (u, v) along sliceAxes(axis) (voxel centres at integers); the
/// polygon is closed implicitly. Even-odd rule: a voxel is set when its centre is inside an odd
/// number of times (self-intersecting outlines leave their doubly covered parts empty). Centres
/// exactly on an edge follow a half-open rule (left/lower edges in, right/upper edges out), so
/// polygons that share an edge never both claim a voxel. Voxels that already hold `value` are
/// not recorded. Changed voxels are appended to `changes` when it is not null. The mask must be
/// uint8. Returns the number of voxels changed; a slice outside the grid changes nothing.
std::int64_t fillPolygon(Volume& mask, int axis, std::int64_t sliceIndex,
                         const std::vector<std::array<double, 2>>& polygonInIndexCoords,
                         std::uint8_t value, std::vector<ChangedVoxel>* changes = nullptr);

/// Paints a disc of radius `radiusMm` (in-plane world distance, anisotropic spacing included) on
/// the slice across grid axis `axis` nearest to `centerWorld` (LPS mm). The voxel nearest to the
/// centre is always painted, so a brush smaller than a voxel still paints one. Nothing happens
/// when the centre's slice is outside the grid. Returns the number of voxels changed.
std::int64_t paintBrush(Volume& mask, const Vec3& centerWorld, double radiusMm, int axis,
                        std::uint8_t value, std::vector<ChangedVoxel>* changes = nullptr);

/// Restores the values before a list of changes (applied in reverse order).
void undoChanges(Volume& mask, const std::vector<ChangedVoxel>& changes);
/// Applies a list of changes again (the values after).
void redoChanges(Volume& mask, const std::vector<ChangedVoxel>& changes);

}  // namespace viren::seg
