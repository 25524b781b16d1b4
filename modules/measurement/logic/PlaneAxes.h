#pragma once
/// \file PlaneAxes.h
/// Private to the measurement logic: the in-plane axis of a cross-section or a CPR's sampling
/// direction, from a hint made orthogonal to the path's direction.

#include <cmath>

#include "viren/core/Vec3.h"

namespace viren::measure::detail {

/// `hint` made orthogonal to the unit `axis` and normalised; where the hint lies (nearly) along
/// the axis, the world x axis (or y, when the axis is near x) made orthogonal instead.
inline Vec3 unitAcross(const Vec3& hint, const Vec3& axis) {
  Vec3 u = sub(hint, scale(axis, dot(hint, axis)));
  if (!(norm(u) > 1e-6)) {
    const Vec3 world = std::abs(axis[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    u = sub(world, scale(axis, dot(world, axis)));
  }
  return scale(u, 1 / norm(u));
}

}  // namespace viren::measure::detail
