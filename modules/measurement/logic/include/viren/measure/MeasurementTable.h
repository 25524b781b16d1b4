#pragma once
/// \file MeasurementTable.h
/// The measurements as a table of text: `viren-cli markups -o OUT.csv`, and the Measurements
/// pane's "export CSV" and "copy as text" (one implementation, so the three agree).

#include <string>
#include <vector>

#include "viren/core/Measurement.h"

namespace viren::measure {

/// CSV (RFC 4180, "\n" line ends) with the header `name,kind,value,unit,x_mm,y_mm,z_mm` and one
/// row per measurement: kind as measurementKindName, value and unit as measurementValue (mm for
/// rulers and curves, deg for angles, mm2 for contour and ellipse ROIs; both empty for a point or
/// an incomplete measurement), the location (measurementLocation: the point, the first point, the
/// angle's vertex, the contour's centroid, the ellipse's centre) in world LPS mm, empty without
/// points. Numbers with up to 10 significant digits; a field with a comma, a quote or a line
/// break is quoted, its quotes doubled.
std::string measurementsCsv(const std::vector<NamedMeasurement>& measurements);

/// One CSV field, quoted when needed (see measurementsCsv).
std::string csvField(const std::string& text);

}  // namespace viren::measure
