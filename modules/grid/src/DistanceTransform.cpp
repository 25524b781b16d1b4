#include "viren/grid/DistanceTransform.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace viren::grid {

namespace {

/// 1D squared distance transform of `f` (kFarSquared = no feature) with sample spacing `s`,
/// written to `d`. `v` and `z` are scratch buffers of n and n+1 elements.
// The lower envelope of parabolas (Felzenszwalb & Huttenlocher, "Distance Transforms of
// Sampled Functions"): v holds the positions of the parabolas in the envelope, z the
// boundaries between them. Linear in n; positions are scaled by the spacing `s` (mm).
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
      // Where the parabola from q meets the envelope's last one; if that lies left of where the
      // last one starts, the last one is hidden and is dropped.
      sIntersect = ((f[q] + xq * xq) - (f[v[k]] + xv * xv)) / (2.0 * (xq - xv));
      if (sIntersect > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = sIntersect;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  // No feature in the line at all: everything stays "far".
  if (k < 0) {
    for (std::int64_t q = 0; q < n; ++q) d[q] = kFarSquared;
    return;
  }
  std::int64_t j = 0;
  for (std::int64_t q = 0; q < n; ++q) {
    const double xq = q * s;
    // Second sweep: read each sample's value off the envelope segment it lies in.
    while (z[j + 1] < xq) ++j;
    const double dx = xq - v[j] * s;
    d[q] = dx * dx + f[v[j]];
  }
}

}  // namespace

// Separable: one exact 1D transform along x, then along y and z on the previous pass's
// squared distances. Scratch buffers are sized for the longest axis and reused by every line.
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
          // A line whose samples are all far (no feature reached it in the earlier passes) stays
          // far; skipping it saves the envelope construction on large empty regions.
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

}  // namespace viren::grid
