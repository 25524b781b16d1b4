#include "viren/seg/RegionGrower.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>

#include "viren/core/Error.h"
#include "viren/seg/Morphology.h"

namespace viren::seg {

namespace {

// Formatting for error messages: six significant digits is enough to recognise a threshold or a
// coordinate the user typed, without the noise of a full double.
std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string vec(const Vec3& v) {
  return "(" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + ")";
}

std::string idx(const Index3& v) {
  return "(" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " + std::to_string(v[2]) +
         ")";
}

// A seed resolved to its voxel, with everything an error message about it needs; `value` is in
// image units (HU for CT).
struct SeedVoxel {
  int number;  // 1-based, for messages
  Vec3 world;  // as given
  Index3 ijk;
  std::int64_t linear;
  double value;
  std::string describe() const {
    return "seed " + std::to_string(number) + " at " + vec(world) + " mm (voxel " + idx(ijk) +
           ", value " + num(value) + ")";
  }
};

std::vector<SeedVoxel> locateSeeds(const Volume& image, const std::vector<Vec3>& seedsWorld) {
  if (!image.data() || image.geometry().voxelCount() <= 0)
    throw Error("region growing: the image is empty");
  if (seedsWorld.empty()) throw Error("region growing needs at least one seed");
  const ImageGeometry& g = image.geometry();
  std::vector<SeedVoxel> out;
  for (std::size_t n = 0; n < seedsWorld.size(); ++n) {
    const Vec3& w = seedsWorld[n];
    for (double c : w)
      if (!std::isfinite(c))
        throw Error("seed " + std::to_string(n + 1) + " is not a finite point");
    const Vec3 ci = g.worldToIndex(w);
    bool representable = true;
    // A far-away point (typed wrongly, or a huge coordinate) would overflow the conversion to an
    // integer index; such a seed is simply reported as outside.
    for (double c : ci) representable = representable && std::abs(c) < 1e15;
    const Index3 ijk = representable ? g.worldToNearestIndex(w) : Index3{-1, -1, -1};
    if (!g.contains(ijk))
      throw Error("seed " + std::to_string(n + 1) + " at " + vec(w) +
                  " mm lies outside the volume: its nearest voxel " + idx(ijk) +
                  " is outside the " + std::to_string(g.dimensions[0]) + " x " +
                  std::to_string(g.dimensions[1]) + " x " + std::to_string(g.dimensions[2]) +
                  " grid");
    SeedVoxel s;
    s.number = static_cast<int>(n + 1);
    s.world = w;
    s.ijk = ijk;
    s.linear = ijk[0] + g.dimensions[0] * (ijk[1] + g.dimensions[1] * ijk[2]);
    s.value = image.valueAt(ijk[0], ijk[1], ijk[2]);
    // A NaN seed would fail every threshold comparison and grow nothing; refusing it gives the user
    // a reason instead of an empty mask.
    if (!std::isfinite(s.value))
      throw Error(s.describe() +
                  " lies on a voxel that is not a finite number: region growing "
                  "starts from finite voxels only (NaN and infinite voxels never join a region)");
    out.push_back(s);
  }
  return out;
}

// A run of voxel indices along x.
struct Interval {
  std::int64_t lo, hi;  // inclusive
};

constexpr double kEps = 1e-7;  // index units: voxel centres exactly on a limit count as inside

/// Which voxels of each x row may join: the intersection of the grid, the box and (with a leak
/// guard) the union of the seed spheres, as sorted disjoint index intervals.
class RowLimiter {
 public:
  RowLimiter(const ImageGeometry& g, const std::vector<SeedVoxel>& seeds, double maxDistanceMm,
             const std::optional<GrowBox>& box)
      : g_(g), box_(box), r2_(maxDistanceMm * maxDistanceMm), useDistance_(maxDistanceMm > 0) {
    // m_[c] is the world (LPS mm) displacement of one step along grid axis c: direction column c
    // scaled by spacing c. With it a row's world positions are base + i * m_[0], linear in i, which
    // is what lets each limit be solved for an interval of i instead of testing every voxel.
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) m_[c][r] = g.direction[r * 3 + c] * g.spacing[c];
    if (box_) {
      for (int a = 0; a < 3; ++a) {
        lo_[a] = std::min(box_->lower[a], box_->upper[a]);
        hi_[a] = std::max(box_->lower[a], box_->upper[a]);
      }
    }
    for (const auto& s : seeds)
      centres_.push_back(g.indexToWorld({double(s.ijk[0]), double(s.ijk[1]), double(s.ijk[2])}));
  }

