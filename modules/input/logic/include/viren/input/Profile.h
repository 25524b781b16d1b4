#pragma once
/// \file Profile.h
/// An input profile: how a reader wants the device's axes and buttons and the workstation's
/// keys. Axis processing (per device axis, in this order): the raw value over the full scale
/// (clamped to [-1, 1]); the dead zone (|x| below it gives 0, above it rescaled so the output
/// starts at 0: (|x| - dz) / (1 - dz)); the response curve (that to the power `curve`, 1 linear,
/// 2 quadratic, 3 cubic); the sensitivity (a factor); invert (the sign). Dominant-axis mode then
/// keeps only the axis with the largest processed value. Each device axis drives one motion axis
/// of the camera (or none); full deflection at sensitivity 1 is maxSpeedMmPerS for a translation
/// and maxTurnDegPerS for a rotation. Buttons map to navigation actions.
///
/// Profiles are JSON (profileToJson / profileFromJson):
///   {"format": "viren-input-profile", "version": 1, "name": "Default",
///    "full_scale": 350, "max_speed_mm_per_s": 20, "max_turn_deg_per_s": 45,
///    "dominant_axis": false,
///    "axes": [{"device_axis": "tx", "motion": "right", "dead_zone": 0.08, "sensitivity": 1,
///              "curve": 1.5, "invert": false}, ... six, tx ty tz rx ry rz],
///    "buttons": {"0": "autopilot", "1": "reverse"},
///    "keys": {"endoscopic.forward": ["W", "Up"], ...}}

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "viren/core/NavigationPosition.h"
#include "viren/input/Devices.h"

namespace viren::input {

/// The camera's motion axes: translation right, up, forward (mm/s) and rotation yaw (left),
/// pitch (up), roll (rad/s), NavigationMotion's order.
enum class MotionAxis { None = -1, Right = 0, Up, Forward, Yaw, Pitch, Roll };
/// "none", "right", "up", "forward", "yaw", "pitch", "roll".
std::string motionAxisName(MotionAxis a);
std::optional<MotionAxis> motionAxisFromName(const std::string& name);
/// The device axes' names, tx ty tz rx ry rz.
const std::array<const char*, 6>& deviceAxisNames();

struct AxisSettings {
  MotionAxis motion = MotionAxis::None;
  double deadZone = 0.08;  ///< fraction of the full scale, [0, 0.9]
  double sensitivity = 1;  ///< [0, 10]
  double curve = 1.5;      ///< exponent, [1, 4]
  bool invert = false;
  bool operator==(const AxisSettings& o) const = default;
};

struct InputProfile {
  std::string name = "Default";
  /// Device axes tx, ty, tz, rx, ry, rz. The defaults follow 3Dconnexion's HID axes (x right,
  /// y towards the user, z down; rotations about them) onto the camera: tx right, ty back, tz
  /// down, rx pitch, rz yaw, ry roll.
  std::array<AxisSettings, 6> axes{};
  double fullScale = 350;      ///< raw value of full deflection, [1, 32767]
  double maxSpeedMmPerS = 20;  ///< (0, 200]
  double maxTurnDegPerS = 45;  ///< (0, 360]
  bool dominantAxis = false;
  std::map<int, NavigationAction> buttons;  ///< device button (from 0) -> action
  /// KeyBindings command id -> keys (QKeySequence portable text); commands it does not name keep
  /// their defaults.
  std::map<std::string, std::vector<std::string>> keys;
  bool operator==(const InputProfile& o) const = default;
};

/// The default profile (the axes as above; button 0 autopilot, button 1 reverse).
InputProfile defaultProfile();

struct ProcessedAxes {
  /// Each device axis after dead zone, curve, sensitivity, invert and the dominant-axis choice,
  /// in [-sensitivity, sensitivity] (what the settings' bars show).
  std::array<double, 6> value{0, 0, 0, 0, 0, 0};
  NavigationMotion motion;  ///< the velocity command (seconds 0)
  bool moving() const;      ///< any motion component non-zero
};
ProcessedAxes processAxes(const DeviceState& state, const InputProfile& profile);

/// JSON text of `profile` (indented).
std::string profileToJson(const InputProfile& profile);
/// Reads a profile; throws viren::Error naming the field for a malformed or out-of-range one
/// (not JSON, another format, a newer version, an unknown axis or action, a value out of its
/// range). Missing fields keep the default profile's values.
InputProfile profileFromJson(const std::string& text);

/// What one tick of the input sends to the navigation: the motion (seconds set) and the actions
/// of the buttons pressed since the previous tick (a button held down acts once).
struct DriveStep {
  ProcessedAxes axes;
  NavigationMotion motion;
  std::vector<NavigationAction> actions;
};

class InputDriver {
 public:
  /// The step for `state` after `seconds` since the previous one; `pressedSince`: buttons the
  /// reader saw go down since the previous step (DeviceSnapshot::pressedSinceTaken), which act
  /// even when they are up again by now.
  DriveStep step(const DeviceState& state, const InputProfile& profile, double seconds,
                 std::uint64_t pressedSince = 0);
  /// Forgets the buttons held (a device vanished: its buttons count as released).
  void reset() { lastButtons_ = 0; }

 private:
  std::uint64_t lastButtons_ = 0;
};

}  // namespace viren::input
