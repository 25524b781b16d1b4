#pragma once
// The CLI contract tests' input masks: a grid in world LPS mm (sizes, spacing, origin, direction)
// and a raw uint8 NRRD of it written by hand, so the tests do not go through the project's own
// writer.
#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace viren::test {

struct TestGrid {
  using P3 = std::array<double, 3>;
  int nx = 1, ny = 1, nz = 1;
  P3 spacing{1, 1, 1};
  P3 origin{0, 0, 0};
  std::array<double, 9> dir{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< row-major; column a = axis a
  /// World position of voxel (i, j, k).
  P3 world(double i, double j, double k) const {
    const P3 v{i * spacing[0], j * spacing[1], k * spacing[2]};
    return {origin[0] + dir[0] * v[0] + dir[1] * v[1] + dir[2] * v[2],
            origin[1] + dir[3] * v[0] + dir[4] * v[1] + dir[5] * v[2],
            origin[2] + dir[6] * v[0] + dir[7] * v[1] + dir[8] * v[2]};
  }
};

/// Writes `v` (nx * ny * nz voxels, i fastest) as a raw uint8 NRRD with the grid's geometry.
inline void writeRawNrrdU8(const std::string& path, const TestGrid& g,
                           const std::vector<unsigned char>& v) {
  std::ofstream f(path, std::ios::binary);
  char dirs[256];
  std::snprintf(dirs, sizeof dirs, "(%.10f,%.10f,%.10f) (%.10f,%.10f,%.10f) (%.10f,%.10f,%.10f)",
                g.dir[0] * g.spacing[0], g.dir[3] * g.spacing[0], g.dir[6] * g.spacing[0],
                g.dir[1] * g.spacing[1], g.dir[4] * g.spacing[1], g.dir[7] * g.spacing[1],
                g.dir[2] * g.spacing[2], g.dir[5] * g.spacing[2], g.dir[8] * g.spacing[2]);
  f << "NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\nsizes: " << g.nx << " "
    << g.ny << " " << g.nz << "\nspace directions: " << dirs
    << "\nkinds: domain domain domain\nendian: little\nencoding: raw\nspace origin: ("
    << g.origin[0] << "," << g.origin[1] << "," << g.origin[2] << ")\n\n";
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size()));
}

}  // namespace viren::test
