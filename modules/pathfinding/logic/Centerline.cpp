/// \file Centerline.cpp
/// The whole pipeline behind `viren-cli centerline` and `viren-cli skeleton`: preparation,
/// distance map, parallel thinning, then the stages of CenterlinePath.cpp / DistancePath.cpp.

#include "viren/path/Centerline.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "viren/core/ByteScan.h"
#include "viren/core/Error.h"
#include "viren/core/LargeBuffer.h"
#include "viren/grid/BinaryMorphology.h"
#include "viren/grid/FloodFill.h"

namespace viren::path {

namespace {

// Stage timings (CenterlineResult::seconds) on a monotonic clock.
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Voxel dimensions in the form the grid-level functions (thinning, flood fill) take.
Dims3 dimsOf(const ImageGeometry& g) { return {g.dimensions[0], g.dimensions[1], g.dimensions[2]}; }

/// The prepared mask cropped to the object's bounding box plus `margin` background voxels on
/// every side (the box may reach beyond the grid: outside the grid is background anyway). Every
/// later stage works in world mm, so it runs on the box unchanged; `offset` maps box indices back.
struct Cropped {
  Volume mask;
  std::array<std::int64_t, 3> offset{};  ///< full index = box index + offset
};

/// Margins in voxels per side of each axis.
struct Margins {
  std::array<std::int64_t, 3> lo{0, 0, 0}, hi{0, 0, 0};
};

// Only reads the mask: the const_cast below is there because dispatchScalar takes a void*, and
// the lambda never writes through p. The box origin is the world (LPS mm) position of box index
// 0, so box indices map to the same world points as the full grid's.
Cropped cropToObject(const Volume& mask, const Margins& margin) {
  const ImageGeometry& g = mask.geometry();
  if (!mask.data() || g.voxelCount() <= 0) throw Error("the mask is empty");
  const std::int64_t nx = g.dimensions[0], ny = g.dimensions[1], nz = g.dimensions[2];
  std::int64_t lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
  Cropped out;
  // Any scalar type: nonzero is object (NaN is background). Two passes over the typed voxels:
  // the bounding box, then the box's rows into a 0/1 uint8 grid; no full-size copy.
  dispatchScalar(mask.scalarType(), const_cast<void*>(mask.data()), [&](auto* p) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
    for (std::int64_t k = 0; k < nz; ++k)
      for (std::int64_t j = 0; j < ny; ++j) {
        const auto* row = p + nx * (j + ny * k);
        std::int64_t first = 0;
        if constexpr (std::is_integral_v<T>) {  // skip zero runs eight bytes at a time
          const std::int64_t b = firstNonZeroByte(reinterpret_cast<const std::uint8_t*>(row),
                                                  nx * static_cast<std::int64_t>(sizeof(T)));
          if (b < 0) continue;
          first = b / static_cast<std::int64_t>(sizeof(T));
        }
        while (first < nx && !isObjectValue(row[first])) ++first;
        if (first == nx) continue;
        std::int64_t last = nx - 1;
        while (!isObjectValue(row[last])) --last;
        lo[0] = std::min(lo[0], first), hi[0] = std::max(hi[0], last);
        lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
        lo[2] = std::min(lo[2], k), hi[2] = std::max(hi[2], k);
      }
    if (hi[0] < 0) throw Error("the mask has no object voxels (every voxel is zero)");
    ImageGeometry box = g;
    for (std::size_t a = 0; a < 3; ++a) {
      out.offset[a] = lo[a] - margin.lo[a];
      box.dimensions[a] = hi[a] - lo[a] + 1 + margin.lo[a] + margin.hi[a];
    }
    box.origin =
        g.indexToWorld({double(out.offset[0]), double(out.offset[1]), double(out.offset[2])});
    out.mask = Volume(box, ScalarType::UInt8);
    out.mask.metadata() = mask.metadata();
    std::uint8_t* dst = out.mask.dataAs<std::uint8_t>();
    const std::int64_t bx = box.dimensions[0], by = box.dimensions[1];
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
        const auto* src = p + nx * (j + ny * k);
        std::uint8_t* row =
            dst + (lo[0] - out.offset[0]) + bx * ((j - out.offset[1]) + by * (k - out.offset[2]));
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i) row[i - lo[0]] = isObjectValue(src[i]);
      }
  });
  return out;
}