  /// Allowed intervals of row (j, k) into `out` (cleared first).
  void rowIntervals(std::int64_t j, std::int64_t k, std::vector<Interval>& out) const {
    out.clear();
    double lo = 0, hi = static_cast<double>(g_.dimensions[0] - 1);
    Vec3 base;  // world position of voxel (0, j, k)
    for (int r = 0; r < 3; ++r) base[r] = g_.origin[r] + m_[1][r] * j + m_[2][r] * k;
    if (box_) {
      // Index box: rows outside [lo, hi] in j or k are skipped entirely; along x it clips the
      // range.
      if (box_->units == GrowBox::Units::Index) {
        if (j < lo_[1] - kEps || j > hi_[1] + kEps || k < lo_[2] - kEps || k > hi_[2] + kEps)
          return;
        lo = std::max(lo, lo_[0]);
        hi = std::min(hi, hi_[0]);
      } else {
        // World box on a possibly oblique grid: each world coordinate r is linear in i, so the slab
        // lo_[r] <= base[r] + i * slope <= hi_[r] is an interval of i. A row parallel to the slab
        // (slope 0) is either wholly inside or wholly outside it.
        for (int r = 0; r < 3; ++r) {
          const double slope = m_[0][r];
          if (std::abs(slope) < 1e-12) {
            const double tol = 1e-9 * (1 + std::abs(base[r]));
            if (base[r] < lo_[r] - tol || base[r] > hi_[r] + tol) return;
            continue;
          }
          double t1 = (lo_[r] - base[r]) / slope, t2 = (hi_[r] - base[r]) / slope;
          if (t1 > t2) std::swap(t1, t2);
          lo = std::max(lo, t1);
          hi = std::min(hi, t2);
        }
      }
    }
    const std::int64_t ilo = static_cast<std::int64_t>(std::ceil(lo - kEps));
    const std::int64_t ihi = static_cast<std::int64_t>(std::floor(hi + kEps));
    if (ilo > ihi) return;
    if (!useDistance_) {
      out.push_back({ilo, ihi});
      return;
    }
    // |base - c + m0 * i|^2 <= R^2: a quadratic in i per seed.
    // a = |m0|^2, b = m0 . p, c = |p|^2 - R^2: the roots (-b +- sqrt(b^2 - a c)) / a bound the
    // voxels of the row inside that seed's sphere. R^2 is enlarged by a relative 1e-9 so a centre
    // exactly at the distance limit is not lost to rounding.
    const double a = m_[0][0] * m_[0][0] + m_[0][1] * m_[0][1] + m_[0][2] * m_[0][2];
    for (const Vec3& c : centres_) {
      const Vec3 p{base[0] - c[0], base[1] - c[1], base[2] - c[2]};
      const double b = m_[0][0] * p[0] + m_[0][1] * p[1] + m_[0][2] * p[2];
      const double cc = p[0] * p[0] + p[1] * p[1] + p[2] * p[2] - r2_ * (1 + 1e-9);
      const double disc = b * b - a * cc;
      if (disc < 0) continue;
      const double sq = std::sqrt(disc);
      const std::int64_t s0 =
          std::max(ilo, static_cast<std::int64_t>(std::ceil((-b - sq) / a - kEps)));
      const std::int64_t s1 =
          std::min(ihi, static_cast<std::int64_t>(std::floor((-b + sq) / a + kEps)));
      if (s0 <= s1) out.push_back({s0, s1});
    }
    // Several seeds give overlapping intervals: merge them (touching ones too) so that no voxel is
    // marked twice and the intervals stay disjoint, as markCandidates and the count rely on.
    if (out.size() > 1) {
      std::sort(out.begin(), out.end(),
                [](const Interval& x, const Interval& y) { return x.lo < y.lo; });
      std::size_t w = 0;
      for (std::size_t r = 1; r < out.size(); ++r) {
        if (out[r].lo <= out[w].hi + 1) {
          out[w].hi = std::max(out[w].hi, out[r].hi);
        } else {
          out[++w] = out[r];
        }
      }
      out.resize(w + 1);
    }
  }

