#include "viren/core/ImageGeometry.h"

#include "viren/core/Vec3.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace viren {

// 0 for any non-positive dimension, so callers can use "voxelCount() <= 0" as "empty grid".
std::int64_t ImageGeometry::voxelCount() const {
  for (auto d : dimensions)
    if (d <= 0) return 0;
  return dimensions[0] * dimensions[1] * dimensions[2];
}

// world = origin + D * diag(spacing) * index, in LPS mm; D's columns are the directions of
// the grid axes (ITK/DICOM convention), so spacing scales columns, not rows.
Vec3 ImageGeometry::indexToWorld(const Vec3& index) const {
  Vec3 w = origin;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) w[r] += direction[r * 3 + c] * spacing[c] * index[c];
  return w;
}

Vec3 ImageGeometry::worldToIndex(const Vec3& world) const {
  // D is orthonormal in valid geometries, but oblique headers are often slightly off: invert the
  // full matrix so indexToWorld(worldToIndex(p)) == p holds for any non-singular direction.
  Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[r * 3 + c] = direction[r * 3 + c] * spacing[c];
  const Mat3 inv = inverse(m);
  const Vec3 d{world[0] - origin[0], world[1] - origin[1], world[2] - origin[2]};
  return matVec(inv, d);
}

// The voxel whose centre is nearest; may lie outside the grid (check with contains()).
Index3 ImageGeometry::worldToNearestIndex(const Vec3& world) const {
  const Vec3 ci = worldToIndex(world);
  return {static_cast<std::int64_t>(std::llround(ci[0])),
          static_cast<std::int64_t>(std::llround(ci[1])),
          static_cast<std::int64_t>(std::llround(ci[2]))};
}

bool ImageGeometry::contains(const Index3& index) const {
  for (int a = 0; a < 3; ++a)
    if (index[a] < 0 || index[a] >= dimensions[a]) return false;
  return true;
}

// Voxels are cells of width 1 around their centres, so the grid covers [-0.5, n - 0.5] on
// each axis. The negated test also rejects NaN.
bool ImageGeometry::containsContinuous(const Vec3& index) const {
  for (int a = 0; a < 3; ++a)
    if (!(index[a] >= -0.5 && index[a] <= dimensions[a] - 0.5)) return false;
  return true;
}

Vec3 ImageGeometry::axisDirection(int axis) const {
  return {direction[0 * 3 + axis], direction[1 * 3 + axis], direction[2 * 3 + axis]};
}

// The grid axis whose direction has the largest component along world axis `worldAxis`
// (row `worldAxis` of D): e.g. which voxel axis runs head to foot in an oblique scan.
int ImageGeometry::gridAxisClosestTo(int worldAxis) const {
  int best = 0;
  double bestAbs = -1;
  for (int c = 0; c < 3; ++c) {
    const double a = std::abs(direction[worldAxis * 3 + c]);
    if (a > bestAbs) {
      bestAbs = a;
      best = c;
    }
  }
  return best;
}

// The eight corner voxel centres (not the outer cell faces), bit n of the index picking the
// low or high end on each axis.
std::array<Vec3, 8> ImageGeometry::worldCorners() const {
  std::array<Vec3, 8> out;
  for (int n = 0; n < 8; ++n) {
    Vec3 idx{(n & 1) ? double(dimensions[0] - 1) : 0.0, (n & 2) ? double(dimensions[1] - 1) : 0.0,
             (n & 4) ? double(dimensions[2] - 1) : 0.0};
    out[n] = indexToWorld(idx);
  }
  return out;
}

Vec3 ImageGeometry::worldCenter() const {
  return indexToWorld(
      {(dimensions[0] - 1) / 2.0, (dimensions[1] - 1) / 2.0, (dimensions[2] - 1) / 2.0});
}

