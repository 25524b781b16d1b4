#pragma once
/// \file RegionGrower.h
/// 3D region growing from seeds given in world coordinates (LPS mm): connected threshold (a
/// fixed [lower, upper] range) and confidence connected (the range follows the statistics of
/// the region, as ITK's ConfidenceConnectedImageFilter does).
///
/// Both return a uint8 0/1 mask with the image's exact geometry (dimensions, origin, spacing,
/// direction). The grower is a scanline flood fill on the output mask itself (no second visited
/// map): one typed threshold pass marks candidate voxels, the fill walks runs along x.
///
/// Non-finite voxels (NaN, infinity in float volumes) never join a region and are left out of
/// the confidence statistics; a seed on one is refused (viren::Error).

#include <optional>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"

namespace viren::seg {

/// A box that limits the growing. Voxels count as inside when their centre is inside.
struct GrowBox {
  enum class Units {
    World,  ///< `lower`/`upper` are world (LPS mm) corners of an axis-aligned world box; on an
            ///< oblique grid it cuts the grid obliquely
    Index   ///< `lower`/`upper` are (continuous) voxel indices i, j, k; inclusive
  };
  Vec3 lower{0, 0, 0};
  Vec3 upper{0, 0, 0};
  Units units = Units::World;
};

struct GrowOptions {
  double lower = -1024;  ///< inclusive lower threshold (image units, HU for CT)
  double upper = -500;   ///< inclusive upper threshold
  int connectivity = 6;  ///< 6 (faces) or 26 (faces, edges and corners)
  /// Leak guard, 0 = none: only voxels whose centre lies within this Euclidean distance (world
  /// mm, straight line, anisotropic spacing and oblique directions included) of the centre of
  /// the nearest seed voxel can join. A sphere around each seed, not a path length: a leak that
  /// starts farther than this from every seed cannot happen at all.
  double maxDistanceMm = 0;
  std::optional<GrowBox> boundingBox;  ///< only voxels inside the box can join
  bool fillHoles = false;              ///< fill enclosed cavities of the result (3D)
};

/// Connected-threshold region growing: the voxels connected to any seed through voxels with
/// values in [lower, upper] (and within the leak guard and box). Seeds are world positions; each
/// selects its nearest voxel. Throws viren::Error naming the seed (number, world position, voxel
/// and value) when a seed lies outside the volume or the box, or its value is outside
/// [lower, upper]; also for bad options. Throws viren::Canceled when canceled.
Volume growConnectedThreshold(const Volume& image, const std::vector<Vec3>& seedsWorld,
                              const GrowOptions& options,
                              const Progress::Range& progress = nullProgress().range());

struct ConfidenceResult {
  Volume mask;
  double lower = 0, upper = 0;  ///< the range of the last growing pass
  double mean = 0, stddev = 0;  ///< the statistics that range came from
  int iterationsRun = 0;        ///< re-estimations done (fewer when the variance became 0)
};

/// Confidence-connected region growing with ITK's semantics: the initial range is
/// mean +- multiplier * stddev of the (2r+1)^3 neighbourhoods around the seeds (indices clamped
/// at the border; the mean is the average of the per-seed neighbourhood means, the variance
/// pooled over all neighbourhood samples); the region is grown, then `iterations` times its
/// mean and standard deviation are re-estimated from all voxels of the current region and the
/// region is grown again from the seeds. The range is always widened to include every seed's
/// value and clipped to the range of the voxel type. Stops early when the variance is 0.
/// `maxDistanceMm` is the same leak guard as GrowOptions::maxDistanceMm. Throws viren::Error
/// for seeds outside the volume.
ConfidenceResult growConfidenceConnected(const Volume& image, const std::vector<Vec3>& seedsWorld,
                                         double multiplier = 2.5, int iterations = 4,
                                         int neighbourhoodRadiusVoxels = 1, int connectivity = 6,
                                         double maxDistanceMm = 0,
                                         const Progress::Range& progress = nullProgress().range());

}  // namespace viren::seg
