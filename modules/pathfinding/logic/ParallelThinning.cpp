#include "viren/path/ParallelThinning.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstring>
#include <thread>

#include "viren/core/ByteScan.h"
#include "viren/core/Error.h"
#include "viren/core/LargeBuffer.h"
#include "viren/grid/BinaryMorphology.h"
#include "viren/path/ThinningTemplates.h"

namespace viren::path {

// The names are the ones the command line, PATH.json and the skeleton's series description
// use; parseThinningVariant accepts them back (plus the "masonka" spelling).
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
// 0 = (-,-,-) and 7 = (+,+,+) are opposite octants, as are 1/6, 2/5 and 4/3.
constexpr int kOrientationCycle[8] = {0, 7, 1, 6, 2, 5, 4, 3};
/// Orientation values of the passes without a preferred side: symmetric (two-voxel-thick parts
/// are left alone) and intrinsic (the layer with fewer object neighbours goes, ties stay).
constexpr int kSymmetric = -1;
constexpr int kIntrinsic = -2;

// A point the template pass would delete, with the class of the template that matched (for the
// per-class statistics) and, for the VirEn guard, whether its deletion is order independent.
struct Candidate {
  std::int64_t p;
  int cls;
  bool robust = false;  ///< simple even with every other candidate around it deleted
};

// The read-only part of one pass: template matching on the padded byte box. The box itself is
// owned by parallelThinning(); the Thinner only keeps a pointer and never writes through it, which
// is what makes findCandidates safe to run on several threads at once.
class Thinner {
 public:
  Thinner(std::uint8_t* pad, const Dims3& pd, const ParallelThinningOptions& options)
      // Offsets of the 27 neighbourhood bits in the padded box; the face bit (axis, +1) gives the
      // index step along each axis. Templates are grouped by class once so match() can test the
      // classes one sub-iteration asks for without filtering the whole list each time.
      : pad_(pad), pd_(pd), options_(options), off_(neighbourOffsets(pd)) {
    for (int axis = 0; axis < 3; ++axis) axisOff_[axis] = off_[faceBit(axis, 1)];
    for (const ThinningTemplate& t : thinningTemplates())
      byClass_[static_cast<std::size_t>(t.cls)].push_back(&t);
    threads_ = options.threads > 0
                   ? options.threads
                   : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  }

  /// Template match of the point at p with the orientation `orient`, restricted to the classes
  /// in `classMask` (bit c = class c). Returns the class matched, or -1. Sets `blocked` when a
  /// template matched but the point was kept only by the extended check or as a rod tip, i.e.
  /// when another kind of pass could delete it.
  int match(std::int64_t p, int orient, unsigned classMask, bool& blocked) const {
    // The end-point and border tests are cheap: they reject a point before any template is tried.
    const Mask27 m = packNeighbourhood(pad_ + p, off_);
    if (options_.keepEndPoints && isEndPoint(m)) return -1;
    if (!isBorderPoint(m)) return -1;
    // Deletable when any template of the classes asked for matches and passes its extended
    // check (D also the simple-point test). B and C conditions contain A's, so the class counted
    // is the most specific one that passes: C, then B, then A.
    int found = -1;
    bool held = false;
    for (int cls : {2, 1, 0}) {
      if (found >= 0 || !((classMask >> cls) & 1u)) continue;
      for (const ThinningTemplate* t : byClass_[static_cast<std::size_t>(cls)]) {
        if (!t->matches(m)) continue;
        const Extended e = extendedOk(p, *t, orient);
        if (e == kGo) {
          found = cls;
          break;
        }
        held = held || e == kHeld;
      }
    }
    if (found < 0 && ((classMask >> 3) & 1u)) {
      // Class D is the only class that needs the (expensive) simple-point test; it is computed
      // lazily, once, and only when some D template matched the 26-neighbourhood.
      int simple = -1;  // unknown
      for (const ThinningTemplate* t : byClass_[3]) {
        if (!t->matches(m)) continue;
        if (simple < 0) simple = isSimplePoint(m);
        if (!simple) return -1;  // no pass can delete it while the image stays as it is
        const Extended e = extendedOk(p, *t, orient);
        if (e == kGo) {
          found = 3;
          break;
        }
        held = held || e == kHeld;
      }
    }
    if (found < 0) {
      blocked = blocked || held;
      return -1;
    }
    // The rod-tip test looks along all three axes, so it runs last, only for points that would go.
    if (orient < 0 && isRodTip(p)) {  // symmetric and intrinsic passes keep rod tips
      blocked = true;
      return -1;
    }
    return found;
  }

