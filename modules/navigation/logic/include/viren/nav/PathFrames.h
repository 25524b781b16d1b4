#pragma once
/// \file PathFrames.h
/// Camera frames along a path (world mm): rotation-minimising frames by the double reflection
/// method (Wang, Juettler, Zheng and Liu, ACM TOG 27(1), 2008), so the frame is transported along
/// the path without twist: the view never rolls or flips on its own, also where the path runs
/// parallel to a fixed axis (a Frenet frame flips at inflections and is undefined on straight
/// parts; a fixed "up" flips where the path passes it).

#include <vector>

#include "viren/nav/Camera.h"

namespace viren::nav {

struct PathFrame {
  double s = 0;         ///< arc length from the first point, mm
  dvec3 position{0.0};  ///< world mm
  dvec3 tangent{0.0};   ///< unit, towards increasing s
  dvec3 normal{0.0};    ///< unit, orthogonal to the tangent: the camera's up
};

class PathFrames {
 public:
  /// Frames at the path's points (consecutive duplicates dropped). The first normal is
  /// `preferredUp` (default +z, superior in LPS) made orthogonal to the first tangent, or another
  /// axis where it is parallel. Throws viren::Error for fewer than two distinct points.
  explicit PathFrames(const std::vector<Vec3>& pointsMm, const dvec3& preferredUp = dvec3(0, 0, 1));

  double length() const { return frames_.back().s; }
  const std::vector<PathFrame>& frames() const { return frames_; }
  /// The frame at arc length s (clamped to [0, length]): position interpolated linearly, the
  /// frame rotated between the two neighbouring frames (slerp) so it stays orthonormal.
  PathFrame at(double s) const;
  /// Camera at s looking along the path (direction +1) or back along it (-1), up = the normal.
  Camera cameraAt(double s, int direction = 1) const;
  /// Arc length of the path point nearest to `p` (projection on the polyline's segments).
  double nearestS(const dvec3& p) const;

 private:
  std::vector<PathFrame> frames_;
};

}  // namespace viren::nav
