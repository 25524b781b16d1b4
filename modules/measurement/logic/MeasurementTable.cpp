#include "viren/measure/MeasurementTable.h"

#include <cmath>
#include <cstdio>
#include <optional>

namespace viren::measure {

namespace {

// %.10g: a length in mm to well under a micrometre, and no trailing zeros; "C" formatting (no
// locale's decimal comma, which would break the columns).
std::string number(double v) {
  if (!std::isfinite(v)) return {};
  char buf[32];
  // -0 (a negated zero coordinate) prints as 0.
  std::snprintf(buf, sizeof buf, "%.10g", v == 0 ? 0.0 : v);
  return buf;
}

}  // namespace

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
  return out;
}

std::string measurementsCsv(const std::vector<NamedMeasurement>& measurements) {
  std::string out = "name,kind,value,unit,x_mm,y_mm,z_mm\n";
  for (const NamedMeasurement& m : measurements) {
    const std::optional<MeasurementValue> value = measurementValue(m.data);
    const std::optional<Vec3> at = measurementLocation(m.data);
    out += csvField(m.name) + ',' + measurementKindName(m.data.kind) + ',';
    out += value ? number(value->value) + ',' + value->unit : std::string(",");
    for (int a = 0; a < 3; ++a) out += ',' + (at ? number((*at)[a]) : std::string());
    out += '\n';
  }
  return out;
}

}  // namespace viren::measure
