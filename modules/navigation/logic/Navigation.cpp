#include "viren/nav/Navigation.h"

#include <algorithm>
#include <cmath>

#include "viren/core/Error.h"
#include "viren/grid/DistanceTransform.h"

namespace viren::nav {

// ---------------------------------------------------------------------------------------------
// Clearance
// ---------------------------------------------------------------------------------------------

// The clearance field is computed once per lumen mask (it is the expensive part: one exact EDT),
// and then queried many times per navigation command, so everything at() needs is precomputed.
MaskClearance::MaskClearance(const Volume& mask) : geometry_(mask.geometry()) {
  if (geometry_.voxelCount() <= 0 || !mask.data()) throw Error("clearance: the mask is empty");
  // The lumen's bounding box with two voxels of wall around it (clamped to the grid): the
  // distances inside it are those of the whole grid, at a fraction of the memory and time.
  const std::optional<IndexBox> box = objectBox(mask, 2);
  if (!box) throw Error("clearance: the mask has no lumen voxels");
  const Volume cropped = cropObjectMask(mask, *box);
  geometry_ = cropped.geometry();
  const auto& d = geometry_.dimensions;
  const auto* c = cropped.dataAs<std::uint8_t>();
  mask_.assign(c, c + geometry_.voxelCount());
  // The transform measures the distance to the nearest nonzero voxel, so the feature is the wall
  // (the background), not the lumen. Spacing is enough: the direction matrix only rotates the grid
  // and leaves distances unchanged.
  std::vector<std::uint8_t> background(mask_.size());
  for (std::size_t v = 0; v < mask_.size(); ++v) background[v] = !mask_[v];
  distance_.resize(mask_.size());
  grid::squaredDistanceTransform(background.data(), {d[0], d[1], d[2]}, geometry_.spacing,
                                 distance_.data());
  // Outside the grid is wall too: bound by the distance to the grid's edge (the crop's edges lie
  // beyond its wall margin, so the bound changes nothing there).
  // Indices are voxel indices of the cropped grid; i + 1 is the distance in voxels from centre i to
  // the virtual wall voxel just outside the grid at index -1 (likewise d - i at the far side).
  const Vec3& s = geometry_.spacing;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const double b = std::min({static_cast<double>(std::min(i + 1, d[0] - i)) * s[0],
                                   static_cast<double>(std::min(j + 1, d[1] - j)) * s[1],
                                   static_cast<double>(std::min(k + 1, d[2] - k)) * s[2]});
        float& r = distance_[static_cast<std::size_t>(i + d[0] * (j + d[1] * k))];
        r = static_cast<float>(std::sqrt(std::min(static_cast<double>(r), b * b)));
      }
}

// Trilinear interpolation of the distance (mm) at a world LPS point, so the clearance varies
// smoothly between voxel centres and the Soft push's finite-difference gradient is usable.
double MaskClearance::at(const dvec3& p) const {
  const auto& d = geometry_.dimensions;
  const Vec3 ci = geometry_.worldToIndex({p.x, p.y, p.z});
  const Index3 nearest = geometry_.worldToNearestIndex({p.x, p.y, p.z});
  // A point whose nearest voxel is outside the crop or is wall is outside the lumen: 0, whatever
  // the interpolation of the neighbours would give, so a move can never end inside the wall.
  if (!geometry_.contains(nearest)) return 0.0;
  if (!mask_[static_cast<std::size_t>(nearest[0] + d[0] * (nearest[1] + d[1] * nearest[2]))])
    return 0.0;
  std::int64_t i0[3];
  double f[3];
  // The lower corner of the interpolation cell, kept one voxel below the last index so the upper
  // corner exists; an axis with a single voxel has no second corner (f = 0).
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(ci[a], 0.0, static_cast<double>(d[a] - 1));
    i0[a] = std::min<std::int64_t>(static_cast<std::int64_t>(std::floor(c)),
                                   std::max<std::int64_t>(d[a] - 2, 0));
    f[a] = d[a] > 1 ? c - static_cast<double>(i0[a]) : 0.0;
  }
  double v = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1;
    std::int64_t idx[3];
    for (int a = 0; a < 3; ++a) {
      const int bit = (corner >> a) & 1;
      idx[a] = std::min(i0[a] + bit, d[a] - 1);
      w *= bit ? f[a] : 1 - f[a];
    }
    if (w > 0)
      v += w * distance_[static_cast<std::size_t>(idx[0] + d[0] * (idx[1] + d[1] * idx[2]))];
  }
  return v;
}

