#include "viren/grid/LinearSampler.h"

#include <cmath>

#include "viren/core/Error.h"

namespace viren::grid {

LinearSampler::LinearSampler(const Volume& volume, double outside)
    : volume_(volume), outside_(outside), dims_(volume.geometry().dimensions) {
  const ImageGeometry& g = volume.geometry();
  if (g.voxelCount() <= 0) throw Error("cannot sample an empty volume");
  origin_ = g.origin;
  // index = diag(1/spacing) * D^-1 * (world - origin); the inverse is taken from
  // worldToIndex on the unit offsets, so it is the geometry's own inverse (the one place it is
  // written) and a slightly non-orthonormal header inverts the same way everywhere.
  const Vec3 o = g.worldToIndex(origin_);
  for (int c = 0; c < 3; ++c) {
    Vec3 e{0, 0, 0};
    e[c] = 1;
    const Vec3 ic = g.worldToIndex(add(origin_, e));
    for (int r = 0; r < 3; ++r) m_[r * 3 + c] = ic[r] - o[r];
  }
}

Vec3 LinearSampler::index(const Vec3& w) const { return indexOffset(sub(w, origin_)); }

Vec3 LinearSampler::indexOffset(const Vec3& d) const {
  return {m_[0] * d[0] + m_[1] * d[1] + m_[2] * d[2], m_[3] * d[0] + m_[4] * d[1] + m_[5] * d[2],
          m_[6] * d[0] + m_[7] * d[1] + m_[8] * d[2]};
}

template <typename T>
double LinearSampler::interpolate(const T* v, const Vec3& x) const {
  const double fx0 = std::floor(x[0]), fy0 = std::floor(x[1]), fz0 = std::floor(x[2]);
  const std::int64_t i0 = static_cast<std::int64_t>(fx0), j0 = static_cast<std::int64_t>(fy0),
                     k0 = static_cast<std::int64_t>(fz0);
  const double fx = x[0] - fx0, fy = x[1] - fy0, fz = x[2] - fz0;
  const std::int64_t nx = dims_[0], ny = dims_[1], nz = dims_[2];
  const bool interior = i0 >= 0 && j0 >= 0 && k0 >= 0 && i0 + 1 < nx && j0 + 1 < ny && k0 + 1 < nz;
  auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) -> double {
    if (!interior && (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz)) return outside_;
    return static_cast<double>(v[i + nx * (j + ny * k)]);
  };
  const double c00 = at(i0, j0, k0) + fx * (at(i0 + 1, j0, k0) - at(i0, j0, k0));
  const double c10 = at(i0, j0 + 1, k0) + fx * (at(i0 + 1, j0 + 1, k0) - at(i0, j0 + 1, k0));
  const double c01 = at(i0, j0, k0 + 1) + fx * (at(i0 + 1, j0, k0 + 1) - at(i0, j0, k0 + 1));
  const double c11 =
      at(i0, j0 + 1, k0 + 1) + fx * (at(i0 + 1, j0 + 1, k0 + 1) - at(i0, j0 + 1, k0 + 1));
  const double c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
  return c0 + fz * (c1 - c0);
}

double LinearSampler::at(const Vec3& w) const { return atIndex(index(w)); }

double LinearSampler::atIndex(const Vec3& x) const {
  // Beyond one voxel outside the grid every neighbour is outside (NaN fails every test too).
  if (!(x[0] > -1 && x[1] > -1 && x[2] > -1 && x[0] < dims_[0] && x[1] < dims_[1] &&
        x[2] < dims_[2]))
    return outside_;
  return dispatchScalar(volume_.scalarType(), const_cast<void*>(volume_.data()),
                        [&](auto* p) { return interpolate(p, x); });
}

}  // namespace viren::grid
