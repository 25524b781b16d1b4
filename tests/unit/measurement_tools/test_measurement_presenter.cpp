// The Measurements presenter without a display: a placement of any number of clicks and a
// handle drag are one undo step each, Esc-like cancels leave the study untouched, a locked
// measurement refuses drags and deletion, an ROI's label carries its HU mean, the path
// distance column and the length along the path between two arc lengths.
#include <gtest/gtest.h>

#include <cmath>

#include "MeasurementPresenter.h"
#include "viren/core/Error.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"

using namespace viren;

namespace {
std::vector<std::shared_ptr<MeasurementItem>> items(Study& s) {
  return s.itemsOf<MeasurementItem>();
}
}  // namespace

TEST(MeasurementPresenter, PlacementIsOneUndoStepAndCancelLeavesNothing) {
  Study study;
  MeasurementPresenter p(study);
  int changes = 0;
  QObject::connect(&p, &MeasurementPresenter::changed, [&] { ++changes; });
  p.startPlacement(MeasurementKind::Angle, {10, 0, 0});
  EXPECT_FALSE(p.addPlacementPoint({0, 0, 0}));
  EXPECT_TRUE(items(study).empty());
  EXPECT_EQ(study.undoStack().count(), 0u);
  // The placement is drawn while it is made (id 0).
  ASSERT_EQ(p.drawn().size(), 1u);
  EXPECT_EQ(p.drawn()[0].id, 0u);
  EXPECT_TRUE(p.addPlacementPoint({0, 7, 0}));
  ASSERT_EQ(items(study).size(), 1u);
  EXPECT_EQ(study.undoStack().count(), 1u);
  EXPECT_EQ(items(study)[0]->name(), "Angle 1");
  EXPECT_NEAR(measurementValue(items(study)[0]->data())->value, 90.0, 1e-9);
  EXPECT_EQ(p.valueLabel(items(study)[0]->data()), QString::fromUtf8("90.0°"));
  EXPECT_EQ(p.selected(), items(study)[0]->id());
  EXPECT_GT(changes, 2);

  // A cancelled curve adds nothing; a finished one is one step however many points.
  p.startPlacement(MeasurementKind::Curve, {0, 0, 0});
  p.addPlacementPoint({3, 4, 0});
  p.cancelPlacement();
  EXPECT_EQ(items(study).size(), 1u);
  p.startPlacement(MeasurementKind::Curve, {0, 0, 0});
  for (int i = 1; i <= 5; ++i) p.addPlacementPoint({3.0 * i, 4.0 * i, 0});
  EXPECT_TRUE(p.finishPlacement());
  ASSERT_EQ(items(study).size(), 2u);
  EXPECT_EQ(study.undoStack().count(), 2u);
  EXPECT_NEAR(measurementValue(items(study)[1]->data())->value, 25.0, 1e-9);
  // A curve of one point cannot finish: it is dropped.
  p.startPlacement(MeasurementKind::Curve, {0, 0, 0});
  EXPECT_FALSE(p.finishPlacement());
  EXPECT_FALSE(p.placing());
  EXPECT_EQ(items(study).size(), 2u);
  study.undoStack().undo();
  EXPECT_EQ(items(study).size(), 1u);
}

