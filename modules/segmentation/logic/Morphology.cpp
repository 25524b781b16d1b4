#include "logic/Morphology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "viren/core/ByteScan.h"
#include "viren/core/Error.h"
#include "viren/core/LargeBuffer.h"

namespace viren::seg {

namespace {

constexpr std::int64_t kProgressEvery = 1 << 20;

std::int64_t voxelCount(const Dims3& d) { return d[0] * d[1] * d[2]; }

/// An axis-aligned index box [lo, hi] (inclusive).
struct IndexBox {
  Dims3 lo{0, 0, 0}, hi{-1, -1, -1};
  bool empty() const { return hi[0] < lo[0] || hi[1] < lo[1] || hi[2] < lo[2]; }
  Dims3 size() const { return {hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1}; }
};

/// Bounding box of the nonzero voxels (empty box when there are none).
IndexBox nonzeroBox(const std::uint8_t* m, const Dims3& d) {
  IndexBox b;
  b.lo = {d[0], d[1], d[2]};
  b.hi = {-1, -1, -1};
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j) {
      const std::uint8_t* row = m + d[0] * (j + d[1] * k);
      const std::int64_t first = firstNonZeroByte(row, d[0]);
      if (first < 0) continue;
      std::int64_t last = d[0] - 1;
      while (!row[last]) --last;
      b.lo[0] = std::min(b.lo[0], first);
      b.hi[0] = std::max(b.hi[0], last);
      b.lo[1] = std::min(b.lo[1], j);
      b.hi[1] = std::max(b.hi[1], j);
      b.lo[2] = std::min(b.lo[2], k);
      b.hi[2] = std::max(b.hi[2], k);
    }
  if (b.hi[0] < 0) return IndexBox{};
  return b;
}

IndexBox grow(IndexBox b, const Dims3& margin, const Dims3& dims) {
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::max<std::int64_t>(0, b.lo[a] - margin[a]);
    b.hi[a] = std::min<std::int64_t>(dims[a] - 1, b.hi[a] + margin[a]);
  }
  return b;
}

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

