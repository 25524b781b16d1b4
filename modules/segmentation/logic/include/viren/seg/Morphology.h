#pragma once
/// \file Morphology.h
/// Operations on binary masks (uint8 volumes, nonzero = foreground) in world millimetres:
/// hole filling, opening/closing with a ball of radius in mm (an ellipsoid in voxels on
/// anisotropic grids), connected components, thresholds and overlap measures. Every function
/// that returns a mask returns a 0/1 uint8 volume with the input's exact geometry.
///
/// The building blocks (flood fill, distance transform, hole filling, dilation and erosion) are
/// the grid layer's (modules/grid, viren/grid/*.h), shared with pathfinding and navigation.

#include <array>
#include <cstdint>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/grid/BinaryMorphology.h"
#include "viren/grid/DistanceTransform.h"
#include "viren/grid/FloodFill.h"

namespace viren::seg {

// The grid layer's building blocks (viren/grid), under their old names for the segmentation
// code that calls them seg::floodFill, seg::close, ...
using grid::binaryCopy;
using grid::checkConnectivity;
using grid::close;
using grid::dilate;
using grid::Dims3;
using grid::emptyMaskLike;
using grid::erode;
using grid::fillHoles;
using grid::floodFill;
using grid::kFarSquared;
using grid::open;
using grid::requireMask;
using grid::squaredDistanceTransform;

// ---------------------------------------------------------------------------------------------
// Masks
// ---------------------------------------------------------------------------------------------

/// Voxels with value in [lower, upper] (inclusive) -> 1, others 0.
Volume threshold(const Volume& image, double lower, double upper);

/// Number of nonzero voxels.
std::int64_t countVoxels(const Volume& mask);
/// Number of voxels equal to `label`.
std::int64_t countVoxels(const Volume& mask, std::uint8_t label);
/// Volume of one voxel in mm^3 (spacing product times |det direction|).
double voxelVolumeMm3(const ImageGeometry& g);
/// Volume of the nonzero voxels in millilitres (cm^3).
double volumeMl(const Volume& mask);
/// Dice overlap 2|A and B| / (|A| + |B|) of the nonzero voxels; 1 when both are empty. The
/// grids must have the same dimensions.
double dice(const Volume& a, const Volume& b);

/// 2D hole filling in every slice across grid axis `axis` (0, 1, 2; 2 = axial k slices): in each
/// slice, background not 4-connected to the slice border becomes foreground. Fills lumens of
/// tubes that are open at their ends, which the 3D version leaves alone.
Volume fillHolesPerSlice(const Volume& mask, int axis = 2,
                         const Progress::Range& progress = nullProgress().range());

/// Keeps the largest connected component (connectivity 6 or 26); empty stays empty.
Volume keepLargestComponent(const Volume& mask, int connectivity = 6,
                            const Progress::Range& progress = nullProgress().range());
/// Removes connected components whose volume is below `minVolumeMm3`.
Volume removeIslandsSmallerThan(const Volume& mask, double minVolumeMm3, int connectivity = 6,
                                const Progress::Range& progress = nullProgress().range());

/// Sizes (voxel counts) of the connected components, largest first.
std::vector<std::int64_t> componentSizes(const Volume& mask, int connectivity = 6);

}  // namespace viren::seg