// Samples the segment at most every sampleMm (floored at 1 micrometre so a zero sample size cannot
// loop forever): checking only `to` would let a long step jump across a wall thinner than the step.
dvec3 constrainMove(const Clearance& c, const dvec3& from, const dvec3& to, double minClearance,
                    double sampleMm) {
  if (c.at(from) < minClearance) return from;
  const double len = glm::length(to - from);
  const int steps = std::max(1, static_cast<int>(std::ceil(len / std::max(sampleMm, 1e-3))));
  dvec3 last = from;
  for (int i = 1; i <= steps; ++i) {
    const dvec3 p = from + (to - from) * (static_cast<double>(i) / steps);
    if (c.at(p) < minClearance) return last;
    last = p;
  }
  return to;
}

// ---------------------------------------------------------------------------------------------
// Planned navigation
// ---------------------------------------------------------------------------------------------

Autopilot::Autopilot(std::shared_ptr<const PathFrames> path) : path_(std::move(path)) {
  if (!path_) throw Error("autopilot: no path");
}

// NaN fails the comparison too, so it is refused with the negative speeds.
void Autopilot::setSpeed(double v) {
  if (!(v >= 0)) throw Error("autopilot: the speed must not be negative");
  speed_ = v;
}

void Autopilot::setDirection(int d) { direction_ = d >= 0 ? 1 : -1; }

void Autopilot::setPosition(double s) { s_ = std::clamp(s, 0.0, path_->length()); }

void Autopilot::step(double mm) { setPosition(s_ + direction_ * mm); }

bool Autopilot::atEnd() const { return direction_ > 0 ? s_ >= path_->length() : s_ <= 0.0; }

// Stops at the end it runs into rather than wrapping or bouncing: the user decides whether to
// reverse (NavigationController::toggleAutopilot reverses before starting again).
void Autopilot::advance(double seconds) {
  if (!playing_ || !(seconds > 0)) return;
  step(speed_ * seconds);
  if (atEnd()) playing_ = false;
}

