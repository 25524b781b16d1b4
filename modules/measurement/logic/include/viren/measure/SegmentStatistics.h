#pragma once
/// \file SegmentStatistics.h
/// Per-label statistics of a label map (3D Slicer's Segment statistics): voxel count, volume,
/// surface area and, with an intensity volume on the same grid, the HU statistics. The area is
/// the one the exported surface has (viren/surface/Surface.h: flying edges at the half level of
/// the label's 0/1 mask, windowed-sinc smoothed), so the number in the table and the mesh agree;
/// a count of voxel faces would overstate a smooth organ's area by about half (the staircase).

#include <cstdint>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"

namespace viren::measure {

struct SegmentStatistics {
  int label = 0;  ///< the voxel value (1 to 255)
  std::int64_t voxelCount = 0;
  double volumeMl = 0;        ///< voxel count x voxel volume (spacing product) / 1000
  double surfaceAreaMm2 = 0;  ///< of the label's smoothed surface (see the file comment)
  bool hasIntensity = false;  ///< the HU fields below are set
  /// Over the label's voxels with a finite intensity (population SD); NaN when there is none.
  double mean = 0, sd = 0, min = 0, max = 0;
};

/// One entry per label value present in `labels` (a UInt8 volume), in increasing value order.
/// `intensity`, when given, must have the labels' grid (dimensions and geometry within 1e-5).
/// Throws viren::Error for another label type, a grid mismatch, or a label map without labels.
std::vector<SegmentStatistics> segmentStatistics(
    const Volume& labels, const Volume* intensity = nullptr,
    const Progress::Range& progress = nullProgress().range());

}  // namespace viren::measure
