#include "viren/grid/BinaryMorphology.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "viren/core/Error.h"
#include "viren/core/LargeBuffer.h"
#include "viren/grid/DistanceTransform.h"
#include "viren/grid/FloodFill.h"

namespace viren::grid {

namespace {

/// Ball radii are compared with a small relative slack, so voxel centres exactly on the sphere
/// (common with round spacings) count as inside whatever the rounding.
constexpr double kRadiusSlack = 1 + 1e-5;

/// The ball as rows: for each (dj, dk) whose row meets the ball, the half-width w in voxels
/// along x (offsets (di, dj, dk) with |di| <= w are within the radius).
struct RowOffset {
  int dj, dk;
  std::int64_t w;
};
std::vector<RowOffset> ballRowOffsets(const Vec3& sp, double radiusMm) {
  // Spacing per axis in mm, so on an anisotropic grid the ball is an ellipsoid in voxels: fewer
  // rows along a thick-slice z axis.
  const double r2 = radiusMm * radiusMm * kRadiusSlack;
  const int rj = static_cast<int>(std::floor(std::sqrt(r2) / sp[1]));
  const int rk = static_cast<int>(std::floor(std::sqrt(r2) / sp[2]));
  std::vector<RowOffset> out;
  for (int dk = -rk; dk <= rk; ++dk)
    for (int dj = -rj; dj <= rj; ++dj) {
      const double rest = r2 - (dj * sp[1]) * (dj * sp[1]) - (dk * sp[2]) * (dk * sp[2]);
      if (rest < 0) continue;
      out.push_back({dj, dk, static_cast<std::int64_t>(std::floor(std::sqrt(rest) / sp[0]))});
    }
  return out;
}
/// Above this many rows in the ball the distance transform is cheaper than widening runs.
// Run widening costs (runs x rows of the ball); the distance transform costs a fixed few
// passes per voxel of the box whatever the radius, so it wins for large balls.
constexpr std::size_t kMaxRowOffsets = 200;

/// First x' >= x in [x, n) where (q[x'] != 0) == nonzero, or n; skips 8 bytes at a time.
std::int64_t findByte(const std::uint8_t* q, std::int64_t x, std::int64_t n, bool nonzero) {
  while (x + 8 <= n) {
    std::uint64_t w;
    std::memcpy(&w, q + x, 8);
    // The second test is the classic "word has a zero byte" trick: it has no false positives
    // for whether some byte is zero, and the byte loop below then finds which one.
    const bool found =
        nonzero ? w != 0 : ((w - 0x0101010101010101ULL) & ~w & 0x8080808080808080ULL) != 0;
    if (found) break;
    x += 8;
  }
  while (x < n && (q[x] != 0) != nonzero) ++x;
  return x;
}

/// Dilation by run widening: every run of foreground voxels of `src` (background when
/// `invert`) is written, widened by w, into each row of the ball around its row. `dst` must be
/// zero; rows whose `targetRows` flag is 0 are not written (when given).
// Works on whole runs with memset instead of per voxel, so cost grows with the number of runs
// (object boundaries), not with the volume of the ball.
void widenRuns(const std::uint8_t* src, bool invert, const Dims3& d,
               const std::vector<RowOffset>& offsets, std::uint8_t* dst,
               const std::vector<std::uint8_t>* targetRows, const Progress::Range& progress) {
  const std::int64_t nx = d[0], ny = d[1], nz = d[2];
  for (std::int64_t k = 0; k < nz; ++k) {
    for (std::int64_t j = 0; j < ny; ++j) {
      const std::uint8_t* q = src + nx * (j + ny * k);
      std::int64_t x = findByte(q, 0, nx, !invert);
      while (x < nx) {
        const std::int64_t end = findByte(q, x, nx, invert);  // one past the run
        for (const RowOffset& o : offsets) {
          const std::int64_t jj = j + o.dj, kk = k + o.dk;
          if (jj < 0 || jj >= ny || kk < 0 || kk >= nz) continue;
          const std::int64_t row = jj + ny * kk;
          if (targetRows && !(*targetRows)[row]) continue;
          const std::int64_t a = std::max<std::int64_t>(0, x - o.w);
          const std::int64_t b = std::min<std::int64_t>(nx, end + o.w);
          std::memset(dst + row * nx + a, 1, static_cast<std::size_t>(b - a));
        }
        x = findByte(q, end, nx, !invert);
      }
    }
    // Per slice: often enough for the bar, rare enough to cost nothing.
    progress.setFraction(static_cast<double>(k + 1) / static_cast<double>(nz));
    progress.throwIfCanceled();
  }
}

}  // namespace

// Volume's constructor zeroes the voxels, which widenRuns relies on.
Volume emptyMaskLike(const Volume& v) { return Volume(v.geometry(), ScalarType::UInt8); }

/// A 0/1 copy of a mask.
Volume binaryCopy(const Volume& mask) {
  Volume out = emptyMaskLike(mask);
  const std::uint8_t* src = mask.dataAs<std::uint8_t>();
  std::uint8_t* dst = out.dataAs<std::uint8_t>();
  const std::int64_t n = mask.geometry().voxelCount();
  for (std::int64_t i = 0; i < n; ++i) dst[i] = src[i] != 0;
  return out;
}

// The algorithms below read the voxels as bytes; a label volume of another type would be
// read as garbage, so it is refused instead of converted silently.
void requireMask(const Volume& mask, const char* what) {
  if (!mask.data() || mask.geometry().voxelCount() <= 0)
    throw Error(std::string(what) + " is empty");
  if (mask.scalarType() != ScalarType::UInt8)
    throw Error(std::string(what) + " must be a uint8 label volume, not " +
                scalarTypeName(mask.scalarType()));
}

// ---------------------------------------------------------------------------------------------
// Masks
// ---------------------------------------------------------------------------------------------

Volume fillHoles(const Volume& mask, int backgroundConnectivity, const Progress::Range& progress) {
  requireMask(mask);
  checkConnectivity(backgroundConnectivity);
  const Dims3& d = mask.geometry().dimensions;
  const std::int64_t nx = d[0], ny = d[1], nz = d[2];
  LargeBuffer<std::uint8_t> state(static_cast<std::size_t>(voxelCount(d)));
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  std::int64_t background = 0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    // States: 0 foreground, 2 background not (yet) reached from the border, 1 background
    // reached. Counting the background gives the flood fill its progress total.
    state[i] = m[i] ? 0 : 2;
    background += !m[i];
  }
  // Seeds: every background voxel on the six faces.
  std::vector<std::int64_t> seeds;
  auto seed = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const std::int64_t idx = i + nx * (j + ny * k);
    if (state[idx] == 2) seeds.push_back(idx);
  };
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j) {
      const bool faceRow = k == 0 || k == nz - 1 || j == 0 || j == ny - 1;
      if (faceRow) {
        for (std::int64_t i = 0; i < nx; ++i) seed(i, j, k);
      } else {
        seed(0, j, k);
        seed(nx - 1, j, k);
      }
    }
  floodFill(state.data(), d, seeds, 2, 1, backgroundConnectivity, progress.sub(0, 0.9), background);
  Volume out = emptyMaskLike(mask);
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  // Foreground plus every background voxel the border could not reach: the holes.
  for (std::size_t i = 0; i < state.size(); ++i) o[i] = state[i] != 1;
  progress.setFraction(1.0);
  return out;
}

