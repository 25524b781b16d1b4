#include "logic/ParallelThinning.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <thread>

#include "viren/core/Error.h"
#include "viren/core/LargeBuffer.h"
#include "logic/ThinningTemplates.h"

namespace viren::path {

const char* thinningVariantName(ThinningVariant v) {
  return v == ThinningVariant::MaSonka ? "ma-sonka" : "viren";
}

ThinningVariant parseThinningVariant(const std::string& name) {
  if (name == "viren") return ThinningVariant::Viren;
  if (name == "ma-sonka" || name == "masonka") return ThinningVariant::MaSonka;
  throw Error("unknown thinning variant '" + name + "' (use viren or ma-sonka)");
}

namespace {

/// Orientation of the extended checks: for each axis, the sign of the side whose layer may be
/// deleted where the object is two voxels thick. Encoded as 3 bits (bit a set = +).
/// VirEn cycles through the eight octants, each followed by its opposite, so that neither side of
/// any axis is favoured for more than one iteration in a row.
constexpr int kOrientationCycle[8] = {0, 7, 1, 6, 2, 5, 4, 3};

struct Candidate {
  std::int64_t p;
  int cls;
};

class Thinner {
 public:
  Thinner(std::uint8_t* pad, const Dims3& pd, const ParallelThinningOptions& options)
      : pad_(pad), pd_(pd), options_(options), off_(neighbourOffsets(pd)) {
    for (int axis = 0; axis < 3; ++axis) axisOff_[axis] = off_[faceBit(axis, 1)];
    for (const ThinningTemplate& t : thinningTemplates())
      byClass_[static_cast<std::size_t>(t.cls)].push_back(&t);
    threads_ = options.threads > 0 ? options.threads
                                   : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  }

  /// Template match of the point at p with the orientation `orient`, restricted to the classes
  /// in `classMask` (bit c = class c). Returns the class matched, or -1.
  int match(std::int64_t p, int orient, unsigned classMask) const {
    const Mask27 m = packNeighbourhood(pad_ + p, off_);
    if (options_.keepEndPoints && isEndPoint(m)) return -1;
    if (!isBorderPoint(m)) return -1;
    // Deletable when any template of the classes asked for matches and passes its extended
    // check (D also the simple-point test). B and C conditions contain A's, so the class counted
    // is the most specific one that passes: C, then B, then A.
    for (int cls : {2, 1, 0}) {
      if (!((classMask >> cls) & 1u)) continue;
      for (const ThinningTemplate* t : byClass_[static_cast<std::size_t>(cls)])
        if (t->matches(m) && extendedOk(p, *t, orient)) return cls;
    }
    if ((classMask >> 3) & 1u) {
      for (const ThinningTemplate* t : byClass_[3])
        if (t->matches(m) && extendedOk(p, *t, orient)) return isSimplePoint(m) ? 3 : -1;
    }
    return -1;
  }

  /// Candidates among `border` (parallel over threads; the image is only read).
  void findCandidates(const std::vector<std::int64_t>& border, int orient, unsigned classMask,
                      std::vector<Candidate>& out) const {
    out.clear();
    const std::size_t n = border.size();
    const int threads = n < 20000 ? 1 : threads_;
    std::vector<std::vector<Candidate>> parts(static_cast<std::size_t>(threads));
    auto work = [&](int t) {
      const std::size_t begin = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
      const std::size_t end = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(threads);
      auto& part = parts[static_cast<std::size_t>(t)];
      for (std::size_t i = begin; i < end; ++i) {
        const int cls = match(border[i], orient, classMask);
        if (cls >= 0) part.push_back({border[i], cls});
      }
    };
    if (threads == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
      work(0);
      for (auto& th : pool) th.join();
    }
    for (auto& part : parts) out.insert(out.end(), part.begin(), part.end());
  }

  const std::array<std::int64_t, 27>& offsets() const { return off_; }

 private:
  /// Where the object is two voxels thick along an open direction d (p - d object, p - 2d
  /// background), only the side the orientation prefers may be deleted.
  bool extendedOk(std::int64_t p, const ThinningTemplate& t, int orient) const {
    auto preferred = [&](int axis) { return ((orient >> axis) & 1) ? 1 : -1; };
    bool faceSupport = false;
    for (const auto& od : t.open) {
      const int axis = od[0];
      if (axis < 0) break;
      const int sign = od[1];
      const std::int64_t step = axisOff_[axis] * sign;  // towards the open side d
      if (!pad_[p - step]) continue;                    // no support behind along this axis
      faceSupport = true;
      if (pad_[p - 2 * step] != 0) continue;  // at least three voxels thick
      if (sign != preferred(axis)) return false;
    }
    if (faceSupport || t.cls != TemplateClass::D) return true;
    // D supported only by the edge neighbour -(d1 + d2): a diagonal ribbon. Two thick along the
    // diagonal -> only the side whose sign on d1's axis is preferred.
    const int a1 = t.open[0][0], a2 = t.open[1][0];
    const std::int64_t diag = axisOff_[a1] * t.open[0][1] + axisOff_[a2] * t.open[1][1];
    if (pad_[p - 2 * diag] != 0) return true;
    return t.open[0][1] == preferred(a1);
  }

