#include "viren/core/Measurement.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "viren/core/Error.h"
#include "viren/core/Study.h"

namespace viren {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 unit(const Vec3& a) {
  const double n = norm(a);
  return n > 0 ? scale(a, 1.0 / n) : Vec3{0, 0, 0};
}

Vec3 centroidOf(const std::vector<Vec3>& points) {
  Vec3 c{0, 0, 0};
  for (const Vec3& p : points) c = add(c, p);
  return points.empty() ? c : scale(c, 1.0 / static_cast<double>(points.size()));
}

// The Newell vector: sum of cross(p_i, p_i+1) over the closed polygon. Its direction is the
// best-fit normal and its length twice the area of the polygon projected on the plane normal to
// it. Taken about the centroid, which changes nothing mathematically but keeps the products small
// for a polygon far from the world origin (less cancellation).
Vec3 newellVector(const std::vector<Vec3>& points) {
  const Vec3 c = centroidOf(points);
  Vec3 n{0, 0, 0};
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 p = sub(points[i], c);
    const Vec3 q = sub(points[(i + 1) % points.size()], c);
    n = add(n, cross(p, q));
  }
  return n;
}

}  // namespace

std::string measurementKindName(MeasurementKind kind) {
  switch (kind) {
    case MeasurementKind::Point:
      return "point";
    case MeasurementKind::Ruler:
      return "ruler";
    case MeasurementKind::Angle:
      return "angle";
    case MeasurementKind::Curve:
      return "curve";
    case MeasurementKind::ClosedContour:
      return "closed_contour";
    case MeasurementKind::Ellipse:
      return "ellipse";
  }
  return "point";
}

std::optional<MeasurementKind> measurementKindFromName(const std::string& name) {
  for (MeasurementKind k :
       {MeasurementKind::Point, MeasurementKind::Ruler, MeasurementKind::Angle,
        MeasurementKind::Curve, MeasurementKind::ClosedContour, MeasurementKind::Ellipse})
    if (measurementKindName(k) == name) return k;
  return std::nullopt;
}

std::size_t minimumPoints(MeasurementKind kind) {
  switch (kind) {
    case MeasurementKind::Point:
      return 1;
    case MeasurementKind::Ruler:
      return 2;
    case MeasurementKind::Angle:
      return 3;
    case MeasurementKind::Curve:
      return 2;
    case MeasurementKind::ClosedContour:
      return 3;
    case MeasurementKind::Ellipse:
      return 3;
  }
  return 1;
}

std::size_t maximumPoints(MeasurementKind kind) {
  switch (kind) {
    case MeasurementKind::Point:
      return 1;
    case MeasurementKind::Ruler:
      return 2;
    case MeasurementKind::Angle:
      return 3;
    case MeasurementKind::Ellipse:
      return 3;
    case MeasurementKind::Curve:
    case MeasurementKind::ClosedContour:
      break;
  }
  return std::numeric_limits<std::size_t>::max();
}

std::string measurementProblem(const MeasurementData& m) {
  const std::string kind = measurementKindName(m.kind);
  for (const Vec3& p : m.pointsMm)
    if (!isFinite(p)) return "a " + kind + " point has a coordinate that is not a finite number";
  if (m.pointsMm.size() < minimumPoints(m.kind))
    return "a " + kind + " needs at least " + std::to_string(minimumPoints(m.kind)) +
           " points, this one has " + std::to_string(m.pointsMm.size());
  if (m.pointsMm.size() > maximumPoints(m.kind))
    return "a " + kind + " has at most " + std::to_string(maximumPoints(m.kind)) +
           " points, this one has " + std::to_string(m.pointsMm.size());
  if (m.kind == MeasurementKind::Ellipse && !ellipseGeometry(m.pointsMm).valid)
    return "an ellipse needs two axes of nonzero length";
  return {};
}

double rulerLengthMm(const Vec3& a, const Vec3& b) { return distance(a, b); }

// atan2 of |cross| and dot rather than acos of the normalised dot: acos loses half the digits
// near 0 and 180 degrees, where an almost straight angle is measured.
double angleDegrees(const Vec3& a, const Vec3& vertex, const Vec3& c) {
  const Vec3 r1 = sub(a, vertex), r2 = sub(c, vertex);
  if (norm(r1) == 0 || norm(r2) == 0) return std::numeric_limits<double>::quiet_NaN();
  return std::atan2(norm(cross(r1, r2)), dot(r1, r2)) * 180.0 / kPi;
}

double polylineLengthMm(const std::vector<Vec3>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += distance(points[i - 1], points[i]);
  return length;
}

PolygonPlane polygonPlane(const std::vector<Vec3>& points) {
  PolygonPlane p;
  p.centroid = centroidOf(points);
  if (points.size() < 3) return p;
  const Vec3 n = newellVector(points);
  if (!(norm(n) > 0)) return p;
  p.normal = unit(n);
  // u along the first vertex's offset from the centroid projected on the plane (any in-plane
  // direction would do; this one is reproducible); fall back to the other vertices when the first
  // is the centroid.
  for (const Vec3& q : points) {
    const Vec3 d = sub(q, p.centroid);
    const Vec3 inPlane = sub(d, scale(p.normal, dot(d, p.normal)));
    if (norm(inPlane) > 0) {
      p.u = unit(inPlane);
      break;
    }
  }
  p.v = cross(p.normal, p.u);
  p.valid = true;
  return p;
}

double polygonAreaMm2(const std::vector<Vec3>& points) {
  if (points.size() < 3) return 0;
  return 0.5 * norm(newellVector(points));
}

