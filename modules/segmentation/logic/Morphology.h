#pragma once
/// \file Morphology.h
/// Operations on binary masks (uint8 volumes, nonzero = foreground) in world millimetres:
/// hole filling, opening/closing with a ball of radius in mm (an ellipsoid in voxels on
/// anisotropic grids), connected components, thresholds and overlap measures. Every function
/// that returns a mask returns a 0/1 uint8 volume with the input's exact geometry.
///
/// Also the two building blocks the other segmentation tools share: a scanline flood fill on a
/// byte grid and an exact Euclidean distance transform with anisotropic spacing.

#include <array>
#include <cstdint>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"

namespace viren::seg {

using Dims3 = std::array<std::int64_t, 3>;

// ---------------------------------------------------------------------------------------------
// Building blocks
// ---------------------------------------------------------------------------------------------

/// Scanline flood fill on a byte grid (x fastest, index i + nx*(j + ny*k)): every voxel whose
/// value is `from` and that is connected to one of `seeds` (linear indices) through voxels of
/// value `from` becomes `to`. Seeds whose voxel is not `from` are ignored. `connectivity` is 6
/// (faces) or 26 (faces, edges, corners); a grid with nz = 1 gives 4- or 8-connectivity in 2D.
/// Reports progress as filled / `expectedTotal` (when > 0) and checks cancel about every million
/// voxels (throws viren::Canceled). Returns the number of voxels changed. `from` != `to`.
std::int64_t floodFill(std::uint8_t* grid, const Dims3& dims,
                       const std::vector<std::int64_t>& seeds, std::uint8_t from, std::uint8_t to,
                       int connectivity, const Progress::Range& progress = nullProgress().range(),
                       std::int64_t expectedTotal = 0);

/// Exact squared Euclidean distance transform (Felzenszwalb & Huttenlocher), in mm^2: for each
/// voxel centre the squared distance to the nearest voxel centre where `feature` is nonzero, with
/// the grid's anisotropic `spacing` (mm). Voxels with no feature anywhere get kFarSquared.
/// `out` holds dims[0]*dims[1]*dims[2] floats.
void squaredDistanceTransform(const std::uint8_t* feature, const Dims3& dims, const Vec3& spacing,
                              float* out, const Progress::Range& progress = nullProgress().range());
/// The value squaredDistanceTransform gives where there is no feature voxel at all.
constexpr float kFarSquared = 1e30f;

/// Throws viren::Error unless `mask` is a non-empty uint8 volume (`what` names it).
void requireMask(const Volume& mask, const char* what = "mask");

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

/// 3D hole filling: background not connected to the volume border (through 6-connected
/// background, or 26 with `backgroundConnectivity` = 26) becomes foreground.
Volume fillHoles(const Volume& mask, int backgroundConnectivity = 6,
                 const Progress::Range& progress = nullProgress().range());
/// 2D hole filling in every slice across grid axis `axis` (0, 1, 2; 2 = axial k slices): in each
/// slice, background not 4-connected to the slice border becomes foreground. Fills lumens of
/// tubes that are open at their ends, which the 3D version leaves alone.
Volume fillHolesPerSlice(const Volume& mask, int axis = 2,
                         const Progress::Range& progress = nullProgress().range());

/// Dilation by a ball of radius `radiusMm`: voxels whose centre lies within radiusMm of a
/// foreground voxel centre. Outside the grid counts as background.
Volume dilate(const Volume& mask, double radiusMm,
              const Progress::Range& progress = nullProgress().range());
/// Erosion by a ball of radius `radiusMm`: foreground voxels with no background voxel centre
/// within radiusMm. Outside the grid counts as foreground (masks that leave the volume, like
/// an airway cut by the top slice, do not erode from the cut), as in ITK's BinaryErode.
Volume erode(const Volume& mask, double radiusMm,
             const Progress::Range& progress = nullProgress().range());
/// Opening (erode, then dilate): removes parts thinner than about 2 * radiusMm.
Volume open(const Volume& mask, double radiusMm,
            const Progress::Range& progress = nullProgress().range());
/// Closing (dilate, then erode): fills gaps and dents narrower than about 2 * radiusMm.
Volume close(const Volume& mask, double radiusMm,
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
