#pragma once
/// \file NavigationController.h
/// The endoscope's camera and the commands that move it, without any toolkit: what the
/// workstation's endoscopic view and overview drive (through the rendering plugin's
/// NavigationPresenter, which maps keys, buttons and a timer onto these commands) and what the
/// property tests drive directly.
///
/// The controller owns the camera, the path position and travel direction, the mode (one
/// Navigator at a time, rebuilt from the camera when the mode changes), the collision settings
/// (the lumen's clearance field, the minimum clearance), the autopilot (speed in mm/s; tick(dt)
/// moves the camera by speed x dt along the path, or along the view in manual flight) and the
/// keyframes. A command that cannot be done leaves the camera where it was and reports why
/// through Listener::failed; nothing throws out of a command.

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "viren/nav/Camera.h"
#include "viren/nav/KeyframePlayer.h"
#include "viren/nav/Navigation.h"
#include "viren/nav/Navigator.h"
#include "viren/nav/PathFrames.h"

namespace viren::nav {

class NavigationController {
 public:
  /// Called after the camera moved or turned, after a change of mode, autopilot, speed,
  /// direction, collision or keyframes, and with the reason when a command could not be done.
  /// Any may be empty.
  struct Listener {
    std::function<void()> cameraChanged;
    std::function<void()> stateChanged;
    std::function<void(const std::string&)> failed;
  };
  static constexpr double kMinSpeed = 0.5, kMaxSpeed = 200;  ///< autopilot, mm/s
  /// A longer tick (a stalled event loop) moves the camera as if it lasted this long.
  static constexpr double kMaxTickSeconds = 0.5;

  NavigationController() = default;
  void setListener(Listener listener) { listener_ = std::move(listener); }

  /// Flies along `path` (null: none): planned mode at its start looking along it, direction
  /// forward, autopilot stopped, keyframes and the clearance forgotten. Calls no listener (the
  /// caller announces the new path).
  void setPath(std::shared_ptr<const PathFrames> path);
  const std::shared_ptr<const PathFrames>& path() const { return path_; }
  /// The lumen's clearance (null: none yet). The current navigator keeps the one it started with.
  void setClearance(std::shared_ptr<const Clearance> clearance) {
    clearance_ = std::move(clearance);
  }
  const std::shared_ptr<const Clearance>& clearance() const { return clearance_; }

  const Camera& camera() const { return camera_; }
  /// Arc length of the camera's place on the path, mm (0 without a path).
  double pathPosition() const { return s_; }
  /// +1 forward along the path, -1 backward.
  int direction() const { return direction_; }

  NavigationMode mode() const { return mode_; }
  /// Whether `m` needs the clearance field (guided modes; manual flight with collision).
  bool needsClearance(NavigationMode m) const { return modeNeedsClearance(m, collision_); }
  /// Switches the mode, the camera kept where the new mode allows (guided modes start at the
  /// nearest path point). Refused without a path or without the clearance where it is needed.
  void setMode(NavigationMode m);
  bool collision() const { return collision_; }
  /// Manual flight stops at the wall (on needs the clearance).
  void setCollision(bool on);
  double minClearanceMm() const { return minClearance_; }

  double speed() const { return speed_; }
  void setSpeed(double mmPerSecond);  ///< clamped to [kMinSpeed, kMaxSpeed]

  // --- commands ---------------------------------------------------------------------------------
  /// A move in camera axes (x right, y up, z forward), mm.
  void move(const dvec3& localMm);
  /// Turns the view (radians, camera axes; positive yaw left, positive pitch up).
  void turn(double yaw, double pitch, double roll = 0);
  /// Along the path by `mm` in the travel direction (negative: back).
  void stepAlongPath(double mm);
  /// Reverses the travel direction; the view turns round.
  void reverse();
  /// To arc length s (clamped), looking along the path in the travel direction.
  void jumpTo(double s);
  /// To the path point nearest to `world`.
  void jumpToNearest(const dvec3& world);
  /// Looks along the path again at the camera's path position (the turn undone).
  void lookAlongPath() { jumpTo(s_); }
  /// Puts the camera at the pose `c` (a finding's camera restored): the autopilot and a keyframe
  /// playback stop, the current mode's navigator starts from `c` (planned and guided modes at
  /// the path point nearest to c.position with the view's turn kept, so a pose taken on the
  /// path comes back exactly; manual flight where the clearance allows). Without a path nothing
  /// happens.
  void setCamera(const Camera& c);