/// grid::fillHoles done in the box's own buffer (no second and third grid): background 6-connected
/// to the box's faces is outside; the rest of the background (cavities) becomes object.
void fillCavitiesInPlace(Volume& box, const Progress::Range& progress) {
  const auto& d = box.geometry().dimensions;
  const std::int64_t nx = d[0], ny = d[1], nz = d[2], n = nx * ny * nz;
  std::uint8_t* v = box.dataAs<std::uint8_t>();
  std::int64_t background = 0;
  // Labels: 0 object, 2 background not yet reached, 1 background reached from the faces (outside).
  // `background` is passed to the flood fill only as the expected count for its progress.
  for (std::int64_t i = 0; i < n; ++i) {  // object -> 0, background -> 2
    v[i] = v[i] ? 0 : 2;
    background += v[i] != 0;
  }
  std::vector<std::int64_t> seeds;
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j) {
      // Seeds: every background voxel on the box's six faces. Inside rows only the first and the
      // last voxel lie on a face, hence the jump of nx - 1. The box has a background margin around
      // the object (cropMargin), so the outside is one connected region touching the faces.
      const bool faceRow = k == 0 || k == nz - 1 || j == 0 || j == ny - 1;
      for (std::int64_t i = 0; i < nx; i += (faceRow || i == nx - 1) ? 1 : nx - 1) {
        const std::int64_t idx = i + nx * (j + ny * k);
        if (v[idx] == 2) seeds.push_back(idx);
      }
    }
  // 6-connected background, the complement of the 26-connected object the thinning assumes: a
  // cavity sealed only diagonally is still a cavity.
  grid::floodFill(v, {nx, ny, nz}, seeds, 2, 1, 6, progress.sub(0.0, 0.9), background);
  for (std::int64_t i = 0; i < n; ++i) v[i] = v[i] != 1;  // outside (1) -> 0, the rest -> 1
  progress.setFraction(1.0);
}

/// Cavity filling and handle closing on the (already 0/1) box.
// Cavities must go before thinning: an enclosed bubble of background makes the thinning keep a
// closed surface around it instead of a curve (topology is preserved, cavities included).
Volume fillAndClose(Volume box, const MaskPreparation& p, const Progress::Range& progress) {
  if (p.fillCavities) fillCavitiesInPlace(box, progress.sub(0.0, 0.3));
  if (p.closeHandlesMm > 0) {
    box = grid::close(box, p.closeHandlesMm, progress.sub(0.3, 0.8));
    // Closing can seal a hole of the wall into a new cavity: fill again.
    if (p.fillCavities) fillCavitiesInPlace(box, progress.sub(0.8, 1.0));
  }
  progress.setFraction(1.0);
  return box;
}

/// Index range of the original grid in box indices.
struct GridRange {
  std::array<std::int64_t, 3> lo{}, hi{};
  bool contains(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i >= lo[0] && j >= lo[1] && k >= lo[2] && i <= hi[0] && j <= hi[1] && k <= hi[2];
  }
};
// The box may extend past the grid by the margins, so lo can be negative and hi beyond the box.
GridRange gridRange(const std::array<std::int64_t, 3>& offset, const ImageGeometry& full) {
  GridRange r;
  for (std::size_t a = 0; a < 3; ++a) {
    r.lo[a] = -offset[a];
    r.hi[a] = full.dimensions[a] - 1 - offset[a];
  }
  return r;
}

