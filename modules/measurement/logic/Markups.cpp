#include "viren/measure/Markups.h"

#include <QByteArray>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QJsonValue>
#include <QString>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <system_error>

#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"

namespace viren::measure {

namespace {

const char* const kSchema =
    "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/"
    "Schema/markups-schema-v1.0.3.json#";

QString q(const std::string& s) { return QString::fromStdString(s); }

// Every lookup names where it is ("markup 2 (Line), control point 3: ...") so that a user can
// find the bad line of a hand-edited file. An absent key gives the fallback; a present key of
// the wrong type is an error, never silently the fallback.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw IoError(source_ + ": " + (where.empty() ? "" : where + ": ") + what);
  }
  std::string string(const QJsonObject& o, const char* key, const std::string& where,
                     const std::string& fallback) const {
    const QJsonValue v = o.value(key);
    if (v.isUndefined() || v.isNull()) return fallback;
    if (!v.isString()) fail(where, std::string("\"") + key + "\" is not a string");
    return v.toString().toStdString();
  }
  bool boolean(const QJsonObject& o, const char* key, const std::string& where,
               bool fallback) const {
    const QJsonValue v = o.value(key);
    if (v.isUndefined() || v.isNull()) return fallback;
    if (!v.isBool()) fail(where, std::string("\"") + key + "\" is not true or false");
    return v.toBool();
  }
  // Exactly `n` finite numbers.
  std::vector<double> numbers(const QJsonValue& v, int n, const char* key,
                              const std::string& where) const {
    if (!v.isArray() || v.toArray().size() != n)
      fail(where, std::string("\"") + key + "\" is not " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const QJsonValue& x : v.toArray()) {
      // JSON has no NaN or infinity and Qt's parser refuses a number beyond a double's range
      // ("illegal number"), so a finite check here only guards against a parser that would not.
      if (!x.isDouble() || !std::isfinite(x.toDouble()))
        fail(where, std::string("\"") + key + "\" holds something that is not a finite number");
      out.push_back(x.toDouble());
    }
    return out;
  }

 private:
  std::string source_;
};

std::optional<MeasurementKind> kindOfType(const std::string& type) {
  if (type == "Fiducial") return MeasurementKind::Point;
  if (type == "Line") return MeasurementKind::Ruler;
  if (type == "Angle") return MeasurementKind::Angle;
  if (type == "Curve") return MeasurementKind::Curve;
  if (type == "ClosedCurve") return MeasurementKind::ClosedContour;
  return std::nullopt;
}

