#pragma once
/// \file Coverage.h
/// Which part of the wall a fly-through has shown (issue 16). The wall is the lumen's surface
/// mesh (the surface module's, world LPS mm). A triangle counts as seen when, in at least one
/// frame, it is in the camera's triangle-id buffer (inside the field of view and not occluded:
/// a z-buffered rasterisation of every triangle from the camera, on the CPU, so it runs on any
/// thread beside the GPU's rendering and gives the same answer everywhere), faces the camera
/// within ViewCriteria::maxAngleDeg and lies within ViewCriteria::maxDistanceMm of it.
///
/// Unseen triangles that share an edge form the unseen patches; each patch gets the camera on
/// the path (position and direction) that sees most of its area. simulateFlight() is the batch
/// fly-through (`viren-cli coverage`); the workstation feeds the same VisibilityRenderer from the
/// endoscope camera while the reader flies.
///
/// Threads: every function and const member here may run on any thread; a VisibilityRenderer is
/// immutable after construction and may be shared.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "viren/core/Finding.h"  // CameraPose
#include "viren/core/Progress.h"
#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"

namespace viren::nav {
class PathFrames;
}

namespace viren::coverage {

/// The wall's triangles in world LPS mm, with what visibility and patches need per triangle.
struct WallMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::int32_t, 3>> triangles;
  std::vector<double> areaMm2;  ///< per triangle
  std::vector<Vec3> normals;    ///< unit, per triangle (from the winding; sign irrelevant)
  std::vector<Vec3> centroids;  ///< per triangle
  double totalAreaMm2 = 0;
  std::size_t size() const { return triangles.size(); }
};

/// The triangles of `mesh` (polygons triangulated, degenerate triangles kept with area 0, lines
/// and vertices ignored), in the mesh's cell order for its polygons so that per-triangle arrays
/// line up with the mesh's cells. Throws viren::Error for a mesh without triangles.
WallMesh wallMeshFrom(vtkPolyData* mesh);

/// When a triangle in the id buffer counts as seen.
struct ViewCriteria {
  /// Largest angle between the triangle's normal (either side) and the direction to the camera.
  double maxAngleDeg = 80;
  /// Farthest distance from the camera to the visible point (mm).
  double maxDistanceMm = 100;
};

/// A z-buffered id image: the nearest triangle per pixel (-1: none), its distance (mm).
struct IdBuffer {
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> ids;
  std::vector<float> depthMm;  ///< distance along the view direction, +inf where ids is -1
};

/// Rasterises the wall's triangle ids from a perspective camera (pixel centres, top-left fill
/// rule, near plane 0.1 mm, triangles clipped against it), culling with a uniform grid of
/// triangle bounds so that only cells inside the frustum and within the far distance are
/// visited.
class VisibilityRenderer {
 public:
  explicit VisibilityRenderer(std::shared_ptr<const WallMesh> wall);
  const WallMesh& wall() const { return *wall_; }
  const std::shared_ptr<const WallMesh>& wallPtr() const { return wall_; }

  /// The id buffer from `camera` (its fieldOfViewDeg is the vertical angle; the horizontal one
  /// follows from width / height), nothing farther than `farMm`.
  IdBuffer render(const CameraPose& camera, int width, int height, double farMm = 1000) const;

  /// The triangles that count as seen from `camera` under `criteria` (ascending, each once).
  std::vector<std::int32_t> visibleTriangles(const CameraPose& camera, int width, int height,
                                             const ViewCriteria& criteria) const;

 private:
  std::shared_ptr<const WallMesh> wall_;
  struct Grid;
  std::shared_ptr<const Grid> grid_;
};

/// Marks `ids` seen in `seen` (one byte per triangle: 0 unseen, 1 seen). Returns the area (mm2)
/// newly seen.
double markSeen(const WallMesh& wall, const std::vector<std::int32_t>& ids,
                std::vector<std::uint8_t>& seen);
/// Sum of the seen triangles' areas (mm2).
double seenAreaMm2(const WallMesh& wall, const std::vector<std::uint8_t>& seen);

