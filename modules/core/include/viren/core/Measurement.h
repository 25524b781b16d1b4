#pragma once
/// \file Measurement.h
/// Measurements owned by the study (points, rulers, angles, curves, contour and ellipse ROIs) in
/// world LPS mm, their undoable edit, and the one implementation of their values (length,
/// angle, area, perimeter) that the views' labels, the Measurements pane, the CSV table and the
/// markups export all show. Adding, deleting and renaming a measurement go through the study's
/// own commands (Study::addItemUndoable, removeItemUndoable, renameItemUndoable); everything
/// else a user does to one (placing a point, dragging a handle, colour, visibility, lock) is a
/// MeasurementEditCommand.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "viren/core/StudyItem.h"
#include "viren/core/UndoStack.h"
#include "viren/core/Vec3.h"

namespace viren {

class Study;

/// What a measurement's points mean.
enum class MeasurementKind {
  Point,          ///< one point
  Ruler,          ///< two points: the distance between them
  Angle,          ///< three points, the vertex in the middle
  Curve,          ///< an open polyline of two or more points: its length
  ClosedContour,  ///< a polygon ROI of three or more points (closed implicitly)
  /// An ellipse ROI of three points: the centre, the end of the first semi-axis, and a point
  /// that gives the second semi-axis as its offset from the centre perpendicular to the first
  /// (so a handle dragged off the perpendicular still defines one ellipse in one plane).
  Ellipse
};

/// A measurement's content. The name lives in the StudyItem (the study pane renames it).
struct MeasurementData {
  MeasurementKind kind = MeasurementKind::Point;
  std::vector<Vec3> pointsMm;  ///< world LPS mm
  std::array<std::uint8_t, 3> color{255, 215, 0};
  bool visible = true;
  bool locked = false;  ///< a locked measurement refuses every edit but unlocking
  std::string description;

  bool operator==(const MeasurementData& o) const = default;
};

/// A measurement with its name, outside a study (markups files, CSV tables).
struct NamedMeasurement {
  std::string name;
  MeasurementData data;
  bool operator==(const NamedMeasurement& o) const = default;
};

/// Stable lower-case names: "point", "ruler", "angle", "curve", "closed_contour", "ellipse"
/// (the CSV's kind column).
std::string measurementKindName(MeasurementKind kind);
/// The kind of a name measurementKindName gives; nullopt for other text.
std::optional<MeasurementKind> measurementKindFromName(const std::string& name);
/// The fewest points a complete measurement of `kind` has (1, 2, 3, 2, 3, 3).
std::size_t minimumPoints(MeasurementKind kind);
/// The most points (1, 2, 3, 3 for Point, Ruler, Angle, Ellipse; unbounded for the others).
std::size_t maximumPoints(MeasurementKind kind);
/// Why `m` is not a complete measurement ("" when it is): a non-finite coordinate, too few or
/// too many points, a degenerate ellipse (an axis of zero length).
std::string measurementProblem(const MeasurementData& m);

/// Distance between two points (mm).
double rulerLengthMm(const Vec3& a, const Vec3& b);
/// The angle at `vertex` between the rays to `a` and `c`, 0 to 180 degrees; NaN when a ray has
/// zero length.
double angleDegrees(const Vec3& a, const Vec3& vertex, const Vec3& c);
/// Length of the open polyline (mm); 0 for fewer than two points.
double polylineLengthMm(const std::vector<Vec3>& points);

/// A polygon in 3D on its best-fit plane: the Newell normal (robust for any simple polygon, also
/// a concave or slightly non-planar one) through the vertices' centroid.
struct PolygonPlane {
  Vec3 centroid{0, 0, 0};       ///< mean of the vertices
  Vec3 normal{0, 0, 1};         ///< unit; right-handed with the vertex order
  Vec3 u{1, 0, 0}, v{0, 1, 0};  ///< unit in-plane axes, u x v = normal
  bool valid = false;           ///< false for fewer than three points or a zero-area polygon
};
PolygonPlane polygonPlane(const std::vector<Vec3>& points);
/// Area (mm^2) of the polygon projected on its best-fit plane (half the Newell vector's length).
double polygonAreaMm2(const std::vector<Vec3>& points);
/// Perimeter (mm) of the polygon projected on its best-fit plane, the closing edge included.
double polygonPerimeterMm(const std::vector<Vec3>& points);

/// An ellipse ROI's geometry from its three points (see MeasurementKind::Ellipse).
struct EllipseGeometry {
  Vec3 centre{0, 0, 0};
  Vec3 u{1, 0, 0}, v{0, 1, 0};  ///< unit axis directions, v perpendicular to u
  Vec3 normal{0, 0, 1};         ///< u x v
  double a = 0, b = 0;          ///< semi-axes along u and v (mm)
  bool valid = false;           ///< false unless three finite points give two nonzero axes
};
EllipseGeometry ellipseGeometry(const std::vector<Vec3>& points);
/// pi a b (mm^2).
double ellipseAreaMm2(double a, double b);
/// Ramanujan's second approximation, pi (a + b) (1 + 3h / (10 + sqrt(4 - 3h))) with
/// h = ((a - b) / (a + b))^2: exact for a circle, relative error below 1e-6 down to b/a = 0.2,
/// 1.2e-5 at b/a = 0.1 and 4e-4 at worst (a flat ellipse): far below what points are placed to.
double ellipsePerimeterMm(double a, double b);
/// `segments` points on the ellipse (for an export as a closed curve and for drawing).
std::vector<Vec3> ellipsePolygon(const EllipseGeometry& e, int segments);

/// The value a measurement shows: mm (ruler, curve), degrees (angle), mm^2 (contour, ellipse).
struct MeasurementValue {
  double value = 0;
  std::string unit;  ///< "mm", "deg", "mm2"
};
/// nullopt for a point (it has no value) and for an incomplete measurement (measurementProblem).
std::optional<MeasurementValue> measurementValue(const MeasurementData& m);
/// Where a table lists a measurement: the point (Point), the first point (Ruler, Curve), the
/// vertex (Angle), the vertices' centroid (ClosedContour), the centre (Ellipse); nullopt
/// without points.
std::optional<Vec3> measurementLocation(const MeasurementData& m);

/// A measurement in a study.
class MeasurementItem : public StudyItem {
 public:
  explicit MeasurementItem(MeasurementData data = {}) : data_(std::move(data)) {}
  std::string typeName() const override { return "measurement"; }
  const MeasurementData& data() const { return data_; }
  /// Direct change without undo (loading; edits use MeasurementEditCommand).
  void setData(MeasurementData d) { data_ = std::move(d); }

 private:
  MeasurementData data_;
};

/// Undoable change of a measurement (small: stores the whole data before and after). The
/// constructor throws viren::Error when the item is not a measurement of the study, when `after`
/// has a non-finite coordinate or changes the kind, and when the item is locked and `after`
/// differs from it in more than being unlocked. An incomplete point list is allowed: placing a
/// ruler adds its points one edit at a time.
class MeasurementEditCommand : public UndoCommand {
 public:
  MeasurementEditCommand(Study& study, ItemId measurement, MeasurementData after, std::string text);
  std::string text() const override { return text_; }
  void redo() override;
  void undo() override;

 private:
  void apply(const MeasurementData& d);
  Study& study_;
  ItemId id_;
  MeasurementData before_, after_;
  std::string text_;
};

}  // namespace viren