TEST(MeasurementPresenter, DragIsOneUndoStepAndLockRefuses) {
  Study study;
  MeasurementPresenter p(study);
  p.startPlacement(MeasurementKind::Ruler, {0, 0, 0});
  p.addPlacementPoint({10, 0, 0});
  const ItemId id = items(study)[0]->id();
  ASSERT_TRUE(p.beginDrag(id, 1));
  for (int i = 1; i <= 10; ++i) p.dragTo({10, 2.0 * i, 0});
  // Live: drawn moved, stored unchanged until the release.
  EXPECT_NEAR(measurementValue(p.drawn()[0].data)->value, std::hypot(10, 20), 1e-9);
  EXPECT_NEAR(measurementValue(items(study)[0]->data())->value, 10, 1e-9);
  p.endDrag();
  EXPECT_EQ(study.undoStack().count(), 2u);
  EXPECT_NEAR(measurementValue(items(study)[0]->data())->value, std::hypot(10, 20), 1e-9);
  study.undoStack().undo();
  EXPECT_NEAR(measurementValue(items(study)[0]->data())->value, 10, 1e-9);
  study.undoStack().redo();
  // A cancelled drag changes nothing.
  ASSERT_TRUE(p.beginDrag(id, 0));
  p.dragTo({-50, 0, 0});
  p.cancelDrag();
  EXPECT_EQ(study.undoStack().count(), 2u);
  EXPECT_NEAR(measurementValue(p.drawn()[0].data)->value, std::hypot(10, 20), 1e-9);

  MeasurementData locked = items(study)[0]->data();
  locked.locked = true;
  p.edit(id, locked, "Lock");
  EXPECT_FALSE(p.beginDrag(id, 0));
  EXPECT_THROW(p.remove(id), Error);
  EXPECT_EQ(items(study).size(), 1u);
  p.rename(id, "polyp");
  EXPECT_EQ(items(study)[0]->name(), "polyp");
}

TEST(MeasurementPresenter, RoiLabelHasTheHuMeanAndImportIsOneStep) {
  Study study;
  ImageGeometry g;
  g.dimensions = {20, 20, 3};
  g.spacing = {1, 1, 1};
  auto v = std::make_shared<Volume>(g, ScalarType::Int16);
  for (std::int64_t i = 0; i < g.voxelCount(); ++i) v->dataAs<std::int16_t>()[i] = 42;
  study.setActiveVolume(study.addItem(std::make_shared<VolumeItem>(v)));
  MeasurementPresenter p(study);
  MeasurementData sq;
  sq.kind = MeasurementKind::ClosedContour;
  sq.pointsMm = {{2.5, 2.5, 1}, {12.5, 2.5, 1}, {12.5, 12.5, 1}, {2.5, 12.5, 1}};
  const QString label = p.valueLabel(sq);
  EXPECT_TRUE(label.startsWith(QString::fromUtf8("100.0 mm²"))) << label.toStdString();
  EXPECT_TRUE(label.contains("42 HU")) << label.toStdString();
  const std::size_t before = study.undoStack().count();
  const auto ids = p.addAll({{"a", sq}, {"", sq}}, "Import");
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_EQ(study.undoStack().count(), before + 1);
  EXPECT_EQ(items(study)[1]->name(), "Contour ROI 1");
  const auto rows = p.rows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].unit, "mm2");
  EXPECT_TRUE(rows[0].value.contains("42 HU"));
  EXPECT_TRUE(std::isnan(rows[0].pathDistanceMm));  // no path
  study.undoStack().undo();
  EXPECT_TRUE(items(study).empty());
}

TEST(MeasurementPresenter, DistanceAlongThePathAndLengthBetweenMarks) {
  Study study;
  MeasurementPresenter p(study);
  // An L-shaped path: 100 mm along x, then 50 mm along y.
  PathData d;
  d.pointsMm = {{0, 0, 0}, {100, 0, 0}, {100, 50, 0}};
  study.addItem(std::make_shared<PathItem>(d));
  EXPECT_NEAR(p.pathDistanceMm({42, 3, 0}), 42.0, 1e-9);
  EXPECT_NEAR(p.pathDistanceMm({104, 20, 0}), 120.0, 1e-9);
  p.startPlacement(MeasurementKind::Point, {100, 30, 5});
  ASSERT_EQ(p.rows().size(), 1u);
  EXPECT_NEAR(p.rows()[0].pathDistanceMm, 130.0, 1e-9);
  // Between s = 42 and s = 120: 58 mm along x, then 20 along y, through the corner.
  const auto between = p.pathBetween(120, 42);
  ASSERT_EQ(between.size(), 3u);
  EXPECT_NEAR(polylineLengthMm(between), 78.0, 1e-9);
  EXPECT_NEAR(distance(between.front(), {42, 0, 0}), 0, 1e-9);
  EXPECT_NEAR(distance(between[1], {100, 0, 0}), 0, 1e-9);
  EXPECT_NEAR(distance(between.back(), {100, 20, 0}), 0, 1e-9);
}
