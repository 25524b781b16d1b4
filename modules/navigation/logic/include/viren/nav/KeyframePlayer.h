#pragma once
/// \file KeyframePlayer.h
/// Stored camera poses and their smooth playback (interpolateKeyframes: Catmull-Rom positions,
/// slerp orientations). A pose is stored one second after the last; play() spaces the keys
/// evenly and advance() moves the playback clock on.

#include <vector>

#include "viren/nav/Camera.h"
#include "viren/nav/Navigation.h"

namespace viren::nav {

class KeyframePlayer {
 public:
  const std::vector<Keyframe>& keys() const { return keys_; }
  void store(const Camera& camera);
  /// Forgets every pose (and stops a playback).
  void clear();
  /// Starts the playback at the first pose, `secondsPerKey` from one pose to the next; false (and
  /// nothing changes) with fewer than two poses or a spacing that is not positive.
  bool play(double secondsPerKey);
  void stop() { playing_ = false; }
  bool playing() const { return playing_; }
  /// The pose `seconds` later in the playback (the last pose once it is reached: then
  /// finished() is true). Throws viren::Error without poses.
  Camera advance(double seconds);
  bool finished() const { return keys_.empty() || time_ >= keys_.back().time; }
  /// The first pose (the start of a playback). Throws viren::Error without poses.
  const Camera& first() const;

 private:
  std::vector<Keyframe> keys_;
  double time_ = 0;
  bool playing_ = false;
};

}  // namespace viren::nav
