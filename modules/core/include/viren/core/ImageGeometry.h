#pragma once
/// \file ImageGeometry.h
/// World geometry of a voxel grid: the one place where index <-> world conversion lives.
/// World coordinates are DICOM patient coordinates (LPS, millimetres).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace viren {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  ///< row-major 3x3; column c is the world direction of axis c
using Index3 = std::array<std::int64_t, 3>;

/// Dimensions, origin, spacing and direction of a 3D grid.
/// world = origin + D * diag(spacing) * index, where column c of D is the unit world direction of
/// grid axis c (i, j, k). Spacing is always positive; mirrored axes live in D.
struct ImageGeometry {
  std::array<std::int64_t, 3> dimensions{0, 0, 0};
  Vec3 origin{0, 0, 0};
  Vec3 spacing{1, 1, 1};
  Mat3 direction{1, 0, 0, 0, 1, 0, 0, 0, 1};

  /// Number of voxels (0 when any dimension is 0).
  std::int64_t voxelCount() const;

  /// World position (LPS mm) of a continuous index.
  Vec3 indexToWorld(const Vec3& index) const;
  /// Continuous index of a world position (LPS mm).
  Vec3 worldToIndex(const Vec3& world) const;
  /// Nearest voxel index of a world position (may be outside the grid).
  Index3 worldToNearestIndex(const Vec3& world) const;
  /// True when the integer index lies inside the grid.
  bool contains(const Index3& index) const;
  /// True when the continuous index lies within [-0.5, dim - 0.5] on every axis.
  bool containsContinuous(const Vec3& index) const;

  /// World direction (unit) of grid axis `axis`.
  Vec3 axisDirection(int axis) const;
  /// Grid axis whose world direction is closest to the world axis `worldAxis` (0=x,1=y,2=z).
  int gridAxisClosestTo(int worldAxis) const;
  /// Corners of the grid's voxel-centre box in world coordinates (8 points).
  std::array<Vec3, 8> worldCorners() const;
  /// World position of the grid centre.
  Vec3 worldCenter() const;

  /// Checks that spacing is positive and finite, direction orthonormal within tolerance and
  /// dimensions positive. Returns an empty string when valid, otherwise the reason.
  std::string validate() const;

  /// Replace the direction by the nearest orthonormal matrix (Gram-Schmidt on its columns).
  void orthonormalizeDirection();

  bool operator==(const ImageGeometry& o) const = default;
  /// Equality within tolerances (mm for origin, relative for spacing, absolute for direction).
  bool approxEquals(const ImageGeometry& o, double tol = 1e-5) const;
};

/// 3x3 helpers (row-major).
Mat3 matMul(const Mat3& a, const Mat3& b);
Vec3 matVec(const Mat3& a, const Vec3& v);
Mat3 transpose(const Mat3& a);
/// Inverse of a general 3x3 matrix; throws std::invalid_argument when singular.
Mat3 inverse(const Mat3& a);
double determinant(const Mat3& a);

/// Anatomical orientation code of the grid axes, e.g. "LPS" or "RAI" (each letter: the patient
/// direction the axis points to, for the closest world axis).
std::string orientationCode(const ImageGeometry& g);

}  // namespace viren
