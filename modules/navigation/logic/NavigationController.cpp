/// \file NavigationController.cpp
/// Mode switching, the autopilot and keyframe ticks, and the commands routed to the current
/// Navigator; the listener hears of every camera and state change.
#include "viren/nav/NavigationController.h"

#include <algorithm>
#include <cmath>
#include <exception>

namespace viren::nav {

void NavigationController::cameraChanged() {
  if (listener_.cameraChanged) listener_.cameraChanged();
}
void NavigationController::stateChanged() {
  if (listener_.stateChanged) listener_.stateChanged();
}
void NavigationController::failed(const std::string& message) {
  if (listener_.failed) listener_.failed(message);
}

void NavigationController::setPath(std::shared_ptr<const PathFrames> path) {
  running_ = false;
  keys_.clear();  // poses along another path
  navigator_.reset();
  clearance_.reset();
  path_ = std::move(path);
  mode_ = NavigationMode::Planned;
  direction_ = 1;
  s_ = 0;
  if (!path_) {  // commands do nothing without a path
    camera_ = Camera{};
    return;
  }
  camera_ = path_->cameraAt(0, 1);
  navigator_ = makeNavigator(NavigationMode::Planned, context(), camera_, direction_);
  navigator_->jumpTo(0);  // exactly along the path (no rounding of the view offset)
  camera_ = navigator_->camera();
}

void NavigationController::rebuild(NavigationMode m) {
  navigator_ = makeNavigator(m, context(), camera_, direction_);
  sync();
}

void NavigationController::sync() {
  camera_ = navigator_->camera();
  s_ = navigator_->pathPosition();
  cameraChanged();
}

void NavigationController::setPose(const Camera& c) {
  camera_ = c;
  if (path_) s_ = path_->nearestS(c.position);
  cameraChanged();
}

template <typename F>
void NavigationController::command(F&& f) {
  try {
    f(*navigator_);
  } catch (const std::exception& e) {
    failed(e.what());
    return;  // the navigator kept its camera
  }
  sync();
}

void NavigationController::setMode(NavigationMode m) {
  if (!path_) {
    failed("There is no path to navigate along: compute a centerline or open a PATH.json.");
    stateChanged();
    return;
  }
  if (needsClearance(m) && !clearance_) {
    failed("This mode needs the lumen's collision field, which is not there yet.");
    stateChanged();
    return;
  }
  try {
    rebuild(m);
  } catch (const std::exception& e) {
    failed(e.what());
    stateChanged();
    return;
  }
  mode_ = m;
  stateChanged();
}

void NavigationController::setCollision(bool on) {
  if (on == collision_) return;
  if (on && !clearance_) {
    failed("Collision needs the lumen's collision field, which is not there yet.");
    stateChanged();
    return;
  }
  interruptKeyframes();
  const bool before = collision_;
  collision_ = on;
  if (mode_ == NavigationMode::Manual && path_) {
    try {
      rebuild(NavigationMode::Manual);
    } catch (const std::exception& e) {
      collision_ = before;  // the navigator kept the old setting
      failed(e.what());
    }
  }
  stateChanged();
}

void NavigationController::setSpeed(double v) {
  v = std::clamp(v, kMinSpeed, kMaxSpeed);
  if (v == speed_) return;
  speed_ = v;
  stateChanged();
}

void NavigationController::interruptKeyframes() {
  if (keys_.playing()) stopAutopilot();
}

void NavigationController::move(const dvec3& localMm) {
  interruptKeyframes();
  if (!navigator_) return;
  command([&](Navigator& n) { n.move(localMm); });
}

void NavigationController::turn(double yaw, double pitch, double roll) {
  interruptKeyframes();
  if (!navigator_) return;
  command([&](Navigator& n) { n.turn(yaw, pitch, roll); });
}

void NavigationController::stepAlongPath(double mm) {
  if (!navigator_) return;
  interruptKeyframes();
  command([&](Navigator& n) { n.step(mm); });
}

void NavigationController::reverse() {
  interruptKeyframes();
  direction_ = -direction_;
  if (navigator_) command([](Navigator& n) { n.reverse(); });
  stateChanged();
}

void NavigationController::jumpTo(double s) {
  interruptKeyframes();
  if (!navigator_) return;
  command([&](Navigator& n) { n.jumpTo(std::clamp(s, 0.0, path_->length())); });
}

void NavigationController::jumpToNearest(const dvec3& world) {
  if (path_) jumpTo(path_->nearestS(world));
}

void NavigationController::toggleAutopilot() {
  if (running_) {
    stopAutopilot();
    return;
  }
  if (!path_) {
    failed("There is no path to fly along: compute a centerline or open a PATH.json.");
    return;
  }
  // At the end it would run into: start again from the other end's direction.
  if (mode_ != NavigationMode::Manual &&
      ((direction_ > 0 && s_ >= path_->length() - 1e-6) || (direction_ < 0 && s_ <= 1e-6)))
    reverse();
  keys_.stop();
  running_ = true;
  stateChanged();
}

void NavigationController::stopAutopilot() {
  if (!running_) return;
  running_ = false;
  const bool keys = keys_.playing();
  keys_.stop();
  if (keys && path_) {
    try {
      rebuild(mode_);  // the mode takes over from the last key pose
    } catch (const std::exception& e) {
      mode_ = NavigationMode::Planned;
      rebuild(mode_);
      failed(std::string("After the keyframes the camera went back to planned navigation: ") +
             e.what());
    }
  }
  stateChanged();
}

void NavigationController::tick(double seconds) {
  if (!running_) return;
  const double dt = std::clamp(seconds, 0.0, kMaxTickSeconds);  // a long stall does not jump
  if (keys_.playing()) {
    if (keys_.keys().size() < 2) {
      stopAutopilot();
      return;
    }
    Camera c = keys_.advance(dt);
    // Where the mode keeps the camera in the lumen, so does the playback: the spline between
    // two poses may cut a bend.
    if (clearance_ && needsClearance(mode_) && clearance_->at(camera_.position) >= minClearance_)
      c.position = constrainMove(*clearance_, camera_.position, c.position, minClearance_);
    setPose(c);
    if (keys_.finished()) stopAutopilot();
    return;
  }
  if (!navigator_) {
    stopAutopilot();
    return;
  }
  const double d = speed_ * dt;
  const dvec3 before = camera_.position;
  const double sBefore = s_;
  if (mode_ == NavigationMode::Manual) {
    command([&](Navigator& n) { n.move({0, 0, d}); });
    if (glm::length(camera_.position - before) < 1e-3 * d) stopAutopilot();  // blocked by a wall
    return;
  }
  command([&](Navigator& n) { n.step(d); });
  const bool atEnd = direction_ > 0 ? s_ >= path_->length() - 1e-6 : s_ <= 1e-6;
  if (atEnd ||
      (std::abs(s_ - sBefore) < 1e-4 * d && glm::length(camera_.position - before) < 1e-4 * d))
    stopAutopilot();
}

void NavigationController::storeKeyframe() {
  if (!path_) return;
  keys_.store(camera_);
  stateChanged();
}

void NavigationController::clearKeyframes() {
  interruptKeyframes();
  keys_.clear();
  stateChanged();
}

bool NavigationController::playKeyframes(double secondsPerKey) {
  if (keys_.keys().size() < 2 || !(secondsPerKey > 0)) return false;
  stopAutopilot();
  keys_.play(secondsPerKey);
  running_ = true;
  setPose(keys_.first());
  stateChanged();
  return true;
}

}  // namespace viren::nav
