// Measurement items in the study (Measurement.h): the values (ruler, angle, curve, polygon on its
// best-fit plane, ellipse) against hand-computed truth, the completeness rules, and the undo of
// every edit: MeasurementEditCommand for points, colour, visibility and lock (a locked item
// refuses all but unlocking), the study's own commands for add, delete and rename.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "viren/core/Error.h"
#include "viren/core/Measurement.h"
#include "viren/core/Study.h"
#include "viren/core/StudyCommands.h"

using namespace viren;

namespace {

constexpr double kPi = 3.14159265358979323846;

MeasurementData ruler(Vec3 a, Vec3 b) {
  MeasurementData d;
  d.kind = MeasurementKind::Ruler;
  d.pointsMm = {a, b};
  return d;
}

std::shared_ptr<MeasurementItem> item(const std::string& name, MeasurementData d) {
  auto m = std::make_shared<MeasurementItem>(std::move(d));
  m->setName(name);
  return m;
}

// A 3-4-5 triangle's legs rotated by an arbitrary rotation, for values that must not depend on
// the plane's orientation.
Vec3 rotate(const Vec3& p) {
  const double c = std::cos(0.7), s = std::sin(0.7), c2 = std::cos(-0.4), s2 = std::sin(-0.4);
  const Vec3 r1{c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]};
  return {r1[0], c2 * r1[1] - s2 * r1[2], s2 * r1[1] + c2 * r1[2]};
}

}  // namespace

TEST(MeasurementValues, RulerAngleAndCurve) {
  EXPECT_DOUBLE_EQ(rulerLengthMm({1, 2, 3}, {4, 6, 3}), 5.0);
  EXPECT_NEAR(angleDegrees({1, 0, 0}, {0, 0, 0}, {0, 1, 0}), 90.0, 1e-12);
  EXPECT_NEAR(angleDegrees({1, 0, 0}, {0, 0, 0}, {-1, 0, 0}), 180.0, 1e-12);
  EXPECT_NEAR(angleDegrees({1, 0, 0}, {0, 0, 0}, {1, 1e-9, 0}), 0.0, 1e-6);
  EXPECT_NEAR(angleDegrees({10, 10, 5}, {10, 10, 0}, {10, 10 + std::sqrt(3.0), 1}), 60.0, 1e-9);
  EXPECT_TRUE(std::isnan(angleDegrees({0, 0, 0}, {0, 0, 0}, {1, 0, 0})));
  EXPECT_DOUBLE_EQ(polylineLengthMm({{0, 0, 0}, {3, 4, 0}, {3, 4, 12}}), 17.0);
  EXPECT_DOUBLE_EQ(polylineLengthMm({{1, 1, 1}}), 0.0);
}

