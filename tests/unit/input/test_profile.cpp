// The axis processing against hand-computed values, the default mapping, the input driver's
// button edges, and profiles as JSON: the round trip and hostile files.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "viren/core/Error.h"
#include "viren/input/Profile.h"

using namespace viren;
using namespace viren::input;

namespace {

/// A profile with every axis unmapped, linear, no dead zone: each test sets what it checks.
InputProfile plainProfile() {
  InputProfile p;
  for (AxisSettings& a : p.axes) a = AxisSettings{MotionAxis::None, 0, 1, 1, false};
  p.fullScale = 400;
  p.maxSpeedMmPerS = 20;
  p.maxTurnDegPerS = 90;
  return p;
}

DeviceState translation(int x, int y, int z) {
  DeviceState s;
  s.translation = {x, y, z};
  return s;
}

}  // namespace

TEST(InputProfile, DeadZoneCurveSensitivityInvert) {
  InputProfile p = plainProfile();
  p.axes[0] = {MotionAxis::Right, 0.2, 2, 2, false};
  // 200 / 400 = 0.5; dead zone 0.2: (0.5 - 0.2) / 0.8 = 0.375; squared 0.140625; x2 = 0.28125.
  ProcessedAxes a = processAxes(translation(200, 0, 0), p);
  EXPECT_NEAR(a.value[0], 0.28125, 1e-12);
  EXPECT_NEAR(a.motion.translationMmPerS[0], 0.28125 * 20, 1e-12);
  EXPECT_TRUE(a.moving());
  // Negative deflection: the same magnitude, its sign.
  a = processAxes(translation(-200, 0, 0), p);
  EXPECT_NEAR(a.value[0], -0.28125, 1e-12);
  // Inside the dead zone (79 / 400 < 0.2): nothing, and no motion.
  a = processAxes(translation(79, 0, 0), p);
  EXPECT_EQ(a.value[0], 0);
  EXPECT_FALSE(a.moving());
  // Just at the dead zone's edge: 0 (the output starts at 0, no jump).
  a = processAxes(translation(80, 0, 0), p);
  EXPECT_NEAR(a.value[0], 0, 1e-12);
  // Beyond the full scale: clamped to 1, then x sensitivity.
  a = processAxes(translation(32767, 0, 0), p);
  EXPECT_NEAR(a.value[0], 2, 1e-12);
  // Invert flips the sign.
  p.axes[0].invert = true;
  a = processAxes(translation(200, 0, 0), p);
  EXPECT_NEAR(a.value[0], -0.28125, 1e-12);
  // Curve 1.5, no dead zone: 0.25^1.5 = 0.125.
  p.axes[0] = {MotionAxis::Forward, 0, 1, 1.5, false};
  a = processAxes(translation(100, 0, 0), p);
  EXPECT_NEAR(a.value[0], 0.125, 1e-12);
  EXPECT_NEAR(a.motion.translationMmPerS[2], 2.5, 1e-12);
}

