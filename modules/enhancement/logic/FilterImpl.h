#pragma once
/// \file FilterImpl.h
/// Internals of the enhancement filters shared by Filters.cpp, SliceFilters.cpp and
/// VolumeFilters.cpp. Not part of the module's API.

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "viren/enhance/Filters.h"

namespace cv {
class Mat;
}

namespace viren::enhance::detail {

/// What a filter needs to know about its input besides the voxels.
struct InputInfo {
  Vec3 spacing{1, 1, 1};
  ScalarType type = ScalarType::Int16;
  /// Value range of the volume the step filters (the full volume, also for a preview slab), used
  /// where a filter maps wide value ranges (32-bit and float types) onto 16 bits.
  double lo = 0, hi = 0;
};

/// True for the types whose values fit a 65536-bin histogram exactly (8 and 16 bit integers).
bool isSmallIntegerType(ScalarType t);
/// Lowest value of a small integer type (the offset that makes its values non-negative).
int smallIntegerOffset(ScalarType t);

/// Runs body(i) for i in [0, n) on OpenCV's thread pool; reports the fraction of finished items
/// into `progress`, stops early when it is canceled (then throws viren::Canceled) and rethrows
/// the first exception a body threw.
void parallelFor(std::int64_t n, const std::function<void(std::int64_t)>& body,
                 const Progress::Range& progress);

/// A per-slice filter: `src` is one axial slice as CV_32F (ny rows, nx columns, physical values);
/// it writes a CV_32F `dst` of the same size. Called from several threads at once.
using SliceFunction = std::function<void(const cv::Mat& src, cv::Mat& dst)>;
/// The slice function of a per-slice filter with resolved parameters.
SliceFunction makeSliceFunction(const std::string& name, const FilterParams& p,
                                const InputInfo& info);
/// Applies a slice function to every axial slice.
Volume applyPerSlice(const Volume& in, const SliceFunction& f, const Progress::Range& progress);

/// Normalized sampled Gaussian of standard deviation `sigma` (voxels), radius ceil(3 sigma) >= 1.
std::vector<float> gaussianKernel(double sigma);

/// 3D filters (resolved parameters).
Volume gaussian3d(const Volume& in, double sigmaMm, const Progress::Range& progress);
Volume median3d(const Volume& in, int radius, const Progress::Range& progress);
Volume diffusion3d(const Volume& in, int iterations, double kappa, double timeStep,
                   const Progress::Range& progress);

/// Median of a window made of `nRows` rows of `nx` values each, `radius` wide along x (indices
/// clamped to the row), written for every x into `out`. Exact. When `histogramBins` > 0 the
/// values are integers in [lowest, lowest + histogramBins) and a sliding histogram is used,
/// otherwise a selection per voxel.
void medianRows(const float* const* rows, int nRows, int nx, int radius, int lowest,
                int histogramBins, std::vector<int>& histogram, std::vector<float>& scratch,
                float* out);
/// The histogram size medianRows can use for values in [lo, hi] of a volume of type `t`: the
/// span for 8/16-bit integer types, 0 (selection) otherwise.
int medianHistogramBins(ScalarType t, double lo, double hi);

/// A float rounded to the nearest value of T and clamped to T's range (NaN becomes 0); floating
/// point types take the value as it is.
template <typename T>
inline T roundTo(float v) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(v);
  } else {
    constexpr double lo = static_cast<double>(std::numeric_limits<T>::lowest());
    constexpr double hi = static_cast<double>(std::numeric_limits<T>::max());
    const double d = v;
    if (d >= hi) return std::numeric_limits<T>::max();
    if (d <= lo) return std::numeric_limits<T>::lowest();
    if (d != d) return T(0);
    return static_cast<T>(std::llrint(d));
  }
}

/// Writes float values into a typed buffer, rounding and clamping to the type's range.
void storeConverted(const float* src, ScalarType type, void* dst, std::int64_t count);
/// Reads a typed buffer into floats.
void loadConverted(ScalarType type, const void* src, float* dst, std::int64_t count);

}  // namespace viren::enhance::detail