std::uint8_t toByte(double c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

void readMarkup(const Reader& r, const QJsonObject& m, int index,
                std::vector<NamedMeasurement>& out) {
  std::string where = "markup " + std::to_string(index);
  const std::string type = r.string(m, "type", where, "");
  if (type.empty()) r.fail(where, "has no \"type\"");
  where += " (" + type + ")";
  const std::optional<MeasurementKind> kind = kindOfType(type);
  if (!kind)
    r.fail(where, "unsupported markup type \"" + type +
                      "\" (Fiducial, Line, Angle, Curve and ClosedCurve are read)");
  const std::string system = r.string(m, "coordinateSystem", where, "LPS");
  if (system != "LPS" && system != "RAS")
    r.fail(where, "unknown coordinateSystem \"" + system + "\" (LPS or RAS)");
  const std::string units = r.string(m, "coordinateUnits", where, "mm");
  double toMm = 1;
  if (units == "um")
    toMm = 0.001;
  else if (units != "mm")
    r.fail(where, "unknown coordinateUnits \"" + units + "\" (mm or um)");
  // RAS -> LPS: the patient's right-left and anterior-posterior axes point the other way.
  const double flip = system == "RAS" ? -1.0 : 1.0;

  MeasurementData base;
  base.kind = *kind;
  base.locked = r.boolean(m, "locked", where, false);
  const QJsonValue display = m.value("display");
  if (!display.isUndefined() && !display.isNull()) {
    if (!display.isObject()) r.fail(where, "\"display\" is not an object");
    const QJsonObject d = display.toObject();
    base.visible = r.boolean(d, "visibility", where + ", display", true);
    if (d.contains("color")) {
      const std::vector<double> c = r.numbers(d.value("color"), 3, "color", where + ", display");
      base.color = {toByte(c[0]), toByte(c[1]), toByte(c[2])};
    }
  }
  const std::string markupName = r.string(m, "name", where, "");

  const QJsonValue cpv = m.value("controlPoints");
  if (!cpv.isArray()) r.fail(where, "\"controlPoints\" is missing or not a list");
  struct Cp {
    Vec3 p;
    std::string label, description;
  };
  std::vector<Cp> points;
  int cpIndex = 0;
  for (const QJsonValue& v : cpv.toArray()) {
    const std::string at = where + ", control point " + std::to_string(++cpIndex);
    if (!v.isObject()) r.fail(at, "is not an object");
    const QJsonObject cp = v.toObject();
    // Placeholders Slicer keeps for points still to be placed carry no position.
    if (r.string(cp, "positionStatus", at, "defined") != "defined") continue;
    const std::vector<double> x = r.numbers(cp.value("position"), 3, "position", at);
    r.boolean(cp, "locked", at, false);
    r.boolean(cp, "visibility", at, true);
    r.boolean(cp, "selected", at, true);
    // "+ 0.0" turns the -0 that negating a RAS zero gives into 0 (a table would show "-0").
    points.push_back({{flip * x[0] * toMm + 0.0, flip * x[1] * toMm + 0.0, x[2] * toMm},
                      r.string(cp, "label", at, ""),
                      r.string(cp, "description", at, "")});
  }
  if (points.empty()) r.fail(where, "has no defined control points");

  if (*kind == MeasurementKind::Point) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      NamedMeasurement n{points[i].label, base};
      if (n.name.empty())
        n.name = (markupName.empty() ? "F" : markupName) + "-" + std::to_string(i + 1);
      n.data.pointsMm = {points[i].p};
      n.data.description = points[i].description;
      out.push_back(std::move(n));
    }
    return;
  }
  // Slicer keeps the node's name outside the file (it is the file's name) unless "name" is
  // written; its default label format "%N-%d" makes the first label "<name>-1", so that is where
  // the name is recovered from.
  std::string name = markupName;
  if (name.empty()) {
    name = points.front().label;
    if (r.string(m, "labelFormat", where, "%N-%d") == "%N-%d" && name.size() > 2 &&
        name.compare(name.size() - 2, 2, "-1") == 0)
      name.resize(name.size() - 2);
  }
  NamedMeasurement n{name.empty() ? type + " " + std::to_string(index) : name, base};
  n.data.description = points.front().description;
  for (const Cp& c : points) n.data.pointsMm.push_back(c.p);
  if (const std::string why = measurementProblem(n.data); !why.empty()) r.fail(where, why);
  out.push_back(std::move(n));
}

QJsonArray array(const Vec3& p) { return {p[0], p[1], p[2]}; }
QJsonArray colour(const std::array<std::uint8_t, 3>& c) {
  return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
}

QJsonObject measurementEntry(const char* name, double value, const char* units,
                             const char* format) {
  QJsonObject e;
  e["name"] = name;
  e["enabled"] = true;
  e["value"] = value;
  e["units"] = units;
  e["printFormat"] = format;
  return e;
}

