#include "viren/nav/KeyframePlayer.h"

#include "viren/core/Error.h"

namespace viren::nav {

// Keys are stored one second apart as a placeholder: play() respaces them anyway, the spacing
// only has to increase for interpolateKeyframes.
void KeyframePlayer::store(const Camera& camera) {
  const double t = keys_.empty() ? 0.0 : keys_.back().time + 1.0;
  keys_.push_back({t, camera});
}

void KeyframePlayer::clear() {
  keys_.clear();
  playing_ = false;
  time_ = 0;
}

// Even spacing, not distance-based timing: a tour of poses the user placed by hand gives each
// pose the same time, whatever the distance between them.
bool KeyframePlayer::play(double secondsPerKey) {
  if (keys_.size() < 2 || !(secondsPerKey > 0)) return false;
  for (std::size_t i = 0; i < keys_.size(); ++i)
    keys_[i].time = static_cast<double>(i) * secondsPerKey;
  time_ = 0;
  playing_ = true;
  return true;
}

// Negative or zero steps leave the clock where it is; interpolateKeyframes clamps past the last
// key, so finished() holds from there on.
Camera KeyframePlayer::advance(double seconds) {
  if (seconds > 0) time_ += seconds;
  return interpolateKeyframes(keys_, time_);
}

const Camera& KeyframePlayer::first() const {
  if (keys_.empty()) throw Error("keyframes: none stored");
  return keys_.front().camera;
}

}  // namespace viren::nav