Volume dilate(const Volume& mask, double radiusMm, const Progress::Range& progress) {
  requireMask(mask);
  // Also catches NaN: a radius that is not positive changes nothing.
  if (!(radiusMm > 0)) return binaryCopy(mask);
  const ImageGeometry& g = mask.geometry();
  const Dims3& d = g.dimensions;
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  Volume out = emptyMaskLike(mask);
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  const std::vector<RowOffset> offsets = ballRowOffsets(g.spacing, radiusMm);
  if (offsets.size() <= kMaxRowOffsets) {
    widenRuns(m, false, d, offsets, o, nullptr, progress);
    return out;
  }
  // Large ball: distance transform on the foreground's box grown by the radius (plus one
  // voxel), since nothing farther out can be within the radius; the rest of `out` stays 0.
  const IndexBox fg = nonzeroBox(m, d);
  if (boxIsEmpty(fg)) return out;
  Dims3 margin;
  for (int a = 0; a < 3; ++a)
    margin[a] = static_cast<std::int64_t>(std::ceil(radiusMm / g.spacing[a])) + 1;
  const IndexBox box = grow(fg, margin, d);
  const Dims3 s = boxSize(box);
  const std::vector<std::uint8_t> feature = extractBox(m, d, box, false);
  std::vector<float> dist(feature.size());
  squaredDistanceTransform(feature.data(), s, g.spacing, dist.data(), progress.sub(0, 0.95));
  const float limit = static_cast<float>(radiusMm * radiusMm * kRadiusSlack);
  for (std::int64_t k = 0; k < s[2]; ++k)
    for (std::int64_t j = 0; j < s[1]; ++j) {
      const float* src = dist.data() + s[0] * (j + s[1] * k);
      std::uint8_t* dst = o + box.lo[0] + d[0] * ((box.lo[1] + j) + d[1] * (box.lo[2] + k));
      for (std::int64_t i = 0; i < s[0]; ++i) dst[i] = src[i] <= limit;
    }
  progress.setFraction(1.0);
  return out;
}