TEST(MeasurementValues, PolygonOnItsPlaneIsOrientationFree) {
  // An L-shaped (concave) hexagon: a 2 x 2 square less a 1 x 1 corner, area 3, perimeter 8.
  const std::vector<Vec3> flat{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  EXPECT_NEAR(polygonAreaMm2(flat), 3.0, 1e-12);
  EXPECT_NEAR(polygonPerimeterMm(flat), 8.0, 1e-12);
  std::vector<Vec3> tilted;
  for (const Vec3& p : flat) tilted.push_back(add(rotate(p), Vec3{-120, 85, 310}));
  EXPECT_NEAR(polygonAreaMm2(tilted), 3.0, 1e-9);
  EXPECT_NEAR(polygonPerimeterMm(tilted), 8.0, 1e-9);
  const PolygonPlane pl = polygonPlane(tilted);
  ASSERT_TRUE(pl.valid);
  EXPECT_NEAR(std::abs(dot(pl.normal, rotate({0, 0, 1}))), 1.0, 1e-12);
  // Clockwise order gives the same area (the normal flips, the area does not).
  std::vector<Vec3> reversed(tilted.rbegin(), tilted.rend());
  EXPECT_NEAR(polygonAreaMm2(reversed), 3.0, 1e-9);
  // Collinear points enclose nothing.
  EXPECT_FALSE(polygonPlane({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}).valid);
  EXPECT_NEAR(polygonAreaMm2({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}), 0.0, 1e-12);
}

TEST(MeasurementValues, NonPlanarPolygonIsProjectedOnTheBestFitPlane) {
  // A unit square with its corners alternately 0.1 mm above and below z = 0: the projection on
  // the best-fit plane (z = 0 by symmetry) is the unit square.
  const std::vector<Vec3> warped{{0, 0, 0.1}, {1, 0, -0.1}, {1, 1, 0.1}, {0, 1, -0.1}};
  EXPECT_NEAR(polygonAreaMm2(warped), 1.0, 1e-12);
  EXPECT_NEAR(polygonPerimeterMm(warped), 4.0, 1e-12);
}

TEST(MeasurementValues, Ellipse) {
  // Second point off the perpendicular: only its perpendicular part (3 mm) is the semi-axis.
  const EllipseGeometry e = ellipseGeometry({{10, 0, 0}, {15, 0, 0}, {12, 3, 0}});
  ASSERT_TRUE(e.valid);
  EXPECT_DOUBLE_EQ(e.a, 5.0);
  EXPECT_DOUBLE_EQ(e.b, 3.0);
  EXPECT_NEAR(ellipseAreaMm2(5, 3), 15 * kPi, 1e-12);
  // Circle: exact; a = 5, b = 3: the series value 25.5269 (to 4 decimals).
  EXPECT_NEAR(ellipsePerimeterMm(4, 4), 8 * kPi, 1e-12);
  EXPECT_NEAR(ellipsePerimeterMm(5, 3), 25.52699, 1e-4);
  // A 64-gon on the ellipse has the area of the ellipse within 0.2 %.
  const std::vector<Vec3> poly = ellipsePolygon(e, 64);
  ASSERT_EQ(poly.size(), 64u);
  EXPECT_NEAR(polygonAreaMm2(poly) / ellipseAreaMm2(5, 3), 1.0, 2e-3);
  EXPECT_FALSE(ellipseGeometry({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}).valid);
}

TEST(MeasurementValues, ValueUnitAndCompleteness) {
  EXPECT_EQ(measurementValue(ruler({0, 0, 0}, {0, 0, 7}))->unit, "mm");
  EXPECT_DOUBLE_EQ(measurementValue(ruler({0, 0, 0}, {0, 0, 7}))->value, 7.0);
  MeasurementData a;
  a.kind = MeasurementKind::Angle;
  a.pointsMm = {{1, 0, 0}, {0, 0, 0}};
  EXPECT_FALSE(measurementValue(a));  // two of three points placed
  EXPECT_NE(measurementProblem(a).find("at least 3"), std::string::npos);
  a.pointsMm.push_back({0, 1, 0});
  EXPECT_EQ(measurementValue(a)->unit, "deg");
  EXPECT_EQ(*measurementLocation(a), (Vec3{0, 0, 0}));  // the vertex
  a.pointsMm.push_back({0, 0, 1});
  EXPECT_NE(measurementProblem(a).find("at most 3"), std::string::npos);
  MeasurementData p;
  p.pointsMm = {{1, 2, std::nan("")}};
  EXPECT_NE(measurementProblem(p).find("finite"), std::string::npos);
  EXPECT_EQ(measurementKindFromName("closed_contour"), MeasurementKind::ClosedContour);
  EXPECT_FALSE(measurementKindFromName("polygon"));
}

TEST(MeasurementItems, EditIsUndoableAndKeepsTheStudysOwnCommands) {
  Study study;
  const ItemId id = study.addItemUndoable(item("R1", ruler({0, 0, 0}, {10, 0, 0})));
  ASSERT_NE(id, 0u);
  EXPECT_EQ(study.item(id)->typeName(), "measurement");
  int changes = 0;
  QObject::connect(&study, &Study::itemChanged, [&](ItemId) { ++changes; });

  // Dragging the second handle.
  MeasurementData moved = study.itemAs<MeasurementItem>(id)->data();
  moved.pointsMm[1] = {0, 20, 0};
  study.undoStack().push(std::make_unique<MeasurementEditCommand>(study, id, moved, "Move"));
  EXPECT_DOUBLE_EQ(measurementValue(study.itemAs<MeasurementItem>(id)->data())->value, 20.0);
  EXPECT_EQ(changes, 1);
  study.undoStack().undo();
  EXPECT_DOUBLE_EQ(measurementValue(study.itemAs<MeasurementItem>(id)->data())->value, 10.0);
  study.undoStack().redo();
  EXPECT_DOUBLE_EQ(measurementValue(study.itemAs<MeasurementItem>(id)->data())->value, 20.0);

  // Colour and visibility.
  MeasurementData red = moved;
  red.color = {255, 0, 0};
  red.visible = false;
  study.undoStack().push(std::make_unique<MeasurementEditCommand>(study, id, red, "Colour"));
  EXPECT_FALSE(study.itemAs<MeasurementItem>(id)->data().visible);
  study.undoStack().undo();
  EXPECT_TRUE(study.itemAs<MeasurementItem>(id)->data().visible);
  EXPECT_EQ(study.itemAs<MeasurementItem>(id)->data().color, moved.color);

  // Rename and delete go through the study's commands, with undo.
  study.renameItemUndoable(id, "Polyp");
  EXPECT_EQ(study.item(id)->name(), "Polyp");
  study.undoStack().undo();
  EXPECT_EQ(study.item(id)->name(), "R1");
  study.removeItemUndoable(id);
  EXPECT_FALSE(study.item(id));
  study.undoStack().undo();
  ASSERT_TRUE(study.itemAs<MeasurementItem>(id));
  // The edit history before the deletion still applies to the item put back with its id.
  study.undoStack().undo();  // the colour edit was undone already: this undoes the move
  EXPECT_DOUBLE_EQ(measurementValue(study.itemAs<MeasurementItem>(id)->data())->value, 10.0);
  study.undoStack().undo();  // the add
  EXPECT_TRUE(study.itemsOf<MeasurementItem>().empty());
}

TEST(MeasurementItems, LockedRefusesEditsButUnlocking) {
  Study study;
  MeasurementData d = ruler({0, 0, 0}, {5, 0, 0});
  d.locked = true;
  const ItemId id = study.addItemUndoable(item("Locked", d));
  MeasurementData moved = d;
  moved.pointsMm[1] = {6, 0, 0};
  EXPECT_THROW(MeasurementEditCommand(study, id, moved, "Move"), Error);
  MeasurementData recoloured = d;
  recoloured.color = {0, 0, 255};
  EXPECT_THROW(MeasurementEditCommand(study, id, recoloured, "Colour"), Error);
  // Unlocking and moving at once is refused too: unlock first.
  moved.locked = false;
  EXPECT_THROW(MeasurementEditCommand(study, id, moved, "Move"), Error);
  const std::size_t before = study.undoStack().count();
  MeasurementData unlocked = d;
  unlocked.locked = false;
  study.undoStack().push(std::make_unique<MeasurementEditCommand>(study, id, unlocked, "Unlock"));
  EXPECT_EQ(study.undoStack().count(), before + 1);
  EXPECT_FALSE(study.itemAs<MeasurementItem>(id)->data().locked);
  study.undoStack().push(std::make_unique<MeasurementEditCommand>(study, id, moved, "Move"));
  EXPECT_DOUBLE_EQ(measurementValue(study.itemAs<MeasurementItem>(id)->data())->value, 6.0);
  study.undoStack().undo();
  study.undoStack().undo();
  EXPECT_TRUE(study.itemAs<MeasurementItem>(id)->data().locked);
}

TEST(MeasurementItems, RefusedEdits) {
  Study study;
  const ItemId id = study.addItemUndoable(item("R", ruler({0, 0, 0}, {1, 0, 0})));
  MeasurementData bad = ruler({0, 0, 0}, {1, std::numeric_limits<double>::infinity(), 0});
  EXPECT_THROW(MeasurementEditCommand(study, id, bad, "Move"), Error);
  MeasurementData other = ruler({0, 0, 0}, {1, 0, 0});
  other.kind = MeasurementKind::Curve;
  EXPECT_THROW(MeasurementEditCommand(study, id, other, "Kind"), Error);
  EXPECT_THROW(MeasurementEditCommand(study, id + 1, ruler({0, 0, 0}, {1, 0, 0}), "X"), Error);
  // A point placed one at a time: the incomplete ruler is a valid edit state.
  MeasurementData first;
  first.kind = MeasurementKind::Ruler;
  first.pointsMm = {{0, 0, 0}};
  auto placing = item("New", first);
  const ItemId p = study.addItemUndoable(placing);
  MeasurementData second = placing->data();
  second.pointsMm.push_back({0, 0, 3});
  study.undoStack().push(std::make_unique<MeasurementEditCommand>(study, p, second, "Place"));
  EXPECT_DOUBLE_EQ(measurementValue(study.itemAs<MeasurementItem>(p)->data())->value, 3.0);
  // The grouped form of the study's commands works for measurement items too.
  auto group = std::make_unique<CompoundCommand>("Delete both");
  group->append(makeRemoveItemCommand(study, id));
  group->append(makeRemoveItemCommand(study, p));
  study.undoStack().push(std::move(group));
  EXPECT_TRUE(study.itemsOf<MeasurementItem>().empty());
  study.undoStack().undo();
  EXPECT_EQ(study.itemsOf<MeasurementItem>().size(), 2u);
}