  // Used to check seeds against the box before growing, with the same rounding as the growing
  // itself, so that a seed accepted here is never dropped by the marking pass.
  bool containsSeed(const SeedVoxel& s) const {
    std::vector<Interval> iv;
    rowIntervals(s.ijk[1], s.ijk[2], iv);
    for (const auto& x : iv)
      if (s.ijk[0] >= x.lo && s.ijk[0] <= x.hi) return true;
    return false;
  }

 private:
  // Non-owning: the limiter lives only inside one grow call, while the image's geometry is alive.
  const ImageGeometry& g_;
  std::optional<GrowBox> box_;
  double r2_;
  bool useDistance_;
  double m_[3][3];  // m_[c] = world step of grid axis c
  Vec3 lo_{}, hi_{};
  std::vector<Vec3> centres_;
};

/// Bounds [lo, hi] in the voxel type T that select exactly the values v with lower <= v <= upper.
/// Returns false when no value of T lies in the range.
template <typename T>
bool typedBounds(double lower, double upper, T& lo, T& hi) {
  // Integers: round the limits inwards and clamp them to T, so that a threshold like -1024.5 on an
  // int16 CT selects the same voxels as the double comparison would, and a range beyond T's limits
  // neither overflows nor wraps around.
  if constexpr (std::is_integral_v<T>) {
    const double l = std::ceil(lower), h = std::floor(upper);
    const double tmin = static_cast<double>(std::numeric_limits<T>::lowest());
    const double tmax = static_cast<double>(std::numeric_limits<T>::max());
    if (l > h || l > tmax || h < tmin) return false;
    lo = static_cast<T>(std::max(l, tmin));
    hi = static_cast<T>(std::min(h, tmax));
    return true;
  } else {
    // Infinite limits stop at T's finite range: infinite voxels never join the region
    // (RegionGrower.h), even with an upper limit of +inf.
    lower = std::max(lower, static_cast<double>(std::numeric_limits<T>::lowest()));
    upper = std::min(upper, static_cast<double>(std::numeric_limits<T>::max()));
    if (lower > upper) return false;
    // Floats: the conversion to float may round a limit outwards; nextafter steps it back inside so
    // that no value outside [lower, upper] is selected.
    lo = static_cast<T>(lower);
    if (static_cast<double>(lo) < lower) lo = std::nextafter(lo, std::numeric_limits<T>::max());
    hi = static_cast<T>(upper);
    if (static_cast<double>(hi) > upper) hi = std::nextafter(hi, std::numeric_limits<T>::lowest());
    return lo <= hi;
  }
}

/// Marks voxels with lo <= value <= hi as 2, others 0; returns how many were marked. A plain
/// loop the vectorizer turns into 16 voxels per step.
template <typename T>
std::int64_t markCandidates(const T* __restrict src, std::uint8_t* __restrict dst, std::int64_t n,
                            T lo, T hi) {
  std::int64_t count = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    // Bitwise & rather than &&: no branch, so the loop vectorizes. NaN compares false and is never
    // a candidate.
    const std::uint8_t in = static_cast<std::uint8_t>((src[i] >= lo) & (src[i] <= hi));
    dst[i] = static_cast<std::uint8_t>(in << 1);
    count += in;
  }
  return count;
}