Volume erode(const Volume& mask, double radiusMm, const Progress::Range& progress) {
  requireMask(mask);
  if (!(radiusMm > 0)) return binaryCopy(mask);
  const ImageGeometry& g = mask.geometry();
  const Dims3& d = g.dimensions;
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  Volume out = emptyMaskLike(mask);
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  const std::vector<RowOffset> offsets = ballRowOffsets(g.spacing, radiusMm);
  if (offsets.size() <= kMaxRowOffsets) {
    // The background widened by the ball, written only into rows that hold foreground; what
    // of the foreground it does not cover survives. Only background inside the grid widens, so
    // the outside acts as foreground.
    const std::int64_t rows = d[1] * d[2];
    std::vector<std::uint8_t> hasForeground(static_cast<std::size_t>(rows));
    for (std::int64_t row = 0; row < rows; ++row)
      hasForeground[row] = findByte(m + row * d[0], 0, d[0], true) < d[0];
    // Zero-initialised, as widenRuns requires.
    std::vector<std::uint8_t> covered(static_cast<std::size_t>(g.voxelCount()));
    widenRuns(m, true, d, offsets, covered.data(), &hasForeground, progress.sub(0, 0.95));
    for (std::int64_t row = 0; row < rows; ++row) {
      if (!hasForeground[row]) continue;
      const std::int64_t off = row * d[0];
      for (std::int64_t i = 0; i < d[0]; ++i)
        o[off + i] = static_cast<std::uint8_t>((m[off + i] != 0) & (covered[off + i] == 0));
    }
    progress.setFraction(1.0);
    return out;
  }
  const IndexBox fg = nonzeroBox(m, d);
  if (boxIsEmpty(fg)) return out;
  // One background layer around the foreground is enough: the nearest background voxel of any
  // foreground voxel lies within it or inside the box. Where the box meets the grid border there
  // is no layer, so the outside acts as foreground.
  const IndexBox box = grow(fg, {1, 1, 1}, d);
  const Dims3 s = boxSize(box);
  const std::vector<std::uint8_t> background = extractBox(m, d, box, true);
  std::vector<float> dist(background.size());
  squaredDistanceTransform(background.data(), s, g.spacing, dist.data(), progress.sub(0, 0.95));
  const float limit = static_cast<float>(radiusMm * radiusMm * kRadiusSlack);
  for (std::int64_t k = 0; k < s[2]; ++k)
    for (std::int64_t j = 0; j < s[1]; ++j) {
      const float* src = dist.data() + s[0] * (j + s[1] * k);
      const std::int64_t off = box.lo[0] + d[0] * ((box.lo[1] + j) + d[1] * (box.lo[2] + k));
      for (std::int64_t i = 0; i < s[0]; ++i) o[off + i] = m[off + i] && src[i] > limit;
    }
  progress.setFraction(1.0);
  return out;
}

// Progress: each half of the bar for one of the two passes.
Volume open(const Volume& mask, double radiusMm, const Progress::Range& progress) {
  const Volume e = erode(mask, radiusMm, progress.sub(0, 0.5));
  return dilate(e, radiusMm, progress.sub(0.5, 1));
}

Volume close(const Volume& mask, double radiusMm, const Progress::Range& progress) {
  const Volume di = dilate(mask, radiusMm, progress.sub(0, 0.5));
  return erode(di, radiusMm, progress.sub(0.5, 1));
}

}  // namespace viren::grid