  std::uint8_t* pad_;
  Dims3 pd_;
  ParallelThinningOptions options_;
  std::array<std::int64_t, 27> off_;
  std::array<std::int64_t, 3> axisOff_{};
  int threads_ = 1;
  std::array<std::vector<const ThinningTemplate*>, 4> byClass_;
};

}  // namespace

ParallelThinningStats parallelThinning(std::vector<std::uint8_t>& grid, const Dims3& dims,
                                       const ParallelThinningOptions& options,
                                       const Progress::Range& progress) {
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  if (nx <= 0 || ny <= 0 || nz <= 0 || static_cast<std::int64_t>(grid.size()) != nx * ny * nz)
    throw Error("parallelThinning: the grid size does not match its dimensions");
  ParallelThinningStats stats;
  // Bounding box of the object (rows scanned a 64-bit word at a time: most of a CT-sized mask
  // is empty), then a copy of the box padded with one background voxel.
  auto firstNonZero = [](const std::uint8_t* row, std::int64_t n) -> std::int64_t {
    std::int64_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, row + i, 8);
      if (w) break;
    }
    for (; i < n; ++i)
      if (row[i]) return i;
    return -1;
  };
  std::int64_t lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
  for (std::int64_t k = 0; k < nz; ++k) {
    if ((k & 15) == 0) progress.throwIfCanceled();
    for (std::int64_t j = 0; j < ny; ++j) {
      const std::uint8_t* row = grid.data() + nx * (j + ny * k);
      const std::int64_t first = firstNonZero(row, nx);
      if (first < 0) continue;
      std::int64_t last = nx - 1;
      while (row[last] == 0) --last;
      lo[0] = std::min(lo[0], first), hi[0] = std::max(hi[0], last);
      lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
      lo[2] = std::min(lo[2], k), hi[2] = std::max(hi[2], k);
    }
  }
  if (hi[0] < 0) {  // empty object
    progress.setFraction(1.0);
    return stats;
  }
  const Dims3 pd{hi[0] - lo[0] + 3, hi[1] - lo[1] + 3, hi[2] - lo[2] + 3};
  const std::int64_t boxX = hi[0] - lo[0] + 1;
  // Voxel states in the padded box: bit 0 = object, bit 1 = on the border list.
  LargeBuffer<std::uint8_t> pad(static_cast<std::size_t>(pd[0] * pd[1] * pd[2]));
  auto padIndex = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i - lo[0] + 1) + pd[0] * ((j - lo[1] + 1) + pd[1] * (k - lo[2] + 1));
  };
  std::vector<std::int64_t> objectList;
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
      const std::uint8_t* src = grid.data() + lo[0] + nx * (j + ny * k);
      if (firstNonZero(src, boxX) < 0) continue;
      const std::int64_t base = padIndex(lo[0], j, k);
      std::uint8_t* dst = pad.data() + base;
      for (std::int64_t i = 0; i < boxX; ++i) dst[i] = src[i] != 0;
      for (std::int64_t i = 0; i < boxX; ++i)
        if (dst[i]) objectList.push_back(base + i);
    }
  stats.objectVoxels = static_cast<std::int64_t>(objectList.size());

  Thinner thinner(pad.data(), pd, options);
  const auto& off = thinner.offsets();
  std::array<std::int64_t, 6> face{};
  for (int f = 0, b = 0; b < 27; ++b)
    if ((kN6Mask >> b) & 1u) face[static_cast<std::size_t>(f++)] = off[static_cast<std::size_t>(b)];

  // Border list: object voxels with a background 6-neighbour (only they can match a template).
  constexpr std::uint8_t kObject = 1, kListed = 2;
  std::vector<std::int64_t> border;
  for (std::int64_t p : objectList)
    for (std::int64_t f : face)
      if (!(pad[static_cast<std::size_t>(p + f)] & kObject)) {
        border.push_back(p);
        pad[static_cast<std::size_t>(p)] |= kListed;
        break;
      }
  objectList = {};
  const bool viren = options.variant == ThinningVariant::Viren;
  std::int64_t deletedTotal = 0;
  const double expected = std::max(1.0, 0.97 * static_cast<double>(stats.objectVoxels));
  std::vector<Candidate> candidates;
  std::vector<std::int64_t> deleted;

  // Deletes the candidates. Ma-Sonka: all at once (fully parallel, as published). VirEn: the
  // topology guard re-checks each candidate against the image as it is after the deletions
  // before it in the same pass (still simple, still not an end point), so every single deletion
  // removes a simple point and the topology is preserved; the order alternates per iteration.
  auto applyDeletions = [&](bool guard, bool reverse) {
    deleted.clear();
    // Index order, forwards or backwards: the guard's choices do not depend on list history.
    if (guard) {
      std::sort(candidates.begin(), candidates.end(),
                [](const Candidate& a, const Candidate& b) { return a.p < b.p; });
      if (reverse) std::reverse(candidates.begin(), candidates.end());
    }
    if (!guard) {
      for (const Candidate& c : candidates) {
        deleted.push_back(c.p);
        ++stats.deletedByClass[static_cast<std::size_t>(c.cls)];
      }
      for (std::int64_t p : deleted) pad[static_cast<std::size_t>(p)] = 0;
    } else {
      for (const Candidate& c : candidates) {
        const Mask27 m = packNeighbourhood(pad.data() + c.p, off);
        if ((options.keepEndPoints && isEndPoint(m)) || !isSimplePoint(m)) {
          ++stats.keptByTopologyGuard;
          continue;
        }
        pad[static_cast<std::size_t>(c.p)] = 0;
        deleted.push_back(c.p);
        ++stats.deletedByClass[static_cast<std::size_t>(c.cls)];
      }
    }
    // Update the border list: drop the deleted, add their object 6-neighbours.
    if (deleted.empty()) return std::int64_t{0};
    for (std::int64_t p : deleted) {
      for (std::int64_t f : face) {
        std::uint8_t& q = pad[static_cast<std::size_t>(p + f)];
        if (q == kObject) {  // object, not listed yet
          q |= kListed;
          border.push_back(p + f);
        }
      }
    }
    border.erase(std::remove_if(border.begin(), border.end(),
                                [&](std::int64_t p) { return pad[static_cast<std::size_t>(p)] == 0; }),
                 border.end());
    deletedTotal += static_cast<std::int64_t>(deleted.size());
    return static_cast<std::int64_t>(deleted.size());
  };

  constexpr unsigned kABC = 0b0111, kD = 0b1000, kAll = 0b1111;
  int idleIterations = 0;
  // Ma-Sonka: one orientation, stop at the first iteration without deletions. VirEn: stop when a
  // whole cycle of the eight orientations deleted nothing.
  const int idleLimit = viren ? 8 : 1;
  while (options.maxIterations <= 0 || stats.iterations < options.maxIterations) {
    progress.throwIfCanceled();
    const int orient = viren ? kOrientationCycle[stats.iterations % 8] : 0;
    std::int64_t removed = 0;
    if (viren) {
      const bool reverse = (stats.iterations & 1) != 0;
      thinner.findCandidates(border, orient, kABC, candidates);
      removed += applyDeletions(true, reverse);
      progress.throwIfCanceled();
      thinner.findCandidates(border, orient, kD, candidates);
      removed += applyDeletions(true, reverse);
    } else {
      thinner.findCandidates(border, orient, kAll, candidates);
      removed += applyDeletions(false, false);
    }
    ++stats.iterations;
    progress.setFraction(std::min(0.99, static_cast<double>(deletedTotal) / expected));
    idleIterations = removed == 0 ? idleIterations + 1 : 0;
    if (idleIterations >= idleLimit) break;
  }

  // Copy back (outside the box the grid is background already).
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
      std::uint8_t* dst = grid.data() + lo[0] + nx * (j + ny * k);
      if (firstNonZero(dst, boxX) < 0) continue;  // no object in this row to begin with
      const std::uint8_t* src = pad.data() + padIndex(lo[0], j, k);
      for (std::int64_t i = 0; i < boxX; ++i) dst[i] = src[i] & kObject;
    }
  stats.skeletonVoxels = stats.objectVoxels - deletedTotal;
  progress.setFraction(1.0);
  return stats;
}

Volume parallelThinning(const Volume& mask, const ParallelThinningOptions& options,
                        const Progress::Range& progress, ParallelThinningStats* stats) {
  seg::requireMask(mask, "mask");
  const auto& g = mask.geometry();
  const Dims3 dims{g.dimensions[0], g.dimensions[1], g.dimensions[2]};
  const std::uint8_t* src = mask.dataAs<std::uint8_t>();
  std::vector<std::uint8_t> grid(src, src + g.voxelCount());
  const ParallelThinningStats s = parallelThinning(grid, dims, options, progress);
  if (stats) *stats = s;
  Volume out(g, ScalarType::UInt8);
  std::memcpy(out.dataAs<std::uint8_t>(), grid.data(), grid.size());
  out.metadata() = mask.metadata();
  out.metadata().seriesDescription =
      std::string("skeleton (") + thinningVariantName(options.variant) + " thinning)";
  return out;
}

}  // namespace viren::path