TEST(InputProfile, RotationsInRadiansPerSecond) {
  InputProfile p = plainProfile();
  p.axes[5] = {MotionAxis::Yaw, 0, 1, 1, false};
  p.axes[3] = {MotionAxis::Pitch, 0, 0.5, 1, true};
  DeviceState s;
  s.rotation = {400, 0, -200};
  const ProcessedAxes a = processAxes(s, p);
  // rz -0.5 -> yaw -0.5 x 90 deg/s; rx 1 x 0.5 inverted -> pitch -45 deg/s.
  EXPECT_NEAR(a.motion.rotationRadPerS[0], -0.5 * std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(a.motion.rotationRadPerS[1], -0.5 * std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(a.motion.rotationRadPerS[2], 0);
  EXPECT_EQ(a.motion.translationMmPerS[0], 0);
  EXPECT_EQ(a.motion.seconds, 0);
}

TEST(InputProfile, DominantAxisKeepsTheLargestMappedOne) {
  InputProfile p = plainProfile();
  p.axes[0].motion = MotionAxis::Right;
  p.axes[1].motion = MotionAxis::Forward;
  p.axes[3].motion = MotionAxis::Pitch;
  p.dominantAxis = true;
  DeviceState s = translation(100, -300, 390);  // tz is the largest but unmapped
  s.rotation = {200, 0, 0};
  const ProcessedAxes a = processAxes(s, p);
  EXPECT_EQ(a.value[0], 0);
  EXPECT_NEAR(a.value[1], -0.75, 1e-12);
  EXPECT_EQ(a.value[2], 0);
  EXPECT_EQ(a.value[3], 0);
  EXPECT_NEAR(a.motion.translationMmPerS[2], -15, 1e-12);
  EXPECT_EQ(a.motion.translationMmPerS[0], 0);
  EXPECT_EQ(a.motion.rotationRadPerS[1], 0);
  // Without it, all three drive.
  p.dominantAxis = false;
  const ProcessedAxes b = processAxes(s, p);
  EXPECT_NEAR(b.motion.translationMmPerS[0], 5, 1e-12);
  EXPECT_NEAR(b.motion.rotationRadPerS[1], 0.5 * std::numbers::pi / 2, 1e-12);
}

TEST(InputProfile, DefaultMappingFollowsTheHidAxes) {
  const InputProfile p = defaultProfile();
  EXPECT_EQ(p.axes[0].motion, MotionAxis::Right);
  EXPECT_EQ(p.axes[1].motion, MotionAxis::Forward);
  EXPECT_EQ(p.axes[2].motion, MotionAxis::Up);
  EXPECT_EQ(p.axes[3].motion, MotionAxis::Pitch);
  EXPECT_EQ(p.axes[4].motion, MotionAxis::Roll);
  EXPECT_EQ(p.axes[5].motion, MotionAxis::Yaw);
  // The cap pushed away from the user (negative y) flies forward; pressed down (positive z)
  // goes down; twisted clockwise seen from above (positive rz) turns right (negative yaw).
  DeviceState s = translation(0, -350, 350);
  s.rotation = {0, 0, 350};
  const ProcessedAxes a = processAxes(s, p);
  EXPECT_NEAR(a.motion.translationMmPerS[2], p.maxSpeedMmPerS, 1e-9);
  EXPECT_NEAR(a.motion.translationMmPerS[1], -p.maxSpeedMmPerS, 1e-9);
  EXPECT_NEAR(a.motion.rotationRadPerS[0], -p.maxTurnDegPerS * std::numbers::pi / 180, 1e-9);
  EXPECT_EQ(p.buttons.at(0), NavigationAction::ToggleAutopilot);
  EXPECT_EQ(p.buttons.at(1), NavigationAction::Reverse);
}

TEST(InputProfile, NamesOfMotionAxes) {
  for (int i = -1; i < 6; ++i) {
    const auto m = static_cast<MotionAxis>(i);
    EXPECT_EQ(motionAxisFromName(motionAxisName(m)), m);
  }
  EXPECT_FALSE(motionAxisFromName("sideways"));
  EXPECT_EQ(std::string(deviceAxisNames()[4]), "ry");
}

TEST(InputDriver, ButtonsActOncePerPressAndMotionGetsTheSeconds) {
  InputProfile p = defaultProfile();
  p.buttons[5] = NavigationAction::MarkFinding;
  InputDriver d;
  DeviceState s = translation(0, -350, 0);
  s.buttons = 0b1;
  DriveStep step = d.step(s, p, 0.008);
  EXPECT_EQ(step.actions, (std::vector<NavigationAction>{NavigationAction::ToggleAutopilot}));
  EXPECT_DOUBLE_EQ(step.motion.seconds, 0.008);
  EXPECT_NEAR(step.motion.translationMmPerS[2], p.maxSpeedMmPerS, 1e-9);
  // Held: nothing more. Button 1 and 5 pressed as well: reverse and mark, ascending.
  EXPECT_TRUE(d.step(s, p, 0.008).actions.empty());
  s.buttons = 0b100011;
  EXPECT_EQ(
      d.step(s, p, 0.008).actions,
      (std::vector<NavigationAction>{NavigationAction::Reverse, NavigationAction::MarkFinding}));
  // Released and pressed again: acts again. An unmapped button does nothing.
  s.buttons = 0;
  EXPECT_TRUE(d.step(s, p, 0.008).actions.empty());
  s.buttons = 0b1001;
  EXPECT_EQ(d.step(s, p, 0.008).actions,
            (std::vector<NavigationAction>{NavigationAction::ToggleAutopilot}));
  // After reset() (the device vanished), a held button counts as a new press.
  d.reset();
  EXPECT_EQ(d.step(s, p, 0.008).actions.size(), 1u);
  // Negative or non-finite seconds give no time.
  EXPECT_EQ(d.step(s, p, -1).motion.seconds, 0);
  EXPECT_EQ(d.step(s, p, std::nan("")).motion.seconds, 0);
}

TEST(InputProfileJson, RoundTrip) {
  InputProfile p = defaultProfile();
  p.name = "Dr. Müller's \"slow\" profile";
  p.axes[2] = {MotionAxis::None, 0.3, 0.25, 3.5, true};
  p.fullScale = 512;
  p.maxSpeedMmPerS = 7.5;
  p.maxTurnDegPerS = 30;
  p.dominantAxis = true;
  p.buttons = {{0, NavigationAction::MarkFinding}, {30, NavigationAction::ToggleMode}};
  p.keys = {{"endoscopic.forward", {"W", "Up"}}, {"view.fullscreen", {}}};
  const std::string json = profileToJson(p);
  EXPECT_EQ(profileFromJson(json), p);
  EXPECT_EQ(profileFromJson(profileToJson(defaultProfile())), defaultProfile());
  EXPECT_NE(json.find("\"viren-input-profile\""), std::string::npos);
  EXPECT_NE(json.find("\"device_axis\": \"tz\""), std::string::npos) << json;
}

TEST(InputProfileJson, MissingFieldsKeepTheDefaults) {
  const InputProfile p = profileFromJson(
      R"({"format": "viren-input-profile", "version": 1,
          "axes": [{"device_axis": "rz", "sensitivity": 2}]})");
  InputProfile expected = defaultProfile();
  expected.axes[5].sensitivity = 2;
  EXPECT_EQ(p, expected);
}

// Hostile and broken files: each refused with a message that names what is wrong.
TEST(InputProfileJson, HostileFilesAreRefusedNamingTheField) {
  const std::string head = R"({"format": "viren-input-profile", "version": 1, )";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "not JSON"},
      {"{", "not JSON"},
      {"[1, 2]", "not a JSON object"},
      {"null", "not"},
      {R"({"version": 1})", "format"},
      {R"({"format": "viren-path", "version": 1})", "format"},
      {R"({"format": "viren-input-profile"})", "version"},
      {R"({"format": "viren-input-profile", "version": 2})", "newer"},
      {R"({"format": "viren-input-profile", "version": 1.5})", "version"},
      {R"({"format": "viren-input-profile", "version": "1"})", "version"},
      {head + R"("full_scale": 0})", "full_scale"},
      {head + R"("full_scale": 1e999})", "not JSON"},
      {head + R"("full_scale": -1e300})", "full_scale"},
      {head + R"("full_scale": NaN})", "not JSON"},
      {head + R"("max_speed_mm_per_s": 0})", "max_speed_mm_per_s"},
      {head + R"("max_speed_mm_per_s": "fast"})", "max_speed_mm_per_s"},
      {head + R"("max_turn_deg_per_s": 361})", "max_turn_deg_per_s"},
      {head + R"("dominant_axis": 1})", "dominant_axis"},
      {head + R"("name": ""})", "name"},
      {head + R"("name": 7})", "name"},
      {head + R"("speed": 3})", "unknown field 'speed'"},
      {head + R"("axes": {}})", "axes"},
      {head + R"("axes": [1]})", "axes[0]"},
      {head + R"("axes": [{"device_axis": "tw"}]})", "'tw'"},
      {head + R"("axes": [{"motion": "up"}]})", "axes[0].device_axis"},
      {head + R"("axes": [{"device_axis": "tx"}, {"device_axis": "tx"}]})", "second time"},
      {head + R"("axes": [{"device_axis": "tx", "motion": "sideways"}]})", "'sideways'"},
      {head + R"("axes": [{"device_axis": "tx", "dead_zone": 0.95}]})", "axes[0].dead_zone"},
      {head + R"("axes": [{"device_axis": "tx", "dead_zone": -0.1}]})", "axes[0].dead_zone"},
      {head + R"("axes": [{"device_axis": "ry", "sensitivity": 11}]})", "axes[0].sensitivity"},
      {head + R"("axes": [{"device_axis": "ry", "curve": 0.5}]})", "axes[0].curve"},
      {head + R"("axes": [{"device_axis": "ry", "invert": "yes"}]})", "axes[0].invert"},
      {head + R"("axes": [{"device_axis": "ry", "gain": 1}]})", "unknown field 'axes[0].gain'"},
      {head + R"("axes": [{"device_axis":"tx"},{"device_axis":"ty"},{"device_axis":"tz"},
                          {"device_axis":"rx"},{"device_axis":"ry"},{"device_axis":"rz"},
                          {"device_axis":"tx"}]})",
       "at most 6"},
      {head + R"("buttons": []})", "buttons"},
      {head + R"("buttons": {"x": "reverse"}})", "buttons.x"},
      {head + R"("buttons": {"64": "reverse"}})", "buttons.64"},
      {head + R"("buttons": {"-1": "reverse"}})", "buttons.-1"},
      {head + R"("buttons": {"0": "self-destruct"}})", "'self-destruct'"},
      {head + R"("buttons": {"0": 3}})", "buttons.0"},
      {head + R"("keys": {"endoscopic.forward": "W"}})", "keys.endoscopic.forward"},
      {head + R"("keys": {"endoscopic.forward": [""]}})", "keys.endoscopic.forward"},
      {head + R"("keys": {"": ["W"]}})", "empty command"},
  };
  for (const auto& [text, needle] : cases) {
    try {
      profileFromJson(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "message '" << e.what() << "' does not name '" << needle << "' for " << text;
    }
  }
}

TEST(InputProfileJson, ButtonNoneMeansUnmapped) {
  const InputProfile p = profileFromJson(
      R"({"format": "viren-input-profile", "version": 1, "buttons": {"3": "none", "1": "reset-view"}})");
  EXPECT_EQ(p.buttons.size(), 1u);
  EXPECT_EQ(p.buttons.at(1), NavigationAction::ResetView);
}