/// 1D squared distance transform of `f` (kFarSquared = no feature) with sample spacing `s`,
/// written to `d`. `v` and `z` are scratch buffers of n and n+1 elements.
void edt1d(const double* f, double* d, std::int64_t n, double s, std::int64_t* v, double* z) {
  std::int64_t k = -1;
  for (std::int64_t q = 0; q < n; ++q) {
    if (f[q] >= 1e29) continue;  // not a feature candidate
    const double xq = q * s;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -std::numeric_limits<double>::infinity();
      z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    double sIntersect;
    while (true) {  // z[0] = -inf stops the loop at k = 0
      const double xv = v[k] * s;
      sIntersect = ((f[q] + xq * xq) - (f[v[k]] + xv * xv)) / (2.0 * (xq - xv));
      if (sIntersect > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = sIntersect;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    for (std::int64_t q = 0; q < n; ++q) d[q] = kFarSquared;
    return;
  }
  std::int64_t j = 0;
  for (std::int64_t q = 0; q < n; ++q) {
    const double xq = q * s;
    while (z[j + 1] < xq) ++j;
    const double dx = xq - v[j] * s;
    d[q] = dx * dx + f[v[j]];
  }
}

/// Copies a sub-box of a mask into a dense buffer (nonzero -> 1, or inverted).
std::vector<std::uint8_t> extractBox(const std::uint8_t* m, const Dims3& d, const IndexBox& b,
                                     bool invert) {
  const Dims3 s = b.size();
  std::vector<std::uint8_t> out(static_cast<std::size_t>(voxelCount(s)));
  for (std::int64_t k = 0; k < s[2]; ++k)
    for (std::int64_t j = 0; j < s[1]; ++j) {
      const std::uint8_t* src = m + b.lo[0] + d[0] * ((b.lo[1] + j) + d[1] * (b.lo[2] + k));
      std::uint8_t* dst = out.data() + s[0] * (j + s[1] * k);
      for (std::int64_t i = 0; i < s[0]; ++i) dst[i] = (src[i] != 0) != invert;
    }
  return out;
}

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
constexpr std::size_t kMaxRowOffsets = 200;

/// First x' >= x in [x, n) where (q[x'] != 0) == nonzero, or n; skips 8 bytes at a time.
std::int64_t findByte(const std::uint8_t* q, std::int64_t x, std::int64_t n, bool nonzero) {
  while (x + 8 <= n) {
    std::uint64_t w;
    std::memcpy(&w, q + x, 8);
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
    progress.setFraction(static_cast<double>(k + 1) / static_cast<double>(nz));
    progress.throwIfCanceled();
  }
}

void checkConnectivity(int c) {
  if (c != 6 && c != 26) throw Error("connectivity must be 6 or 26, not " + std::to_string(c));
}

/// Labels components of `state` (foreground = 2) by turning each into 1; returns (seed, size).
std::vector<std::pair<std::int64_t, std::int64_t>> findComponents(std::vector<std::uint8_t>& state,
                                                                  const Dims3& d, int connectivity,
                                                                  const Progress::Range& progress) {
  std::vector<std::pair<std::int64_t, std::int64_t>> comps;
  const std::int64_t n = voxelCount(d);
  std::uint8_t* base = state.data();
  std::int64_t pos = 0;
  while (pos < n) {
    const void* hit = std::memchr(base + pos, 2, static_cast<std::size_t>(n - pos));
    if (!hit) break;
    const std::int64_t idx = static_cast<const std::uint8_t*>(hit) - base;
    const std::int64_t size = floodFill(base, d, {idx}, 2, 1, connectivity);
    comps.emplace_back(idx, size);
    pos = idx + 1;
    progress.setFraction(static_cast<double>(pos) / static_cast<double>(n));
    progress.throwIfCanceled();
  }
  return comps;
}

std::vector<std::uint8_t> maskState(const Volume& mask) {
  const std::int64_t n = mask.geometry().voxelCount();
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  std::vector<std::uint8_t> state(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) state[i] = m[i] ? 2 : 0;
  return state;
}

Volume keepComponents(const Volume& mask, std::vector<std::uint8_t>& state,
                      const std::vector<std::int64_t>& seeds, int connectivity) {
  const Dims3& d = mask.geometry().dimensions;
  floodFill(state.data(), d, seeds, 1, 3, connectivity);
  Volume out = emptyMaskLike(mask);
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  const std::int64_t n = voxelCount(d);
  for (std::int64_t i = 0; i < n; ++i) o[i] = state[i] == 3;
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Building blocks
// ---------------------------------------------------------------------------------------------

std::int64_t floodFill(std::uint8_t* g, const Dims3& d, const std::vector<std::int64_t>& seeds,
                       std::uint8_t from, std::uint8_t to, int connectivity,
                       const Progress::Range& progress, std::int64_t expectedTotal) {
  if (from == to) throw Error("floodFill: the fill value equals the value it replaces");
  checkConnectivity(connectivity);
  const std::int64_t nx = d[0], ny = d[1], nz = d[2];
  if (nx <= 0 || ny <= 0 || nz <= 0) return 0;
  if (nx > INT32_MAX || ny > INT32_MAX || nz > INT32_MAX)
    throw Error("floodFill: grid axis longer than 2^31 voxels");
  const std::int64_t n = nx * ny * nz;
  struct RowStep {
    int dj, dk;
  };
  static constexpr RowStep kSteps6[] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  static constexpr RowStep kSteps26[] = {{-1, -1}, {0, -1}, {1, -1}, {-1, 0},
                                         {1, 0},   {-1, 1}, {0, 1},  {1, 1}};
  const RowStep* steps = connectivity == 26 ? kSteps26 : kSteps6;
  const int stepCount = connectivity == 26 ? 8 : 4;
  const std::int64_t ext = connectivity == 26 ? 1 : 0;

  // A filled run [l, r] of row (j, k) whose neighbour rows are still to be scanned. Runs are
  // filled when they are found, so each is pushed exactly once.
  struct Span {
    std::int32_t j, k, l, r;
  };
  std::vector<Span> stack;
  stack.reserve(4096);
  std::int64_t filled = 0, nextReport = kProgressEvery;
  const std::uint64_t pattern = 0x0101010101010101ULL * from;

  // First index in [x, b] holding `from`, or b + 1; skips 8 bytes at a time.
  auto findFrom = [&](const std::uint8_t* q, std::int64_t x, std::int64_t b) {
    while (x + 8 <= b + 1) {
      std::uint64_t w;
      std::memcpy(&w, q + x, 8);
      const std::uint64_t v = w ^ pattern;  // zero bytes where q == from
      if ((v - 0x0101010101010101ULL) & ~v & 0x8080808080808080ULL) break;
      x += 8;
    }
    while (x <= b && q[x] != from) ++x;
    return x;
  };
  // Last index of the run of `from` that starts at x (q[x] == from).
  auto runEnd = [&](const std::uint8_t* q, std::int64_t x) {
    ++x;
    while (x + 8 <= nx) {
      std::uint64_t w;
      std::memcpy(&w, q + x, 8);
      if (w != pattern) break;
      x += 8;
    }
    while (x < nx && q[x] == from) ++x;
    return x - 1;
  };
  // Fills the run through x of row (j, k) and pushes it.
  auto takeRun = [&](std::uint8_t* q, std::int64_t x, std::int64_t j, std::int64_t k) {
    std::int64_t l = x;
    while (l > 0 && q[l - 1] == from) --l;
    const std::int64_t r = runEnd(q, x);
    std::memset(q + l, to, static_cast<std::size_t>(r - l + 1));
    filled += r - l + 1;
    stack.push_back({static_cast<std::int32_t>(j), static_cast<std::int32_t>(k),
                     static_cast<std::int32_t>(l), static_cast<std::int32_t>(r)});
    return r;
  };

  for (std::int64_t s : seeds) {
    if (s < 0 || s >= n || g[s] != from) continue;
    const std::int64_t row = s / nx;
    takeRun(g + row * nx, s - row * nx, row % ny, row / ny);
  }
  while (!stack.empty()) {
    const Span sp = stack.back();
    stack.pop_back();
    const std::int64_t a = std::max<std::int64_t>(sp.l - ext, 0);
    const std::int64_t b = std::min<std::int64_t>(sp.r + ext, nx - 1);
    for (int s = 0; s < stepCount; ++s) {
      const std::int64_t jj = sp.j + steps[s].dj, kk = sp.k + steps[s].dk;
      if (jj < 0 || jj >= ny || kk < 0 || kk >= nz) continue;
      std::uint8_t* q = g + (jj + ny * kk) * nx;
      std::int64_t x = findFrom(q, a, b);
      while (x <= b) {
        x = takeRun(q, x, jj, kk) + 1;
        x = findFrom(q, x, b);
      }
    }
    if (filled >= nextReport) {
      nextReport = filled + kProgressEvery;
      if (expectedTotal > 0)
        progress.setFraction(static_cast<double>(filled) / static_cast<double>(expectedTotal));
      progress.throwIfCanceled();
    }
  }
  return filled;
}

void squaredDistanceTransform(const std::uint8_t* feature, const Dims3& d, const Vec3& spacing,
                              float* out, const Progress::Range& progress) {
  const std::int64_t nx = d[0], ny = d[1], nz = d[2];
  const std::int64_t nmax = std::max({nx, ny, nz});
  std::vector<double> f(static_cast<std::size_t>(nmax)), r(static_cast<std::size_t>(nmax));
  std::vector<double> z(static_cast<std::size_t>(nmax + 1));
  std::vector<std::int64_t> v(static_cast<std::size_t>(nmax));

  // x: exact 1D distances along each row.
  for (std::int64_t row = 0; row < ny * nz; ++row) {
    const std::uint8_t* src = feature + row * nx;
    float* dst = out + row * nx;
    for (std::int64_t i = 0; i < nx; ++i) f[i] = src[i] ? 0.0 : kFarSquared;
    edt1d(f.data(), r.data(), nx, spacing[0], v.data(), z.data());
    for (std::int64_t i = 0; i < nx; ++i) dst[i] = static_cast<float>(r[i]);
  }
  progress.setFraction(0.2);
  progress.throwIfCanceled();
  // y and z: lower envelopes of the previous pass's parabolas. Lines are processed in blocks of
  // kBlock neighbours that are adjacent in memory, so that each gathered cache line (and page)
  // serves the whole block instead of one line.
  constexpr std::int64_t kBlock = 16;
  std::vector<double> fb(static_cast<std::size_t>(kBlock * nmax));
  std::vector<double> rb(static_cast<std::size_t>(kBlock * nmax));
  auto pass = [&](std::int64_t n, std::int64_t stride, double s, std::int64_t outerCount,
                  std::int64_t outerStride, std::int64_t innerCount) {
    for (std::int64_t outer = 0; outer < outerCount; ++outer)
      for (std::int64_t i0 = 0; i0 < innerCount; i0 += kBlock) {
        const std::int64_t bw = std::min(kBlock, innerCount - i0);
        float* base = out + outer * outerStride + i0;
        for (std::int64_t q = 0; q < n; ++q) {
          const float* src = base + q * stride;
          for (std::int64_t b = 0; b < bw; ++b) fb[b * n + q] = src[b];
        }
        for (std::int64_t b = 0; b < bw; ++b) {
          double* line = fb.data() + b * n;
          double* res = rb.data() + b * n;
          bool any = false;
          for (std::int64_t q = 0; q < n && !any; ++q) any = line[q] < 1e29;
          if (any) {
            edt1d(line, res, n, s, v.data(), z.data());
          } else {
            std::copy(line, line + n, res);
          }
        }
        for (std::int64_t q = 0; q < n; ++q) {
          float* dst = base + q * stride;
          for (std::int64_t b = 0; b < bw; ++b) dst[b] = static_cast<float>(rb[b * n + q]);
        }
      }
  };
  if (ny > 1) pass(ny, nx, spacing[1], nz, nx * ny, nx);
  progress.setFraction(0.6);
  progress.throwIfCanceled();
  if (nz > 1) pass(nz, nx * ny, spacing[2], 1, 0, nx * ny);
  progress.setFraction(1.0);
}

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

Volume threshold(const Volume& image, double lower, double upper) {
  if (!image.data()) throw Error("threshold: the image is empty");
  Volume out = emptyMaskLike(image);
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  const std::int64_t n = image.geometry().voxelCount();
  dispatchScalar(image.scalarType(), const_cast<void*>(image.data()), [&](auto* p) {
    for (std::int64_t i = 0; i < n; ++i) {
      const double v = static_cast<double>(p[i]);
      o[i] = static_cast<std::uint8_t>((v >= lower) & (v <= upper));
    }
  });
  return out;
}

std::int64_t countVoxels(const Volume& mask) {
  requireMask(mask);
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  const std::int64_t n = mask.geometry().voxelCount();
  return countNonZeroBytes(m, n);
}

std::int64_t countVoxels(const Volume& mask, std::uint8_t label) {
  requireMask(mask);
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  const std::int64_t n = mask.geometry().voxelCount();
  std::int64_t c = 0;
  for (std::int64_t i = 0; i < n; ++i) c += m[i] == label;
  return c;
}

double voxelVolumeMm3(const ImageGeometry& g) {
  return g.spacing[0] * g.spacing[1] * g.spacing[2] * std::abs(determinant(g.direction));
}

double volumeMl(const Volume& mask) {
  return static_cast<double>(countVoxels(mask)) * voxelVolumeMm3(mask.geometry()) / 1000.0;
}

double dice(const Volume& a, const Volume& b) {
  requireMask(a, "first mask");
  requireMask(b, "second mask");
  if (a.geometry().dimensions != b.geometry().dimensions)
    throw Error("dice: the masks have different grid sizes");
  const std::uint8_t* pa = a.dataAs<std::uint8_t>();
  const std::uint8_t* pb = b.dataAs<std::uint8_t>();
  const std::int64_t n = a.geometry().voxelCount();
  std::int64_t na = 0, nb = 0, both = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    const bool x = pa[i] != 0, y = pb[i] != 0;
    na += x;
    nb += y;
    both += x && y;
  }
  if (na + nb == 0) return 1.0;
  return 2.0 * static_cast<double>(both) / static_cast<double>(na + nb);
}

Volume fillHoles(const Volume& mask, int backgroundConnectivity, const Progress::Range& progress) {
  requireMask(mask);
  checkConnectivity(backgroundConnectivity);
  const Dims3& d = mask.geometry().dimensions;
  const std::int64_t nx = d[0], ny = d[1], nz = d[2];
  LargeBuffer<std::uint8_t> state(static_cast<std::size_t>(voxelCount(d)));
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  std::int64_t background = 0;
  for (std::size_t i = 0; i < state.size(); ++i) {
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
  for (std::size_t i = 0; i < state.size(); ++i) o[i] = state[i] != 1;
  progress.setFraction(1.0);
  return out;
}

Volume fillHolesPerSlice(const Volume& mask, int axis, const Progress::Range& progress) {
  requireMask(mask);
  if (axis < 0 || axis > 2) throw Error("fillHolesPerSlice: axis must be 0, 1 or 2");
  const Dims3& d = mask.geometry().dimensions;
  const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
  const Dims3 stride{1, d[0], d[0] * d[1]};
  const std::int64_t nu = d[u], nv = d[v];
  Volume out = binaryCopy(mask);
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  std::vector<std::uint8_t> slice(static_cast<std::size_t>(nu * nv));
  std::vector<std::int64_t> seeds;
  for (std::int64_t t = 0; t < d[axis]; ++t) {
    const std::int64_t base = t * stride[axis];
    for (std::int64_t b = 0; b < nv; ++b)
      for (std::int64_t a = 0; a < nu; ++a)
        slice[a + nu * b] = o[base + a * stride[u] + b * stride[v]] ? 0 : 2;
    seeds.clear();
    for (std::int64_t a = 0; a < nu; ++a) {
      seeds.push_back(a);
      seeds.push_back(a + nu * (nv - 1));
    }
    for (std::int64_t b = 0; b < nv; ++b) {
      seeds.push_back(nu * b);
      seeds.push_back(nu - 1 + nu * b);
    }
    floodFill(slice.data(), {nu, nv, 1}, seeds, 2, 1, 6);
    for (std::int64_t b = 0; b < nv; ++b)
      for (std::int64_t a = 0; a < nu; ++a)
        if (slice[a + nu * b] == 2) o[base + a * stride[u] + b * stride[v]] = 1;
    progress.setFraction(static_cast<double>(t + 1) / static_cast<double>(d[axis]));
    progress.throwIfCanceled();
  }
  return out;
}

Volume dilate(const Volume& mask, double radiusMm, const Progress::Range& progress) {
  requireMask(mask);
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
  const IndexBox fg = nonzeroBox(m, d);
  if (fg.empty()) return out;
  Dims3 margin;
  for (int a = 0; a < 3; ++a)
    margin[a] = static_cast<std::int64_t>(std::ceil(radiusMm / g.spacing[a])) + 1;
  const IndexBox box = grow(fg, margin, d);
  const Dims3 s = box.size();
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
  if (fg.empty()) return out;
  // One background layer around the foreground is enough: the nearest background voxel of any
  // foreground voxel lies within it or inside the box. Where the box meets the grid border there
  // is no layer, so the outside acts as foreground.
  const IndexBox box = grow(fg, {1, 1, 1}, d);
  const Dims3 s = box.size();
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

Volume open(const Volume& mask, double radiusMm, const Progress::Range& progress) {
  const Volume e = erode(mask, radiusMm, progress.sub(0, 0.5));
  return dilate(e, radiusMm, progress.sub(0.5, 1));
}

Volume close(const Volume& mask, double radiusMm, const Progress::Range& progress) {
  const Volume di = dilate(mask, radiusMm, progress.sub(0, 0.5));
  return erode(di, radiusMm, progress.sub(0.5, 1));
}

Volume keepLargestComponent(const Volume& mask, int connectivity, const Progress::Range& progress) {
  requireMask(mask);
  checkConnectivity(connectivity);
  std::vector<std::uint8_t> state = maskState(mask);
  const auto comps =
      findComponents(state, mask.geometry().dimensions, connectivity, progress.sub(0, 0.9));
  if (comps.empty()) return emptyMaskLike(mask);
  const auto best = std::max_element(
      comps.begin(), comps.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
  Volume out = keepComponents(mask, state, {best->first}, connectivity);
  progress.setFraction(1.0);
  return out;
}

Volume removeIslandsSmallerThan(const Volume& mask, double minVolumeMm3, int connectivity,
                                const Progress::Range& progress) {
  requireMask(mask);
  checkConnectivity(connectivity);
  std::vector<std::uint8_t> state = maskState(mask);
  const auto comps =
      findComponents(state, mask.geometry().dimensions, connectivity, progress.sub(0, 0.9));
  const double vv = voxelVolumeMm3(mask.geometry());
  std::vector<std::int64_t> keep;
  for (const auto& [seed, size] : comps)
    if (static_cast<double>(size) * vv >= minVolumeMm3) keep.push_back(seed);
  Volume out = keepComponents(mask, state, keep, connectivity);
  progress.setFraction(1.0);
  return out;
}

std::vector<std::int64_t> componentSizes(const Volume& mask, int connectivity) {
  requireMask(mask);
  checkConnectivity(connectivity);
  std::vector<std::uint8_t> state = maskState(mask);
  const auto comps =
      findComponents(state, mask.geometry().dimensions, connectivity, nullProgress().range());
  std::vector<std::int64_t> sizes;
  for (const auto& c : comps) sizes.push_back(c.second);
  std::sort(sizes.rbegin(), sizes.rend());
  return sizes;
}

}  // namespace viren::seg