  /// Candidates among `border` (parallel over threads; the image is only read). Returns the
  /// number of points blocked (see match).
  std::int64_t findCandidates(const std::vector<std::int64_t>& border, int orient,
                              unsigned classMask, std::vector<Candidate>& out) const {
    // The border list is split into contiguous slices, one per thread, each with its own output
    // vector, so no locking is needed; the parts are concatenated in thread order, which keeps the
    // candidate order (and hence the guard's deletion order) independent of the thread count.
    // Below 20000 border points the thread start-up costs more than the matching itself.
    out.clear();
    const std::size_t n = border.size();
    const int threads = n < 20000 ? 1 : threads_;
    std::vector<std::vector<Candidate>> parts(static_cast<std::size_t>(threads));
    std::vector<std::int64_t> blockedCount(static_cast<std::size_t>(threads), 0);
    auto work = [&](int t) {
      const std::size_t begin = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
      const std::size_t end =
          n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(threads);
      auto& part = parts[static_cast<std::size_t>(t)];
      std::int64_t blockedHere = 0;
      for (std::size_t i = begin; i < end; ++i) {
        bool blocked = false;
        const int cls = match(border[i], orient, classMask, blocked);
        if (cls >= 0) part.push_back({border[i], cls});
        blockedHere += blocked;
      }
      blockedCount[static_cast<std::size_t>(t)] = blockedHere;
    };
    if (threads == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
      work(0);
      for (auto& th : pool) th.join();
    }
    // Joined above: every worker has finished writing its part before it is read here.
    for (auto& part : parts) out.insert(out.end(), part.begin(), part.end());
    std::int64_t blocked = 0;
    for (std::int64_t b : blockedCount) blocked += b;
    return blocked;
  }

  const std::array<std::int64_t, 27>& offsets() const { return off_; }

 private:
  /// Result of the extended check: deletable in this pass, held (another kind of pass could
  /// delete it), or not deletable while the image stays as it is.
  enum Extended { kGo = 0, kHeld = 1, kNo = 2 };