/// A connected unseen region of the wall (triangles sharing an edge).
struct Patch {
  std::vector<std::int32_t> triangles;  ///< ascending
  double areaMm2 = 0;
  Vec3 centroidMm{0, 0, 0};  ///< area-weighted (mm)
  /// Where on the path the patch is seen best (position on the path, direction and up; the
  /// field of view of BestViewOptions). Valid when hasView.
  bool hasView = false;
  CameraPose view;
  double viewArcMm = -1;       ///< the view's arc length on the path
  double viewSeenAreaMm2 = 0;  ///< the patch's area that view shows
  /// (Added for the review.) Every triangle that view counts as seen, ascending (the patch's
  /// and others'): what visiting the patch adds to the seen map. Filled with the view.
  std::vector<std::int32_t> viewVisible{};
};

/// The unseen patches of `seen`, largest area first (ties: smallest first triangle id). Their
/// areas add up to the unseen area. Views are not yet filled (findBestViews).
std::vector<Patch> unseenPatches(const WallMesh& wall, const std::vector<std::uint8_t>& seen);

struct BestViewOptions {
  double fieldOfViewDeg = 90;
  int size = 128;  ///< id buffer edge (pixels)
  ViewCriteria criteria;
  double candidateStepMm = 2;  ///< path positions tried (within criteria.maxDistanceMm of it)
  int maxCandidates = 32;      ///< at most this many positions per patch (evenly thinned)
  /// (Added.) The id buffer edge the candidates are compared on (0: size); the chosen view is
  /// rendered at `size` for viewSeenAreaMm2 and viewVisible.
  int searchSize = 128;
  int threads = 0;  ///< (added) patches shared over this many threads; 0: two where there are
};

/// Fills the view of each of the first `count` patches (all: count < 0): among path positions
/// near the patch, the camera at that position looking at the patch's centroid (up: the path
/// frame's normal made orthogonal) that sees the largest area of the patch. A patch no
/// position sees keeps the best-facing candidate with viewSeenAreaMm2 = 0.
void findBestViews(const VisibilityRenderer& renderer, const nav::PathFrames& path,
                   std::vector<Patch>& patches, const BestViewOptions& options,
                   const Progress::Range& progress, int count = -1);

enum class Directions { Forward, Backward, Both };
/// "forward" | "backward" | "both"; throws viren::Error otherwise.
Directions parseDirections(const std::string& text);
std::string directionsName(Directions d);

struct FlightOptions {
  double fieldOfViewDeg = 90;  ///< vertical = horizontal (square frames)
  Directions directions = Directions::Both;
  double stepMm = 1;  ///< one frame every stepMm along the path
  int size = 256;     ///< frame edge (pixels)
  ViewCriteria criteria;
  // (Added.) The best views of the patches (findBestViews; its field of view and criteria are
  // the flight's, its id buffer edge `size`):
  double candidateStepMm = 2;  ///< path positions tried per patch
  int maxCandidates = 32;      ///< at most this many per patch
  int maxPatchViews = -1;      ///< views for the largest this many patches only (-1: all)
  int threads = 0;  ///< (added) frames rendered on this many threads; 0: two where there are
};

struct CoverageResult {
  double wallAreaMm2 = 0;
  double seenAreaMm2 = 0;
  double seenPercent = 0;
  int frames = 0;
  std::vector<std::uint8_t> seen;  ///< per triangle of the wall
  std::vector<Patch> patches;      ///< largest first, with views
  double pathLengthMm = 0;         ///< (added) the path's arc length
};

/// The automatic fly-through along `pathMm` (rotation-minimising frames, camera looking along the
/// path, or back along it) rendered without showing it; the patches of what stays unseen with
/// their best views. Throws viren::Error for a path of fewer than two distinct points, Canceled.
CoverageResult simulateFlight(const VisibilityRenderer& renderer, const std::vector<Vec3>& pathMm,
                              const FlightOptions& options, const Progress::Range& progress);

/// `viren-cli coverage`'s JSON (wall_area_mm2, seen_area_mm2, seen_percent, frames, patches
/// with area_mm2, centroid_mm, view {position_mm, direction, up, arc_mm, seen_area_mm2}).
std::string coverageToJson(const CoverageResult& result, const FlightOptions& options);