// A readable reason, or "" when valid. Readers call it on what a header says, so a
// malformed file is rejected with a message before anything divides by its spacing or
// inverts its direction matrix.
std::string ImageGeometry::validate() const {
  std::ostringstream why;
  for (int a = 0; a < 3; ++a) {
    if (dimensions[a] <= 0) {
      why << "dimension " << a << " is " << dimensions[a] << " (must be positive)";
      return why.str();
    }
    if (!(std::isfinite(spacing[a]) && spacing[a] > 0)) {
      why << "spacing " << a << " is " << spacing[a] << " mm (must be positive and finite)";
      return why.str();
    }
    if (!std::isfinite(origin[a])) return "origin is not finite";
  }
  for (double d : direction)
    if (!std::isfinite(d)) return "direction matrix is not finite";
  // D^T D = I within 1e-3: loose enough for the rounding in real scanner headers (oblique
  // directions written with six decimals), strict enough to catch a shear or a scaled axis.
  const Mat3 dtd = matMul(transpose(direction), direction);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (std::abs(dtd[r * 3 + c] - (r == c ? 1.0 : 0.0)) > 1e-3)
        return "direction matrix is not orthonormal";
  return {};
}

// Gram-Schmidt on the columns, in axis order: the first axis keeps its direction, the
// others are made orthogonal to it. Repairs headers that are only slightly off.
void ImageGeometry::orthonormalizeDirection() {
  Vec3 cols[3];
  for (int c = 0; c < 3; ++c) cols[c] = axisDirection(c);
  for (int c = 0; c < 3; ++c) {
    for (int p = 0; p < c; ++p) {
      const double d = dot(cols[c], cols[p]);
      for (int r = 0; r < 3; ++r) cols[c][r] -= d * cols[p][r];
    }
    const double n = std::sqrt(dot(cols[c], cols[c]));
    if (n > 0)
      for (int r = 0; r < 3; ++r) cols[c][r] /= n;
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) direction[r * 3 + c] = cols[c][r];
}

// Relative tolerance for origin and spacing (absolute below 1 mm), absolute for the unit
// direction cosines; dimensions must match exactly.
bool ImageGeometry::approxEquals(const ImageGeometry& o, double tol) const {
  if (dimensions != o.dimensions) return false;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(origin[a] - o.origin[a]) > tol * std::max(1.0, std::abs(origin[a]))) return false;
    if (std::abs(spacing[a] - o.spacing[a]) > tol * std::max(1.0, spacing[a])) return false;
  }
  for (int i = 0; i < 9; ++i)
    if (std::abs(direction[i] - o.direction[i]) > tol) return false;
  return true;
}

// Mat3 is row-major: element (r, c) at r * 3 + c.
Mat3 matMul(const Mat3& a, const Mat3& b) {
  Mat3 m{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) m[r * 3 + c] += a[r * 3 + k] * b[k * 3 + c];
  return m;
}

Vec3 matVec(const Mat3& a, const Vec3& v) {
  return {a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
          a[6] * v[0] + a[7] * v[1] + a[8] * v[2]};
}

Mat3 transpose(const Mat3& a) { return {a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]}; }

double determinant(const Mat3& a) {
  return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
         a[2] * (a[3] * a[7] - a[4] * a[6]);
}

// Adjugate over determinant: exact enough for 3x3 direction*spacing matrices, and no
// dependency on a linear algebra library.
Mat3 inverse(const Mat3& a) {
  const double det = determinant(a);
  if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
    throw std::invalid_argument("singular 3x3 matrix");
  const double id = 1.0 / det;
  return {(a[4] * a[8] - a[5] * a[7]) * id, (a[2] * a[7] - a[1] * a[8]) * id,
          (a[1] * a[5] - a[2] * a[4]) * id, (a[5] * a[6] - a[3] * a[8]) * id,
          (a[0] * a[8] - a[2] * a[6]) * id, (a[2] * a[3] - a[0] * a[5]) * id,
          (a[3] * a[7] - a[4] * a[6]) * id, (a[1] * a[6] - a[0] * a[7]) * id,
          (a[0] * a[4] - a[1] * a[3]) * id};
}

// Three letters, one per grid axis, naming the patient direction the axis points towards
// (e.g. "LPS" for a plain axial CT, "LPI" when the slices go from head to foot).
std::string orientationCode(const ImageGeometry& g) {
  // LPS: +x = Left, +y = Posterior, +z = Superior.
  static const char pos[3] = {'L', 'P', 'S'};
  static const char neg[3] = {'R', 'A', 'I'};
  std::string code;
  for (int c = 0; c < 3; ++c) {
    const Vec3 d = g.axisDirection(c);
    int best = 0;
    for (int r = 1; r < 3; ++r)
      if (std::abs(d[r]) > std::abs(d[best])) best = r;
    code += d[best] >= 0 ? pos[best] : neg[best];
  }
  return code;
}

}  // namespace viren
