#pragma once
// Synthetic phantoms with a known true lumen for the segmentation tests.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "viren/core/Volume.h"

namespace viren::segtest {

/// A straight tube piece: capsule from a to b (world mm) with radius r.
struct Capsule {
  Vec3 a, b;
  double r;
};

inline double capsuleDistance(const Vec3& p, const Capsule& c) {
  Vec3 ab{c.b[0] - c.a[0], c.b[1] - c.a[1], c.b[2] - c.a[2]};
  Vec3 ap{p[0] - c.a[0], p[1] - c.a[1], p[2] - c.a[2]};
  const double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  double t = len2 > 0 ? (ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  double d2 = 0;
  for (int r = 0; r < 3; ++r) {
    const double x = ap[r] - t * ab[r];
    d2 += x * x;
  }
  return std::sqrt(d2) - c.r;
}

struct Phantom {
  Volume image;  // int16 HU
  Volume truth;  // uint8 0/1: voxel centre inside the lumen
  Vec3 seed;     // world mm, inside the lumen
};

/// A CT-like branching airway: a trachea (radius 7 mm) entering from the top of the volume and
/// splitting into two main bronchi (radius 4.5 mm) that split again, in soft tissue (40 HU),
/// lumen -1000 HU, partial volume at the wall (linear coverage over one voxel), Gaussian noise.
inline Phantom airwayPhantom(double noiseSigma = 45, unsigned seed = 7,
                             const ImageGeometry* geometry = nullptr) {
  ImageGeometry g;
  if (geometry) {
    g = *geometry;
  } else {
    g.dimensions = {80, 70, 90};
    g.spacing = {0.8, 0.85, 1.2};
    g.origin = {-32, -29, -50};
  }
  // Centrelines in world mm (z up: superior).
  const double zTop = 70, zBif = 15;
  const Vec3 bif{0, 0, zBif};
  const Vec3 left{-16, 2, -12}, right{15, -2, -15};
  std::vector<Capsule> tubes = {
      {{0, 0, zTop}, bif, 7.0},    {bif, left, 4.5},
      {bif, right, 4.5},           {left, {-22, 6, -40}, 3.5},
      {left, {-10, -8, -45}, 3.0}, {right, {24, 4, -42}, 3.5},
  };
  Phantom p{Volume(g, ScalarType::Int16), Volume(g, ScalarType::UInt8), {0, 0, 40}};
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noiseSigma);
  auto* img = p.image.dataAs<std::int16_t>();
  auto* tr = p.truth.dataAs<std::uint8_t>();
  const double h = (g.spacing[0] + g.spacing[1] + g.spacing[2]) / 3.0;
  std::int64_t n = 0;
  for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
    for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
      for (std::int64_t i = 0; i < g.dimensions[0]; ++i, ++n) {
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        double d = 1e9;
        for (const auto& c : tubes) d = std::min(d, capsuleDistance(w, c));
        const double f = std::clamp(0.5 - d / h, 0.0, 1.0);
        const double hu = -1000.0 * f + 40.0 * (1 - f) + noise(rng);
        img[n] = static_cast<std::int16_t>(std::lround(std::clamp(hu, -1024.0, 3000.0)));
        tr[n] = d <= 0;
      }
  return p;
}

/// A uint8 volume with the given geometry, filled by f(i, j, k) -> value.
template <typename F>
Volume makeMask(const ImageGeometry& g, F&& f) {
  Volume v(g, ScalarType::UInt8);
  auto* m = v.dataAs<std::uint8_t>();
  std::int64_t n = 0;
  for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
    for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
      for (std::int64_t i = 0; i < g.dimensions[0]; ++i) m[n++] = f(i, j, k);
  return v;
}

/// An int16 volume with the given geometry, filled by f(i, j, k) -> HU.
template <typename F>
Volume makeImage(const ImageGeometry& g, F&& f) {
  Volume v(g, ScalarType::Int16);
  auto* m = v.dataAs<std::int16_t>();
  std::int64_t n = 0;
  for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
    for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
      for (std::int64_t i = 0; i < g.dimensions[0]; ++i)
        m[n++] = static_cast<std::int16_t>(f(i, j, k));
  return v;
}

inline ImageGeometry testGrid(std::int64_t nx, std::int64_t ny, std::int64_t nz,
                              Vec3 spacing = {1, 1, 1}, Vec3 origin = {0, 0, 0}) {
  ImageGeometry g;
  g.dimensions = {nx, ny, nz};
  g.spacing = spacing;
  g.origin = origin;
  return g;
}

/// An oblique, mirrored direction: rotation by `degrees` about z, x mirrored.
inline Mat3 obliqueDirection(double degrees = 25) {
  const double a = degrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
  return {-c, -s, 0, -s, c, 0, 0, 0, 1};
}

inline std::uint8_t at(const Volume& m, std::int64_t i, std::int64_t j, std::int64_t k) {
  const auto& d = m.geometry().dimensions;
  return m.dataAs<std::uint8_t>()[i + d[0] * (j + d[1] * k)];
}

inline double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace viren::segtest