double polygonPerimeterMm(const std::vector<Vec3>& points) {
  if (points.size() < 2) return 0;
  const PolygonPlane plane = polygonPlane(points);
  // Projected on the plane so that area and perimeter describe the same flat polygon; for a
  // degenerate (collinear) one the edges are taken as they are.
  auto onPlane = [&](const Vec3& q) {
    if (!plane.valid) return q;
    const Vec3 d = sub(q, plane.centroid);
    return sub(q, scale(plane.normal, dot(d, plane.normal)));
  };
  double length = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    length += distance(onPlane(points[i]), onPlane(points[(i + 1) % points.size()]));
  return length;
}

EllipseGeometry ellipseGeometry(const std::vector<Vec3>& points) {
  EllipseGeometry e;
  if (points.size() != 3 || !isFinite(points[0]) || !isFinite(points[1]) || !isFinite(points[2]))
    return e;
  e.centre = points[0];
  const Vec3 da = sub(points[1], e.centre);
  e.a = norm(da);
  if (!(e.a > 0)) return e;
  e.u = scale(da, 1.0 / e.a);
  const Vec3 db = sub(points[2], e.centre);
  // Only the part perpendicular to the first axis counts (see MeasurementKind::Ellipse).
  const Vec3 perp = sub(db, scale(e.u, dot(db, e.u)));
  e.b = norm(perp);
  // A second axis under a millionth of the first is a drag onto the first axis, not an ellipse.
  if (!(e.b > e.a * 1e-6)) return e;
  e.v = scale(perp, 1.0 / e.b);
  e.normal = cross(e.u, e.v);
  e.valid = true;
  return e;
}

double ellipseAreaMm2(double a, double b) { return kPi * a * b; }

double ellipsePerimeterMm(double a, double b) {
  if (a + b <= 0) return 0;
  const double h = ((a - b) / (a + b)) * ((a - b) / (a + b));
  return kPi * (a + b) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
}

std::vector<Vec3> ellipsePolygon(const EllipseGeometry& e, int segments) {
  std::vector<Vec3> out;
  if (!e.valid || segments < 3) return out;
  out.reserve(static_cast<std::size_t>(segments));
  for (int i = 0; i < segments; ++i) {
    const double t = 2 * kPi * i / segments;
    out.push_back(add(e.centre, add(scale(e.u, e.a * std::cos(t)), scale(e.v, e.b * std::sin(t)))));
  }
  return out;
}

std::optional<MeasurementValue> measurementValue(const MeasurementData& m) {
  if (!measurementProblem(m).empty()) return std::nullopt;
  const auto& p = m.pointsMm;
  switch (m.kind) {
    case MeasurementKind::Point:
      return std::nullopt;
    case MeasurementKind::Ruler:
      return MeasurementValue{rulerLengthMm(p[0], p[1]), "mm"};
    case MeasurementKind::Angle: {
      const double deg = angleDegrees(p[0], p[1], p[2]);
      if (!std::isfinite(deg)) return std::nullopt;
      return MeasurementValue{deg, "deg"};
    }
    case MeasurementKind::Curve:
      return MeasurementValue{polylineLengthMm(p), "mm"};
    case MeasurementKind::ClosedContour:
      return MeasurementValue{polygonAreaMm2(p), "mm2"};
    case MeasurementKind::Ellipse: {
      const EllipseGeometry e = ellipseGeometry(p);
      return MeasurementValue{ellipseAreaMm2(e.a, e.b), "mm2"};
    }
  }
  return std::nullopt;
}

std::optional<Vec3> measurementLocation(const MeasurementData& m) {
  const auto& p = m.pointsMm;
  if (p.empty()) return std::nullopt;
  switch (m.kind) {
    case MeasurementKind::Angle:
      if (p.size() >= 2) return p[1];
      return p[0];
    case MeasurementKind::ClosedContour:
      return centroidOf(p);
    case MeasurementKind::Point:
    case MeasurementKind::Ruler:
    case MeasurementKind::Curve:
    case MeasurementKind::Ellipse:
      return p[0];
  }
  return p[0];
}

MeasurementEditCommand::MeasurementEditCommand(Study& study, ItemId measurement,
                                               MeasurementData after, std::string text)
    : study_(study), id_(measurement), after_(std::move(after)), text_(std::move(text)) {
  auto item = study_.itemAs<MeasurementItem>(id_);
  if (!item) throw Error("no measurement with id " + std::to_string(id_));
  // The "before" state is captured now, i.e. before push() redoes the command.
  before_ = item->data();
  for (const Vec3& p : after_.pointsMm)
    if (!isFinite(p)) throw Error("a measurement point must have finite coordinates");
  // A ruler does not turn into an angle: the tools make a new item for another kind, and the
  // views' handles assume the kind stays.
  if (after_.kind != before_.kind) throw Error("an edit cannot change a measurement's kind");
  if (before_.locked) {
    MeasurementData unlocked = before_;
    unlocked.locked = false;
    if (after_ != unlocked)
      throw Error("'" + item->name() + "' is locked: unlock it before changing it");
  }
}

// The item is looked up by id on each redo/undo, because it may have been removed and put back
// (a later undo of its deletion) between them.
void MeasurementEditCommand::apply(const MeasurementData& d) {
  auto item = study_.itemAs<MeasurementItem>(id_);
  if (!item) throw Error("the measurement of this edit is no longer in the study");
  item->setData(d);
  study_.notifyItemChanged(id_);
}

void MeasurementEditCommand::redo() { apply(after_); }
void MeasurementEditCommand::undo() { apply(before_); }

}  // namespace viren
