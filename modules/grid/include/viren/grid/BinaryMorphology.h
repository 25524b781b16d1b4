#pragma once
/// \file BinaryMorphology.h
/// Binary masks (uint8 volumes, nonzero = foreground) in world millimetres: hole filling and
/// dilation, erosion, opening and closing with a ball of radius in mm (an ellipsoid in voxels on
/// anisotropic grids). Every function that returns a mask returns a 0/1 uint8 volume with the
/// input's exact geometry. The segmentation editor, the centerline's lumen preparation and the
/// navigation use these.

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/grid/Grid.h"

namespace viren::grid {

/// Throws viren::Error unless `mask` is a non-empty uint8 volume (`what` names it).
void requireMask(const Volume& mask, const char* what = "mask");
/// A zero uint8 volume with `v`'s geometry.
Volume emptyMaskLike(const Volume& v);
/// A 0/1 copy of a uint8 mask.
Volume binaryCopy(const Volume& mask);

/// 3D hole filling: background not connected to the volume border (through 6-connected
/// background, or 26 with `backgroundConnectivity` = 26) becomes foreground.
Volume fillHoles(const Volume& mask, int backgroundConnectivity = 6,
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

}  // namespace viren::grid
