// Slicer markups JSON (Markups.h): a file written by hand in Slicer 5's exact format, in RAS,
// with a Fiducial of two points, a Line, an Angle, a Curve (with an undefined placeholder point)
// and a locked red ClosedCurve: the LPS conversion (x and y negated), the values (line 50 mm,
// angle 60 deg, curve 30 mm, contour 400 mm2), names, colour, visibility, lock; the round trip
// write -> read of every kind (an ellipse comes back as a 64-point contour of its area); hostile
// input: truncated JSON, wrong types, NaN and infinity, no or too few points, unknown types and
// coordinate systems, a file over 64 MB.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/core/Measurement.h"
#include "viren/measure/Markups.h"

using namespace viren;
using viren::measure::parseMarkups;
using viren::measure::readMarkups;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string slicerFile() {
  return std::string(VIREN_SOURCE_DIR) + "/tests/unit/measurement/data/slicer_markups_ras.mrk.json";
}

void expectPoint(const Vec3& a, const Vec3& b) {
  EXPECT_NEAR(a[0], b[0], 1e-12);
  EXPECT_NEAR(a[1], b[1], 1e-12);
  EXPECT_NEAR(a[2], b[2], 1e-12);
}

/// A markups document of one markup; `type`, `system` and `points` are JSON text.
std::string doc(const std::string& type, const std::string& points,
                const std::string& system = "\"LPS\"") {
  return R"({"@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#",
 "markups": [{"type": )" +
         type + R"(, "coordinateSystem": )" + system +
         R"(, "coordinateUnits": "mm", "controlPoints": )" + points + "}]}";
}

std::string cp(const std::string& position) {
  return R"({"id": "1", "label": "X-1", "position": )" + position +
         R"(, "positionStatus": "defined"})";
}

void expectRefused(const std::string& json, const std::string& words) {
  try {
    parseMarkups(json, "test.mrk.json");
    ADD_FAILURE() << "accepted: " << json;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.mrk.json"), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Markups, ReadsSlicersFileInRas) {
  const auto m = readMarkups(slicerFile());
  ASSERT_EQ(m.size(), 6u);  // two fiducial points, a line, an angle, a curve, a closed curve

  EXPECT_EQ(m[0].name, "F-1");
  EXPECT_EQ(m[0].data.kind, MeasurementKind::Point);
  expectPoint(m[0].data.pointsMm[0], {-10.5, 20.0, 30.0});  // RAS (10.5, -20, 30)
  EXPECT_EQ(m[0].data.description, "polyp tip");
  EXPECT_EQ(m[0].data.color, (std::array<std::uint8_t, 3>{102, 255, 255}));
  EXPECT_EQ(m[1].name, "F-2");
  expectPoint(m[1].data.pointsMm[0], {-1, -2, 3});

  EXPECT_EQ(m[2].name, "L");
  EXPECT_EQ(m[2].data.kind, MeasurementKind::Ruler);
  expectPoint(m[2].data.pointsMm[1], {-30, -40, 0});
  EXPECT_NEAR(measurementValue(m[2].data)->value, 50.0, 1e-12);
  EXPECT_EQ(m[2].data.color, (std::array<std::uint8_t, 3>{0, 0, 255}));

  EXPECT_EQ(m[3].name, "A");
  EXPECT_EQ(m[3].data.kind, MeasurementKind::Angle);
  EXPECT_NEAR(measurementValue(m[3].data)->value, 60.0, 1e-9);
  EXPECT_FALSE(m[3].data.visible);

  EXPECT_EQ(m[4].name, "OC");
  EXPECT_EQ(m[4].data.kind, MeasurementKind::Curve);
  EXPECT_EQ(m[4].data.pointsMm.size(), 4u);  // the undefined placeholder is skipped
  EXPECT_NEAR(measurementValue(m[4].data)->value, 30.0, 1e-12);

  EXPECT_EQ(m[5].name, "CC");
  EXPECT_EQ(m[5].data.kind, MeasurementKind::ClosedContour);
  EXPECT_TRUE(m[5].data.locked);
  EXPECT_EQ(m[5].data.color, (std::array<std::uint8_t, 3>{255, 0, 0}));
  EXPECT_NEAR(measurementValue(m[5].data)->value, 400.0, 1e-9);
  EXPECT_NEAR(polygonPerimeterMm(m[5].data.pointsMm), 80.0, 1e-9);
  expectPoint(m[5].data.pointsMm[0], {10, 10, 5});
}

TEST(Markups, RoundTripOfEveryKind) {
  std::vector<NamedMeasurement> in = readMarkups(slicerFile());
  NamedMeasurement e;
  e.name = "Ellipse, \"ROI\"";
  e.data.kind = MeasurementKind::Ellipse;
  e.data.pointsMm = {{-5, 12, 100}, {5, 12, 100}, {-5, 12, 106}};  // a = 10, b = 6
  e.data.color = {12, 34, 56};
  e.data.description = "an ellipse";
  in.push_back(e);

  const auto dir = viren::test::scratchDir("markups_round_trip");
  const std::string path = (dir / "out.mrk.json").string();
  measure::writeMarkups(path, in);
  const auto back = readMarkups(path);
  ASSERT_EQ(back.size(), in.size());
  for (std::size_t i = 0; i + 1 < in.size(); ++i) EXPECT_EQ(back[i], in[i]) << in[i].name;
  // The ellipse is a closed curve of 64 points on it: same name, colour, area within 0.2 %.
  const NamedMeasurement& b = back.back();
  EXPECT_EQ(b.name, e.name);
  EXPECT_EQ(b.data.kind, MeasurementKind::ClosedContour);
  EXPECT_EQ(b.data.pointsMm.size(), 64u);
  EXPECT_EQ(b.data.color, e.data.color);
  EXPECT_EQ(b.data.description, e.data.description);
  EXPECT_NEAR(measurementValue(b.data)->value / (60 * kPi), 1.0, 2e-3);

  // Written in LPS with Slicer's fields.
  std::ifstream f(path);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (const char* field :
       {"\"@schema\"", "markups-schema-v1.0.3.json#", "\"coordinateSystem\": \"LPS\"",
        "\"coordinateUnits\": \"mm\"", "\"positionStatus\": \"defined\"", "\"orientation\"",
        "\"type\": \"ClosedCurve\"", "\"type\": \"Fiducial\"", "\"type\": \"Line\"",
        "\"type\": \"Angle\"", "\"type\": \"Curve\"", "\"selectedColor\"", "\"measurements\""})
    EXPECT_NE(text.find(field), std::string::npos) << field;
}

TEST(Markups, UnitsAndLpsInput) {
  std::string text =
      doc("\"Line\"", "[" + cp("[1000, 2000, 0]") + ", " + cp("[4000, 6000, 0]") + "]");
  const auto m = parseMarkups(text, "lps");
  ASSERT_EQ(m.size(), 1u);
  expectPoint(m[0].data.pointsMm[1], {4000, 6000, 0});  // LPS: as written
  EXPECT_NEAR(measurementValue(m[0].data)->value, 5000.0, 1e-9);
  text.replace(text.find("\"mm\""), 4, "\"um\"");  // micrometres
  EXPECT_NEAR(measurementValue(parseMarkups(text, "um")[0].data)->value, 5.0, 1e-12);
}

TEST(Markups, HostileInputIsRefusedWithAReason) {
  const std::string good = doc("\"Line\"", "[" + cp("[0, 0, 0]") + ", " + cp("[1, 0, 0]") + "]");
  ASSERT_EQ(parseMarkups(good, "good").size(), 1u);
  expectRefused(good.substr(0, good.size() / 2), "not valid JSON");
  expectRefused("[1, 2, 3]", "not a JSON object");
  expectRefused(R"({"markups": 5})", "\"markups\" is missing or not a list");
  expectRefused(R"({"markups": ["Line"]})", "markup 1: is not an object");
  expectRefused(doc("7", "[]"), "\"type\" is not a string");
  expectRefused(doc("\"Plane\"", "[" + cp("[0, 0, 0]") + "]"), "unsupported markup type");
  expectRefused(doc("\"Line\"", "[" + cp("[0, 0, 0]") + "]", "\"IJK\""), "coordinateSystem");
  expectRefused(doc("\"Line\"", "{}"), "\"controlPoints\" is missing or not a list");
  expectRefused(doc("\"Line\"", "[]"), "no defined control points");
  expectRefused(doc("\"Fiducial\"", "[]"), "no defined control points");
  expectRefused(doc("\"Line\"", "[" + cp("[0, 0, 0]") + "]"), "at least 2");
  expectRefused(doc("\"Angle\"", "[" + cp("[0, 0, 0]") + ", " + cp("[1, 0, 0]") + "]"),
                "at least 3");
  expectRefused(doc("\"Line\"",
                    "[" + cp("[0, 0, 0]") + ", " + cp("[1, 0, 0]") + ", " + cp("[2, 0, 0]") + "]"),
                "at most 2");
  expectRefused(doc("\"ClosedCurve\"", "[" + cp("[0, 0, 0]") + ", " + cp("[1, 0, 0]") + "]"),
                "at least 3");
  expectRefused(doc("\"Line\"", "[" + cp("[\"0\", 0, 0]") + ", " + cp("[1, 0, 0]") + "]"),
                "not a finite number");
  expectRefused(doc("\"Line\"", "[" + cp("[0, 0]") + ", " + cp("[1, 0, 0]") + "]"),
                "control point 1: \"position\" is not 3 numbers");
  expectRefused(doc("\"Line\"", "[" + cp("[NaN, 0, 0]") + ", " + cp("[1, 0, 0]") + "]"),
                "not valid JSON");
  // Beyond a double's range: Qt's parser refuses it ("illegal number"), never an infinity.
  expectRefused(doc("\"Line\"", "[" + cp("[1e999, 0, 0]") + ", " + cp("[1, 0, 0]") + "]"),
                "not valid JSON");
  std::string lockedText = good;
  lockedText.replace(lockedText.find("\"coordinateUnits\""), 0, "\"locked\": \"yes\", ");
  expectRefused(lockedText, "\"locked\" is not true or false");
  std::string units = good;
  units.replace(units.find("\"mm\""), 4, "\"inch\"");
  expectRefused(units, "coordinateUnits");
}

TEST(Markups, FilesTooLargeOrMissing) {
  const auto dir = viren::test::scratchDir("markups_files");
  const std::string huge = (dir / "huge.mrk.json").string();
  { std::ofstream(huge) << "{"; }
  std::filesystem::resize_file(huge, measure::kMaxMarkupsBytes + 1);  // sparse: no disk used
  EXPECT_THROW(readMarkups(huge), IoError);
  EXPECT_THROW(readMarkups((dir / "absent.mrk.json").string()), IoError);
  EXPECT_THROW(readMarkups(dir.string()), IoError);  // a folder
}

TEST(Markups, WriteRefusesIncompleteMeasurements) {
  NamedMeasurement half;
  half.name = "half";
  half.data.kind = MeasurementKind::Ruler;
  half.data.pointsMm = {{0, 0, 0}};
  EXPECT_THROW(measure::markupsJson({half}), Error);
}