/// (Added.) The guided review of the missed patches: the reader flies the path (once per
/// direction flown) at a reading speed, then visits every listed patch's best view in turn and
/// dwells there. Patches smaller than minPatchAreaMm2 are not visited.
struct ReviewOptions {
  double readingSpeedMmPerS = 15;  ///< fly-through speed while reading (mm/s)
  double dwellSPerPatch = 3;       ///< time at each visited patch (s), the move there included
  double minPatchAreaMm2 = 0;      ///< smallest patch visited (mm2)
  /// Rounds of the review (reviewInRounds): 1 visits the flight's patches; each further round
  /// visits the best views of the patches still unseen after the previous one.
  int rounds = 1;
  /// Smallest patch visited in the rounds after the first (mm2; at least minPatchAreaMm2): the
  /// leftovers of a visited patch are mostly slivers a reader would not go to.
  double laterMinPatchAreaMm2 = 1;
};

/// One round of a review: the patches it visited and the seen percentage after it.
struct ReviewRound {
  int patchesVisited = 0;
  double seenPercent = 0;
};

struct ReviewResult {
  ReviewOptions options;
  double seenAreaMm2 = 0;  ///< after the review
  double seenPercent = 0;
  int patchesVisited = 0;             ///< patches with a view that were visited
  double flightTimeS = 0;             ///< flown length / reading speed
  double dwellTimeS = 0;              ///< patchesVisited x dwell
  double readingTimeS = 0;            ///< flightTimeS + dwellTimeS
  std::vector<std::uint8_t> seen;     ///< the seen map after the review
  std::vector<ReviewRound> rounds{};  ///< per round (reviewPatches: one)
};

/// The seen map `seen` with, for every patch of at least minPatchAreaMm2 whose view shows some
/// of it (viewSeenAreaMm2 > 0; one no position shows is not visited), the
/// triangles its view shows (Patch::viewVisible) added; the reading time of flying
/// `flownLengthMm` (the path's length times the directions flown) and visiting them. Throws
/// viren::Error for a seen map of another size or a speed <= 0 or a dwell < 0.
ReviewResult reviewPatches(const WallMesh& wall, const std::vector<std::uint8_t>& seen,
                           const std::vector<Patch>& patches, double flownLengthMm,
                           const ReviewOptions& options = {});
/// The review in options.rounds rounds: the first is reviewPatches of the flight's patches; each
/// further one takes the unseen patches left (unseenPatches), finds their best views with the
/// flight's options (findBestViews, at most options.maxPatchViews) and visits them; it stops
/// early when no view shows anything more. Throws viren::Error for rounds < 1, Canceled.
ReviewResult reviewInRounds(const VisibilityRenderer& renderer, const std::vector<Vec3>& pathMm,
                            const CoverageResult& flight, const FlightOptions& options,
                            const ReviewOptions& review, const Progress::Range& progress);
/// The path length the flight flew: once per direction.
double flownLengthMm(const CoverageResult& result, Directions directions);

/// coverageToJson with a "review" object: {seen_area_mm2, seen_percent, patches_visited,
/// flight_time_s, dwell_time_s, reading_time_s, reading_speed_mm_per_s, dwell_s_per_patch,
/// min_patch_area_mm2, rounds [{patches_visited, seen_percent}]}.
std::string coverageToJson(const CoverageResult& result, const FlightOptions& options,
                           const ReviewResult& review);

/// Throws viren::Error naming the first point of `pathMm` that lies outside `volume`'s grid, or,
/// with `inObject`, where `volume` (a 0/1 lumen) interpolates below 0.5: the path is not one of
/// this study (or of this mask and label). The commands check it before flying or unfolding, so
/// that a wrong PATH.json is an error instead of an empty result.
void requirePathInside(const Volume& volume, const std::vector<Vec3>& pathMm, bool inObject);

/// A copy of `mesh` with a per-triangle unsigned char cell array "seen" (0/1) from `seen`.
vtkSmartPointer<vtkPolyData> meshWithSeen(vtkPolyData* mesh, const std::vector<std::uint8_t>& seen);

}  // namespace viren::coverage
