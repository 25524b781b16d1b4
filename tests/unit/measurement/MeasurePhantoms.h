#pragma once
// Tube phantoms with analytic cross-sections for the measurement tests: a straight tube along
// the world z axis, its radius in the two in-plane directions given as functions of z (a circle,
// an ellipse, a Gaussian narrowing), rasterised (voxel centre inside = 1) on a grid that may be
// anisotropic, rotated and mirrored, so the tube runs obliquely through the grid.

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>

#include "viren/core/ImageGeometry.h"
#include "viren/core/Volume.h"

namespace viren::measure::test {

enum class Grid { Isotropic, Anisotropic, Oblique, ObliqueMirrored };

inline const char* gridName(Grid g) {
  switch (g) {
    case Grid::Isotropic:
      return "isotropic";
    case Grid::Anisotropic:
      return "anisotropic";
    case Grid::Oblique:
      return "oblique";
    default:
      return "oblique-mirrored";
  }
}

/// A grid of about `extentMm` (x, y) by `lengthMm` (z) centred on the world origin.
inline ImageGeometry phantomGeometry(Grid kind, double extentMm, double lengthMm) {
  ImageGeometry g;
  g.spacing = kind == Grid::Isotropic ? Vec3{0.8, 0.8, 0.8} : Vec3{0.7, 0.9, 1.6};
  if (kind == Grid::Oblique || kind == Grid::ObliqueMirrored) {
    const double a = 0.5, b = 0.35;  // radians about z, then about x: not a multiple of 90
    const Mat3 rz{std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
    const Mat3 rx{1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b)};
    g.direction = matMul(rx, rz);
    if (kind == Grid::ObliqueMirrored)
      for (int r = 0; r < 3; ++r) g.direction[r * 3 + 1] = -g.direction[r * 3 + 1];
    // A rotated box must still hold the tube: make it a cube of the larger extent.
    extentMm = lengthMm = std::max(extentMm, lengthMm) * 1.25;
  }
  const Vec3 size{extentMm, extentMm, lengthMm};
  for (int a = 0; a < 3; ++a)
    g.dimensions[a] = static_cast<std::int64_t>(std::ceil(size[a] / g.spacing[a])) + 1;
  // Origin such that the grid's centre is the world origin.
  Vec3 half{};
  for (int a = 0; a < 3; ++a) half[a] = (g.dimensions[a] - 1) * g.spacing[a] / 2;
  const Vec3 r = matVec(g.direction, half);
  g.origin = {-r[0], -r[1], -r[2]};
  return g;
}

/// 0/1 mask: voxel centres (x, y, z) with (x / a(z))^2 + (y / b(z))^2 <= 1 and |z| <= zMax.
inline Volume ellipticTube(const ImageGeometry& g, const std::function<double(double)>& a,
                           const std::function<double(double)>& b, double zMax) {
  Volume v(g, ScalarType::UInt8);
  std::uint8_t* p = v.dataAs<std::uint8_t>();
  const auto& d = g.dimensions;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        const double x = w[0] / a(w[2]), y = w[1] / b(w[2]);
        p[i + d[0] * (j + d[1] * k)] = (x * x + y * y <= 1 && std::abs(w[2]) <= zMax) ? 1 : 0;
      }
  return v;
}

}  // namespace viren::measure::test
