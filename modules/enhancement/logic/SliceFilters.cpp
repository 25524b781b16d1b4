// Per-slice filters: each axial slice is converted to float32 (physical values), filtered with
// OpenCV (or the exact median below) and rounded back to the volume's type.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include <algorithm>
#include <cmath>

#include "FilterImpl.h"
#include "viren/core/Error.h"

namespace viren::enhance::detail {

namespace {

// Replicate border, as the OpenCV calls below use (BORDER_REPLICATE).
int clampIndex(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }

// A 1 x n kernel that owns its data (clone): the slice function outlives the vector.
cv::Mat kernelMat(const std::vector<float>& k) {
  return cv::Mat(1, static_cast<int>(k.size()), CV_32F, const_cast<float*>(k.data())).clone();
}

/// Median in the slice: OpenCV's medianBlur for 3x3 and 5x5 (exact on float32), the sliding
/// histogram / selection of medianRows for larger windows (medianBlur only takes 8-bit images
/// there, which would lose HU values).
/// The returned function captures everything by value: it is called from several threads at
/// once and must not share mutable state; its scratch buffers are local to each call.
SliceFunction makeMedian(int radius, const InputInfo& info) {
  const ScalarType type = info.type;
  return [=](const cv::Mat& src, cv::Mat& dst) {
    if (radius <= 2) {
      cv::medianBlur(src, dst, 2 * radius + 1);
      return;
    }
    dst.create(src.size(), CV_32F);
    const int ny = src.rows, nx = src.cols, n = 2 * radius + 1;
    std::vector<const float*> rows(n);
    std::vector<int> histogram;
    std::vector<float> scratch;
    double lo = 0, hi = 0;
    cv::minMaxLoc(src, &lo, &hi);
    const int bins = medianHistogramBins(type, lo, hi);
    for (int j = 0; j < ny; ++j) {
      for (int d = 0; d < n; ++d) rows[d] = src.ptr<float>(clampIndex(j + d - radius, ny));
      medianRows(rows.data(), n, nx, radius, static_cast<int>(lo), bins, histogram, scratch,
                 dst.ptr<float>(j));
    }
  };
}

// The sigma in mm becomes a sigma in pixels per in-plane axis, so non-square pixels are
// smoothed over the same physical distance along x and y.
SliceFunction makeGaussian(double sigmaMm, const InputInfo& info) {
  const cv::Mat kx = kernelMat(gaussianKernel(sigmaMm / info.spacing[0]));
  const cv::Mat ky = kernelMat(gaussianKernel(sigmaMm / info.spacing[1]));
  return [=](const cv::Mat& src, cv::Mat& dst) {
    cv::sepFilter2D(src, dst, CV_32F, kx, ky, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  };
}

// bilateralFilter takes one spatial sigma, so pixels are taken as square with the geometric
// mean of the spacings. A diameter of 2 * ceil(2 sigma) + 1 covers +-2 sigma, where the
// spatial weight has fallen to e^-2; wider would cost time quadratically for little change.
SliceFunction makeBilateral(double sigmaMm, double sigmaHu, const InputInfo& info) {
  const double sigmaPx = sigmaMm / std::sqrt(info.spacing[0] * info.spacing[1]);
  const int diameter = 2 * static_cast<int>(std::ceil(2 * sigmaPx)) + 1;
  return [=](const cv::Mat& src, cv::Mat& dst) {
    cv::bilateralFilter(src, dst, diameter, sigmaHu, sigmaPx, cv::BORDER_REPLICATE);
  };
}

/// Linear map of values onto 16 bits for OpenCV functions that take CV_16U: u = (v - lo) * scale.
struct Map16 {
  double lo = 0, scale = 1;
};

/// 8/16-bit integers: a shift by the type's lowest value (exact, scale 1, so HU stay HU).
/// Wider types: the volume's value range stretched onto 0..65535.
Map16 map16For(const InputInfo& info) {
  if (isSmallIntegerType(info.type))
    return {-static_cast<double>(smallIntegerOffset(info.type)), 1};
  if (!(info.hi > info.lo)) return {info.lo, 1};
  return {info.lo, 65535.0 / (info.hi - info.lo)};
}

// OpenCV's NLM takes 8 or 16-bit input only, hence the map onto 16 bits; h is scaled with the
// map, so for 8/16-bit volumes (scale 1) it stays exactly in HU. NORM_L1 is the norm OpenCV
// supports for 16-bit input.
SliceFunction makeNlMeans(double h, int templateSize, int searchSize, const InputInfo& info) {
  const Map16 m = map16For(info);
  const std::vector<float> hs{static_cast<float>(h * m.scale)};
  return [=](const cv::Mat& src, cv::Mat& dst) {
    cv::Mat u, d;
    src.convertTo(u, CV_16U, m.scale, -m.lo * m.scale);  // rounds and saturates
    cv::fastNlMeansDenoising(u, d, hs, templateSize, searchSize, cv::NORM_L1);
    // The inverse map back to physical values.
    d.convertTo(dst, CV_32F, 1.0 / m.scale, m.lo);
  };
}

/// CLAHE on 16 bits. OpenCV's 16-bit CLAHE has 65536 bins, relates the clip limit to them and
/// stretches its output over 0..65535. The window [lo, hi] is quantized into L levels (one per
/// integer value for integer volumes, 4096 for float volumes), spread evenly over 0..65535, and
/// the clip limit is scaled by 65536 / L so that it means a multiple of the mean height of the
/// L-level histogram, as for 8-bit images. The output maps 0..65535 back onto [lo, hi].
SliceFunction makeClahe(double clipLimit, int tiles, double center, double width,
                        const InputInfo& info) {
  // Integer windows start at a whole value and hold a whole number of values, so every HU in the
  // window gets its own level and nothing is merged before equalisation.
  const bool integer = info.type != ScalarType::Float32 && info.type != ScalarType::Float64;
  double lo = center - width / 2, hi = center + width / 2;
  double levels = 4096;
  if (integer) {
    lo = std::floor(lo);
    const double w = std::max(1.0, std::round(width));
    hi = lo + w;
    levels = w + 1;
  }
  const double toLevel = (levels - 1) / (hi - lo), levelTo16 = 65535.0 / (levels - 1);
  const double clip = clipLimit * 65536.0 / levels;
  return [=](const cv::Mat& src, cv::Mat& dst) {
    const int ny = src.rows, nx = src.cols;
    cv::Mat u(ny, nx, CV_16U), d;
    for (int j = 0; j < ny; ++j) {
      const float* s = src.ptr<float>(j);
      auto* o = u.ptr<std::uint16_t>(j);
      for (int i = 0; i < nx; ++i) {
        const double v = std::clamp(static_cast<double>(s[i]), lo, hi);
        o[i] = static_cast<std::uint16_t>(std::lround(std::round((v - lo) * toLevel) * levelTo16));
      }
    }
    // No more tiles than pixels per axis: OpenCV refuses tiles smaller than one pixel.
    const int t = std::max(1, std::min({tiles, nx, ny}));
    cv::createCLAHE(clip, cv::Size(t, t))->apply(u, d);
    dst.create(src.size(), CV_32F);
    const double back = (hi - lo) / 65535.0;
    for (int j = 0; j < ny; ++j) {
      const float* s = src.ptr<float>(j);
      const auto* e = d.ptr<std::uint16_t>(j);
      float* o = dst.ptr<float>(j);
      for (int i = 0; i < nx; ++i)
        // Outside the window the input value is kept: the clamp above only served the equalisation.
        o[i] = (s[i] >= lo && s[i] <= hi) ? static_cast<float>(lo + e[i] * back) : s[i];
    }
  };
}

}  // namespace

// Maps a per-slice filter's name to its slice function; the names match makeSpecs in
// Filters.cpp.
SliceFunction makeSliceFunction(const std::string& name, const FilterParams& p,
                                const InputInfo& info) {
  if (name == "median") return makeMedian(static_cast<int>(p.at("radius")), info);
  if (name == "gaussian") return makeGaussian(p.at("sigma_mm"), info);
  if (name == "bilateral") return makeBilateral(p.at("sigma_mm"), p.at("sigma_hu"), info);
  if (name == "nlmeans")
    return makeNlMeans(p.at("h"), static_cast<int>(p.at("template_size")),
                       static_cast<int>(p.at("search_size")), info);
  if (name == "clahe")
    return makeClahe(p.at("clip_limit"), static_cast<int>(p.at("tiles")), p.at("window_center"),
                     p.at("window_width"), info);
  throw Error("'" + name + "' is not a per-slice filter");
}

// Slices are independent, so they run in parallel on OpenCV's pool (parallelFor); each worker
// converts its slice to float, filters it and writes its own slice of `out`, so no locks are
// needed.
Volume applyPerSlice(const Volume& in, const SliceFunction& f, const Progress::Range& progress) {
  const auto& d = in.geometry().dimensions;
  const int nx = static_cast<int>(d[0]), ny = static_cast<int>(d[1]);
  const std::int64_t nxy = d[0] * d[1];
  const std::size_t sliceBytes = static_cast<std::size_t>(nxy) * scalarTypeSize(in.scalarType());
  Volume out(in.geometry(), in.scalarType());
  const char* src = static_cast<const char*>(in.data());
  char* dst = static_cast<char*>(out.data());
  parallelFor(
      d[2],
      [&](std::int64_t k) {
        cv::Mat a(ny, nx, CV_32F), b;
        loadConverted(in.scalarType(), src + sliceBytes * k, a.ptr<float>(), nxy);
        f(a, b);
        // storeConverted reads the result as one contiguous float array: guard against a slice
        // function that returned another type, size or a strided view.
        CV_Assert(b.type() == CV_32F && b.size() == a.size() && b.isContinuous());
        storeConverted(b.ptr<float>(), in.scalarType(), dst + sliceBytes * k, nxy);
      },
      progress);
  return out;
}

// Only 8/16-bit integers: their span is at most 65536 bins. Wider or float values would need
// a histogram too large (or bins that merge values), so they use selection.
int medianHistogramBins(ScalarType t, double lo, double hi) {
  if (!isSmallIntegerType(t) || !(hi >= lo)) return 0;
  return static_cast<int>(hi - lo) + 1;
}

// Two exact methods: nth_element on the window for wide or float values (O(window) per
// voxel), or a sliding histogram for small integers (O(nRows) per voxel once the window has
// moved). The window is nRows x (2r+1) values; the median is the value of rank n/2 (n odd).
void medianRows(const float* const* rows, int nRows, int nx, int radius, int lowest,
                int histogramBins, std::vector<int>& histogram, std::vector<float>& scratch,
                float* out) {
  const int n = nRows * (2 * radius + 1), rank = n / 2;
  if (histogramBins <= 0) {
    scratch.resize(n);
    for (int i = 0; i < nx; ++i) {
      float* s = scratch.data();
      for (int x = i - radius; x <= i + radius; ++x) {
        const int xc = clampIndex(x, nx);
        for (int m = 0; m < nRows; ++m) *s++ = rows[m][xc];
      }
      std::nth_element(scratch.begin(), scratch.begin() + rank, scratch.end());
      out[i] = scratch[rank];
    }
    return;
  }
  // Sliding histogram along x (Huang's algorithm) with an incrementally tracked median:
  // `med` is the median's bin and `lt` the number of window values in lower bins. The histogram
  // is left all zero for the next call; spanning only the values present keeps it in cache.
  if (histogram.size() < static_cast<std::size_t>(histogramBins))
    histogram.assign(histogramBins, 0);
  int* hist = histogram.data();
  auto bin = [lowest](float v) { return static_cast<int>(v) - lowest; };
  int med = bin(rows[0][0]), lt = 0;
  auto add = [&](int x) {
    for (int m = 0; m < nRows; ++m) {
      const int b = bin(rows[m][x]);
      ++hist[b];
      lt += b < med;
    }
  };
  auto remove = [&](int x) {
    for (int m = 0; m < nRows; ++m) {
      const int b = bin(rows[m][x]);
      --hist[b];
      lt -= b < med;
    }
  };
  for (int x = -radius; x <= radius; ++x) add(clampIndex(x, nx));
  for (int i = 0; i < nx; ++i) {
    if (i > 0) {
      const int xo = clampIndex(i - radius - 1, nx), xi = clampIndex(i + radius, nx);
      if (xo != xi) {
        remove(xo);
        add(xi);
      }
    }
    // Moves `med` down or up until the bin holding rank `rank` is found: lt <= rank < lt +
    // hist[med]. The median moves little from one x to the next, so these loops are short.
    while (lt > rank) lt -= hist[--med];
    while (lt + hist[med] <= rank) lt += hist[med++];
    out[i] = static_cast<float>(med + lowest);
  }
  // Remove the last window so the histogram is all zero again for the caller's next row.
  for (int x = nx - 1 - radius; x <= nx - 1 + radius; ++x) remove(clampIndex(x, nx));
}

}  // namespace viren::enhance::detail
