#pragma once
/// \file RoiStatistics.h
/// Statistics of a planar region of interest (a closed contour or an ellipse measurement) on a
/// volume: the region's area and perimeter from its geometry, and the HU statistics of the
/// voxels it covers. A voxel is covered when its centre lies in the ROI's plane slab (closer to
/// the plane than half the voxel's extent along the plane's normal, so that an axial ROI takes
/// exactly one slice and an oblique one a one-voxel-thick slab) and, projected on the plane,
/// inside the polygon or ellipse. Values are the voxels' own (no interpolation: the centres are
/// the samples), so the statistics match what the voxels hold, as in 3D Slicer's segment
/// statistics.

#include <cstdint>

#include "viren/core/Measurement.h"
#include "viren/core/Volume.h"

namespace viren::measure {

struct RoiStatistics {
  double areaMm2 = 0;           ///< of the polygon (best-fit plane) or the ellipse (pi a b)
  double perimeterMm = 0;       ///< of the polygon or the ellipse (Ramanujan)
  std::int64_t voxelCount = 0;  ///< covered voxels with a finite value
  /// Over the covered voxels; NaN when voxelCount is 0. SD is the population SD (divides by
  /// the count), as Slicer's statistics report it.
  double mean = 0, sd = 0, min = 0, max = 0;
};

/// Throws viren::Error for a measurement that is not a ClosedContour or Ellipse, or that is
/// incomplete or degenerate (measurementProblem; a polygon of zero area). Voxels with NaN or
/// infinite values (float volumes) are not counted.
RoiStatistics roiStatistics(const Volume& volume, const MeasurementData& roi);

}  // namespace viren::measure
