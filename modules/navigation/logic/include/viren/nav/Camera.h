#pragma once
/// \file Camera.h
/// The endoscope camera: a position in world LPS mm and an orientation quaternion (GLM, double),
/// the rotation from camera space to world space. Camera space follows VTK/OpenGL: the camera
/// looks along -z, +y is up, +x is right.

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "viren/core/ImageGeometry.h"

namespace viren::nav {

using dvec3 = glm::dvec3;
using dquat = glm::dquat;

// One vector type per layer: module APIs and the study speak viren::Vec3 (world LPS mm); the
// camera maths inside navigation and rendering is GLM's, converted only at that boundary.
inline dvec3 toGlm(const Vec3& v) { return {v[0], v[1], v[2]}; }
inline Vec3 fromGlm(const dvec3& v) { return {v.x, v.y, v.z}; }

/// Yaw (about the reference up), pitch (about the reference right), roll (about the reference
/// forward), radians, applied in that order.
struct YawPitchRoll {
  double yaw = 0, pitch = 0, roll = 0;
};

struct Camera {
  dvec3 position{0.0};
  dquat orientation{1.0, 0.0, 0.0, 0.0};

  dvec3 forward() const { return orientation * dvec3(0, 0, -1); }
  dvec3 up() const { return orientation * dvec3(0, 1, 0); }
  dvec3 right() const { return orientation * dvec3(1, 0, 0); }

  /// Camera at `eye` looking at `target` with `up` (projected to be orthogonal to the view).
  /// Throws viren::Error when eye == target or up is parallel to the view direction.
  static Camera lookAt(const dvec3& eye, const dvec3& target, const dvec3& up);
  /// Camera at `eye` looking along `forward` with `up` (same rules).
  static Camera looking(const dvec3& eye, const dvec3& forward, const dvec3& up);
  /// The look-at form: (eye, a point 1 mm ahead, up).
  void toLookAt(dvec3& eye, dvec3& target, dvec3& upOut) const;

  /// Rotations about the camera's own axes (radians; positive yaw turns left, positive pitch
  /// looks up, positive roll turns the image clockwise as seen by the viewer).
  void yaw(double radians);
  void pitch(double radians);
  void roll(double radians);
  /// Moves by `delta` given in camera axes (x right, y up, z forward), mm.
  void moveLocal(const dvec3& delta);

  /// The orientation relative to `reference` as yaw, pitch, roll; fromYawPitchRoll inverts it.
  YawPitchRoll yawPitchRoll(const dquat& reference) const;
  static dquat fromYawPitchRoll(const dquat& reference, const YawPitchRoll& ypr);
};

}  // namespace viren::nav
