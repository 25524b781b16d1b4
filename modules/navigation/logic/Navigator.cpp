/// \file Navigator.cpp
/// The four navigation modes on top of the tested primitives (Autopilot, GuidedNavigator,
/// ManualNavigator, constrainMove).
#include "viren/nav/Navigator.h"

#include <algorithm>
#include <cmath>

#include "viren/core/Error.h"

namespace viren::nav {

namespace {
/// Half a turn about the camera's up (camera space: +y up): reversing turns the view round.
dquat halfTurnAboutUp() { return glm::angleAxis(M_PI, dvec3(0, 1, 0)); }
}  // namespace

// Planned navigation trusts the path and manual flight without collision goes anywhere; only the
// modes that keep the camera inside the lumen need the field, which is computed in the background
// from the lumen mask and may still be missing.
bool modeNeedsClearance(NavigationMode mode, bool collision) {
  return mode == NavigationMode::GuidedOnPath || mode == NavigationMode::GuidedSoft ||
         (mode == NavigationMode::Manual && collision);
}

// The context's path is checked here once, so the navigators below can dereference it freely.
std::unique_ptr<Navigator> makeNavigator(NavigationMode mode, const NavigatorContext& context,
                                         const Camera& from, int direction) {
  if (!context.path) throw Error("navigation: there is no path");
  switch (mode) {
    case NavigationMode::Planned:
      return std::make_unique<PlannedNavigator>(context, from, direction);
    case NavigationMode::GuidedOnPath:
      return std::make_unique<GuidedOnPathNavigator>(context, from, direction);
    case NavigationMode::GuidedSoft:
      return std::make_unique<GuidedSoftNavigator>(context, from, direction);
    case NavigationMode::Manual:
      return std::make_unique<ManualFlightNavigator>(context, from, direction);
  }
  // Unreachable for the enumerators above; it keeps a cast integer from returning nothing.
  throw Error("navigation: unknown mode");
}

// Reuses GuidedNavigator's search (first admissible point at construction, then outwards from s in
// recentre) rather than a second copy of it; only its position is wanted.
dvec3 pathPointKeepingClearance(const NavigatorContext& context, double s) {
  GuidedNavigator::Options o;
  o.minClearanceMm = context.minClearanceMm;
  GuidedNavigator g(context.path, context.clearance, o);  // throws when no path point keeps it
  g.jumpTo(s);
  return g.camera().position;
}

// --- planned ------------------------------------------------------------------------------------

PlannedNavigator::PlannedNavigator(const NavigatorContext& context, const Camera& from,
                                   int direction)
    : Navigator(direction), path_(context.path), autopilot_(context.path) {
  // At the nearest path point; the view keeps its turn relative to the path frame there.
  autopilot_.setDirection(direction_);
  autopilot_.setPosition(path_->nearestS(from.position));
  // viewOffset_ is the view relative to the path frame (frame^-1 * view, GLM quaternions compose
  // right to left), so place() can reapply it to whatever frame the autopilot reaches.
  const Camera frame = autopilot_.camera();
  viewOffset_ = glm::normalize(glm::inverse(frame.orientation) * from.orientation);
  place();
}

// Planned navigation does not consult the clearance: the path is trusted to run inside the lumen
// (the paper's planned mode replays a precomputed centreline).
void PlannedNavigator::place() {
  camera_ = autopilot_.camera();
  camera_.orientation = glm::normalize(camera_.orientation * viewOffset_);
}

void PlannedNavigator::step(double mm) {
  autopilot_.step(mm);
  place();
}

void PlannedNavigator::move(const dvec3& mm) {
  // On the path: only the part along the path's direction counts.
  const dvec3 world = mm.x * camera_.right() + mm.y * camera_.up() + mm.z * camera_.forward();
  // Autopilot::step multiplies by the direction again, so the two factors cancel and the camera
  // moves the way the user's move points along the tangent, whichever way it travels.
  step(glm::dot(world, path_->at(autopilot_.position()).tangent) * direction_);
}

void PlannedNavigator::turn(double yaw, double pitch, double roll) {
  camera_.yaw(yaw);
  camera_.pitch(pitch);
  camera_.roll(roll);
  // The reference is the path frame without the old offset (autopilot_.camera()), not camera_.
  viewOffset_ = glm::normalize(glm::inverse(autopilot_.camera().orientation) * camera_.orientation);
}

void PlannedNavigator::reverse() {
  // The path frame turns round with the direction; the view's turn relative to it is kept.
  direction_ = -direction_;
  autopilot_.reverse();
  place();
}

// A jump is a fresh start at s: the header promises a view along the path, so the turn is dropped.
void PlannedNavigator::jumpTo(double s) {
  autopilot_.setPosition(s);
  viewOffset_ = dquat(1, 0, 0, 0);
  place();
}

// --- guided -------------------------------------------------------------------------------------

namespace {
// Only the mode and the minimum clearance come from the context; pull, comfort and push keep
// GuidedNavigator's defaults.
GuidedNavigator::Options guidedOptions(const NavigatorContext& c, GuidedNavigator::Mode mode) {
  GuidedNavigator::Options o;
  o.mode = mode;
  o.minClearanceMm = c.minClearanceMm;
  return o;
}
}  // namespace

GuidedModeNavigator::GuidedModeNavigator(const NavigatorContext& context, const Camera& from,
                                         int direction, GuidedNavigator::Mode mode)
    : Navigator(direction),
      path_(context.path),
      guided_(context.path, context.clearance, guidedOptions(context, mode)) {
  // GuidedNavigator's constructor placed the camera at the first admissible path point; this moves
  // it next to where the previous mode left it and keeps that view direction.
  guided_.jumpTo(path_->nearestS(from.position));
  guided_.setOrientation(from.orientation);
}

void GuidedModeNavigator::reverse() {
  // The half turn is applied on the right, i.e. about the camera's own up, not the world's.
  direction_ = -direction_;
  guided_.setOrientation(guided_.camera().orientation * halfTurnAboutUp());
}

void GuidedModeNavigator::jumpTo(double s) {
  guided_.jumpTo(s);
  guided_.setOrientation(path_->cameraAt(guided_.pathPosition(), direction_).orientation);
}

// --- manual -------------------------------------------------------------------------------------

ManualFlightNavigator::ManualFlightNavigator(const NavigatorContext& context, const Camera& from,
                                             int direction)
    : Navigator(direction), context_(context) {
  // Collision without a clearance field cannot be enforced: this navigator then flies freely
  // rather than refusing to start (NavigationController asks for the field beforehand).
  const bool collision = context_.collision && context_.clearance;
  context_.collision = collision;
  Camera start = from;
  if (collision && context_.clearance->at(start.position) < context_.minClearanceMm) {
    // Off the lumen (keyframes, a loaded pose): start from the nearest path point, or the
    // nearest one that keeps the clearance.
    const double s = context_.path->nearestS(from.position);
    start.position = context_.path->at(s).position;
    if (context_.clearance->at(start.position) < context_.minClearanceMm)
      start.position = pathPointKeepingClearance(context_, s);
  }
  place(start);
}

void ManualFlightNavigator::place(const Camera& c) {
  // Built first, swapped in only when it accepted the pose: a refused pose keeps the camera.
  auto next = std::make_unique<ManualNavigator>(c, context_.clearance, context_.minClearanceMm,
                                                context_.collision);
  manual_ = std::move(next);
  updatePathPosition();
}

// A step aims at the path point mm further on from the nearest one, in a straight line; with
// collision it stops at the wall like any other move.
void ManualFlightNavigator::step(double mm) {
  const double s = std::clamp(s_ + direction_ * mm, 0.0, context_.path->length());
  Camera c = manual_->camera();
  const dvec3 to = context_.path->at(s).position;
  c.position = context_.collision
                   ? constrainMove(*context_.clearance, c.position, to, context_.minClearanceMm)
                   : to;
  place(c);
}

// The nearest path point follows the free camera so that a later step or a mode change starts
// from the right place on the path.
void ManualFlightNavigator::move(const dvec3& localMm) {
  manual_->move(localMm);
  updatePathPosition();
}

void ManualFlightNavigator::turn(double yaw, double pitch, double roll) {
  manual_->turn(yaw, pitch, roll);
}

// Same as the guided modes' half turn about the camera's up: yaw by pi.
void ManualFlightNavigator::reverse() {
  direction_ = -direction_;
  manual_->turn(M_PI, 0, 0);
}

// cameraAt gives the path frame's view in the travel direction; only the position may have to
// move to a point that keeps the clearance, the view stays along the path.
void ManualFlightNavigator::jumpTo(double s) {
  s = std::clamp(s, 0.0, context_.path->length());
  Camera c = context_.path->cameraAt(s, direction_);
  if (context_.collision && context_.clearance->at(c.position) < context_.minClearanceMm)
    c.position = pathPointKeepingClearance(context_, s);
  place(c);
}

}  // namespace viren::nav
