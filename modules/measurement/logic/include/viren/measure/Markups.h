#pragma once
/// \file Markups.h
/// 3D Slicer's markups JSON (.mrk.json, schema markups-schema-v1.0.3) to and from measurements,
/// so that measurements travel between the workstation and Slicer. The mapping:
///   Fiducial    <-> Point: a Fiducial markup of N control points is read as N Point
///                   measurements (each named by its control point's label), because the
///                   workstation's measurements are single items the table lists one by one; each
///                   Point is written as a Fiducial markup of one control point.
///   Line        <-> Ruler (2 points), Angle <-> Angle (3 points, the vertex second),
///   Curve       <-> Curve (2 or more), ClosedCurve <-> ClosedContour (3 or more).
///   Ellipse      -> ClosedCurve of kEllipseExportPoints points on the ellipse (Slicer has no
///                   ellipse markup; it reads back as a ClosedContour whose area is the ellipse's
///                   within 0.2 %).
/// Coordinates: "RAS" files are converted to LPS (x and y negated) on reading; files are written
/// in LPS. "coordinateUnits" "mm" (or absent) and "um" are read. Control points whose
/// positionStatus is not "defined" (Slicer's placeholders: "undefined", "preview") are skipped.
/// Colour comes from display.color (0..1), visibility from display.visibility, lock from the
/// markup's "locked", the description from the first control point's. A markup's name is its
/// "name" when written (this writer does), else its first control point's label without the
/// "-1" that Slicer's default label format "%N-%d" appends.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "viren/core/Measurement.h"

namespace viren::measure {

/// Points of the closed curve an ellipse is written as.
constexpr int kEllipseExportPoints = 64;
/// Larger markups files are refused before they are read (a markups file is kilobytes).
constexpr std::uint64_t kMaxMarkupsBytes = 64ull << 20;

/// Parses markups JSON text; `source` names it in messages. Throws viren::IoError (the message
/// says what and where: "markup 2, control point 3: position is not three numbers") for text
/// that is not JSON, wrong types, an unknown markup type or coordinate system, a non-finite
/// coordinate, too few or too many points for the type.
std::vector<NamedMeasurement> parseMarkups(const std::string& json, const std::string& source);
/// Reads a .mrk.json file (IoError as parseMarkups, and for a missing, unreadable or larger than
/// kMaxMarkupsBytes file).
std::vector<NamedMeasurement> readMarkups(const std::string& path);

/// The markups JSON of `measurements` (LPS, indented as Slicer writes it). Throws viren::Error
/// for an incomplete measurement (measurementProblem).
std::string markupsJson(const std::vector<NamedMeasurement>& measurements);
/// Writes markupsJson through AtomicFile (IoError on failure, an existing file kept).
void writeMarkups(const std::string& path, const std::vector<NamedMeasurement>& measurements);

}  // namespace viren::measure