  /// A velocity command (an input device) applied for `seconds` (at most kMaxTickSeconds), in
  /// the mode that is on: `translationMmPerS` in camera axes (x right, y up, z forward) and
  /// `rotationRadPerS` (yaw left, pitch up, roll). Planned and guided-on-path navigation take the
  /// forward component along the path in the travel direction (backwards when negative) and turn
  /// the view freely; guided soft navigation moves in all three axes, pulled back to the path;
  /// manual flight moves and turns in six degrees of freedom, stopped at the wall when collision
  /// is on. A running autopilot or keyframe playback stops when the command moves the camera. A
  /// move that the mode refuses (the wall, the path's end: the camera did not move although the
  /// command asked it to) leaves the camera where it is and is reported through Listener::failed
  /// at most once per second, so a device held against the wall does not flood the status bar.
  /// A command with a non-finite value, or `seconds` <= 0 or NaN, is ignored.
  void drive(const dvec3& translationMmPerS, const dvec3& rotationRadPerS, double seconds);

  // --- autopilot and keyframes ------------------------------------------------------------------
  /// Starts or stops the autopilot (a running keyframe playback stops as well). At the end it
  /// would run into, it reverses first.
  void toggleAutopilot();
  /// Stops the autopilot or the keyframe playback (the mode takes over from the pose reached).
  void stopAutopilot();
  bool autopilotRunning() const { return running_ && !keys_.playing(); }
  /// True while the autopilot or a keyframe playback wants tick() calls.
  bool ticking() const { return running_; }
  /// Advances the autopilot or the keyframe playback by `seconds` (at most kMaxTickSeconds).
  void tick(double seconds);

  const KeyframePlayer& keyframes() const { return keys_; }
  void storeKeyframe();
  void clearKeyframes();
  /// Plays the stored poses, `secondsPerKey` from one to the next; false with fewer than two.
  bool playKeyframes(double secondsPerKey = 2.0);
  bool playingKeyframes() const { return keys_.playing(); }

  /// Puts the flight back as a saved reading left it (a session opened): the travel direction,
  /// the stored keyframes, the mode (its navigator built from `camera`) and then `camera`
  /// exactly. Without a path nothing changes (false, failed() says why); a mode that cannot
  /// start yet (a guided mode before the clearance is there) gives planned navigation, with
  /// the pose still restored, and false, so the caller may set the mode once it can.
  bool restore(const Camera& camera, int direction, NavigationMode mode,
               const std::vector<Keyframe>& keys);

 private:
  NavigatorContext context() const { return {path_, clearance_, minClearance_, collision_}; }
  /// A navigator for `m` from the camera; throws (and keeps the old one) when it cannot start.
  void rebuild(NavigationMode m);
  /// The camera from the navigator (after a command).
  void sync();
  /// The camera at a pose of its own (keyframe playback).
  void setPose(const Camera& c);
  void interruptKeyframes();
  /// Runs a navigator command; a refusal leaves the camera and is reported.
  template <typename F>
  void command(F&& f);
  void cameraChanged();
  void stateChanged();
  void failed(const std::string& message);

  Listener listener_;
  std::shared_ptr<const PathFrames> path_;
  std::shared_ptr<const Clearance> clearance_;
  std::unique_ptr<Navigator> navigator_;
  Camera camera_;
  double s_ = 0;
  int direction_ = 1;
  NavigationMode mode_ = NavigationMode::Planned;
  bool collision_ = true;
  double minClearance_ = 0.5;
  double speed_ = 10;
  bool running_ = false;  ///< the autopilot or a keyframe playback runs
  std::chrono::steady_clock::time_point lastDriveRefusal_{};  ///< drive()'s last failed() call
  KeyframePlayer keys_;
};

}  // namespace viren::nav