/// Grows into `mask` (zero on entry): a threshold pass marks candidates (2) within the row
/// limits, the flood fill turns the connected ones into 1, the rest goes back to 0. Returns the
/// number of voxels in the region.
std::int64_t growInto(const Volume& image, const std::vector<SeedVoxel>& seeds, double lower,
                      double upper, int connectivity, double maxDistanceMm,
                      const std::optional<GrowBox>& box, Volume& mask,
                      const Progress::Range& progress) {
  const ImageGeometry& g = image.geometry();
  const Dims3& d = g.dimensions;
  std::uint8_t* m = mask.dataAs<std::uint8_t>();
  // Only the allowed intervals of each row are marked; everything else stays 0 and so can never be
  // reached by the fill, which is how the box and the leak guard limit the region.
  const RowLimiter limiter(g, seeds, maxDistanceMm, box);
  std::int64_t candidates = 0;
  const Progress::Range markProgress = progress.sub(0, 0.3);
  // dispatchScalar takes a void*; the lambda only reads the image.
  dispatchScalar(image.scalarType(), const_cast<void*>(image.data()), [&](auto* p) {
    using T = std::remove_const_t<std::remove_pointer_t<decltype(p)>>;
    T lo, hi;
    // No value of the voxel type is in range: nothing is marked and the region stays empty.
    if (!typedBounds<T>(lower, upper, lo, hi)) return;
    std::vector<Interval> iv;
    for (std::int64_t k = 0; k < d[2]; ++k) {
      for (std::int64_t j = 0; j < d[1]; ++j) {
        limiter.rowIntervals(j, k, iv);
        const std::int64_t row = d[0] * (j + d[1] * k);
        const T* src = p + row;
        std::uint8_t* dst = m + row;
        for (const Interval& x : iv)
          candidates += markCandidates(src + x.lo, dst + x.lo, x.hi - x.lo + 1, lo, hi);
      }
      if ((k & 15) == 15) {
        markProgress.setFraction(static_cast<double>(k + 1) / static_cast<double>(d[2]));
        markProgress.throwIfCanceled();
      }
    }
  });
  std::vector<std::int64_t> seedIndices;
  for (const auto& s : seeds) seedIndices.push_back(s.linear);
  const std::int64_t region =
      // Seeds are candidates (their value was checked, and they lie in their own sphere and in the
      // box), so the fill starts from each of them. `candidates` only scales the fill's progress.
      floodFill(m, d, seedIndices, 2, 1, connectivity, progress.sub(0.3, 0.95), candidates);
  // Candidates the fill did not reach (2) become 0, the region (1) stays: keep bit 0.
  const std::int64_t n = g.voxelCount();
  std::int64_t i = 0;
  // Eight voxels at a time through a 64-bit word: the mask of a CT is large and this pass touches
  // every voxel.
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, m + i, 8);
    w &= 0x0101010101010101ULL;
    std::memcpy(m + i, &w, 8);
  }
  for (; i < n; ++i) m[i] &= 1;
  progress.setFraction(1.0);
  return region;
}

// Written as !(x >= 0) so that a NaN distance is rejected too.
void checkCommon(int connectivity, double maxDistanceMm) {
  if (connectivity != 6 && connectivity != 26)
    throw Error("connectivity must be 6 or 26, not " + std::to_string(connectivity));
  if (!(maxDistanceMm >= 0) || !std::isfinite(maxDistanceMm))
    throw Error("the maximum distance must be 0 (none) or a positive number of mm, not " +
                num(maxDistanceMm));
}

/// Lowest and highest value the image's voxel type can hold.
// Only the type matters here, so no data pointer is needed for the dispatch.
std::pair<double, double> typeRange(ScalarType t) {
  return dispatchScalar(t, nullptr, [](auto* p) {
    using T = std::remove_pointer_t<decltype(p)>;
    return std::pair<double, double>(static_cast<double>(std::numeric_limits<T>::lowest()),
                                     static_cast<double>(std::numeric_limits<T>::max()));
  });
}

