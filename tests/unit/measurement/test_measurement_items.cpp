// The measurements' table (MeasurementTable.h): the CSV that viren-cli markups writes and the
// Measurements pane exports and copies: one row per measurement with the kind's value and unit,
// the location rule, empty cells for a point's value, and quoting of names with commas, quotes and
// line breaks.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "viren/core/Measurement.h"
#include "viren/measure/MeasurementTable.h"

using namespace viren;
using viren::measure::measurementsCsv;

namespace {

NamedMeasurement named(const std::string& name, MeasurementKind kind, std::vector<Vec3> pts) {
  NamedMeasurement n;
  n.name = name;
  n.data.kind = kind;
  n.data.pointsMm = std::move(pts);
  return n;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(MeasurementTable, OneRowPerMeasurementWithValueUnitAndLocation) {
  const std::vector<NamedMeasurement> m{
      named("P", MeasurementKind::Point, {{1.5, -2, 3}}),
      named("R", MeasurementKind::Ruler, {{0, 0, 0}, {3, 4, 0}}),
      named("A", MeasurementKind::Angle, {{1, 0, 5}, {0, 0, 5}, {0, 1, 5}}),
      named("C", MeasurementKind::Curve, {{0, 0, 0}, {0, 0, 2}, {0, 2, 2}}),
      named("Sq", MeasurementKind::ClosedContour, {{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}}),
      named("E", MeasurementKind::Ellipse, {{10, 10, 10}, {12, 10, 10}, {10, 11, 10}}),
  };
  const auto l = lines(measurementsCsv(m));
  ASSERT_EQ(l.size(), 7u);
  EXPECT_EQ(l[0], "name,kind,value,unit,x_mm,y_mm,z_mm");
  EXPECT_EQ(l[1], "P,point,,,1.5,-2,3");
  EXPECT_EQ(l[2], "R,ruler,5,mm,0,0,0");
  EXPECT_EQ(l[3], "A,angle,90,deg,0,0,5");
  EXPECT_EQ(l[4], "C,curve,4,mm,0,0,0");
  EXPECT_EQ(l[5], "Sq,closed_contour,16,mm2,2,2,0");      // the centroid
  EXPECT_EQ(l[6], "E,ellipse,6.283185307,mm2,10,10,10");  // pi * 2 * 1 at the centre
}

TEST(MeasurementTable, IncompleteMeasurementHasNoValue) {
  const auto l = lines(measurementsCsv({named("half", MeasurementKind::Ruler, {{1, 2, 3}}),
                                        named("none", MeasurementKind::Curve, {})}));
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[1], "half,ruler,,,1,2,3");
  EXPECT_EQ(l[2], "none,curve,,,,,");
}

TEST(MeasurementTable, NamesAreQuotedWhenNeeded) {
  EXPECT_EQ(measure::csvField("plain name"), "plain name");
  EXPECT_EQ(measure::csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(measure::csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(measure::csvField("two\nlines"), "\"two\nlines\"");
  const std::string csv = measurementsCsv(
      {named("Polyp, 42 cm \"sessile\"", MeasurementKind::Ruler, {{0, 0, 0}, {0, 0, 8.25}})});
  EXPECT_NE(csv.find("\n\"Polyp, 42 cm \"\"sessile\"\"\",ruler,8.25,mm,0,0,0\n"), std::string::npos)
      << csv;
}