/// Moves a graph built on the box back onto the full grid (voxels outside it are dropped).
void moveGraphToGrid(SkeletonGraph& graph, const std::array<std::int64_t, 3>& offset,
                     const ImageGeometry& full) {
  const auto& bd = graph.geometry.dimensions;
  const auto& fd = full.dimensions;
  auto move = [&](std::vector<std::int64_t>& voxels) {
    std::vector<std::int64_t> out;
    out.reserve(voxels.size());
    for (std::int64_t v : voxels) {
      // Only voxel lists are re-indexed; positions and radii are already world mm and the same on
      // either grid.
      const std::int64_t i = v % bd[0] + offset[0], j = (v / bd[0]) % bd[1] + offset[1],
                         k = v / (bd[0] * bd[1]) + offset[2];
      if (i < 0 || j < 0 || k < 0 || i >= fd[0] || j >= fd[1] || k >= fd[2]) continue;
      out.push_back(i + fd[0] * (j + fd[1] * k));
    }
    voxels = std::move(out);
  };
  for (auto& n : graph.nodes) move(n.voxels);
  for (auto& b : graph.branches) move(b.voxels);
  graph.geometry = full;
}

/// The on-demand lumen radius of the box with the walls limited to the original grid.
// Walls are limited to the original grid so that the background of the margin beyond a cut face
// does not count as a wall: where the organ leaves the scan its radius is not known to be small.
LumenRadius radiusField(const std::uint8_t* m, const ImageGeometry& box, const GridRange& grid) {
  return LumenRadius::onDemand(m, box, grid.lo, grid.hi);
}

/// The prune options with the cut faces of the original grid marked (box voxels on a face of
/// the grid; the prepared mask only touches them where the organ does).
PruneOptions withCutFaces(PruneOptions prune, const ImageGeometry& box, const GridRange& grid) {
  const auto bd = box.dimensions;
  // Captured by value: the PruneOptions outlive this call (they are copied into boxOptions and
  // used while pruning), so the lambda must not refer to this function's parameters.
  prune.onCutFace = [bd, grid](std::int64_t v) {
    const std::int64_t idx[3] = {v % bd[0], (v / bd[0]) % bd[1], v / (bd[0] * bd[1])};
    for (std::size_t a = 0; a < 3; ++a)
      if (idx[a] == grid.lo[a] || idx[a] == grid.hi[a]) return true;
    return false;
  };
  return prune;
}

/// Longest extrusion through a cut face, voxels.
constexpr std::int64_t kMaxReach = 64;

/// Where the organ leaves the scanned volume (it touches a face of the grid), a flat cut face
/// would make the thinning fork towards the face's rim. The pipeline extrudes the object through
/// such faces before thinning (a tube goes on straight beyond the grid), so the skeleton reaches
/// the face on the axis, and cuts the skeleton back at the face afterwards. The reach of the
/// extrusion per face, in voxels: the radius of the object's cross-section on that face (half its
/// largest extent in mm) over the smallest spacing, plus two, at most kMaxReach; 0 where the
/// object does not touch the face.
Margins cutFaceReach(const Volume& mask) {
  const ImageGeometry& g = mask.geometry();
  const auto& d = g.dimensions;
  const double minSpacing = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  Margins reach;
  dispatchScalar(mask.scalarType(), const_cast<void*>(mask.data()), [&](auto* p) {
    // For each of the six faces (axis a, side): the extent of the object's footprint on that face
    // along the two other axes u and w.
    for (int a = 0; a < 3; ++a) {
      const int u = (a + 1) % 3, w = (a + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        const std::int64_t f = side == 0 ? 0 : d[static_cast<std::size_t>(a)] - 1;
        std::int64_t lo[2] = {d[static_cast<std::size_t>(u)], d[static_cast<std::size_t>(w)]};
        std::int64_t hi[2] = {-1, -1};
        std::int64_t idx[3];
        idx[a] = f;
        for (idx[w] = 0; idx[w] < d[static_cast<std::size_t>(w)]; ++idx[w])
          for (idx[u] = 0; idx[u] < d[static_cast<std::size_t>(u)]; ++idx[u])
            if (isObjectValue(p[idx[0] + d[0] * (idx[1] + d[1] * idx[2])])) {
              lo[0] = std::min(lo[0], idx[u]), hi[0] = std::max(hi[0], idx[u]);
              lo[1] = std::min(lo[1], idx[w]), hi[1] = std::max(hi[1], idx[w]);
            }
        if (hi[0] < 0) continue;  // the object does not touch this face
        const double radiusMm = 0.5 * std::max(static_cast<double>(hi[0] - lo[0] + 1) *
                                                   g.spacing[static_cast<std::size_t>(u)],
                                               static_cast<double>(hi[1] - lo[1] + 1) *
                                                   g.spacing[static_cast<std::size_t>(w)]);
        // The thinning peels one voxel per pass in index space, so a flat end retreats as many
        // voxels as the cross-section has in its finest direction; capped so that an organ
        // cut over a wide area (the lungs at the field of view's edge) cannot blow up the box.
        const std::int64_t r = std::min<std::int64_t>(
            kMaxReach, static_cast<std::int64_t>(std::ceil(radiusMm / minSpacing)) + 2);
        (side == 0 ? reach.lo : reach.hi)[static_cast<std::size_t>(a)] = r;
      }
    }
  });
  return reach;
}