// One markup as Slicer 5 writes it (the fields of markups-schema-v1.0.3), in LPS mm.
QJsonObject writeMarkup(const NamedMeasurement& n) {
  const MeasurementData& d = n.data;
  std::vector<Vec3> pts = d.pointsMm;
  QString type;
  QJsonArray values;
  switch (d.kind) {
    case MeasurementKind::Point:
      type = "Fiducial";
      break;
    case MeasurementKind::Ruler:
      type = "Line";
      values.append(measurementEntry("length", rulerLengthMm(pts[0], pts[1]), "mm", "%-#4.4gmm"));
      break;
    case MeasurementKind::Angle:
      type = "Angle";
      values.append(
          measurementEntry("angle", angleDegrees(pts[0], pts[1], pts[2]), "deg", "%3.1f%s"));
      break;
    case MeasurementKind::Curve:
      type = "Curve";
      values.append(measurementEntry("length", polylineLengthMm(pts), "mm", "%-#4.4gmm"));
      break;
    case MeasurementKind::Ellipse:
      pts = ellipsePolygon(ellipseGeometry(d.pointsMm), kEllipseExportPoints);
      [[fallthrough]];
    case MeasurementKind::ClosedContour:
      type = "ClosedCurve";
      values.append(measurementEntry("length", polygonPerimeterMm(pts), "mm", "%-#4.4gmm"));
      values.append(measurementEntry("area", polygonAreaMm2(pts), "mm2", "%-#4.4gmm2"));
      break;
  }
  QJsonArray cps;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    QJsonObject cp;
    cp["id"] = QString::number(static_cast<qulonglong>(i + 1));
    // A Fiducial's only point carries the name (it is read back as the Point's name).
    cp["label"] =
        d.kind == MeasurementKind::Point ? q(n.name) : q(n.name + "-" + std::to_string(i + 1));
    cp["description"] = i == 0 ? q(d.description) : QString();
    cp["associatedNodeID"] = "";
    cp["position"] = array(pts[i]);
    // Slicer's identity orientation in LPS (its RAS identity with x and y negated).
    cp["orientation"] = QJsonArray{-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0};
    cp["selected"] = true;
    cp["locked"] = d.locked;
    cp["visibility"] = true;
    cp["positionStatus"] = "defined";
    cps.append(cp);
  }
  QJsonObject display;
  display["visibility"] = d.visible;
  display["opacity"] = 1.0;
  // Slicer draws selected control points (the default) in selectedColor: both carry the colour so
  // that Slicer shows the one the workstation did.
  display["color"] = colour(d.color);
  display["selectedColor"] = colour(d.color);
  display["propertiesLabelVisibility"] = true;
  display["pointLabelsVisibility"] = d.kind == MeasurementKind::Point;

  QJsonObject m;
  m["type"] = type;
  m["name"] = q(n.name);
  m["coordinateSystem"] = "LPS";
  m["coordinateUnits"] = "mm";
  m["locked"] = d.locked;
  m["fixedNumberOfControlPoints"] = false;
  m["labelFormat"] = "%N-%d";
  m["lastUsedControlPointNumber"] = static_cast<int>(pts.size());
  m["controlPoints"] = cps;
  m["measurements"] = values;
  m["display"] = display;
  return m;
}

}  // namespace

std::vector<NamedMeasurement> parseMarkups(const std::string& json, const std::string& source) {
  const Reader r(source);
  if (json.size() > kMaxMarkupsBytes)
    r.fail("", "larger than " + std::to_string(kMaxMarkupsBytes >> 20) + " MB: not a markups file");
  QJsonParseError err{};
  const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(json), &err);
  if (err.error != QJsonParseError::NoError)
    r.fail("", "not valid JSON (" + err.errorString().toStdString() + " at byte " +
                   std::to_string(err.offset) + ")");
  if (!doc.isObject()) r.fail("", "the top level is not a JSON object");
  const QJsonObject root = doc.object();
  const std::string schema = r.string(root, "@schema", "", "");
  if (!schema.empty() && schema.find("markups-schema") == std::string::npos)
    r.fail("", "\"@schema\" is not Slicer's markups schema: " + schema);
  const QJsonValue list = root.value("markups");
  if (!list.isArray()) r.fail("", "\"markups\" is missing or not a list");
  std::vector<NamedMeasurement> out;
  int index = 0;
  for (const QJsonValue& v : list.toArray()) {
    ++index;
    if (!v.isObject()) r.fail("markup " + std::to_string(index), "is not an object");
    readMarkup(r, v.toObject(), index, out);
  }
  return out;
}

std::vector<NamedMeasurement> readMarkups(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError("cannot read '" + path + "': no such file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw IoError("cannot read '" + path + "': " + ec.message());
  // Checked before reading: a mistaken multi-gigabyte file is refused without loading it.
  if (size > kMaxMarkupsBytes)
    throw IoError(path + ": larger than " + std::to_string(kMaxMarkupsBytes >> 20) +
                  " MB: not a markups file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open '" + path + "'");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError("cannot read '" + path + "'");
  return parseMarkups(text, path);
}

std::string markupsJson(const std::vector<NamedMeasurement>& measurements) {
  QJsonArray list;
  for (const NamedMeasurement& n : measurements) {
    if (const std::string why = measurementProblem(n.data); !why.empty())
      throw Error("cannot export '" + n.name + "': " + why);
    list.append(writeMarkup(n));
  }
  QJsonObject root;
  root["@schema"] = kSchema;
  root["markups"] = list;
  return QJsonDocument(root).toJson(QJsonDocument::Indented).toStdString();
}

void writeMarkups(const std::string& path, const std::vector<NamedMeasurement>& measurements) {
  writeFileAtomically(path, markupsJson(measurements));
}

}  // namespace viren::measure
