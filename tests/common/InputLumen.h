#pragma once
// Synthetic lumens for the input chain's tests and benchmark: a straight tube on an oblique,
// anisotropic grid and a bent tube (an arc of a torus), each a binary mask with its centre line as
// the path and the mask's clearance (nav::MaskClearance). The masks are analytic (distance to the
// centre line), so they are built in milliseconds.

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <vector>

#include "viren/core/Volume.h"
#include "viren/nav/Navigation.h"
#include "viren/nav/PathFrames.h"

namespace viren::input::test {

struct InputLumen {
  std::shared_ptr<Volume> mask;
  std::shared_ptr<const nav::PathFrames> path;
  std::shared_ptr<const nav::Clearance> clearance;
  double radiusMm = 0;

  /// `distance`: world point -> distance to the centre line, mm.
  InputLumen(const ImageGeometry& g, const std::vector<Vec3>& centre, double radius,
             const std::function<double(const Vec3&)>& distance)
      : radiusMm(radius) {
    mask = std::make_shared<Volume>(g, ScalarType::UInt8);
    auto* m = mask->dataAs<std::uint8_t>();
    for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
      for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
        for (std::int64_t i = 0; i < g.dimensions[0]; ++i)
          m[i + g.dimensions[0] * (j + g.dimensions[1] * k)] =
              distance(g.indexToWorld({double(i), double(j), double(k)})) <= radius;
    path = std::make_shared<nav::PathFrames>(centre);
    clearance = std::make_shared<nav::MaskClearance>(*mask);
  }
};

/// A straight tube of radius 5 mm along world x from x = 0 to 60 mm (the path from 2 to 58 mm),
/// on 0.7 x 0.8 x 0.9 mm voxels whose grid is turned 30 degrees about z.
inline const InputLumen& straightTube() {
  static const InputLumen lumen = [] {
    ImageGeometry g;
    const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
    g.direction = {c, -s, 0, s, c, 0, 0, 0, 1};
    g.spacing = {0.7, 0.8, 0.9};
    g.dimensions = {100, 60, 16};
    g.origin = {12, -37.2, -7};  // grid coordinates (u, v) = (-8.2, -38.2) there
    std::vector<Vec3> centre;
    for (int i = 0; i <= 56; ++i) centre.push_back({2.0 + i, 0, 0});
    return InputLumen(g, centre, 5, [](const Vec3& p) {
      const double x = std::clamp(p[0], 0.0, 60.0);
      return std::hypot(p[0] - x, p[1], p[2]);
    });
  }();
  return lumen;
}

/// A tube of radius 4 mm bent along three quarters of a circle of radius 20 mm in the x-y plane
/// (centre at the origin, from angle 0 to 270 degrees), on 0.8 x 0.75 x 0.9 mm voxels.
inline const InputLumen& bentTube() {
  static const InputLumen lumen = [] {
    constexpr double kR = 20, kArc = 1.5 * std::numbers::pi;
    ImageGeometry g;
    g.spacing = {0.8, 0.75, 0.9};
    g.dimensions = {62, 66, 12};
    g.origin = {-25, -25, -5};
    std::vector<Vec3> centre;
    for (int i = 0; i <= 300; ++i) {
      const double a = kArc * i / 300.0;
      centre.push_back({kR * std::cos(a), kR * std::sin(a), 0});
    }
    return InputLumen(g, centre, 4, [](const Vec3& p) {
      double a = std::atan2(p[1], p[0]);
      if (a < 0) a += 2 * std::numbers::pi;
      if (a > kArc) a = a - kArc < 2 * std::numbers::pi - a ? kArc : 0;  // the nearer end
      const Vec3 q{kR * std::cos(a), kR * std::sin(a), 0};
      return std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
    });
  }();
  return lumen;
}

}  // namespace viren::input::test