/// Extrudes the object through the original grid's faces by `reach` voxels (see cutFaceReach),
/// axis by axis, so edges and corners extend too.
void extrudeCutFaces(std::uint8_t* m, const Dims3& d, const GridRange& grid, const Margins& reach) {
  const std::int64_t stride[3] = {1, d[0], d[0] * d[1]};
  // Each axis extrudes what the previous ones already extruded, which is what fills the edges and
  // corners of the box beyond two faces at once.
  for (int a = 2; a >= 0; --a) {
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    for (int side : {-1, 1}) {
      const std::int64_t length = (side < 0 ? reach.lo : reach.hi)[static_cast<std::size_t>(a)];
      if (length <= 0) continue;
      const std::int64_t f =
          side < 0 ? grid.lo[static_cast<std::size_t>(a)] : grid.hi[static_cast<std::size_t>(a)];
      // A grid face outside the box means the object does not reach it: nothing to extrude there.
      if (f < 0 || f >= d[static_cast<std::size_t>(a)]) continue;
      // The face's object region with its holes filled (background not 4-connected to the
      // face's border), so the extruded prism has no tunnels a noisy mask's holes would make.
      const std::int64_t nu = d[static_cast<std::size_t>(u)], nw = d[static_cast<std::size_t>(w)];
      std::vector<std::uint8_t> face(static_cast<std::size_t>(nu * nw));  // 0 bg, 1 obj, 2 outside
      std::vector<std::int64_t> stack;
      for (std::int64_t y = 0; y < nw; ++y)
        for (std::int64_t x = 0; x < nu; ++x) {
          face[static_cast<std::size_t>(x + nu * y)] =
              m[x * stride[u] + y * stride[w] + f * stride[a]] != 0;
          if ((x == 0 || y == 0 || x == nu - 1 || y == nw - 1) &&
              !face[static_cast<std::size_t>(x + nu * y)]) {
            face[static_cast<std::size_t>(x + nu * y)] = 2;
            stack.push_back(x + nu * y);
          }
        }
      // 4-connected flood from the face's border marks the outside (2); what remains 0 is a hole.
      while (!stack.empty()) {
        const std::int64_t q = stack.back();
        stack.pop_back();
        const std::int64_t x = q % nu, y = q / nu;
        const std::int64_t next[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
        for (const auto& n : next) {
          if (n[0] < 0 || n[1] < 0 || n[0] >= nu || n[1] >= nw) continue;
          std::uint8_t& v = face[static_cast<std::size_t>(n[0] + nu * n[1])];
          if (v == 0) {
            v = 2;
            stack.push_back(n[0] + nu * n[1]);
          }
        }
      }
      for (std::int64_t y = 0; y < nw; ++y)
        for (std::int64_t x = 0; x < nu; ++x) {
          const std::int64_t base = x * stride[u] + y * stride[w];
          // Object and filled holes are copied straight out of the face, `length` voxels beyond it.
          if (face[static_cast<std::size_t>(x + nu * y)] == 2) continue;
          for (std::int64_t t = 1; t <= length; ++t) {
            const std::int64_t c = f + side * t;
            if (c < 0 || c >= d[static_cast<std::size_t>(a)]) break;
            m[base + c * stride[a]] = 1;
          }
        }
    }
  }
}

/// Clears every voxel outside the original grid (the extrusion, and anything closing grew there).
/// Returns the nonzero voxels left.
// Used twice: on the prepared mask (the lumen must not extend beyond the scan) and on the
// skeleton after thinning (which cuts it back at the cut faces); the count is the skeleton's size.
std::int64_t clearOutsideGrid(std::uint8_t* m, const Dims3& d, const GridRange& grid) {
  std::int64_t left = 0;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j) {
      std::uint8_t* row = m + d[0] * (j + d[1] * k);
      const bool rowInside =
          j >= grid.lo[1] && j <= grid.hi[1] && k >= grid.lo[2] && k <= grid.hi[2];
      for (std::int64_t i = 0; i < d[0]; ++i) {
        if (rowInside && i >= grid.lo[0] && i <= grid.hi[0])
          left += row[i] != 0;
        else
          row[i] = 0;
      }
    }
  return left;
}