// Catmull-Rom rather than linear interpolation so the camera's velocity is continuous through the
// keys; the missing neighbours at the two end segments are mirrored (p0 = 2 p1 - p2), which keeps
// the spline passing through every key.
Camera interpolateKeyframes(const std::vector<Keyframe>& keys, double time) {
  if (keys.empty()) throw Error("keyframes: none stored");
  if (keys.size() == 1 || time <= keys.front().time) return keys.front().camera;
  if (time >= keys.back().time) return keys.back().camera;
  std::size_t i = 0;
  // Linear search for the segment: a stored tour has a handful of keys, a binary search buys
  // nothing. i stops at the last segment so keys[i + 1] always exists.
  while (i + 2 < keys.size() && keys[i + 1].time <= time) ++i;
  const Keyframe& a = keys[i];
  const Keyframe& b = keys[i + 1];
  const double span = b.time - a.time;
  const double u = span > 0 ? (time - a.time) / span : 0.0;
  const dvec3 p1 = a.camera.position, p2 = b.camera.position;
  const dvec3 p0 = i > 0 ? keys[i - 1].camera.position : 2.0 * p1 - p2;
  const dvec3 p3 = i + 2 < keys.size() ? keys[i + 2].camera.position : 2.0 * p2 - p1;
  const double u2 = u * u, u3 = u2 * u;
  Camera c;
  c.position = 0.5 * ((2.0 * p1) + (-p0 + p2) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u2 +
                      (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * u3);
  // q and -q are the same rotation; without flipping one, slerp may take the long way round (a
  // rotation by more than 180 degrees) between two poses that differ only a little.
  dquat qa = a.camera.orientation, qb = b.camera.orientation;
  if (glm::dot(qa, qb) < 0) qb = -qb;  // the shorter arc
  c.orientation = glm::normalize(glm::slerp(qa, qb, u));
  return c;
}

// ---------------------------------------------------------------------------------------------
// Guided navigation
// ---------------------------------------------------------------------------------------------

GuidedNavigator::GuidedNavigator(std::shared_ptr<const PathFrames> path,
                                 std::shared_ptr<const Clearance> lumen, const Options& options)
    : path_(std::move(path)), lumen_(std::move(lumen)), options_(options) {
  if (!path_ || !lumen_) throw Error("guided navigation: a path and a lumen are needed");
  // The path's ends may run closer to the wall than the minimum clearance; a half-millimetre
  // search step is fine next to the minimum clearances in use (0.5 to 1 mm by default).
  // Start at the first path point that keeps the clearance.
  double s = 0;
  const double len = path_->length();
  while (s < len && lumen_->at(path_->at(s).position) < options_.minClearanceMm)
    s = std::min(len, s + 0.5);  // the last step lands on the end point, which is tried too
  if (lumen_->at(path_->at(s).position) < options_.minClearanceMm)
    throw Error("guided navigation: no point of the path keeps the minimum clearance");
  placeOnPath(s);
}

// The camera is the path frame at s turned by relative_, so a turn the user made is carried along
// the path instead of being undone at the next step (OnPath keeps its view relative to the path).
void GuidedNavigator::placeOnPath(double s) {
  s_ = s;
  const PathFrame f = path_->at(s);
  const Camera frame = Camera::looking(f.position, f.tangent, f.normal);
  camera_.position = f.position;
  camera_.orientation = glm::normalize(frame.orientation * relative_);
}

void GuidedNavigator::alongPath(double mm) {
  if (options_.mode == Mode::OnPath) {
    // Walk in small steps, stopping before a path point that would break the clearance.
    const double target = std::clamp(s_ + mm, 0.0, path_->length());
    // 0.25 mm matches constrainMove's default sampling: the same wall resolution in both modes.
    const double step = 0.25 * (target > s_ ? 1 : -1);
    double s = s_;
    while ((step > 0 && s < target) || (step < 0 && s > target)) {
      const double next = step > 0 ? std::min(target, s + step) : std::max(target, s + step);
      if (lumen_->at(path_->at(next).position) < options_.minClearanceMm) break;
      s = next;
    }
    placeOnPath(s);
    return;
  }
  // Soft: the move follows the tangent at the nearest path point, from wherever the camera is; it
  // may leave the path, so the wall check is done on the straight segment, not on path points.
  const PathFrame f = path_->at(path_->nearestS(camera_.position));
  const dvec3 to = constrainMove(*lumen_, camera_.position, camera_.position + mm * f.tangent,
                                 options_.minClearanceMm);
  camera_.position = to;
  s_ = path_->nearestS(to);
}

void GuidedNavigator::move(const dvec3& local) {
  // Camera axes to world: x right, y up, z forward (forward() is the camera's -z in VTK/OpenGL
  // convention).
  const dvec3 world =
      local.x * camera_.right() + local.y * camera_.up() + local.z * camera_.forward();
  if (options_.mode == Mode::OnPath) {
    // Only the component along the path's tangent counts: a sideways key press does nothing rather
    // than moving the camera off the path.
    alongPath(glm::dot(world, path_->at(s_).tangent));
    return;
  }
  // Soft: the user's move, the pull towards the nearest path point and the push from the walls
  // (down the clearance's gradient where it is below the comfort distance); then constrained.
  dvec3 p = camera_.position + world;
  const PathFrame f = path_->at(path_->nearestS(p));
  p += options_.pull * (f.position - p);
  const double c = lumen_->at(p);
  if (c > 0 && c < options_.comfortMm) {
    // Central differences with a 0.25 mm step (a fraction of a typical CT voxel); the gradient of
    // the distance field points away from the nearest wall.
    const double h = 0.25;
    const dvec3 g{lumen_->at(p + dvec3(h, 0, 0)) - lumen_->at(p - dvec3(h, 0, 0)),
                  lumen_->at(p + dvec3(0, h, 0)) - lumen_->at(p - dvec3(0, h, 0)),
                  lumen_->at(p + dvec3(0, 0, h)) - lumen_->at(p - dvec3(0, 0, h))};
    if (glm::length(g) > 1e-9) p += options_.push * (options_.comfortMm - c) * glm::normalize(g);
  }
  camera_.position = constrainMove(*lumen_, camera_.position, p, options_.minClearanceMm);
  s_ = path_->nearestS(camera_.position);
}

// Yaw, pitch and roll are about the camera's own axes (Camera.h); the resulting turn is stored
// relative to the path frame so that OnPath keeps it while the position moves on.
void GuidedNavigator::turn(double yaw, double pitch, double roll) {
  camera_.yaw(yaw);
  camera_.pitch(pitch);
  camera_.roll(roll);
  const PathFrame f = path_->at(s_);
  const Camera frame = Camera::looking(f.position, f.tangent, f.normal);
  relative_ = glm::normalize(glm::inverse(frame.orientation) * camera_.orientation);
}

void GuidedNavigator::setOrientation(const dquat& orientation) {
  camera_.orientation = glm::normalize(orientation);
  const PathFrame f = path_->at(s_);
  const Camera frame = Camera::looking(f.position, f.tangent, f.normal);
  relative_ = glm::normalize(glm::inverse(frame.orientation) * camera_.orientation);
}

void GuidedNavigator::jumpTo(double s) {
  // The turn relative to the path frame survives the jump: recentre() clears it to find the
  // position.
  const dquat keep = relative_;
  recentre(std::clamp(s, 0.0, path_->length()));
  relative_ = keep;
  placeOnPath(s_);
}

void GuidedNavigator::recentre() { recentre(path_->nearestS(camera_.position)); }

void GuidedNavigator::recentre(double s) {
  relative_ = dquat(1, 0, 0, 0);
  // Searching outwards in half-millimetre steps on both sides finds the closest admissible point;
  // when none does, the camera stays at s.
  // The nearest path point keeps the clearance (the guided start did); if not, the closest that
  // does.
  if (lumen_->at(path_->at(s).position) < options_.minClearanceMm) {
    for (double d = 0.5; d < path_->length(); d += 0.5) {
      if (s + d <= path_->length() &&
          lumen_->at(path_->at(s + d).position) >= options_.minClearanceMm) {
        s += d;
        break;
      }
      if (s - d >= 0 && lumen_->at(path_->at(s - d).position) >= options_.minClearanceMm) {
        s -= d;
        break;
      }
    }
  }
  placeOnPath(s);
}

// ---------------------------------------------------------------------------------------------
// Manual navigation
// ---------------------------------------------------------------------------------------------

ManualNavigator::ManualNavigator(const Camera& start, std::shared_ptr<const Clearance> lumen,
                                 double minClearanceMm, bool collision)
    : camera_(start),
      lumen_(std::move(lumen)),
      minClearance_(minClearanceMm),
      collision_(collision) {
  // Without collision the lumen may be null: free flight is allowed anywhere, even outside the
  // body.
  if (collision_ && (!lumen_ || lumen_->at(start.position) < minClearance_))
    throw Error("manual navigation: the start is not inside the lumen with the minimum clearance");
}

// Free flight: the translation in camera axes; with collision the move is cut at the last sample
// that keeps the minimum clearance instead of being refused outright.
void ManualNavigator::move(const dvec3& local) {
  const dvec3 to = camera_.position + local.x * camera_.right() + local.y * camera_.up() +
                   local.z * camera_.forward();
  camera_.position =
      collision_ && lumen_ ? constrainMove(*lumen_, camera_.position, to, minClearance_) : to;
}

void ManualNavigator::turn(double yaw, double pitch, double roll) {
  camera_.yaw(yaw);
  camera_.pitch(pitch);
  camera_.roll(roll);
}

}  // namespace viren::nav
