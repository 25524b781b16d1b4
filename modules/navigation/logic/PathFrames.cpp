#include "viren/nav/PathFrames.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "viren/core/Error.h"

namespace viren::nav {

namespace {

// The camera rotation of a frame, for slerp between frames: a quaternion interpolates the whole
// frame at once and stays orthonormal, which interpolating the vectors would not.
dquat frameQuat(const dvec3& t, const dvec3& n) {
  // Camera axes: x right = t x n, y up = n, z = -t (the camera looks along the tangent).
  const glm::dmat3 m(glm::cross(t, n), n, -t);
  return glm::normalize(glm::quat_cast(m));
}

}  // namespace

// Consecutive duplicates (a centreline often repeats a voxel centre) would give a zero-length
// segment, i.e. an undefined tangent and a division by zero in the reflections below.
PathFrames::PathFrames(const std::vector<Vec3>& pointsMm, const dvec3& preferredUp) {
  std::vector<dvec3> p;
  for (const auto& q : pointsMm) {
    const dvec3 v = toGlm(q);
    if (p.empty() || glm::length(v - p.back()) > 1e-9) p.push_back(v);
  }
  if (p.size() < 2) throw Error("the path needs at least two distinct points");
  const std::size_t n = p.size();
  // Tangents: of each segment, averaged at inner points (unit).
  std::vector<dvec3> t(n);
  // The average of the incoming and outgoing segment directions: a central-difference tangent that
  // changes smoothly at the polyline's corners.
  for (std::size_t i = 0; i < n; ++i) {
    const dvec3 a = i > 0 ? glm::normalize(p[i] - p[i - 1]) : glm::normalize(p[1] - p[0]);
    const dvec3 b = i + 1 < n ? glm::normalize(p[i + 1] - p[i]) : a;
    dvec3 m = a + b;
    t[i] = glm::length(m) > 1e-9 ? glm::normalize(m) : b;  // a hairpin: the next segment's
  }
  // First normal: preferredUp orthogonalised, else the world axis least parallel to t0.
  dvec3 r0 = preferredUp - glm::dot(preferredUp, t[0]) * t[0];
  // Superior (+z in LPS) by default, so the first view of a craniocaudal organ is upright; the
  // fallback axis only applies when the path starts along that axis.
  if (glm::length(r0) < 1e-6) {
    const dvec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double best = 2;
    for (const dvec3& ax : axes)
      if (std::abs(glm::dot(ax, t[0])) < best) best = std::abs(glm::dot(ax, t[0])), r0 = ax;
    r0 = r0 - glm::dot(r0, t[0]) * t[0];
  }
  r0 = glm::normalize(r0);
  frames_.resize(n);
  frames_[0] = {0.0, p[0], t[0], r0};
  // Double reflection (Wang et al.), one segment at a time: reflect the frame in the bisector plane
  // of the chord, then in the plane that maps the reflected tangent onto the next tangent. Two
  // reflections make a rotation without twist about the tangent: the normal rolls no more than
  // the path forces it to.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const dvec3 v1 = p[i + 1] - p[i];
    // Reflection R1 in the plane bisecting the chord v1, applied to the normal and the tangent.
    const double c1 = glm::dot(v1, v1);
    const dvec3 rL = frames_[i].normal - (2.0 / c1) * glm::dot(v1, frames_[i].normal) * v1;
    const dvec3 tL = t[i] - (2.0 / c1) * glm::dot(v1, t[i]) * v1;
    const dvec3 v2 = t[i + 1] - tL;
    const double c2 = glm::dot(v2, v2);
    // Reflection R2 maps the reflected tangent onto the next tangent; when they coincide (a
    // straight part) R2 is the identity.
    dvec3 r = c2 > 1e-18 ? rL - (2.0 / c2) * glm::dot(v2, rL) * v2 : rL;
    r = glm::normalize(r - glm::dot(r, t[i + 1]) * t[i + 1]);  // against rounding drift
    frames_[i + 1] = {frames_[i].s + std::sqrt(c1), p[i + 1], t[i + 1], r};
  }
}

PathFrame PathFrames::at(double s) const {
  s = std::clamp(s, 0.0, length());
  // Binary search for the segment containing s, by arc length.
  const auto it = std::upper_bound(frames_.begin(), frames_.end(), s,
                                   [](double v, const PathFrame& f) { return v < f.s; });
  if (it == frames_.begin()) return frames_.front();
  if (it == frames_.end()) return frames_.back();
  const PathFrame& a = *(it - 1);
  const PathFrame& b = *it;
  // u in [0, 1) along the segment [a, b]; b.s > a.s because duplicates were dropped.
  const double u = (s - a.s) / (b.s - a.s);
  const dquat q = glm::slerp(frameQuat(a.tangent, a.normal), frameQuat(b.tangent, b.normal), u);
  PathFrame f;
  f.s = s;
  f.position = a.position + u * (b.position - a.position);
  f.tangent = q * dvec3(0, 0, -1);
  f.normal = q * dvec3(0, 1, 0);
  return f;
}

Camera PathFrames::cameraAt(double s, int direction) const {
  const PathFrame f = at(s);
  // Up is the transported normal in both directions: reversing turns the view round the up axis and
  // does not flip the image.
  return Camera::looking(f.position, direction >= 0 ? f.tangent : -f.tangent, f.normal);
}

double PathFrames::nearestS(const dvec3& p) const {
  double best = std::numeric_limits<double>::infinity(), bestS = 0;
  // Projection on every segment: linear in the path's points, cheap next to a rendered frame
  // for the few calls a command or a tick makes.
  for (std::size_t i = 0; i + 1 < frames_.size(); ++i) {
    const dvec3 a = frames_[i].position, b = frames_[i + 1].position;
    const dvec3 ab = b - a;
    const double u = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    const double d = glm::length(p - (a + u * ab));
    if (d < best) best = d, bestS = frames_[i].s + u * (frames_[i + 1].s - frames_[i].s);
  }
  return bestS;
}

}  // namespace viren::nav
