#pragma once
/// \file Vec3.h
/// Vector arithmetic on viren::Vec3 (world LPS mm, or unit directions), header-only; the type
/// itself is declared in ImageGeometry.h.

#include <cmath>

#include "viren/core/ImageGeometry.h"

namespace viren {

inline Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
/// Euclidean distance of two world positions (mm).
inline double distance(const Vec3& a, const Vec3& b) { return norm(sub(a, b)); }
/// Whether every coordinate is a finite number (no NaN, no infinity).
inline bool isFinite(const Vec3& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

}  // namespace viren