  /// Where the object is two voxels thick along an open direction d (p - d object, p - 2d
  /// background), only one of the two layers may be deleted; which one is decided by mayGo below.
  Extended extendedOk(std::int64_t p, const ThinningTemplate& t, int orient) const {
    // Which of the two layers of a two-voxel-thick part (p and its partner q behind it) may go:
    // none in a symmetric pass; otherwise (VirEn) the one with fewer object neighbours in N26,
    // then N18, then N6 (properties of the object, not of its orientation); on a tie none in an
    // intrinsic pass, and in an oriented pass the one on the side the orientation prefers along
    // `axis` (the sign of p's open direction on it). Ma-Sonka as published: always the preferred
    // side of its one orientation.
    // Counting neighbours in N26, then N18, then N6 compares the two layers by how much object
    // surrounds them, which is the same whichever way the volume is oriented; only a tie needs an
    // orientation. Results are combined with std::max, so kNo beats kHeld beats kGo.
    auto mayGo = [&](std::int64_t q, int axis, int sign) {
      const bool preferred = orient >= 0 && sign == (((orient >> axis) & 1) ? 1 : -1);
      if (options_.variant != ThinningVariant::Viren) return preferred ? kGo : kNo;
      const Mask27 mp = packNeighbourhood(pad_ + p, off_), mq = packNeighbourhood(pad_ + q, off_);
      int order = 0;  // < 0: p has fewer neighbours (p goes), > 0: q has fewer (p stays)
      for (Mask27 ring : {kN26Mask, kN18Mask, kN6Mask}) {
        const int np = std::popcount(mp & ring), nq = std::popcount(mq & ring);
        if (np != nq) {
          order = np < nq ? -1 : 1;
          break;
        }
      }
      if (order > 0) return kNo;               // q's layer goes in every pass that thins
      if (orient == kSymmetric) return kHeld;  // the intrinsic or an oriented pass decides
      if (order < 0) return kGo;
      if (orient == kIntrinsic) return kHeld;  // a tie: an oriented pass decides
      return preferred ? kGo : kHeld;          // another orientation would take it
    };
    Extended result = kGo;
    auto combine = [&](Extended e) { result = std::max(result, e); };
    // Each open direction of the template is checked: the point behind p along it is its support.
    // If that support is itself the last object voxel before the background, the part is only two
    // voxels thick there and deleting both layers in the same parallel pass would cut it.
    bool faceSupport = false;
    for (const auto& od : t.open) {
      const int axis = od[0];
      if (axis < 0) break;
      const int sign = od[1];
      const std::int64_t step = axisOff_[axis] * sign;  // towards the open side d
      if (!pad_[p - step]) continue;                    // no support behind along this axis
      faceSupport = true;
      if (pad_[p - 2 * step] != 0) continue;  // at least three voxels thick
      combine(mayGo(p - step, axis, sign));
      if (result == kNo) return kNo;
    }
    if (faceSupport || t.cls != TemplateClass::D) return result;
    // D supported only by the edge neighbour -(d1 + d2): a diagonal ribbon, two thick along the
    // diagonal; the tie is broken by the sign on d1's axis.
    const int a1 = t.open[0][0], a2 = t.open[1][0];
    const std::int64_t diag = axisOff_[a1] * t.open[0][1] + axisOff_[a2] * t.open[1][1];
    if (pad_[p - 2 * diag] != 0) return result;
    combine(mayGo(p - diag, a1, t.open[0][1]));
    return result;
  }

  /// Length (1..3, 3 meaning "3 or more") of the run of object voxels through q along `axis`.
  // Used only by isRodTip; it never reads more than two voxels from q, which the two voxels of
  // padding around the box allow for every object voxel.
  int run(std::int64_t q, int axis) const {
    const std::int64_t a = axisOff_[axis];
    int n = 1;
    if (pad_[q + a]) n += pad_[q + 2 * a] ? 2 : 1;
    if (pad_[q - a]) n += pad_[q - 2 * a] ? 2 : 1;
    return std::min(n, 3);
  }

  /// Geometry preservation for rods one or two voxels thick (VirEn's symmetric passes, which leave
  /// two-voxel-thick cross sections alone): p is the tip of such a rod
  /// along some axis when it is open on one side (p + s a background), the rod goes on for two
  /// more voxels on the other side, and at p and those two voxels the object is at most two
  /// voxels thick along both other axes. Tips are kept like end points, so a rod whose cross
  /// section is two voxels wide (an even-diameter tube in its last iterations) does not shrink
  /// from its ends while the symmetric passes leave its cross section alone.
  bool isRodTip(std::int64_t p) const {
    for (int axis = 0; axis < 3; ++axis)
      for (int sign : {1, -1}) {
        const std::int64_t step = axisOff_[axis] * sign;
        if (pad_[p + step] || !pad_[p - step] || !pad_[p - 2 * step]) continue;
        bool thin = true;
        for (int other = 0; other < 3 && thin; ++other) {
          if (other == axis) continue;
          for (std::int64_t q : {p, p - step, p - 2 * step})
            if (run(q, other) > 2) {
              thin = false;
              break;
            }
        }
        if (thin) return true;
      }
    return false;
  }

  // Non-owning: the padded box belongs to parallelThinning() and outlives the Thinner.
  std::uint8_t* pad_;
  Dims3 pd_;
  ParallelThinningOptions options_;
  std::array<std::int64_t, 27> off_;
  std::array<std::int64_t, 3> axisOff_{};
  int threads_ = 1;
  std::array<std::vector<const ThinningTemplate*>, 4> byClass_;
};

}  // namespace

