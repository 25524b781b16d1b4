/// \file NavigationController.cpp
/// Mode switching, the autopilot and keyframe ticks, and the commands routed to the current
/// Navigator; the listener hears of every camera and state change.
#include "viren/nav/NavigationController.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>

namespace viren::nav {

// The listener's slots are optional (a property test may listen to nothing), hence the checks.
void NavigationController::cameraChanged() {
  if (listener_.cameraChanged) listener_.cameraChanged();
}
void NavigationController::stateChanged() {
  if (listener_.stateChanged) listener_.stateChanged();
}
void NavigationController::failed(const std::string& message) {
  if (listener_.failed) listener_.failed(message);
}

// A new path invalidates everything tied to the old one: the keyframes, the navigator and the
// clearance (computed from the old lumen; the caller sets the new one when it is ready).
void NavigationController::setPath(std::shared_ptr<const PathFrames> path) {
  running_ = false;
  lastDriveRefusal_ = {};  // a new flight: its first refusal is told
  keys_.clear();           // poses along another path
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

// makeNavigator throws before navigator_ is assigned, so a refused mode keeps the old navigator
// and the camera untouched.
void NavigationController::rebuild(NavigationMode m) {
  navigator_ = makeNavigator(m, context(), camera_, direction_);
  sync();
}

// The navigator is the authority on the camera; the controller keeps a copy so that camera() is
// valid while there is no navigator (no path) and during keyframe playback.
void NavigationController::sync() {
  camera_ = navigator_->camera();
  s_ = navigator_->pathPosition();
  cameraChanged();
}

// Keyframe playback poses the camera directly, outside any navigator; the navigator is rebuilt
// from this pose when the playback stops.
void NavigationController::setPose(const Camera& c) {
  camera_ = c;
  if (path_) s_ = path_->nearestS(c.position);
  cameraChanged();
}

// Navigators throw viren::Error for what they cannot do and leave themselves unchanged; the
// controller's contract is that nothing throws out of a command, so the error becomes a failed()
// message and no camera change is announced.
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
  // stateChanged() also on refusal, so a view whose mode selector already shows the new mode is
  // reset to the mode that is really in force.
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

// Only manual flight uses the collision setting directly; the guided modes always keep the
// clearance, so for them the flag matters only when the user switches to manual flight later.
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
  // The navigator copied the context when it was built, so a new setting needs a new navigator.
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
  // Clamped, not refused: a value past the limits (a script, a typed number) becomes the limit.
  v = std::clamp(v, kMinSpeed, kMaxSpeed);
  if (v == speed_) return;
  speed_ = v;
  stateChanged();
}

// Any user command takes over from a keyframe playback (it would otherwise be overwritten by
// the next tick), while the planned autopilot keeps running under a turn of the view.
void NavigationController::interruptKeyframes() {
  if (keys_.playing()) stopAutopilot();
}

void NavigationController::move(const dvec3& localMm) {
  interruptKeyframes();
  if (!navigator_) return;
  command([&](Navigator& n) { n.move(localMm); });
}

void NavigationController::drive(const dvec3& translationMmPerS, const dvec3& rotationRadPerS,
                                 double seconds) {
  const double dt = std::clamp(std::isfinite(seconds) ? seconds : 0.0, 0.0, kMaxTickSeconds);
  const dvec3 d = translationMmPerS * dt, r = rotationRadPerS * dt;
  const auto finite = [](const dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  if (!navigator_ || dt <= 0 || !finite(d) || !finite(r)) return;
  const bool moves = glm::length(d) > 0, turns = glm::length(r) > 0;
  if (!moves && !turns) return;
  const bool alongPath = mode_ == NavigationMode::Planned || mode_ == NavigationMode::GuidedOnPath;
  // A move the mode applies (on the path: the forward component) takes over from the autopilot
  // and a keyframe playback; a turn only ends a playback, as a key's turn does: the autopilot
  // flies on under a turned view (planned) or along the turned view (manual).
  if (moves && (!alongPath || d.z != 0)) {
    if (running_) stopAutopilot();
  } else {
    interruptKeyframes();
  }
  // A refusal (the wall, the path's end, a point that breaks the clearance) is reported at most
  // once a second: a device held against the wall asks again on every tick.
  const dvec3 before = camera_.position;
  const double sBefore = s_;
  std::string refusal;
  try {
    if (moves) {
      if (alongPath)
        navigator_->step(d.z);  // along the path in the travel direction
      else
        navigator_->move(d);
    }
    if (turns) navigator_->turn(r.x, r.y, r.z);
  } catch (const std::exception& e) {
    refusal = e.what();
  }
  sync();
  // The navigators stop at the wall and at the path's ends without an error: a move asked for
  // that did not happen (a sideways push on the path is no move there) is the refusal.
  if (refusal.empty() && moves && (!alongPath || d.z != 0)) {
    const double asked = alongPath ? std::abs(d.z) : glm::length(d);
    const bool stuck = alongPath ? std::abs(s_ - sBefore) < 1e-6 * asked + 1e-12
                                 : glm::length(camera_.position - before) < 1e-3 * asked;
    const int towards = alongPath ? (d.z > 0 ? direction_ : -direction_) : 0;
    if (stuck && alongPath && path_ &&
        ((towards > 0 && s_ >= path_->length() - 1e-6) || (towards < 0 && s_ <= 1e-6)))
      refusal = "The camera is at the end of the path.";
    else if (stuck) {
      char text[96];
      std::snprintf(text, sizeof text, "The wall stops the camera (it keeps %.1f mm from it).",
                    minClearance_);
      refusal = text;
    }
  }
  if (refusal.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  if (lastDriveRefusal_.time_since_epoch().count() == 0 ||
      now - lastDriveRefusal_ >= std::chrono::seconds(1)) {
    lastDriveRefusal_ = now;
    failed(refusal);
  }
}

void NavigationController::turn(double yaw, double pitch, double roll) {
  interruptKeyframes();
  if (!navigator_) return;
  command([&](Navigator& n) { n.turn(yaw, pitch, roll); });
}

void NavigationController::stepAlongPath(double mm) {
  // No path, no navigator: the command is silently ignored.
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

// The clamp uses the path's length, so the navigators only ever see an arc length on the path.
void NavigationController::jumpTo(double s) {
  interruptKeyframes();
  if (!navigator_) return;
  command([&](Navigator& n) { n.jumpTo(std::clamp(s, 0.0, path_->length())); });
}

void NavigationController::jumpToNearest(const dvec3& world) {
  if (path_) jumpTo(path_->nearestS(world));
}

void NavigationController::setCamera(const Camera& c) {
  if (!path_) return;
  stopAutopilot();
  const Camera before = camera_;
  camera_ = c;
  try {
    rebuild(mode_);
  } catch (const std::exception& e) {
    camera_ = before;  // the navigator kept its camera
    failed(e.what());
  }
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
  // In manual flight there is no end of the path to run into: the camera flies along its view.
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
  // Remember whether a keyframe playback (rather than the autopilot) was running before stop()
  // forgets it: only then has the camera left the navigator and needs a new one.
  const bool keys = keys_.playing();
  keys_.stop();
  if (keys && path_) {
    try {
      rebuild(mode_);  // the mode takes over from the last key pose
    } catch (const std::exception& e) {
      // Planned navigation needs no clearance, so this fallback cannot fail for the same reason.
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
  // Clamped so that a stalled event loop (a long render, a modal dialog) does not make the camera
  // leap along the path or through a wall in one tick.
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
  // The autopilot's distance for this tick, mm; it is handed to the navigator, so the mode's own
  // rules (on the path, pulled back, stopped at the wall) apply to the autopilot too.
  const double d = speed_ * dt;
  const dvec3 before = camera_.position;
  const double sBefore = s_;
  if (mode_ == NavigationMode::Manual) {
    // Manual flight: forward along the view, z being forward in the navigators' move axes.
    command([&](Navigator& n) { n.move({0, 0, d}); });
    if (glm::length(camera_.position - before) < 1e-3 * d) stopAutopilot();  // blocked by a wall
    return;
  }
  command([&](Navigator& n) { n.step(d); });
  // Stops at the path's end, or when a guided mode can move no further (a point on the path that
  // breaks the clearance), instead of spinning in place on every tick.
  const bool atEnd = direction_ > 0 ? s_ >= path_->length() - 1e-6 : s_ <= 1e-6;
  if (atEnd ||
      (std::abs(s_ - sBefore) < 1e-4 * d && glm::length(camera_.position - before) < 1e-4 * d))
    stopAutopilot();
}

void NavigationController::storeKeyframe() {
  // Without a path there is no navigation to replay, and setPath() would forget the pose anyway.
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
  // Same preconditions as KeyframePlayer::play, checked first so a refused playback does not stop a
  // running autopilot.
  if (keys_.keys().size() < 2 || !(secondsPerKey > 0)) return false;
  stopAutopilot();
  keys_.play(secondsPerKey);
  running_ = true;
  setPose(keys_.first());
  stateChanged();
  return true;
}

// The navigator is rebuilt from the saved pose (so the next command continues from there), then
// the pose is set exactly: a planned navigator would otherwise undo a turn the user had made.
bool NavigationController::restore(const Camera& camera, int direction, NavigationMode mode,
                                   const std::vector<Keyframe>& keys) {
  if (!path_) {
    failed("There is no path to restore the camera on.");
    return false;
  }
  stopAutopilot();
  keys_.clear();
  for (const Keyframe& k : keys) keys_.store(k.camera);
  direction_ = direction < 0 ? -1 : 1;
  camera_ = camera;
  bool modeRestored = !needsClearance(mode) || clearance_;
  try {
    rebuild(modeRestored ? mode : NavigationMode::Planned);
  } catch (const std::exception& e) {
    failed(e.what());
    modeRestored = false;
    camera_ = camera;
    rebuild(NavigationMode::Planned);  // needs only the path
  }
  mode_ = modeRestored ? mode : NavigationMode::Planned;
  setPose(camera);
  stateChanged();
  return modeRestored;
}

}  // namespace viren::nav
