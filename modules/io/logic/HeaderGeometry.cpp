#include "viren/io/HeaderGeometry.h"

#include <algorithm>
#include <cmath>

#include "viren/core/Error.h"
#include "viren/io/HeaderText.h"

namespace viren::io {

// The bounds reject what no scanner writes: an origin beyond 1e12 mm or a spacing outside
// (1e-9, 1e9) mm only comes from garbage or crafted headers, and would make the later
// index/world arithmetic lose all precision.
void checkAndCleanGeometry(ImageGeometry& g, const std::string& format, std::string* warning) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(g.origin[a]) || std::fabs(g.origin[a]) > 1e12)
      throw IoError(format + ": the origin is not a finite position");
    const double s = g.spacing[a];
    if (!std::isfinite(s) || s < 1e-9 || s > 1e9)
      throw IoError(format + ": voxel spacing " + formatDouble(s) + " of axis " +
                    std::to_string(a) + " is not a usable size in mm");
  }
  Mat3& d = g.direction;
  for (double v : d)
    if (!std::isfinite(v)) throw IoError(format + ": the direction matrix is not finite");
  for (int c = 0; c < 3; ++c) {
    const double n = std::sqrt(d[c] * d[c] + d[3 + c] * d[3 + c] + d[6 + c] * d[6 + c]);
    if (!(n > 1e-12))
      throw IoError(format + ": direction of axis " + std::to_string(c) + " is zero");
    for (int r = 0; r < 3; ++r) d[r * 3 + c] /= n;
  }
  // With unit columns, |det| is the volume of the parallelepiped they span: near 0 means two
  // axes (almost) coincide, which no orthogonalisation can repair.
  const double det = d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) +
                     d[2] * (d[3] * d[7] - d[4] * d[6]);
  if (!(std::fabs(det) > 1e-6))
    throw IoError(format + ": the axis directions are parallel (the direction matrix is singular)");
  double worst = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      worst = std::max(worst, std::fabs(d[a] * d[b] + d[3 + a] * d[3 + b] + d[6 + a] * d[6 + b]));
  // Orthonormal already (up to rounding): keep the header's values untouched.
  if (worst < 1e-12) return;
  // Nearest orthonormal matrix (polar decomposition by Newton iteration: X <- (X + X^-T) / 2).
  Mat3 x = d;
  for (int it = 0; it < 60; ++it) {
    const double dt = x[0] * (x[4] * x[8] - x[5] * x[7]) - x[1] * (x[3] * x[8] - x[5] * x[6]) +
                      x[2] * (x[3] * x[7] - x[4] * x[6]);
    if (!(std::fabs(dt) > 1e-300)) break;
    // inverse transpose = cofactor matrix / det
    Mat3 cof{x[4] * x[8] - x[5] * x[7], x[5] * x[6] - x[3] * x[8], x[3] * x[7] - x[4] * x[6],
             x[2] * x[7] - x[1] * x[8], x[0] * x[8] - x[2] * x[6], x[1] * x[6] - x[0] * x[7],
             x[1] * x[5] - x[2] * x[4], x[2] * x[3] - x[0] * x[5], x[0] * x[4] - x[1] * x[3]};
    double change = 0;
    for (int i = 0; i < 9; ++i) {
      const double nx = 0.5 * (x[i] + cof[i] / dt);
      change = std::max(change, std::fabs(nx - x[i]));
      x[i] = nx;
    }
    if (change < 1e-15) break;
  }
  d = x;
  // Cosines up to 1e-4 are decimal rounding of the header text and are fixed silently; larger
  // ones mean a sheared grid, which VirEn cannot represent, so the user is told.
  if (worst > 1e-4 && warning)
    *warning = "the axis directions were not perpendicular (largest cosine " + formatDouble(worst) +
               "); replaced by the nearest orthonormal directions";
}

// The caller runs checkAndCleanGeometry on the result: this only splits the matrix.
ImageGeometry geometryFromAffine(const std::array<double, 12>& m,
                                 const std::array<std::int64_t, 3>& dims,
                                 const std::string& format) {
  ImageGeometry g;
  g.dimensions = dims;
  for (int c = 0; c < 3; ++c) {
    const double x = m[c], y = m[4 + c], z = m[8 + c];
    const double n = std::sqrt(x * x + y * y + z * z);
    if (!std::isfinite(n) || !(n > 0))
      throw IoError(format + ": the voxel-to-world matrix has a zero or invalid column " +
                    std::to_string(c));
    g.spacing[c] = n;
    g.direction[c] = x / n;
    g.direction[3 + c] = y / n;
    g.direction[6 + c] = z / n;
  }
  g.origin = {m[3], m[7], m[11]};
  return g;
}

}  // namespace viren::io