/// Margin of the box: one background voxel, plus the reach of the handle-closing dilation.
Margins cropMargin(const ImageGeometry& g, const MaskPreparation& p, const Margins& reach = {}) {
  const double minSpacing = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  // The closing dilates by closeHandlesMm; in voxels that is largest along the finest spacing,
  // plus one for rounding. Without this margin the dilation would be clipped at the box.
  const std::int64_t closing =
      p.closeHandlesMm > 0 ? static_cast<std::int64_t>(std::ceil(p.closeHandlesMm / minSpacing)) + 1
                           : 0;
  Margins m;
  for (std::size_t a = 0; a < 3; ++a) {
    m.lo[a] = 1 + std::max(closing, reach.lo[a]);
    m.hi[a] = 1 + std::max(closing, reach.hi[a]);
  }
  return m;
}

/// The mask as every stage after the preparation sees it, on the object's box.
struct Box {
  Volume mask;  ///< 0/1, cavities filled, handles closed; 0 outside the original grid
  /// The same extruded through the cut faces (the thinning's input; empty when not asked for).
  LargeBuffer<std::uint8_t> extruded;
  std::array<std::int64_t, 3> offset{};  ///< full-grid index = box index + offset
  GridRange grid;                        ///< the original grid in box indices
};

/// Crop, extrude through the cut faces (so that holes of a noisy mask on a cut face are cavities,
/// filled like anywhere else, and the thinning sees the organ go on), fill and close; keep the
/// extruded copy for the thinning when asked, then clear everything outside the grid. `extrude`
/// is on whenever the thinning method runs (and for prepareLumen, which gives its lumen).
// Order matters: extruding before filling turns a hole of the mask on a cut face into an
// enclosed cavity (filled) instead of a tunnel open to the outside (kept).
Box prepareBox(const Volume& mask, const MaskPreparation& p, bool forThinning,
               const Progress::Range& progress, bool extrude) {
  const Margins reach = extrude ? cutFaceReach(mask) : Margins{};
  Cropped crop = cropToObject(mask, cropMargin(mask.geometry(), p, reach));
  Box box;
  box.offset = crop.offset;
  box.grid = gridRange(crop.offset, mask.geometry());
  extrudeCutFaces(crop.mask.dataAs<std::uint8_t>(), dimsOf(crop.mask.geometry()), box.grid, reach);
  box.mask = fillAndClose(std::move(crop.mask), p, progress);
  std::uint8_t* m = box.mask.dataAs<std::uint8_t>();
  const Dims3 d = dimsOf(box.mask.geometry());
  if (forThinning) {
    box.extruded =
        LargeBuffer<std::uint8_t>(static_cast<std::size_t>(box.mask.geometry().voxelCount()));
    // The thinning works on this copy; box.mask itself becomes the lumen after the clearing below.
    std::memcpy(box.extruded.data(), m, box.extruded.size());
  }
  clearOutsideGrid(m, d, box.grid);
  return box;
}