/// Sum and sum of squares of the image over the mask's nonzero voxels.
void regionStats(const Volume& image, const Volume& mask, double& sum, double& sumSq,
                 std::int64_t& count) {
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  const std::int64_t n = image.geometry().voxelCount();
  const std::int64_t nx = image.geometry().dimensions[0];
  sum = 0;
  sumSq = 0;
  count = 0;
  dispatchScalar(image.scalarType(), const_cast<void*>(image.data()), [&](auto* p) {
    for (std::int64_t row = 0; row < n; row += nx) {
      const std::uint8_t* mr = m + row;
      // Most rows of a CT are outside a region: skip them with one memchr.
      if (!std::memchr(mr, 1, static_cast<std::size_t>(nx))) continue;
      double s = 0, q = 0;
      std::int64_t c = 0;
      for (std::int64_t i = 0; i < nx; ++i) {
        // Branch-free accumulation over the row; the mask is 0/1, so w is the voxel's weight.
        const double w = mr[i];
        // Outside the region the value does not count (0 x NaN would be NaN).
        const double v = mr[i] ? static_cast<double>(p[row + i]) : 0.0;
        s += w * v;
        q += w * v * v;
        c += mr[i];
      }
      sum += s;
      sumSq += q;
      count += c;
    }
  });
}

}  // namespace

Volume growConnectedThreshold(const Volume& image, const std::vector<Vec3>& seedsWorld,
                              const GrowOptions& o, const Progress::Range& progress) {
  checkCommon(o.connectivity, o.maxDistanceMm);
  if (std::isnan(o.lower) || std::isnan(o.upper))
    throw Error("the threshold range is not a number");
  if (o.lower > o.upper)
    throw Error("the lower threshold " + num(o.lower) + " is above the upper threshold " +
                num(o.upper));
  // Every seed is checked before any voxel is marked, so that an error names the first bad seed
  // instead of the user getting a partial region.
  const std::vector<SeedVoxel> seeds = locateSeeds(image, seedsWorld);
  for (const auto& s : seeds)
    if (!(s.value >= o.lower && s.value <= o.upper))
      throw Error(s.describe() + " is outside the threshold range [" + num(o.lower) + ", " +
                  num(o.upper) + "]");
  if (o.boundingBox) {
    const RowLimiter boxOnly(image.geometry(), seeds, 0, o.boundingBox);
    for (const auto& s : seeds)
      if (!boxOnly.containsSeed(s)) throw Error(s.describe() + " lies outside the bounding box");
  }
  progress.setMessage("Region growing");
  Volume mask(image.geometry(), ScalarType::UInt8);
  growInto(image, seeds, o.lower, o.upper, o.connectivity, o.maxDistanceMm, o.boundingBox, mask,
           o.fillHoles ? progress.sub(0, 0.8) : progress);
  // 6-connected background: a cavity that touches the outside only diagonally is still filled.
  if (o.fillHoles) mask = seg::fillHoles(mask, 6, progress.sub(0.8, 1));
  return mask;
}

