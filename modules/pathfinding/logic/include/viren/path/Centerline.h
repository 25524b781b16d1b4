#pragma once
/// \file Centerline.h
/// The optimal path through a hollow organ: the whole pipeline behind `viren-cli centerline`, the
/// pathfinding pane and the tests. Method `thinning` (the paper's): prepare the mask (fill
/// cavities, optionally close small handles), thin (ParallelThinning.h), build and prune the
/// skeleton graph, snap start and target to the nearest skeleton voxel reachable inside the
/// object, shortest route on the graph, smooth inside the lumen, resample at a uniform step.
/// Method `distance` (the paper's comparison): minimum-cost route through the object voxels with
/// a cost that falls with the distance to the wall (penalised distance), same output.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "viren/core/ImageGeometry.h"
#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/path/ParallelThinning.h"
#include "viren/path/PathCentring.h"
#include "viren/path/SkeletonGraph.h"

namespace viren::path {

enum class CenterlineMethod { Thinning, Distance };
const char* centerlineMethodName(CenterlineMethod m);             ///< "thinning" / "distance"
CenterlineMethod parseCenterlineMethod(const std::string& name);  ///< throws viren::Error

struct MaskPreparation {
  bool fillCavities = true;   ///< fill enclosed background before thinning
  double closeHandlesMm = 0;  ///< morphological closing radius in mm (0 = off)
};

/// Cost of the distance method: a step of length l mm between voxels u and v costs
/// l * (c(u) + c(v)) / 2 with c = 1 / (epsilon + d / dmax)^power, d the distance to the wall
/// (lumenRadiusMm) and dmax its maximum over the object, so the route keeps to the middle.
struct DistanceCostOptions {
  double epsilon = 0.05;
  double power = 2.0;
};

struct CenterlineOptions {
  CenterlineMethod method = CenterlineMethod::Thinning;
  ParallelThinningOptions thinning;
  MaskPreparation preparation;
  PruneOptions prune;
  bool pruneEnabled = true;
  /// Break the loops of the pruned skeleton (breakLoops) so it is a tree per component.
  bool breakLoops = true;
  DistanceCostOptions distance;  ///< method distance only
  double stepMm = 1.0;           ///< resampling step of the output path
  /// Length of the moving-average window of the path smoothing, in units of the local lumen
  /// radius (the window spans window/2 x radius on each side); 0 = no smoothing.
  double smoothingWindow = 1.0;
  /// Rounds of centring the path in the lumen's cross-sections after the graph search
  /// (PathCentring.h; method thinning), with the route extended to the start and target points
  /// where they lie beyond the skeleton's ends; 0 = off (the path follows the skeleton as before).
  /// Range and default: kCentringIterations (CenterlineParameters.h).
  int centringIterations = 4;
};

/// A path in world LPS mm with the lumen radius at each point. Points are stepMm apart along the
/// path, from the start; the last point is the end (its segment may be shorter).
struct CenterlinePath {
  std::vector<Vec3> pointsMm;
  std::vector<double> radiusMm;
  double lengthMm = 0;
};

struct CenterlineResult {
  CenterlineMethod method = CenterlineMethod::Thinning;
  ThinningVariant variant = ThinningVariant::Viren;
  MaskPreparation preparation;  ///< how the mask was prepared (the lumen the path lies in)
  CenterlinePath path;
  SkeletonGraph skeleton;  ///< pruned graph (thinning method; empty for distance)
  ParallelThinningStats thinningStats;
  /// The lumen the path was computed in (prepareLumen's result for this mask and preparation;
  /// the distance method does not extrude through the grid's cut faces); published as the
  /// study's LumenItem.
  std::shared_ptr<const Volume> lumen;
  /// Seconds per stage, in order: "prepare", "distance_map", "thinning", "graph", "prune", "path".
  /// The distance method has "prepare", "distance_map", "thinning" (0: it does not thin), "path".
  std::vector<std::pair<std::string, double>> seconds;
};

/// Runs the pipeline. Throws viren::Error with a clear message for a mask that is not a
/// non-empty binary volume (any scalar type; nonzero = object), a start or end outside the
/// object (more than one voxel diagonal away from it), or a target not connected to the start.
CenterlineResult computeCenterline(const Volume& mask, const Vec3& startMm, const Vec3& endMm,
                                   const CenterlineOptions& options = {},
                                   const Progress::Range& progress = nullProgress().range());

/// Only the skeleton (thinning + graph, pruned when options.pruneEnabled, loops broken when
/// options.breakLoops), for `viren-cli skeleton`.
SkeletonGraph computeSkeleton(const Volume& mask, const CenterlineOptions& options = {},
                              const Progress::Range& progress = nullProgress().range(),
                              ParallelThinningStats* stats = nullptr);

/// PATH.json text of the contract in docs (points_mm, radius_mm, length_mm, method, variant,
/// preparation {fill_cavities, close_mm},
/// skeleton {voxels, end_points, junctions, branches [{points_mm, length_mm}]}, seconds {...}).
/// Coordinates in mm with 4 decimals, seconds with 6.
std::string centerlineToJson(const CenterlineResult& result);

// ---------------------------------------------------------------------------------------------
// Stages of the pipeline (computeCenterline runs them in this order; public for tests and tools)
// ---------------------------------------------------------------------------------------------

/// The lumen a path lies in, as a study's LumenItem holds it: the mask's object (any scalar type,
/// nonzero = object) cropped to its box plus the closing's reach, enclosed cavities filled and
/// handles closed as `preparation` says, 0/1 uint8 with the box's geometry (world positions
/// unchanged). The one implementation: the centerline, the navigation's collision field, the
/// surface and the measurements all use it. Throws viren::Error for a mask without object voxels.
Volume prepareLumen(const Volume& mask, const MaskPreparation& preparation = {},
                    const Progress::Range& progress = nullProgress().range());

/// 0/1 uint8 copy of a mask of any scalar type (nonzero = object; NaN = background) with the same
/// geometry, cavities filled and small handles closed as `preparation` says. Throws viren::Error
/// for an empty volume or one without object voxels.
Volume prepareCenterlineMask(const Volume& mask, const MaskPreparation& preparation = {},
                             const Progress::Range& progress = nullProgress().range());

/// The object voxel (linear index) for a world point: the voxel containing it when that is object,
/// else the object voxel whose centre is nearest, if it lies within one voxel diagonal. Throws
/// viren::Error naming `what` (e.g. "start point") and its mm coordinates otherwise.
std::int64_t snapToObject(const std::uint8_t* mask, const ImageGeometry& geometry,
                          const Vec3& pointMm, const char* what);

/// The output path from a raw polyline (voxel centres, world mm): two passes of a moving average
/// over a window of `window` x the local lumen radius (half on each side, shrunk near the ends so
/// that they stay where they are), each point pulled back towards the raw polyline
/// where it would leave the object or come closer to the wall than half the local radius, then
/// resampled every stepMm (straight-line distance between consecutive points), with the radius
/// at each point taken from `radiusMm` as the smallest radius(v) + |p - v| over the 8 voxel
/// centres v around it (no flattening of the map's ridge on the axis, as trilinear would do).
/// With centring.iterations > 0 the smoothed polyline is centred (centrePolyline) before the
/// resampling.
CenterlinePath smoothAndResample(const std::vector<Vec3>& rawMm, const std::uint8_t* mask,
                                 const LumenRadius& radiusMm, const ImageGeometry& geometry,
                                 double stepMm, double window = 1.0,
                                 const PathCentring& centring = {});

/// Route through a skeleton graph: start and end are snapped to object voxels (snapToObject),
/// then to the skeleton voxel of the live graph nearest along a path inside the object (Dijkstra
/// through object voxels); shortest route on the graph (branch lengths, partial branches at both
/// ends). Returns the raw polyline (world mm) from the start's skeleton voxel to the end's.
/// Throws viren::Error when the end is not connected to the start.
std::vector<Vec3> skeletonRoute(const SkeletonGraph& graph, const std::uint8_t* mask,
                                const Vec3& startMm, const Vec3& endMm,
                                const Progress::Range& progress = nullProgress().range());

/// Method thinning after the thinning: graph, prune (options.pruneEnabled), breakLoops
/// (options.breakLoops), skeletonRoute, extendRouteToPoint at both ends and smoothAndResample
/// with centring (options.centringIterations > 0). `mask` is the prepared 0/1 mask,
/// `radiusMm` its lumenRadiusMm, `skeleton` the 0/1 skeleton grid, all of `geometry`'s size.
/// Fills path, skeleton and the seconds of "graph", "prune" and "path".
CenterlineResult centerlineFromSkeleton(const std::uint8_t* mask, const LumenRadius& radiusMm,
                                        const std::uint8_t* skeleton, const ImageGeometry& geometry,
                                        const Vec3& startMm, const Vec3& endMm,
                                        const CenterlineOptions& options = {},
                                        const Progress::Range& progress = nullProgress().range());

/// Method distance: minimum-cost route through the object voxels (26-neighbourhood, steps in mm,
/// cost of DistanceCostOptions; binary heap over the object voxels only) from the start's object
/// voxel to the end's, then smoothAndResample. Throws viren::Error when the end is not connected.
CenterlinePath distanceTransformPath(const std::uint8_t* mask, const float* radiusMm,
                                     const ImageGeometry& geometry, const Vec3& startMm,
                                     const Vec3& endMm, const DistanceCostOptions& cost = {},
                                     double stepMm = 1.0, double smoothingWindow = 1.0,
                                     const Progress::Range& progress = nullProgress().range());

}  // namespace viren::path