/// Thins the box's extruded copy in place and cuts the skeleton back at the grid's faces.
ParallelThinningStats thinBox(Box& box, const ParallelThinningOptions& o,
                              const Progress::Range& progress) {
  const Dims3 d = dimsOf(box.mask.geometry());
  ParallelThinningStats s = parallelThinning(box.extruded.data(), d, o, progress);
  // The count reported is the skeleton inside the grid, not including the extruded part.
  s.skeletonVoxels = clearOutsideGrid(box.extruded.data(), d, box.grid);
  return s;
}

}  // namespace

// Full-size variant (no cropping, no extrusion): the mask as the tools and tests look at it.
Volume prepareCenterlineMask(const Volume& mask, const MaskPreparation& preparation,
                             const Progress::Range& progress) {
  const ImageGeometry& g = mask.geometry();
  if (!mask.data() || g.voxelCount() <= 0) throw Error("the mask is empty");
  Volume bin(g, ScalarType::UInt8);
  bin.metadata() = mask.metadata();
  std::uint8_t* o = bin.dataAs<std::uint8_t>();
  const std::int64_t n = g.voxelCount();
  std::int64_t objectVoxels = 0;
  dispatchScalar(mask.scalarType(), const_cast<void*>(mask.data()), [&](auto* p) {
    for (std::int64_t v = 0; v < n; ++v) {
      o[v] = isObjectValue(p[v]);
      objectVoxels += o[v];
    }
  });
  if (objectVoxels == 0) throw Error("the mask has no object voxels (every voxel is zero)");
  progress.throwIfCanceled();
  return fillAndClose(std::move(bin), preparation, progress);
}

