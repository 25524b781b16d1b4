#pragma once
// Tube phantoms for the coverage tests: a tube along world z (radius 10 mm) with an optional
// annular or partial fold (a ridge of the wall reaching in towards the axis) and an optional
// polyp (a sphere of tissue on the wall), rasterised on a grid that may be anisotropic, rotated
// and mirrored (the measurement tests' grids); the wall is surface::extractSurface's mesh.

#include <cmath>
#include <memory>

#include "../measurement/MeasurePhantoms.h"
#include "viren/coverage/Coverage.h"
#include "viren/surface/Surface.h"

namespace viren::coverage::test {

using measure::test::Grid;

struct TubeSpec {
  double radius = 10;
  double halfLength = 30;  ///< the tube runs over |z| <= halfLength
  bool fold = false;
  double foldInnerRadius = 4;  ///< the fold reaches in to this radius
  double foldHalfThickness = 1.5;
  double foldHalfAngleDeg = 180;  ///< 180: annular; less: a crescent about +x
  bool polyp = false;
  Vec3 polypCentre{8.5, 0, 5};
  double polypRadius = 2.5;
};

inline bool inLumen(const TubeSpec& s, const Vec3& w) {
  const double r = std::hypot(w[0], w[1]);
  if (r > s.radius || std::abs(w[2]) > s.halfLength) return false;
  if (s.fold && std::abs(w[2]) <= s.foldHalfThickness && r >= s.foldInnerRadius) {
    const double angle = std::abs(std::atan2(w[1], w[0])) * 180 / 3.14159265358979323846;
    if (angle <= s.foldHalfAngleDeg) return false;
  }
  if (s.polyp && distance(w, s.polypCentre) <= s.polypRadius) return false;
  return true;
}

inline Volume tubeMask(const TubeSpec& s, Grid grid, double spacing = 0.5) {
  ImageGeometry g = measure::test::phantomGeometry(grid, 2 * s.radius + 4, 2 * s.halfLength + 4);
  if (grid == Grid::Isotropic) {
    // A finer isotropic grid than the measurement tests' (the folds are thin).
    g.spacing = {spacing, spacing, spacing};
    const Vec3 size{2 * s.radius + 4, 2 * s.radius + 4, 2 * s.halfLength + 4};
    for (int a = 0; a < 3; ++a)
      g.dimensions[a] = static_cast<std::int64_t>(std::ceil(size[a] / spacing)) + 1;
    g.origin = {-(g.dimensions[0] - 1) * spacing / 2, -(g.dimensions[1] - 1) * spacing / 2,
                -(g.dimensions[2] - 1) * spacing / 2};
  }
  Volume v(g, ScalarType::UInt8);
  std::uint8_t* p = v.dataAs<std::uint8_t>();
  const auto& d = g.dimensions;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        p[i + d[0] * (j + d[1] * k)] =
            inLumen(s, g.indexToWorld({double(i), double(j), double(k)})) ? 1 : 0;
  return v;
}

struct Wall {
  vtkSmartPointer<vtkPolyData> mesh;
  std::shared_ptr<const WallMesh> wall;
  std::unique_ptr<VisibilityRenderer> renderer;
};

inline Wall tubeWall(const TubeSpec& s, Grid grid = Grid::Isotropic, double spacing = 0.5) {
  Wall w;
  w.mesh = surface::extractSurface(tubeMask(s, grid, spacing)).mesh;
  w.wall = std::make_shared<WallMesh>(wallMeshFrom(w.mesh));
  w.renderer = std::make_unique<VisibilityRenderer>(w.wall);
  return w;
}

/// The straight path along the axis, 2 mm inside each end.
inline std::vector<Vec3> axisPath(const TubeSpec& s, double inset = 2) {
  std::vector<Vec3> path;
  for (double z = -s.halfLength + inset; z <= s.halfLength - inset + 1e-9; z += 1)
    path.push_back({0, 0, z});
  return path;
}

/// Seen fraction of the area of the triangles `select` picks.
template <class F>
double seenFraction(const WallMesh& wall, const std::vector<std::uint8_t>& seen, F&& select) {
  double total = 0, shown = 0;
  for (std::size_t t = 0; t < wall.size(); ++t) {
    if (!select(t)) continue;
    total += wall.areaMm2[t];
    if (seen[t] != 0) shown += wall.areaMm2[t];
  }
  return total > 0 ? shown / total : -1;
}

}  // namespace viren::coverage::test