ConfidenceResult growConfidenceConnected(const Volume& image, const std::vector<Vec3>& seedsWorld,
                                         double multiplier, int iterations,
                                         int neighbourhoodRadiusVoxels, int connectivity,
                                         double maxDistanceMm, const Progress::Range& progress) {
  checkCommon(connectivity, maxDistanceMm);
  if (!(multiplier > 0) || !std::isfinite(multiplier))
    throw Error("the confidence multiplier must be a positive number, not " + num(multiplier));
  if (iterations < 0 || iterations > 1000)
    throw Error("the number of iterations must be between 0 and 1000, not " +
                std::to_string(iterations));
  if (neighbourhoodRadiusVoxels < 0 || neighbourhoodRadiusVoxels > 50)
    throw Error("the neighbourhood radius must be between 0 and 50 voxels, not " +
                std::to_string(neighbourhoodRadiusVoxels));
  const std::vector<SeedVoxel> seeds = locateSeeds(image, seedsWorld);
  const ImageGeometry& g = image.geometry();
  const Dims3& d = g.dimensions;
  progress.setMessage("Confidence-connected region growing");

  // Initial statistics: neighbourhoods around the seeds (indices clamped at the border).
  double mean = 0, variance = 0;
  {
    const int r = neighbourhoodRadiusVoxels;
    double sumOfMeans = 0, sumSq = 0, total = 0;
    for (const auto& s : seeds) {
      double sum = 0, count = 0;
      // Clamped indices repeat border voxels, as ITK does at the image boundary.
      for (int dk = -r; dk <= r; ++dk)
        for (int dj = -r; dj <= r; ++dj)
          for (int di = -r; di <= r; ++di) {
            const std::int64_t i = std::clamp<std::int64_t>(s.ijk[0] + di, 0, d[0] - 1);
            const std::int64_t j = std::clamp<std::int64_t>(s.ijk[1] + dj, 0, d[1] - 1);
            const std::int64_t k = std::clamp<std::int64_t>(s.ijk[2] + dk, 0, d[2] - 1);
            const double v = image.valueAt(i, j, k);
            if (!std::isfinite(v)) continue;  // NaN / infinite voxels carry no statistics
            sum += v;
            sumSq += v * v;
            count += 1;
          }
      sumOfMeans += sum / count;
      total += count;
    }
    mean = sumOfMeans / static_cast<double>(seeds.size());
    // Pooled over all samples around the mean of the per-seed means, ITK's definition; rounding can
    // make it slightly negative, hence the clamp.
    variance = total > 1 ? (sumSq - mean * mean * total) / (total - 1) : 0.0;
    variance = std::max(variance, 0.0);
  }
  double lowestSeed = seeds[0].value, highestSeed = seeds[0].value;
  for (const auto& s : seeds) {
    lowestSeed = std::min(lowestSeed, s.value);
    highestSeed = std::max(highestSeed, s.value);
  }
  // Named values, not a structured binding: clang 14 (clang-tidy) cannot capture a binding in
  // a lambda yet (C++20 allows it; GCC does).
  const std::pair<double, double> typeLimits = typeRange(image.scalarType());
  const double typeMin = typeLimits.first, typeMax = typeLimits.second;
  // Widening to include every seed keeps the seeds inside the range, so each pass grows from all
  // of them; clipping to the type keeps typedBounds' conversions in range.
  auto rangeFrom = [&](double m, double var, double& lower, double& upper) {
    const double sd = std::sqrt(var);
    lower = std::max(std::min(m - multiplier * sd, lowestSeed), typeMin);
    upper = std::min(std::max(m + multiplier * sd, highestSeed), typeMax);
  };

  ConfidenceResult result;
  result.mask = Volume(g, ScalarType::UInt8);
  double lower, upper;
  rangeFrom(mean, variance, lower, upper);
  // Progress: the first growing pass and each re-estimation get an equal share.
  const double passes = iterations + 1.0;
  growInto(image, seeds, lower, upper, connectivity, maxDistanceMm, std::nullopt, result.mask,
           progress.sub(0, 1 / passes));
  result.lower = lower;
  result.upper = upper;
  result.mean = mean;
  result.stddev = std::sqrt(variance);
  for (int it = 0; it < iterations; ++it) {
    double sum, sumSq;
    std::int64_t count;
    regionStats(image, result.mask, sum, sumSq, count);
    // With fewer than two voxels there is no sample variance to re-estimate from.
    if (count < 2) break;
    const double m = sum / static_cast<double>(count);
    const double var =
        std::max(0.0, (sumSq - sum * sum / static_cast<double>(count)) / (count - 1.0));
    if (var < 1e-12 * std::max(1.0, m * m)) break;  // a constant region: nothing to re-estimate
    rangeFrom(m, var, lower, upper);
    // growInto needs a zero mask on entry.
    std::memset(result.mask.data(), 0, result.mask.byteSize());
    growInto(image, seeds, lower, upper, connectivity, maxDistanceMm, std::nullopt, result.mask,
             progress.sub((it + 1) / passes, (it + 2) / passes));
    result.lower = lower;
    result.upper = upper;
    result.mean = m;
    result.stddev = std::sqrt(var);
    result.iterationsRun = it + 1;
  }
  progress.setFraction(1.0);
  return result;
}

}  // namespace viren::seg
