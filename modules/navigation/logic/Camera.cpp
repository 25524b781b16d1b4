#include "viren/nav/Camera.h"

#include <algorithm>
#include <cmath>

#include "viren/core/Error.h"

namespace viren::nav {

// Gram-Schmidt: `up` loses its component along the view, so any up that is not parallel to it
// works. The thresholds only catch degenerate input (zero or parallel vectors), scaled to the
// length of `up` so a long up vector is judged by its direction.
Camera Camera::looking(const dvec3& eye, const dvec3& forward, const dvec3& up) {
  const double fl = glm::length(forward);
  if (!(fl > 1e-12)) throw Error("camera: the view direction is zero");
  const dvec3 f = forward / fl;
  dvec3 u = up - glm::dot(up, f) * f;
  const double ul = glm::length(u);
  if (!(ul > 1e-9 * std::max(1.0, glm::length(up))))
    throw Error("camera: the up vector is parallel to the view direction");
  u /= ul;
  const dvec3 r = glm::cross(f, u);
  // Columns: camera x (right), y (up), z (backward: the camera looks along -z).
  const glm::dmat3 m(r, u, -f);
  Camera c;
  c.position = eye;
  // quat_cast of an orthonormal matrix is a unit quaternion up to rounding; normalising keeps the
  // drift out of every later product.
  c.orientation = glm::normalize(glm::quat_cast(m));
  return c;
}

Camera Camera::lookAt(const dvec3& eye, const dvec3& target, const dvec3& up) {
  // target - eye is normalised in looking(), so the distance to the target does not matter.
  return looking(eye, target - eye, up);
}

void Camera::toLookAt(dvec3& eye, dvec3& target, dvec3& upOut) const {
  eye = position;
  // forward() is a unit vector, so the target lies 1 mm ahead; any point on the view ray would
  // do for a look-at.
  target = position + forward();
  upOut = up();
}

// Rotations about the camera's own axes are multiplied on the right (q * r): the axis is given in
// camera space, and q maps camera to world. Multiplying on the left would turn about world axes.
void Camera::yaw(double a) {
  // Positive about +y turns the view from -z towards -x, i.e. to the left (Camera.h).
  orientation = glm::normalize(orientation * glm::angleAxis(a, dvec3(0, 1, 0)));
}
void Camera::pitch(double a) {
  // Positive about +x turns -z towards +y: the view looks up.
  orientation = glm::normalize(orientation * glm::angleAxis(a, dvec3(1, 0, 0)));
}
void Camera::roll(double a) {
  // A negative angle about the view direction (-z) is a positive one about +z: the camera's x turns
  // towards y, so the image content turns clockwise for the viewer, as Camera.h states.
  orientation = glm::normalize(orientation * glm::angleAxis(-a, dvec3(0, 0, -1)));
}

// Camera axes to world: z here is forward, i.e. the camera's -z.
void Camera::moveLocal(const dvec3& d) { position += d.x * right() + d.y * up() + d.z * forward(); }

dquat Camera::fromYawPitchRoll(const dquat& reference, const YawPitchRoll& ypr) {
  // The same order as yawPitchRoll() reads back: yaw, then pitch, then roll, each about the axes
  // already turned by the previous ones (intrinsic rotations).
  dquat q = reference * glm::angleAxis(ypr.yaw, dvec3(0, 1, 0));
  q = q * glm::angleAxis(ypr.pitch, dvec3(1, 0, 0));
  q = q * glm::angleAxis(-ypr.roll, dvec3(0, 0, -1));
  return glm::normalize(q);
}

YawPitchRoll Camera::yawPitchRoll(const dquat& reference) const {
  // The relative rotation is R = Ry(yaw) Rx(pitch) Rz(roll) in camera axes, so (row, column):
  // R12 = -sin(pitch), R02 / R22 = tan(yaw), R10 / R11 = tan(roll). GLM indexes m[column][row].
  const glm::dmat3 m = glm::mat3_cast(glm::inverse(reference) * orientation);
  YawPitchRoll out;
  // Clamped because rounding can push |m| a hair past 1, where asin would give NaN.
  out.pitch = std::asin(std::clamp(-m[2][1], -1.0, 1.0));
  out.yaw = std::atan2(m[2][0], m[2][2]);
  out.roll = std::atan2(m[0][1], m[1][1]);
  return out;
}

}  // namespace viren::nav
