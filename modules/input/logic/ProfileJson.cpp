/// \file ProfileJson.cpp
/// Input profiles as JSON (Profile.h): written indented, read strictly (every field checked,
/// unknown fields refused, NaN and infinity refused; the message names the field).

#include <QByteArray>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonValue>
#include <QString>
#include <cmath>
#include <cstdio>
#include <set>

#include "viren/core/Error.h"
#include "viren/input/Profile.h"

namespace viren::input {

namespace {

constexpr const char* kFormat = "viren-input-profile";
constexpr int kVersion = 1;

std::string str(const QString& s) { return s.toStdString(); }

std::string shortNumber(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw Error("input profile: '" + field + "' " + why);
}

void onlyKnownFields(const QJsonObject& o, const std::set<std::string>& known,
                     const std::string& where) {
  for (auto it = o.begin(); it != o.end(); ++it)
    if (!known.count(str(it.key())))
      throw Error("input profile: unknown field '" + where + str(it.key()) + "'");
}

double number(const QJsonObject& o, const char* key, const std::string& field, double min,
              double max, bool minOpen, double fallback) {
  if (!o.contains(key)) return fallback;
  const QJsonValue v = o.value(key);
  if (!v.isDouble()) bad(field, "must be a number");
  const double x = v.toDouble();
  if (!std::isfinite(x)) bad(field, "must be a finite number");
  if ((minOpen ? !(x > min) : !(x >= min)) || !(x <= max))
    bad(field, "is " + shortNumber(x) + "; it must be " + (minOpen ? "more than " : "") +
                   shortNumber(min) + (minOpen ? " and at most " : " to ") + shortNumber(max));
  return x;
}

bool boolean(const QJsonObject& o, const char* key, const std::string& field, bool fallback) {
  if (!o.contains(key)) return fallback;
  if (!o.value(key).isBool()) bad(field, "must be true or false");
  return o.value(key).toBool();
}

int deviceAxisIndex(const std::string& name) {
  for (std::size_t i = 0; i < deviceAxisNames().size(); ++i)
    if (name == deviceAxisNames()[i]) return static_cast<int>(i);
  return -1;
}

void readAxes(const QJsonValue& value, InputProfile& p) {
  if (!value.isArray()) bad("axes", "must be a list of axis objects");
  const QJsonArray axes = value.toArray();
  if (axes.size() > 6) bad("axes", "has " + std::to_string(axes.size()) + " entries; at most 6");
  std::set<int> seen;
  for (int i = 0; i < axes.size(); ++i) {
    const std::string where = "axes[" + std::to_string(i) + "]";
    if (!axes[i].isObject()) bad(where, "must be an object");
    const QJsonObject a = axes[i].toObject();
    onlyKnownFields(a, {"device_axis", "motion", "dead_zone", "sensitivity", "curve", "invert"},
                    where + ".");
    if (!a.value("device_axis").isString())
      bad(where + ".device_axis", "must be one of tx, ty, tz, rx, ry, rz");
    const std::string axisName = str(a.value("device_axis").toString());
    const int index = deviceAxisIndex(axisName);
    if (index < 0)
      bad(where + ".device_axis",
          "is '" + axisName + "', not a device axis (tx, ty, tz, rx, ry, rz)");
    if (!seen.insert(index).second)
      bad(where + ".device_axis", "names '" + axisName + "' a second time");
    AxisSettings& s = p.axes[static_cast<std::size_t>(index)];
    if (a.contains("motion")) {
      if (!a.value("motion").isString())
        bad(where + ".motion", "must be none, right, up, forward, yaw, pitch or roll");
      const std::string m = str(a.value("motion").toString());
      const auto motion = motionAxisFromName(m);
      if (!motion)
        bad(where + ".motion",
            "is '" + m + "', not a motion (none, right, up, forward, yaw, pitch, roll)");
      s.motion = *motion;
    }
    s.deadZone = number(a, "dead_zone", where + ".dead_zone", 0, 0.9, false, s.deadZone);
    s.sensitivity = number(a, "sensitivity", where + ".sensitivity", 0, 10, false, s.sensitivity);
    s.curve = number(a, "curve", where + ".curve", 1, 4, false, s.curve);
    s.invert = boolean(a, "invert", where + ".invert", s.invert);
  }
}

void readButtons(const QJsonValue& value, InputProfile& p) {
  if (!value.isObject()) bad("buttons", "must be an object of button number -> action");
  const QJsonObject b = value.toObject();
  p.buttons.clear();
  for (auto it = b.begin(); it != b.end(); ++it) {
    const std::string key = str(it.key());
    const std::string where = "buttons." + key;
    bool digits = !key.empty() && key.size() <= 2;
    for (char c : key) digits = digits && c >= '0' && c <= '9';
    if (!digits || std::stoi(key) > 63) bad(where, "is not a button number (0 to 63)");
    if (!it.value().isString()) bad(where, "must be an action's name");
    const std::string name = str(it.value().toString());
    const auto action = navigationActionFromName(name);
    if (!action) {
      std::string names;
      for (NavigationAction a : navigationActions())
        names += (names.empty() ? "" : ", ") + navigationActionName(a);
      bad(where, "is '" + name + "', not an action (" + names + ", none)");
    }
    if (*action != NavigationAction::None) p.buttons[std::stoi(key)] = *action;
  }
}

void readKeys(const QJsonValue& value, InputProfile& p) {
  if (!value.isObject()) bad("keys", "must be an object of command -> list of keys");
  const QJsonObject k = value.toObject();
  p.keys.clear();
  for (auto it = k.begin(); it != k.end(); ++it) {
    const std::string command = str(it.key());
    const std::string where = "keys." + command;
    if (command.empty()) bad("keys", "names an empty command");
    if (!it.value().isArray()) bad(where, "must be a list of keys (\"Ctrl+S\")");
    std::vector<std::string> keys;
    for (const QJsonValue& key : it.value().toArray()) {
      if (!key.isString() || key.toString().trimmed().isEmpty())
        bad(where, "must list keys as non-empty strings (\"Ctrl+S\")");
      keys.push_back(str(key.toString()));
    }
    p.keys[command] = std::move(keys);
  }
}

}  // namespace

std::string profileToJson(const InputProfile& p) {
  QJsonArray axes;
  for (std::size_t i = 0; i < 6; ++i) {
    const AxisSettings& a = p.axes[i];
    axes.append(QJsonObject{{"device_axis", deviceAxisNames()[i]},
                            {"motion", QString::fromStdString(motionAxisName(a.motion))},
                            {"dead_zone", a.deadZone},
                            {"sensitivity", a.sensitivity},
                            {"curve", a.curve},
                            {"invert", a.invert}});
  }
  QJsonObject buttons;
  for (const auto& [button, action] : p.buttons)
    buttons.insert(QString::number(button), QString::fromStdString(navigationActionName(action)));
  QJsonObject keys;
  for (const auto& [command, list] : p.keys) {
    QJsonArray l;
    for (const std::string& k : list) l.append(QString::fromStdString(k));
    keys.insert(QString::fromStdString(command), l);
  }
  const QJsonObject o{{"format", kFormat},
                      {"version", kVersion},
                      {"name", QString::fromStdString(p.name)},
                      {"full_scale", p.fullScale},
                      {"max_speed_mm_per_s", p.maxSpeedMmPerS},
                      {"max_turn_deg_per_s", p.maxTurnDegPerS},
                      {"dominant_axis", p.dominantAxis},
                      {"axes", axes},
                      {"buttons", buttons},
                      {"keys", keys}};
  return QJsonDocument(o).toJson(QJsonDocument::Indented).toStdString();
}

InputProfile profileFromJson(const std::string& text) {
  QJsonParseError err;
  const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(text), &err);
  if (err.error != QJsonParseError::NoError)
    throw Error("input profile: not JSON (" + str(err.errorString()) + " at character " +
                std::to_string(err.offset) + ")");
  if (!doc.isObject()) throw Error("input profile: not a JSON object");
  const QJsonObject o = doc.object();
  if (!o.value("format").isString() || o.value("format").toString() != kFormat)
    throw Error(std::string("input profile: not an input profile ('format' must be \"") + kFormat +
                "\")");
  const QJsonValue version = o.value("version");
  if (!version.isDouble() || version.toDouble() != std::floor(version.toDouble()) ||
      !std::isfinite(version.toDouble()) || version.toDouble() < 1)
    bad("version", "must be a whole number from 1");
  if (version.toDouble() > kVersion)
    throw Error("input profile: version " + std::to_string(version.toInt()) +
                " is newer than this VirEn reads (" + std::to_string(kVersion) +
                "); update VirEn or export the profile again");
  onlyKnownFields(o,
                  {"format", "version", "name", "full_scale", "max_speed_mm_per_s",
                   "max_turn_deg_per_s", "dominant_axis", "axes", "buttons", "keys"},
                  "");
  InputProfile p = defaultProfile();
  if (o.contains("name")) {
    if (!o.value("name").isString()) bad("name", "must be a string");
    p.name = str(o.value("name").toString());
    if (p.name.empty() || p.name.size() > 200) bad("name", "must be 1 to 200 characters");
  }
  p.fullScale = number(o, "full_scale", "full_scale", 1, 32767, false, p.fullScale);
  p.maxSpeedMmPerS =
      number(o, "max_speed_mm_per_s", "max_speed_mm_per_s", 0, 200, true, p.maxSpeedMmPerS);
  p.maxTurnDegPerS =
      number(o, "max_turn_deg_per_s", "max_turn_deg_per_s", 0, 360, true, p.maxTurnDegPerS);
  p.dominantAxis = boolean(o, "dominant_axis", "dominant_axis", p.dominantAxis);
  if (o.contains("axes")) readAxes(o.value("axes"), p);
  if (o.contains("buttons")) readButtons(o.value("buttons"), p);
  if (o.contains("keys")) readKeys(o.value("keys"), p);
  return p;
}

}  // namespace viren::input
