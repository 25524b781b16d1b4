/// \file Profile.cpp
/// The axis processing, the default profile and the input driver (Profile.h); the JSON form is
/// in ProfileJson.cpp.

#include "viren/input/Profile.h"

#include <algorithm>
#include <cmath>

namespace viren::input {

namespace {

constexpr double kPi = 3.14159265358979323846;

const std::array<const char*, 7>& motionNames() {
  static const std::array<const char*, 7> names = {"none", "right", "up",  "forward",
                                                   "yaw",  "pitch", "roll"};
  return names;
}

}  // namespace

std::string motionAxisName(MotionAxis a) {
  const int i = static_cast<int>(a) + 1;
  return i >= 0 && i < 7 ? motionNames()[static_cast<std::size_t>(i)] : "none";
}

std::optional<MotionAxis> motionAxisFromName(const std::string& name) {
  for (std::size_t i = 0; i < motionNames().size(); ++i)
    if (name == motionNames()[i]) return static_cast<MotionAxis>(static_cast<int>(i) - 1);
  return std::nullopt;
}

const std::array<const char*, 6>& deviceAxisNames() {
  static const std::array<const char*, 6> names = {"tx", "ty", "tz", "rx", "ry", "rz"};
  return names;
}

// 3Dconnexion's HID axes, as the Linux spacenavd and libspnav document them: x to the right,
// y towards the user, z down (a right-handed frame), the rotations about these axes by the
// right-hand rule. So pushing the cap away from the user gives negative ty, pressing it down
// positive tz, tilting its top towards the user positive rx, twisting it clockwise (seen from
// above) positive rz and tilting it to the left positive ry. The default mapping ("camera mode":
// the cap moves the endoscope as if the hand held it): push away = forward, lift = up, tilt the
// top away = look down, twist clockwise = turn right, tilt left = roll the camera left (the image
// turns clockwise, Camera::roll's positive sense). These signs follow the documentation; they
// could not be checked on a real device here, and every one can be flipped in the settings
// (invert) or in a profile.
InputProfile defaultProfile() {
  InputProfile p;
  p.name = "Default";
  auto axis = [](MotionAxis m, bool invert) {
    AxisSettings a;
    a.motion = m;
    a.invert = invert;
    return a;
  };
  p.axes = {axis(MotionAxis::Right, false), axis(MotionAxis::Forward, true),
            axis(MotionAxis::Up, true),     axis(MotionAxis::Pitch, false),
            axis(MotionAxis::Roll, false),  axis(MotionAxis::Yaw, true)};
  p.buttons = {{0, NavigationAction::ToggleAutopilot}, {1, NavigationAction::Reverse}};
  return p;
}

bool ProcessedAxes::moving() const {
  for (int i = 0; i < 3; ++i)
    if (motion.translationMmPerS[i] != 0 || motion.rotationRadPerS[i] != 0) return true;
  return false;
}

ProcessedAxes processAxes(const DeviceState& state, const InputProfile& profile) {
  ProcessedAxes out;
  const double fullScale = profile.fullScale >= 1 ? profile.fullScale : 1;
  for (std::size_t i = 0; i < 6; ++i) {
    const AxisSettings& a = profile.axes[i];
    const int raw = i < 3 ? state.translation[i] : state.rotation[i - 3];
    const double x = std::clamp(raw / fullScale, -1.0, 1.0);
    double m = std::abs(x);
    const double dz = std::clamp(a.deadZone, 0.0, 0.9);
    m = m < dz ? 0.0 : (m - dz) / (1 - dz);
    m = std::pow(m, std::max(a.curve, 1.0)) * a.sensitivity;
    double v = x < 0 ? -m : m;
    if (a.invert) v = -v;
    out.value[i] = v == 0 ? 0.0 : v;  // no negative zero on the bars
  }
  if (profile.dominantAxis) {
    // Only the mapped axis with the largest magnitude drives (the first of equal ones); the
    // others, unmapped ones included, read 0.
    int best = -1;
    for (std::size_t i = 0; i < 6; ++i)
      if (profile.axes[i].motion != MotionAxis::None &&
          (best < 0 ||
           std::abs(out.value[i]) > std::abs(out.value[static_cast<std::size_t>(best)])))
        best = static_cast<int>(i);
    for (std::size_t i = 0; i < 6; ++i)
      if (static_cast<int>(i) != best) out.value[i] = 0;
  }
  const double turn = profile.maxTurnDegPerS * kPi / 180;
  for (std::size_t i = 0; i < 6; ++i) {
    const int m = static_cast<int>(profile.axes[i].motion);
    if (m < 0 || m > 5 || out.value[i] == 0) continue;
    if (m < 3)
      out.motion.translationMmPerS[m] += out.value[i] * profile.maxSpeedMmPerS;
    else
      out.motion.rotationRadPerS[m - 3] += out.value[i] * turn;
  }
  return out;
}

DriveStep InputDriver::step(const DeviceState& state, const InputProfile& profile, double seconds,
                            std::uint64_t pressedSince) {
  DriveStep s;
  s.axes = processAxes(state, profile);
  s.motion = s.axes.motion;
  s.motion.seconds = std::isfinite(seconds) && seconds > 0 ? seconds : 0;
  const std::uint64_t pressed = (state.buttons & ~lastButtons_) | pressedSince;
  for (int b = 0; b < 64; ++b) {
    if (!(pressed & (std::uint64_t{1} << b))) continue;
    const auto it = profile.buttons.find(b);
    if (it != profile.buttons.end() && it->second != NavigationAction::None)
      s.actions.push_back(it->second);
  }
  lastButtons_ = state.buttons;
  return s;
}

}  // namespace viren::input
