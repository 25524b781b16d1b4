// 3D filters: separable Gaussian, cubic median and Perona-Malik diffusion. They work on a float32
// copy of the volume and round back to its type at the end.
#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>

#include <sys/mman.h>

#include "FilterImpl.h"
#include "viren/core/Error.h"

namespace viren::enhance::detail {

namespace {

// Replicate border: a neighbour index outside [0, n) reads the nearest edge voxel, the same
// border rule as BORDER_REPLICATE in the in-plane OpenCV passes.
std::int64_t clampIndex(std::int64_t i, std::int64_t n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }

// The buffers come from malloc/posix_memalign, so they must go back through free(), not
// delete[].
struct FreeDeleter {
  void operator()(float* p) const { std::free(p); }
};
using FloatBuffer = std::unique_ptr<float[], FreeDeleter>;

/// An uninitialized float buffer for `n` voxels. Large ones are 2 MiB aligned and marked for
/// transparent huge pages, as Volume does: first-touch page faults of 4 KiB pages otherwise cost
/// a third of a Gaussian's time.
FloatBuffer floatBuffer(std::int64_t n) {
  const std::size_t bytes = static_cast<std::size_t>(n) * sizeof(float);
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  void* mem = nullptr;
  // Small buffers (previews, thin slabs) gain nothing from huge pages; plain malloc avoids
  // rounding them up to 2 MiB.
  if (bytes < 4 * kHuge) {
    mem = std::malloc(std::max<std::size_t>(bytes, 1));
    if (!mem) throw std::bad_alloc();
    return FloatBuffer(static_cast<float*>(mem));
  }
  const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
  if (posix_memalign(&mem, kHuge, rounded) != 0 || !mem) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(mem, rounded, MADV_HUGEPAGE);
#endif
  return FloatBuffer(static_cast<float*>(mem));
}

/// Stores `n` floats at voxel `offset` of a typed volume (rounded and clamped to its type).
void storeRow(const float* src, Volume& out, std::int64_t offset, std::int64_t n) {
  storeConverted(src, out.scalarType(),
                 static_cast<char*>(out.data()) + offset * scalarTypeSize(out.scalarType()), n);
}

/// acc[i] = sum_d w[d] * rows[d][i] for i in [0, n).
/// Four lanes at a time with OpenCV's universal intrinsics where the build has them (SSE2 or
/// NEON), then a scalar tail; both sum the taps in the same order.
void weightedRowSum(const float* const* rows, const float* w, int taps, float* acc, int n) {
  int i = 0;
#if CV_SIMD128
  for (; i + 4 <= n; i += 4) {
    cv::v_float32x4 s = cv::v_setall_f32(w[0]) * cv::v_load(rows[0] + i);
    for (int d = 1; d < taps; ++d) s = s + cv::v_setall_f32(w[d]) * cv::v_load(rows[d] + i);
    cv::v_store(acc + i, s);
  }
#endif
  for (; i < n; ++i) {
    float s = w[0] * rows[0][i];
    for (int d = 1; d < taps; ++d) s = s + w[d] * rows[d][i];
    acc[i] = s;
  }
}

}  // namespace

// Radius 3 sigma covers 99.7 % of the weight; at least 1 so that a tiny sigma still gives a
// valid 3-tap kernel. Summed in double and normalised so the weights add to 1 and a constant
// region keeps its value.
std::vector<float> gaussianKernel(double sigma) {
  const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<double> w(2 * r + 1);
  double sum = 0;
  for (int d = -r; d <= r; ++d) sum += w[d + r] = std::exp(-0.5 * d * d / (sigma * sigma));
  std::vector<float> k(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) k[i] = static_cast<float>(w[i] / sum);
  return k;
}

// Separable: a 2D in-plane pass per slice into one float copy of the volume, then a 1D pass
// along z per row j written straight into the typed result. The sigma in mm becomes a sigma
// in voxels per axis, so anisotropic spacing still smooths the same physical distance.
Volume gaussian3d(const Volume& in, double sigmaMm, const Progress::Range& progress) {
  const ImageGeometry& g = in.geometry();
  const auto& d = g.dimensions;
  const int nx = static_cast<int>(d[0]), ny = static_cast<int>(d[1]);
  const std::int64_t nz = d[2], nxy = d[0] * d[1];
  const std::vector<float> kx = gaussianKernel(sigmaMm / g.spacing[0]),
                           ky = gaussianKernel(sigmaMm / g.spacing[1]),
                           kz = gaussianKernel(sigmaMm / g.spacing[2]);
  const cv::Mat kxm = cv::Mat(kx, true).t(), kym = cv::Mat(ky, true).t();
  const int rz = static_cast<int>(kz.size() / 2);
  auto buf = floatBuffer(g.voxelCount());
  float* f = buf.get();
  const std::size_t sliceBytes = static_cast<std::size_t>(nxy) * scalarTypeSize(in.scalarType());
  const char* src = static_cast<const char*>(in.data());

  // In-plane pass per slice (the same sepFilter2D as the per-slice "gaussian").
  parallelFor(
      nz,
      [&](std::int64_t k) {
        cv::Mat a(ny, nx, CV_32F);
        loadConverted(in.scalarType(), src + sliceBytes * k, a.ptr<float>(), nxy);
        cv::Mat out(ny, nx, CV_32F, f + nxy * k);
        cv::sepFilter2D(a, out, CV_32F, kxm, kym, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
        // sepFilter2D would silently reallocate `out` if its size or type did not match; the assert
        // guarantees the result landed in our buffer.
        CV_Assert(out.data == reinterpret_cast<uchar*>(f + nxy * k));
      },
      progress.sub(0, 0.5));

  // Pass along z per row j, written straight into the typed result.
  Volume result(g, in.scalarType());
  // The z pass is parallel over rows j: each worker reads all slices but writes only its own
  // row j of every slice, so no two workers write the same memory.
  parallelFor(
      ny,
      [&](std::int64_t j) {
        std::vector<const float*> rows(kz.size());
        std::vector<float> acc(nx);
        for (std::int64_t k = 0; k < nz; ++k) {
          for (int t = 0; t < static_cast<int>(kz.size()); ++t)
            rows[t] = f + nxy * clampIndex(k + t - rz, nz) + nx * j;
          weightedRowSum(rows.data(), kz.data(), static_cast<int>(kz.size()), acc.data(), nx);
          storeRow(acc.data(), result, nxy * k + nx * j, nx);
        }
      },
      progress.sub(0.5, 1));
  return result;
}

// Exact median of the (2r+1)^3 cube: for each output row the window is the n * n input rows
// of the neighbouring slices and rows, and medianRows slides along x over them.
Volume median3d(const Volume& in, int radius, const Progress::Range& progress) {
  const ImageGeometry& g = in.geometry();
  const auto& d = g.dimensions;
  const int nx = static_cast<int>(d[0]);
  const std::int64_t ny = d[1], nz = d[2], nxy = d[0] * d[1];
  auto buf = floatBuffer(g.voxelCount());
  float* f = buf.get();
  loadConverted(in.scalarType(), in.data(), f, g.voxelCount());
  const int n = 2 * radius + 1;
  Volume result(g, in.scalarType());
  parallelFor(
      nz,
      [&](std::int64_t k) {
        std::vector<const float*> rows(static_cast<std::size_t>(n) * n);
        std::vector<int> histogram;
        std::vector<float> scratch, row(nx);
        // The value range of the slices this one reads sizes the histogram.
        const float* first = f + nxy * clampIndex(k - radius, nz);
        const float* last = f + nxy * (clampIndex(k + radius, nz) + 1);
        const auto [lo, hi] = std::minmax_element(first, last);
        // A histogram over the local range rather than the full type range keeps it small (a slab
        // of CT in HU spans far less than 65536 values), which makes the sliding median cheaper.
        const int bins = medianHistogramBins(in.scalarType(), *lo, *hi);
        for (std::int64_t j = 0; j < ny; ++j) {
          std::size_t m = 0;
          for (int dz = -radius; dz <= radius; ++dz)
            for (int dy = -radius; dy <= radius; ++dy)
              rows[m++] = f + nxy * clampIndex(k + dz, nz) + nx * clampIndex(j + dy, ny);
          medianRows(rows.data(), n * n, nx, radius, static_cast<int>(*lo), bins, histogram,
                     scratch, row.data());
          storeRow(row.data(), result, nxy * k + nx * j, nx);
        }
      },
      progress);
  return result;
}

namespace {

/// Flux d * g(d) with the Perona-Malik conductance g(d) = 1 / (1 + (d / kappa)^2).
inline float flux(float d, float invKappa2) { return d / (1.0f + d * d * invKappa2); }

/// One explicit diffusion step for row j of slice k: `c` the row, `ym`/`yp` its neighbours in y,
/// `zm`/`zp` in z (the row itself at the borders: no flux across them).
/// The SIMD loop covers the interior columns 1 .. nx-2, whose x neighbours exist; columns 0
/// and nx-1 (and every column of rows of at most 2 voxels) take the scalar path with its
/// clamped indices. Both compute the same expression.
void diffuseRow(const float* c, const float* ym, const float* yp, const float* zm, const float* zp,
                float* out, int nx, float cx, float cy, float cz, float invKappa2) {
  auto scalar = [&](int i) {
    const float u = c[i];
    const float xm = c[i > 0 ? i - 1 : 0] - u, xp = c[i + 1 < nx ? i + 1 : nx - 1] - u;
    out[i] = u + cx * (flux(xm, invKappa2) + flux(xp, invKappa2)) +
             cy * (flux(ym[i] - u, invKappa2) + flux(yp[i] - u, invKappa2)) +
             cz * (flux(zm[i] - u, invKappa2) + flux(zp[i] - u, invKappa2));
  };
  if (nx <= 2) {
    for (int i = 0; i < nx; ++i) scalar(i);
    return;
  }
  scalar(0);
  int i = 1;
#if CV_SIMD128
  const cv::v_float32x4 one = cv::v_setall_f32(1.0f), ik = cv::v_setall_f32(invKappa2),
                        vx = cv::v_setall_f32(cx), vy = cv::v_setall_f32(cy),
                        vz = cv::v_setall_f32(cz);
  auto vflux = [&](const cv::v_float32x4& dd) { return dd / (one + dd * dd * ik); };
  for (; i + 4 <= nx - 1; i += 4) {
    const cv::v_float32x4 u = cv::v_load(c + i);
    const cv::v_float32x4 sx = vflux(cv::v_load(c + i - 1) - u) + vflux(cv::v_load(c + i + 1) - u);
    const cv::v_float32x4 sy = vflux(cv::v_load(ym + i) - u) + vflux(cv::v_load(yp + i) - u);
    const cv::v_float32x4 sz = vflux(cv::v_load(zm + i) - u) + vflux(cv::v_load(zp + i) - u);
    cv::v_store(out + i, u + vx * sx + vy * sy + vz * sz);
  }
#endif
  for (; i < nx; ++i) scalar(i);
}

}  // namespace

// Perona & Malik (1990) with conductance g(d) = 1 / (1 + (d/kappa)^2), explicit Euler in time.
// Two float buffers are ping-ponged: each iteration reads only `a` and writes only `b`, so the
// slices can be updated in parallel without a copy. Memory peaks at twice the volume in float
// plus the result.
Volume diffusion3d(const Volume& in, int iterations, double kappa, double timeStep,
                   const Progress::Range& progress) {
  const ImageGeometry& g = in.geometry();
  const auto& d = g.dimensions;
  const int nx = static_cast<int>(d[0]);
  const std::int64_t ny = d[1], nz = d[2], nxy = d[0] * d[1];
  auto bufA = floatBuffer(g.voxelCount()), bufB = floatBuffer(g.voxelCount());
  float* a = bufA.get();
  float* b = bufB.get();
  loadConverted(in.scalarType(), in.data(), a, g.voxelCount());
  // u += dt * sum over axes of (flux+ + flux-) / s^2: the HU difference to each neighbour is
  // divided by the spacing twice (gradient in HU/mm, then its divergence).
  const float cx = static_cast<float>(timeStep / (g.spacing[0] * g.spacing[0]));
  const float cy = static_cast<float>(timeStep / (g.spacing[1] * g.spacing[1]));
  const float cz = static_cast<float>(timeStep / (g.spacing[2] * g.spacing[2]));
  const float invKappa2 = static_cast<float>(1.0 / (kappa * kappa));
  for (int it = 0; it < iterations; ++it) {
    progress.setMessage("Anisotropic diffusion 3D: iteration " + std::to_string(it + 1) + " of " +
                        std::to_string(iterations));
    parallelFor(
        nz,
        [&](std::int64_t k) {
          const float* s = a + nxy * k;
          const float* zm = a + nxy * clampIndex(k - 1, nz);
          const float* zp = a + nxy * clampIndex(k + 1, nz);
          float* o = b + nxy * k;
          for (std::int64_t j = 0; j < ny; ++j) {
            const std::int64_t r = nx * j, rm = nx * clampIndex(j - 1, ny),
                               rp = nx * clampIndex(j + 1, ny);
            diffuseRow(s + r, s + rm, s + rp, zm + r, zp + r, o + r, nx, cx, cy, cz, invKappa2);
          }
        },
        progress.sub(static_cast<double>(it) / iterations,
                     static_cast<double>(it + 1) / iterations));
    std::swap(a, b);
  }
  Volume result(g, in.scalarType());
  storeConverted(a, in.scalarType(), result.data(), g.voxelCount());
  return result;
}

}  // namespace viren::enhance::detail