// The vector overload checks the size the pointer overload cannot check, then delegates.
ParallelThinningStats parallelThinning(std::vector<std::uint8_t>& grid, const Dims3& dims,
                                       const ParallelThinningOptions& options,
                                       const Progress::Range& progress) {
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0 ||
      static_cast<std::int64_t>(grid.size()) != dims[0] * dims[1] * dims[2])
    throw Error("parallelThinning: the grid size does not match its dimensions");
  return parallelThinning(grid.data(), dims, options, progress);
}

ParallelThinningStats parallelThinning(std::uint8_t* grid, const Dims3& dims,
                                       const ParallelThinningOptions& options,
                                       const Progress::Range& progress) {
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  if (nx <= 0 || ny <= 0 || nz <= 0) throw Error("parallelThinning: empty grid");
  ParallelThinningStats stats;
  // Bounding box of the object (rows scanned a 64-bit word at a time: most of a CT-sized mask
  // is empty), then a copy of the box padded with one background voxel.

  std::int64_t lo[3] = {nx, ny, nz}, hi[3] = {-1, -1, -1};
  for (std::int64_t k = 0; k < nz; ++k) {
    if ((k & 15) == 0) progress.throwIfCanceled();
    for (std::int64_t j = 0; j < ny; ++j) {
      // Grid index i + nx * (j + ny * k), x fastest. The last non-zero byte of a row is found by a
      // plain backward scan: it stops at the first object voxel from the right, usually soon.
      const std::uint8_t* row = grid + nx * (j + ny * k);
      const std::int64_t first = firstNonZeroByte(row, nx);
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
  // Two background voxels of padding: the extended checks and the rod-tip test look two voxels
  // beyond a border point.
  constexpr std::int64_t kPad = 2;
  const Dims3 pd{hi[0] - lo[0] + 1 + 2 * kPad, hi[1] - lo[1] + 1 + 2 * kPad,
                 hi[2] - lo[2] + 1 + 2 * kPad};
  const std::int64_t boxX = hi[0] - lo[0] + 1;
  // Voxel states in the padded box: bit 0 = object, bit 1 = on the border list.
  // Working on a padded copy of the bounding box rather than on the grid itself means no neighbour
  // access needs a bounds check, and the box is usually far smaller than the CT-sized grid.
  LargeBuffer<std::uint8_t> pad(static_cast<std::size_t>(pd[0] * pd[1] * pd[2]));
  auto padIndex = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return (i - lo[0] + kPad) + pd[0] * ((j - lo[1] + kPad) + pd[1] * (k - lo[2] + kPad));
  };
  // objectList holds padded-box indices of every object voxel; it is only needed to build the first
  // border list and is released right after.
  std::vector<std::int64_t> objectList;
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
      const std::uint8_t* src = grid + lo[0] + nx * (j + ny * k);
      if (firstNonZeroByte(src, boxX) < 0) continue;
      const std::int64_t base = padIndex(lo[0], j, k);
      std::uint8_t* dst = pad.data() + base;
      for (std::int64_t i = 0; i < boxX; ++i) dst[i] = src[i] != 0;
      for (std::int64_t i = 0; i < boxX; ++i)
        if (dst[i]) objectList.push_back(base + i);
    }
  stats.objectVoxels = static_cast<std::int64_t>(objectList.size());

  // face[] holds the index offsets of the six face neighbours, in the bit order of kN6Mask.
  Thinner thinner(pad.data(), pd, options);
  const auto& off = thinner.offsets();
  std::array<std::int64_t, 6> face{};
  for (int f = 0, b = 0; b < 27; ++b)
    if ((kN6Mask >> b) & 1u) face[static_cast<std::size_t>(f++)] = off[static_cast<std::size_t>(b)];

  // Border list: object voxels with a background 6-neighbour (only they can match a template).
  constexpr std::uint8_t kObject = 1, kListed = 2, kCandidate = 4;
  std::vector<std::int64_t> border;
  for (std::int64_t p : objectList)
    for (std::int64_t f : face)
      if (!(pad[static_cast<std::size_t>(p + f)] & kObject)) {
        border.push_back(p);
        pad[static_cast<std::size_t>(p)] |= kListed;
        break;
      }
  objectList = {};
  // expected: the progress bar's estimate of how many voxels thinning removes. A tubular mask loses
  // nearly all of its voxels, so most of the object is a fair guess; the bar switches to busy
  // once the estimate is used up (see runIteration).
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
    // Guard order: first the candidates that stay simple (and not end points) even when every
    // other candidate of their neighbourhood is deleted, whose deletion does not depend on the
    // order; then the others. Within each group index order, forwards or backwards.
    if (guard) {
      // The kCandidate bit marks every candidate of this pass so that `rest` below can be built as
      // the neighbourhood with all other candidates already removed; the bit is cleared again right
      // after so it never leaks into a later pass.
      for (const Candidate& c : candidates) pad[static_cast<std::size_t>(c.p)] |= kCandidate;
      for (Candidate& c : candidates) {
        Mask27 rest = 0;
        const std::uint8_t* q = pad.data() + c.p;
        for (int b = 0; b < 27; ++b)
          rest |= Mask27{(q[off[static_cast<std::size_t>(b)]] & (kObject | kCandidate)) == kObject}
                  << b;
        c.robust =
            isSimplePoint(rest) && !(options.keepEndPoints && objectNeighbourCount(rest) <= 1);
      }
      for (const Candidate& c : candidates)
        pad[static_cast<std::size_t>(c.p)] &= static_cast<std::uint8_t>(~kCandidate);
      std::sort(candidates.begin(), candidates.end(), [&](const Candidate& a, const Candidate& b) {
        if (a.robust != b.robust) return a.robust;
        return reverse ? a.p > b.p : a.p < b.p;
      });
    }
    // Ma-Sonka: the templates alone are trusted to preserve topology, so every candidate is deleted
    // against the image as it was at the start of the pass.
    if (!guard) {
      for (const Candidate& c : candidates) {
        deleted.push_back(c.p);
        ++stats.deletedByClass[static_cast<std::size_t>(c.cls)];
      }
      for (std::int64_t p : deleted) pad[static_cast<std::size_t>(p)] = 0;
    } else {
      // Candidates that are not robust wait for the next iteration (their neighbourhood will have
      // changed) unless no candidate is robust: then they go one by one, so thinning progresses.
      const bool anyRobust = !candidates.empty() && candidates.front().robust;
      for (const Candidate& c : candidates) {
        if (anyRobust && !c.robust) break;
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
    // A neighbour that already has kListed is on the list (pad == kObject | kListed), so the
    // equality test adds each newly exposed voxel once.
    for (std::int64_t p : deleted) {
      for (std::int64_t f : face) {
        std::uint8_t& q = pad[static_cast<std::size_t>(p + f)];
        if (q == kObject) {  // object, not listed yet
          q |= kListed;
          border.push_back(p + f);
        }
      }
    }
    border.erase(
        std::remove_if(border.begin(), border.end(),
                       [&](std::int64_t p) { return pad[static_cast<std::size_t>(p)] == 0; }),
        border.end());
    deletedTotal += static_cast<std::int64_t>(deleted.size());
    return static_cast<std::int64_t>(deleted.size());
  };

  // Class masks for Thinner::match (bit c = class A, B, C, D). VirEn runs the D templates in a
  // sub-iteration of their own, after A, B and C, as the VirEn paper proposes: a D point deleted in
  // parallel with its neighbours cannot be shown to stay simple, which degrades the result of the
  // fully parallel version (the paper's figure 8a against 8b).
  constexpr unsigned kABC = 0b0111, kD = 0b1000, kAll = 0b1111;
  // Ma-Sonka: one fixed orientation, stop at the first iteration without deletions.
  // VirEn: symmetric iterations (parts two voxels thick are left alone, so the result does not
  // depend on the object's orientation) until one deletes nothing; then an intrinsic iteration
  // (of two layers the one with fewer neighbours goes); only when that deletes nothing either an
  // oriented iteration (orientation cycled through the eight octants) settles the ties; stop when
  // a whole cycle of eight oriented iterations deleted nothing.
  // Returns {points deleted, points blocked (another kind of pass could delete them)}.
  auto runIteration = [&](int orient) {
    progress.throwIfCanceled();
    std::int64_t removed = 0, blocked = 0;
    if (viren) {
      // The guard's deletion order alternates between iterations so that neither end of the index
      // range (one corner of the volume) is always served first.
      const bool reverse = (stats.iterations & 1) != 0;
      blocked += thinner.findCandidates(border, orient, kABC, candidates);
      removed += applyDeletions(true, reverse);
      progress.throwIfCanceled();
      blocked += thinner.findCandidates(border, orient, kD, candidates);
      removed += applyDeletions(true, reverse);
    } else {
      thinner.findCandidates(border, orient, kAll, candidates);
      removed += applyDeletions(false, false);
    }
    ++stats.iterations;
    // Deleted voxels over the expected number: honest until the estimate runs out; the last
    // passes (few deletions each, how many is unknown) show a busy bar instead of a frozen one.
    const double done = static_cast<double>(deletedTotal) / expected;
    if (done < 0.99)
      progress.setFraction(done);
    else
      progress.setBusy("Thinning: last passes");
    return std::pair<std::int64_t, std::int64_t>{removed, blocked};
  };
  // maxIterations <= 0 means "until stable"; a positive value is mainly for tests and for
  // inspecting intermediate skeletons.
  auto mayIterate = [&] {
    return options.maxIterations <= 0 || stats.iterations < options.maxIterations;
  };
  // Ma-Sonka as published: one fixed orientation, until an iteration removes nothing.
  if (!viren) {
    while (mayIterate() && runIteration(0).first > 0) {
    }
  } else {
    // A pass that deletes nothing and blocks nothing leaves nothing for any other pass: done.
    int oriented = 0, orientedIdle = 0;
    while (mayIterate()) {
      const auto sym = runIteration(kSymmetric);
      if (sym.first > 0) continue;
      if (sym.second == 0 || !mayIterate()) break;
      const auto intrinsic = runIteration(kIntrinsic);
      if (intrinsic.first > 0) continue;
      if (intrinsic.second == 0 || !mayIterate()) break;
      const auto o = runIteration(kOrientationCycle[oriented++ % 8]);
      if (o.first == 0 && o.second == 0) break;
      orientedIdle = o.first == 0 ? orientedIdle + 1 : 0;
      if (orientedIdle >= 8) break;
    }
  }

  // Copy back (outside the box the grid is background already).
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
      // Thinning only deletes, so a row that had no object voxel before still has none, and it is
      // already all zero in the grid.
      std::uint8_t* dst = grid + lo[0] + nx * (j + ny * k);
      if (firstNonZeroByte(dst, boxX) < 0) continue;  // no object in this row to begin with
      const std::uint8_t* src = pad.data() + padIndex(lo[0], j, k);
      for (std::int64_t i = 0; i < boxX; ++i) dst[i] = src[i] & kObject;
    }
  stats.skeletonVoxels = stats.objectVoxels - deletedTotal;
  progress.setFraction(1.0);
  return stats;
}

// The Volume overload thins a copy, so the caller's mask is kept; the result carries the mask's
// geometry (world LPS placement) and metadata, with a description naming the variant.
Volume parallelThinning(const Volume& mask, const ParallelThinningOptions& options,
                        const Progress::Range& progress, ParallelThinningStats* stats) {
  grid::requireMask(mask, "mask");
  const auto& g = mask.geometry();
  const Dims3 dims{g.dimensions[0], g.dimensions[1], g.dimensions[2]};
  const std::uint8_t* src = mask.dataAs<std::uint8_t>();
  Volume out(g, ScalarType::UInt8);
  std::uint8_t* grid = out.dataAs<std::uint8_t>();
  std::memcpy(grid, src, static_cast<std::size_t>(g.voxelCount()));
  const ParallelThinningStats s = parallelThinning(grid, dims, options, progress);
  if (stats) *stats = s;
  out.metadata() = mask.metadata();
  out.metadata().seriesDescription =
      std::string("skeleton (") + thinningVariantName(options.variant) + " thinning)";
  return out;
}

}  // namespace viren::path
