#pragma once
// Synthetic volumes and measurements shared by the enhancement tests.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "viren/core/Volume.h"
#include "viren/io/Phantoms.h"

namespace viren::test {

/// A volume of the given type whose voxel (i, j, k) is f(i, j, k), rounded and clamped by the
/// type (through double).
inline Volume makeVolume(std::array<std::int64_t, 3> dims, Vec3 spacing, ScalarType type,
                         const std::function<double(std::int64_t, std::int64_t, std::int64_t)>& f) {
  ImageGeometry g;
  g.dimensions = dims;
  g.spacing = spacing;
  Volume v(g, type);
  dispatchScalar(type, v.data(), [&](auto* p) {
    using T = std::remove_pointer_t<decltype(p)>;
    for (std::int64_t k = 0; k < dims[2]; ++k)
      for (std::int64_t j = 0; j < dims[1]; ++j)
        for (std::int64_t i = 0; i < dims[0]; ++i) {
          double x = f(i, j, k);
          if constexpr (std::is_integral_v<T>) {
            x = std::round(std::clamp(x, double(std::numeric_limits<T>::lowest()),
                                      double(std::numeric_limits<T>::max())));
          }
          p[i + dims[0] * (j + dims[1] * k)] = static_cast<T>(x);
        }
  });
  return v;
}

/// The same voxels in another type (values clamped and rounded by the new type).
inline Volume convertVolume(const Volume& in, ScalarType type) {
  Volume v = makeVolume(
      in.geometry().dimensions, in.geometry().spacing, type,
      [&](std::int64_t i, std::int64_t j, std::int64_t k) { return in.valueAt(i, j, k); });
  v.setGeometry(in.geometry());
  v.metadata() = in.metadata();
  return v;
}

/// Mean and standard deviation of the voxels whose world position lies in the box [lo, hi].
struct Stats {
  double mean = 0, sd = 0;
  std::int64_t count = 0;
};
inline Stats statsInBox(const Volume& v, Vec3 lo, Vec3 hi) {
  const auto& d = v.geometry().dimensions;
  double s = 0, s2 = 0;
  std::int64_t n = 0;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const Vec3 w = v.geometry().indexToWorld({double(i), double(j), double(k)});
        if (w[0] < lo[0] || w[1] < lo[1] || w[2] < lo[2] || w[0] > hi[0] || w[1] > hi[1] ||
            w[2] > hi[2])
          continue;
        const double x = v.valueAt(i, j, k);
        s += x;
        s2 += x * x;
        ++n;
      }
  Stats st;
  st.count = n;
  if (n == 0) return st;
  st.mean = s / n;
  st.sd = std::sqrt(std::max(0.0, s2 / n - st.mean * st.mean));
  return st;
}

/// 10%-90% rise distance (same units as `pos`) of a rising edge profile, with linear
/// interpolation between samples; the plateaus are the means of the first and last 4 samples.
inline double riseWidth(const std::vector<double>& pos, const std::vector<double>& val) {
  const std::size_t n = val.size();
  double a = 0, b = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    a += val[i] / 4;
    b += val[n - 1 - i] / 4;
  }
  auto cross = [&](double f) {
    const double t = a + f * (b - a);
    for (std::size_t i = 0; i + 1 < n; ++i)
      if ((val[i] - t) * (val[i + 1] - t) <= 0 && val[i] != val[i + 1])
        return pos[i] + (t - val[i]) / (val[i + 1] - val[i]) * (pos[i + 1] - pos[i]);
    return std::nan("");
  };
  return cross(0.9) - cross(0.1);
}

/// The noisy head phantom most noise tests use: 150 x 180 x 140 mm, 1.5 x 1.5 x 2.5 mm voxels,
/// Gaussian noise of 20 HU.
inline Volume noisyHead(bool oblique = false) {
  PhantomOptions o;
  o.kind = "head";
  o.dimensions = {100, 120, 56};
  o.spacing = {1.5, 1.5, 2.5};
  o.noiseHu = 20;
  o.oblique = oblique;
  o.seed = 7;
  return makePhantom(o);
}

/// Boxes (world mm) inside the head phantom: uniform brain (30 HU) and an air-filled sinus.
inline const Vec3 kBrainLo{-20, -10, 10}, kBrainHi{20, 30, 35};
inline const Vec3 kSinusLo{16, -51, -31}, kSinusHi{28, -39, -19};

}  // namespace viren::test