CenterlineResult computeCenterline(const Volume& mask, const Vec3& startMm, const Vec3& endMm,
                                   const CenterlineOptions& options,
                                   const Progress::Range& progress) {
  if (!(options.stepMm > 0)) throw Error("the path step must be positive");
  const bool distance = options.method == CenterlineMethod::Distance;
  // Progress shares per stage (distance: no thinning, the Dijkstra takes most of the time).
  // These are cumulative end points of the stages on the progress bar, not their widths.
  const double pPrepare = 0.05, pMap = distance ? 0.2 : 0.12, pThin = distance ? 0.2 : 0.8;

  // Cropping scans the whole grid without a fraction: busy until the filling reports one.
  progress.setBusy("Preparing the mask");
  auto t0 = Clock::now();
  // Crop first (cheap, and every later stage then costs the object's box, not the CT's grid).
  Box box =
      prepareBox(mask, options.preparation, !distance, progress.sub(0.0, pPrepare), !distance);
  const ImageGeometry& g = box.mask.geometry();
  const std::uint8_t* m = box.mask.dataAs<std::uint8_t>();
  // Points outside the object are the user's most likely mistake: say so before the slow work.
  snapToObject(m, g, startMm, "start point");
  snapToObject(m, g, endMm, "end point");
  CenterlineResult result;
  result.preparation = options.preparation;
  result.method = options.method;
  result.variant = options.thinning.variant;
  result.seconds.push_back({"prepare", secondsSince(t0)});
  progress.throwIfCanceled();

  progress.setMessage("Distance map");
  t0 = Clock::now();
  // The distance method needs the radius at every object voxel (dense exact EDT); the thinning
  // method only along the skeleton and the path (exact, on demand).
  const std::vector<float> dense =
      distance ? lumenRadiusMm(m, g, box.grid.lo, box.grid.hi, progress.sub(pPrepare, pMap))
               : std::vector<float>{};
  // The dense LumenRadius only points into `dense`, and the on-demand one into the box's mask;
  // both live until the end of this function.
  const LumenRadius radius = distance ? LumenRadius(dense.data()) : radiusField(m, g, box.grid);
  result.seconds.push_back({"distance_map", secondsSince(t0)});
  progress.throwIfCanceled();

  if (distance) {
    progress.setMessage("Minimum-cost path");
    t0 = Clock::now();
    result.path =
        distanceTransformPath(m, dense.data(), g, startMm, endMm, options.distance, options.stepMm,
                              options.smoothingWindow, progress.sub(pMap, 1.0));
    result.seconds.push_back({"path", secondsSince(t0)});
    // The contract's "seconds" always names the thinning: this method spends no time on it.
    result.seconds.insert(result.seconds.begin() + 2, {"thinning", 0.0});
    result.lumen = std::make_shared<const Volume>(std::move(box.mask));
    progress.setFraction(1.0);
    return result;
  }

  progress.setMessage("Thinning");
  t0 = Clock::now();
  result.thinningStats = thinBox(box, options.thinning, progress.sub(pMap, pThin));
  result.seconds.push_back({"thinning", secondsSince(t0)});
  progress.throwIfCanceled();

  progress.setMessage("Skeleton graph and path");
  // The skeleton and the mask are both in box indices here; the graph is moved back onto the full
  // grid afterwards so that its voxel indices match the caller's mask.
  CenterlineOptions boxOptions = options;
  boxOptions.prune = withCutFaces(options.prune, g, box.grid);
  CenterlineResult rest = centerlineFromSkeleton(m, radius, box.extruded.data(), g, startMm, endMm,
                                                 boxOptions, progress.sub(pThin, 1.0));
  result.path = std::move(rest.path);
  result.skeleton = std::move(rest.skeleton);
  moveGraphToGrid(result.skeleton, box.offset, mask.geometry());
  result.seconds.insert(result.seconds.end(), rest.seconds.begin(), rest.seconds.end());
  result.lumen = std::make_shared<const Volume>(std::move(box.mask));
  progress.setFraction(1.0);
  return result;
}

Volume prepareLumen(const Volume& mask, const MaskPreparation& preparation,
                    const Progress::Range& progress) {
  progress.setBusy("Preparing the lumen");
  // As computeCenterline's thinning method prepares it (extruded through the cut faces while
  // filling), so that a lumen prepared again for a path read from a file is the path's.
  return prepareBox(mask, preparation, false, progress, true).mask;
}

// No start point here, so the graph is rooted at its widest end (the trachea of an airway tree,
// the rectum of a colon) rather than at a user's seed.
SkeletonGraph computeSkeleton(const Volume& mask, const CenterlineOptions& options,
                              const Progress::Range& progress, ParallelThinningStats* stats) {
  progress.setBusy("Preparing the mask");
  Box box = prepareBox(mask, options.preparation, true, progress.sub(0.0, 0.05), true);
  const ImageGeometry& g = box.mask.geometry();
  progress.setMessage("Distance map");
  const LumenRadius radius = radiusField(box.mask.dataAs<std::uint8_t>(), g, box.grid);
  progress.setMessage("Thinning");
  const ParallelThinningStats s = thinBox(box, options.thinning, progress.sub(0.15, 0.95));
  if (stats) *stats = s;
  progress.throwIfCanceled();
  progress.setBusy("Skeleton graph");
  SkeletonGraph graph = buildSkeletonGraph(box.extruded.data(), g, radius);
  // Loops first: the branches a cut leaves terminal are then pruned like any other spur.
  if (options.breakLoops) breakLoops(graph);
  if (options.pruneEnabled) pruneSkeleton(graph, withCutFaces(options.prune, g, box.grid));
  orientFromRoot(graph, widestEndPosition(graph));
  moveGraphToGrid(graph, box.offset, mask.geometry());
  progress.setFraction(1.0);
  return graph;
}

}  // namespace viren::path
