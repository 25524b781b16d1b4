// The measurement tools and the Measurements pane through the workstation as a user drives them
// (issue 13): a ruler placed in the axial view by two clicks, its handle dragged, undo and redo,
// its value against the world distance; Esc cancels a ruler being placed, Delete removes the
// selected one; an angle of a known 90 degrees; a square contour ROI of known area; the ruler
// drawn in the coronal view that holds its ends; an ellipse ROI, an open curve and a point (and not
// in one that does not); a Slicer markups file written by hand read, exported and read back; a
// wall-to-wall ruler picked in the endoscopic view across the tube phantom is its diameter.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QComboBox>
#include <QFile>
#include <QItemSelectionModel>
#include <QLineEdit>
#include <QLineF>
#include <QOpenGLWidget>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Measurement.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {

using test::findAction;

std::vector<std::shared_ptr<MeasurementItem>> measurements(MainWindow& w) {
  return w.study().itemsOf<MeasurementItem>();
}

void click(SliceView* v, QPoint p) { QTest::mouseClick(v, Qt::LeftButton, Qt::NoModifier, p); }

// A drag as a user makes it: press, moves in steps, release.
void drag(SliceView* v, QPoint from, QPoint to) {
  QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, from);
  for (int i = 1; i <= 8; ++i) {
    QMouseEvent move(QEvent::MouseMove, QPointF(from + (to - from) * i / 8.0), Qt::LeftButton,
                     Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(v, &move);
  }
  QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, to);
}

// Whether the pixel at `p` (or one beside it) has the measurements' default colour (255, 215, 0).
bool measurementColourAt(const QImage& img, QPoint p) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const QColor c = img.pixelColor(p + QPoint(dx, dy));
      if (c.red() > 220 && c.green() > 180 && c.green() < 240 && c.blue() < 60) return true;
    }
  return false;
}

// Pixels of the measurements' default colour on row `y` between x0 and x1 (or one row beside).
int yellowPixelsOnRow(const QImage& img0, int y, int x0, int x1) {
  const QImage img = img0.convertToFormat(QImage::Format_RGB32);
  int n = 0;
  for (int x = x0; x <= x1; ++x) {
    bool hit = false;
    for (int dy = -2; dy <= 2 && !hit; ++dy) {
      const QColor c = img.pixelColor(x, std::clamp(y + dy, 0, img.height() - 1));
      hit = c.red() > 200 && c.green() > 160 && c.blue() < 80;
    }
    n += hit;
  }
  return n;
}

QObject* measurementPane(MainWindow& w) { return w.findChild<QObject*>("MeasurementPane"); }

QString callPane(MainWindow& w, const char* method, const QString& path) {
  QString error;
  EXPECT_TRUE(QMetaObject::invokeMethod(measurementPane(w), method, Q_RETURN_ARG(QString, error),
                                        Q_ARG(QString, path), Q_ARG(bool, false)));
  return error;
}

class MeasurementGui : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("gui_measurement"); }
};

}  // namespace

TEST_F(MeasurementGui, RulerPlaceDragUndoRedoEscDelete) {
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  // Active, as a click into it would make it without a window manager: the workstation's
  // shortcuts (Esc: back to navigate) then compete with the tool for the keys.
  QApplication::setActiveWindow(&w);
  ASSERT_EQ(QApplication::activeWindow(), &w);
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  QAction* ruler = findAction(&w, "Ruler");
  ASSERT_NE(ruler, nullptr);
  ruler->trigger();
  SliceView* axial = w.sliceView(0);
  QTest::qWait(50);
  const SliceFrame f = axial->frame();
  const double z = w.viewer().crosshair()[2];
  const QPoint pa = f.worldToScreen({-20, 10, z}).toPoint();
  const QPoint pb = f.worldToScreen({20, 10, z}).toPoint();
  const std::size_t stepsBefore = w.study().undoStack().count();
  click(axial, pa);
  EXPECT_TRUE(measurements(w).empty());  // one end: still being placed, not in the study
  click(axial, pb);
  auto ms = measurements(w);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0]->data().kind, MeasurementKind::Ruler);
  // One undo step for the whole placement.
  EXPECT_EQ(w.study().undoStack().count(), stepsBefore + 1);
  const Vec3 a = f.screenToWorld(pa), b = f.screenToWorld(pb);
  const double placed = measurementValue(ms[0]->data())->value;
  // The value is the world distance of the clicked points, and 40 mm within a pixel's rounding.
  EXPECT_NEAR(placed, distance(a, b), 1e-9);
  EXPECT_NEAR(placed, 40.0, 1.5 / f.pixelsPerMm);
  std::printf("ruler: %.3f mm for 40 mm at %.2f px/mm\n", placed, f.pixelsPerMm);

  // The table lists it with its value in mm.
  QTest::qWait(30);
  auto* table = w.findChild<QTableWidget*>("MeasurementTable");
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->rowCount(), 1);
  EXPECT_EQ(table->item(0, 2)->text(), QString::number(placed, 'f', 2));
  EXPECT_EQ(table->item(0, 3)->text(), "mm");
  // Rename through the name cell: one undo step.
  table->item(0, 0)->setText("polyp");
  EXPECT_EQ(measurements(w)[0]->name(), "polyp");
  EXPECT_EQ(w.study().undoStack().count(), stepsBefore + 2);
  w.study().undoStack().undo();
  EXPECT_EQ(measurements(w)[0]->name(), "Ruler 1");
  QTest::qWait(30);
  EXPECT_EQ(table->item(0, 0)->text(), "Ruler 1");

  // Drag the second end 20 mm up (anterior, -y): one undo step, the value follows.
  const QPoint pc = f.worldToScreen({20, -10, z}).toPoint();
  drag(axial, pb, pc);
  ms = measurements(w);
  ASSERT_EQ(ms.size(), 1u);
  const Vec3 c = f.screenToWorld(pc);
  const double moved = measurementValue(ms[0]->data())->value;
  EXPECT_NEAR(moved, distance(a, c), 1e-9);
  EXPECT_NEAR(moved, std::hypot(40.0, 20.0), 2.0 / f.pixelsPerMm);
  EXPECT_EQ(w.study().undoStack().count(), stepsBefore + 2);
  EXPECT_EQ(w.study().undoStack().undoText(), "Move Ruler 1");
  w.study().undoStack().undo();
  EXPECT_NEAR(measurementValue(measurements(w)[0]->data())->value, placed, 1e-9);
  w.study().undoStack().redo();
  EXPECT_NEAR(measurementValue(measurements(w)[0]->data())->value, moved, 1e-9);
  w.study().undoStack().undo();
  w.study().undoStack().undo();
  EXPECT_TRUE(measurements(w).empty());
  w.study().undoStack().redo();
  ASSERT_EQ(measurements(w).size(), 1u);

  // Esc cancels a ruler with one end placed; the next two clicks place a new one.
  const QPoint pd = f.worldToScreen({-20, 30, z}).toPoint();
  const QPoint pe = f.worldToScreen({0, 30, z}).toPoint();
  click(axial, pd);
  QTest::keyClick(axial, Qt::Key_Escape);
  // The first Esc cancels the placement and keeps the tool; the next goes back to navigation.
  EXPECT_NE(w.viewer().activeTool(), nullptr);
  EXPECT_EQ(measurements(w).size(), 1u);
  QTest::keyClick(axial, Qt::Key_Escape);
  EXPECT_EQ(w.viewer().activeTool(), nullptr);
  // Where Esc also ends the tool (back to navigation), pick the ruler again: choosing the tool
  // that is active changes nothing, so this cannot hide a placement Esc did not cancel.
  ruler->trigger();
  click(axial, pe);
  EXPECT_EQ(measurements(w).size(), 1u);  // pe started a new ruler, it is not the second end
  click(axial, pd);
  ms = measurements(w);
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_NEAR(measurementValue(ms[1]->data())->value,
              distance(f.screenToWorld(pd), f.screenToWorld(pe)), 1e-9);
  // Delete removes the selected one (the one just placed), undoably.
  QTest::keyClick(axial, Qt::Key_Delete);
  ms = measurements(w);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_NEAR(measurementValue(ms[0]->data())->value, placed, 1e-9);
  w.study().undoStack().undo();
  EXPECT_EQ(measurements(w).size(), 2u);

  // Hide from the table: the slice views drop its overlay; undo shows it again.
  QTest::qWait(30);
  ASSERT_EQ(table->rowCount(), 2);
  const QString overlayId = QString("measurement.%1.line").arg(measurements(w)[0]->id());
  auto hasOverlay = [&] {
    for (const WorldOverlay& ov : w.viewer().overlays().world)
      if (ov.id == overlayId) return true;
    return false;
  };
  EXPECT_TRUE(hasOverlay());
  table->item(0, 7)->setCheckState(Qt::Unchecked);
  EXPECT_FALSE(measurements(w)[0]->data().visible);
  EXPECT_FALSE(hasOverlay());
  w.study().undoStack().undo();
  EXPECT_TRUE(hasOverlay());
  // Copy as text: the CSV table (a header and a row per measurement) on the clipboard.
  QTest::qWait(30);
  auto* copy = w.findChild<QPushButton*>("CopyMeasurementsButton");
  ASSERT_NE(copy, nullptr);
  QApplication::clipboard()->clear();
  copy->click();
  const QString text = QApplication::clipboard()->text();
  EXPECT_TRUE(text.startsWith("name,kind,value,unit")) << text.toStdString();
  EXPECT_EQ(text.count('\n'), 3);
}

TEST_F(MeasurementGui, AngleAndContourAreaAndCoronalView) {
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  SliceView* axial = w.sliceView(0);
  QTest::qWait(50);
  const SliceFrame f = axial->frame();
  const QPoint centre = f.worldToScreen(w.viewer().crosshair()).toPoint();

  // An angle of 90 degrees: the screen's axes are world axes at one scale.
  QAction* angle = findAction(&w, "Angle");
  ASSERT_NE(angle, nullptr);
  angle->trigger();
  const QPoint v = centre + QPoint(-60, -40);
  click(axial, v + QPoint(50, 0));
  click(axial, v);
  click(axial, v + QPoint(0, -50));
  auto ms = measurements(w);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0]->data().kind, MeasurementKind::Angle);
  EXPECT_NEAR(measurementValue(ms[0]->data())->value, 90.0, 1e-6);
  EXPECT_EQ(measurementValue(ms[0]->data())->unit, "deg");

  // A square contour ROI 30 mm on a side (clicked at whole pixels, so within their rounding),
  // closed by clicking its first vertex: area 900 mm2.
  QAction* contour = findAction(&w, "Contour ROI");
  ASSERT_NE(contour, nullptr);
  contour->trigger();
  const double z = w.viewer().crosshair()[2];
  std::vector<QPoint> corners;
  for (Vec3 p : {Vec3{-15, -15, z}, Vec3{15, -15, z}, Vec3{15, 15, z}, Vec3{-15, 15, z}})
    corners.push_back(f.worldToScreen(p).toPoint());
  for (QPoint p : corners) click(axial, p);
  EXPECT_EQ(measurements(w).size(), 1u);  // not closed yet
  click(axial, corners.front());
  ms = measurements(w);
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_EQ(ms[1]->data().kind, MeasurementKind::ClosedContour);
  ASSERT_EQ(ms[1]->data().pointsMm.size(), 4u);
  const auto area = measurementValue(ms[1]->data());
  ASSERT_TRUE(area);
  EXPECT_EQ(area->unit, "mm2");
  const double side = 30, err = 1.0 / f.pixelsPerMm;  // half a pixel at each end of a side
  EXPECT_NEAR(area->value, side * side, 2 * side * err + err * err);
  // The area of the clicked points exactly: the width times the height in screen pixels.
  const double w_mm = (corners[1].x() - corners[0].x()) / f.pixelsPerMm;
  const double h_mm = (corners[2].y() - corners[1].y()) / f.pixelsPerMm;
  EXPECT_NEAR(area->value, w_mm * h_mm, 1e-6);
  std::printf("contour ROI: %.2f mm2 for 900 mm2 (%.2f x %.2f mm)\n", area->value, w_mm, h_mm);
  // Its row shows the area and the HU mean of the voxels inside.
  QTest::qWait(30);
  auto* table = w.findChild<QTableWidget*>("MeasurementTable");
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->rowCount(), 2);
  EXPECT_TRUE(table->item(1, 2)->text().startsWith(QString::number(area->value, 'f', 1)));
  EXPECT_TRUE(table->item(1, 2)->text().contains("HU")) << table->item(1, 2)->text().toStdString();

  // An ellipse ROI: centre, the end of one axis 40 px to the right, the other axis 24 px up:
  // pi a b with a and b in mm.
  findAction(&w, "Ellipse ROI")->trigger();
  const QPoint ec = centre + QPoint(60, -70);
  click(axial, ec);
  click(axial, ec + QPoint(40, 0));
  click(axial, ec + QPoint(0, -24));
  ms = measurements(w);
  ASSERT_EQ(ms.size(), 3u);
  ASSERT_EQ(ms[2]->data().kind, MeasurementKind::Ellipse);
  EXPECT_NEAR(measurementValue(ms[2]->data())->value,
              M_PI * (40 / f.pixelsPerMm) * (24 / f.pixelsPerMm), 1e-6);
  // An open curve of three points, ended by a second click on its last point.
  findAction(&w, "Curve")->trigger();
  const std::vector<QPoint> curve = {centre + QPoint(-100, 100), centre + QPoint(-70, 120),
                                     centre + QPoint(-30, 110)};
  for (QPoint p : curve) click(axial, p);
  EXPECT_EQ(measurements(w).size(), 3u);  // not ended yet
  click(axial, curve.back());
  ms = measurements(w);
  ASSERT_EQ(ms.size(), 4u);
  ASSERT_EQ(ms[3]->data().kind, MeasurementKind::Curve);
  EXPECT_EQ(ms[3]->data().pointsMm.size(), 3u);
  const double curvePx = QLineF(curve[0], curve[1]).length() + QLineF(curve[1], curve[2]).length();
  EXPECT_NEAR(measurementValue(ms[3]->data())->value, curvePx / f.pixelsPerMm, 1e-6);
  // A point: one click.
  findAction(&w, "Measure point")->trigger();
  click(axial, centre + QPoint(110, 100));
  ms = measurements(w);
  ASSERT_EQ(ms.size(), 5u);
  EXPECT_EQ(ms[4]->data().kind, MeasurementKind::Point);
  EXPECT_LT(distance(ms[4]->data().pointsMm[0], f.screenToWorld(centre + QPoint(110, 100))), 1e-9);

  // A ruler along x at the crosshair's y: a coronal view whose slice holds that y draws its
  // ends; one 20 mm behind does not.
  findAction(&w, "Ruler")->trigger();
  const double y = 25;
  const Vec3 e1{-25, y, z}, e2{25, y, z};
  click(axial, f.worldToScreen(e1).toPoint());
  click(axial, f.worldToScreen(e2).toPoint());
  ms = measurements(w);
  ASSERT_EQ(ms.size(), 6u);
  const auto ends = ms[5]->data().pointsMm;
  // The coronal slice through the ruler; the crosshair's z moved away so its line does not
  // run through the ends.
  // x = 12: the crosshair's vertical line clear of the ends and of the midpoint (x = 0).
  w.viewer().setCrosshair({12, ends[0][1], z + 20});
  SliceView coronal(w.viewer(), SliceOrientation::Coronal);
  coronal.resize(400, 400);
  QImage img = coronal.grab().toImage();
  const SliceFrame cf = coronal.frame();
  for (const Vec3& e : ends)
    EXPECT_TRUE(measurementColourAt(img, cf.worldToScreen(e).toPoint()))
        << "end " << e[0] << " " << e[1] << " " << e[2];
  // Halfway between the ends, the segment (within the slab) is drawn too.
  EXPECT_TRUE(
      measurementColourAt(img, cf.worldToScreen(scale(add(ends[0], ends[1]), 0.5)).toPoint()));
  w.viewer().setCrosshair({12, ends[0][1] + 20, z + 20});
  img = coronal.grab().toImage();
  const SliceFrame cf2 = coronal.frame();
  for (const Vec3& e : ends) EXPECT_FALSE(measurementColourAt(img, cf2.worldToScreen(e).toPoint()));
}

TEST_F(MeasurementGui, SlicerMarkupsRoundTrip) {
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  ASSERT_NE(measurementPane(w), nullptr);
  const QString slicerFile =
      QString(VIREN_SOURCE_DIR) + "/tests/unit/measurement/data/slicer_markups_ras.mrk.json";
  const std::size_t stepsBefore = w.study().undoStack().count();
  EXPECT_EQ(callPane(w, "importMarkups", slicerFile), "");
  auto ms = measurements(w);
  ASSERT_GE(ms.size(), 3u);
  EXPECT_EQ(w.study().undoStack().count(), stepsBefore + 1);  // the import is one undo step
  // The first control point of the file, RAS (10.5, -20, 30), is LPS (-10.5, 20, 30).
  EXPECT_EQ(ms[0]->data().kind, MeasurementKind::Point);
  EXPECT_EQ(ms[0]->name(), "F-1");
  EXPECT_NEAR(ms[0]->data().pointsMm[0][0], -10.5, 1e-9);
  EXPECT_NEAR(ms[0]->data().pointsMm[0][1], 20.0, 1e-9);
  EXPECT_NEAR(ms[0]->data().pointsMm[0][2], 30.0, 1e-9);
  std::vector<NamedMeasurement> first;
  for (const auto& m : ms) first.push_back({m->name(), m->data()});

  const QString out = QString::fromStdString((dir / "round_trip.mrk.json").string());
  EXPECT_EQ(callPane(w, "exportMarkups", out), "");
  // Exporting over the file read is refused (an output never replaces an input).
  EXPECT_NE(callPane(w, "exportMarkups", slicerFile), "");
  w.study().undoStack().undo();
  EXPECT_TRUE(measurements(w).empty());
  EXPECT_EQ(callPane(w, "importMarkups", out), "");
  ms = measurements(w);
  ASSERT_EQ(ms.size(), first.size());
  for (std::size_t i = 0; i < ms.size(); ++i) {
    EXPECT_EQ(ms[i]->name(), first[i].name);
    EXPECT_EQ(ms[i]->data().kind, first[i].data.kind);
    ASSERT_EQ(ms[i]->data().pointsMm.size(), first[i].data.pointsMm.size());
    for (std::size_t k = 0; k < ms[i]->data().pointsMm.size(); ++k)
      EXPECT_LT(distance(ms[i]->data().pointsMm[k], first[i].data.pointsMm[k]), 1e-6);
  }
  // A file that is not markups gives an error, and adds nothing.
  const QString bad = QString::fromStdString(phantomPath);
  EXPECT_NE(callPane(w, "importMarkups", bad), "");
  EXPECT_EQ(measurements(w).size(), first.size());
  // CSV through the table logic: a header and one row per measurement.
  const QString csv = QString::fromStdString((dir / "measurements.csv").string());
  EXPECT_EQ(callPane(w, "exportCsv", csv), "");
  QFile file(csv);
  ASSERT_TRUE(file.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(file.readAll()).split('\n', Qt::SkipEmptyParts);
  EXPECT_EQ(lines.size(), static_cast<int>(first.size()) + 1);
  EXPECT_TRUE(lines.front().startsWith("name,kind,value,unit"));
}

// A straight tube of air, radius 6 mm, along z in soft tissue (1 mm voxels, the wall's HU ramp
// one voxel wide and centred on r = 6 mm, so the half level of the rendering's opacity lies at
// the radius), flown from inside along its axis: two Ctrl+clicks on opposite walls, left and
// right of the view's centre at the same height, hit the wall at the same depth ahead of the
// camera, so the ruler between them is the tube's diameter, 12 mm. (The tube phantom of
// viren-cli is an S curve whose cross-section normal to its axis is narrower than its 6 mm
// horizontal radius where it is steep, so its diameter is not one known number.)
TEST_F(MeasurementGui, WallToWallRulerInTheEndoscopicViewIsTheTubeDiameter) {
  ImageGeometry g;
  g.dimensions = {48, 48, 80};
  g.origin = {-23.5, -23.5, -39.5};
  const double radius = 6;
  Volume ct(g, ScalarType::Int16);
  auto lumen = std::make_shared<Volume>(g, ScalarType::UInt8);
  for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
    for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
      for (std::int64_t i = 0; i < g.dimensions[0]; ++i) {
        const Vec3 p = g.indexToWorld({double(i), double(j), double(k)});
        const double r = std::hypot(p[0], p[1]);
        const double t = std::clamp(r - radius + 0.5, 0.0, 1.0);  // 0 in the air, 1 in tissue
        const std::int64_t n = i + g.dimensions[0] * (j + g.dimensions[1] * k);
        ct.dataAs<std::int16_t>()[n] = static_cast<std::int16_t>(std::lround(-1000 + 1040 * t));
        lumen->dataAs<std::uint8_t>()[n] = r < radius;
      }
  const std::string ctPath = (dir / "straight_tube.nrrd").string();
  writeVolume(modules->writers, ct, ctPath, nullProgress().range());

  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1200, 800);
  w.show();
  QApplication::setActiveWindow(&w);  // the Esc shortcut competes with the view for the key
  ASSERT_TRUE(w.layouts().applyPreset("Endoscopy"));
  auto* view = w.findChild<QOpenGLWidget*>("EndoscopicView");
  ASSERT_NE(view, nullptr);
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ctPath)).first);
  auto lumenItem = std::make_shared<LumenItem>(lumen, LumenParameters{});
  PathData pd;
  for (double z = -34; z <= 34.001; z += 0.5) pd.pointsMm.push_back({0, 0, z});
  pd.radiusMm.assign(pd.pointsMm.size(), radius);
  pd.lumenId = w.study().addItem(lumenItem);
  w.study().addItem(std::make_shared<PathItem>(pd));
  test::waitIdle(w);
  // Into the middle of the tube (Page Up: 5 mm along the path), then a full-quality frame.
  view->setFocus();
  for (int i = 0; i < 6; ++i) QTest::keyClick(view, Qt::Key_PageUp);
  QTest::qWait(700);

  const int y = view->height() / 2;
  const QPoint left(view->width() / 2 - view->width() * 2 / 5, y);
  const QPoint right(view->width() / 2 + view->width() * 2 / 5, y);
  const std::size_t stepsBefore = w.study().undoStack().count();
  const int yellowBefore = yellowPixelsOnRow(view->grabFramebuffer(), y, left.x(), right.x());
  // Shift+click: the crosshair on the wall point, and a path end set there from the Centerline
  // pane ("Set start here" takes the crosshair): a path end picked in 3D.
  QTest::mouseClick(view, Qt::LeftButton, Qt::ShiftModifier, left);
  const Vec3 cross = w.viewer().crosshair();
  EXPECT_NEAR(std::hypot(cross[0], cross[1]), radius, 0.2) << "the crosshair is on the wall";
  auto* setStart = w.findChild<QPushButton*>("SetStartButton");
  ASSERT_NE(setStart, nullptr);
  setStart->click();
  auto* startEdit = w.findChild<QLineEdit*>("PathStartEdit");
  ASSERT_NE(startEdit, nullptr);
  const QStringList xyz = startEdit->text().split(',');
  ASSERT_EQ(xyz.size(), 3) << startEdit->text().toStdString();
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(xyz[a].trimmed().toDouble(), cross[a], 0.05);
  EXPECT_TRUE(measurements(w).empty()) << "a Shift+click measures nothing";
  QTest::mouseClick(view, Qt::LeftButton, Qt::ControlModifier, left);
  EXPECT_TRUE(measurements(w).empty());  // the first end only
  QTest::mouseClick(view, Qt::LeftButton, Qt::ControlModifier, right);
  auto ms = measurements(w);
  ASSERT_EQ(ms.size(), 1u);
  EXPECT_EQ(ms[0]->data().kind, MeasurementKind::Ruler);
  EXPECT_EQ(w.study().undoStack().count(), stepsBefore + 1);
  const auto& ends = ms[0]->data().pointsMm;
  const double diameter = measurementValue(ms[0]->data())->value;
  // Each end on the wall, 6 mm from the axis within a fifth of a voxel, at one depth.
  for (const Vec3& e : ends) {
    const double r = std::hypot(e[0], e[1]);
    EXPECT_NEAR(r, radius, 0.2);
    std::printf("wall point %.2f %.2f %.2f at %.3f mm from the axis\n", e[0], e[1], e[2], r);
  }
  EXPECT_NEAR(ends[0][2], ends[1][2], 0.3);
  std::printf("wall-to-wall ruler: %.3f mm across a tube of 12 mm\n", diameter);
  EXPECT_NEAR(diameter, 2 * radius, 0.4);
  // Drawn in the endoscopic view: the segment between the wall points projects onto the row
  // between the two clicks, in the measurement's colour (unlit), which the wall never has.
  QTest::qWait(700);  // the full-quality frame after the change
  const QImage frame = view->grabFramebuffer();
  frame.save(QString::fromStdString((dir / "endoscopic_wall_ruler.png").string()));
  const int yellowAfter = yellowPixelsOnRow(frame, y, left.x(), right.x());
  std::printf("ruler colour on the row between the clicks: %d pixels before, %d after (of %d)\n",
              yellowBefore, yellowAfter, right.x() - left.x());
  EXPECT_EQ(yellowBefore, 0);
  EXPECT_GT(yellowAfter, (right.x() - left.x()) / 2);
  // The ruler is drawn in the slice views too (world overlays of the viewer).
  bool inSlices = false;
  for (const WorldOverlay& ov : w.viewer().overlays().world)
    inSlices |= ov.id == QString("measurement.%1.line").arg(ms[0]->id());
  EXPECT_TRUE(inSlices);
  // Selecting its row in the Measurements pane flies the endoscope back to it: to the path
  // point nearest its location (its first end), s = z + 34 on this path.
  for (int i = 0; i < 4; ++i) QTest::keyClick(view, Qt::Key_PageDown);
  QTest::qWait(50);
  const double away = w.viewer().navigation().arcLengthMm();
  auto* table = w.findChild<QTableWidget*>("MeasurementTable");
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->rowCount(), 1);
  table->clearSelection();
  table->selectRow(0);
  QTest::qWait(50);
  const double there = ends[0][2] + 34;
  std::printf("camera at s = %.2f mm, after selecting the ruler's row %.2f mm (its end at %.2f)\n",
              away, w.viewer().navigation().arcLengthMm(), there);
  EXPECT_GT(std::abs(away - there), 10);
  EXPECT_NEAR(w.viewer().navigation().arcLengthMm(), there, 0.6);
  EXPECT_LT(distance(w.viewer().crosshair(), ends[0]), 1e-6);
  w.study().undoStack().undo();
  EXPECT_TRUE(measurements(w).empty());

  // Esc drops a first wall point: the next two clicks make the ruler.
  QTest::mouseClick(view, Qt::LeftButton, Qt::ControlModifier, {view->width() / 2, y / 3});
  QTest::keyClick(view, Qt::Key_Escape);
  QTest::mouseClick(view, Qt::LeftButton, Qt::ControlModifier, left);
  EXPECT_TRUE(measurements(w).empty());
  QTest::mouseClick(view, Qt::LeftButton, Qt::ControlModifier, right);
  ASSERT_EQ(measurements(w).size(), 1u);
  EXPECT_NEAR(measurementValue(measurements(w)[0]->data())->value, diameter, 1e-6);
  w.study().undoStack().undo();

  // Surface mode: the same two clicks pick the lumen's surface mesh (vtkCellPicker). The mesh is
  // the lumen mask's half level (between the last voxel centre inside, r < 6, and the first
  // outside), smoothed: within a voxel of the diameter.
  auto* display = w.findChild<QComboBox*>("EndoDisplay");
  ASSERT_NE(display, nullptr);
  display->setCurrentIndex(1);
  emit display->activated(1);
  QTest::qWait(700);
  QTest::mouseClick(view, Qt::LeftButton, Qt::ControlModifier, left);
  QTest::mouseClick(view, Qt::LeftButton, Qt::ControlModifier, right);
  ms = measurements(w);
  ASSERT_EQ(ms.size(), 1u);
  const double onSurface = measurementValue(ms[0]->data())->value;
  std::printf("wall-to-wall ruler on the surface: %.3f mm\n", onSurface);
  EXPECT_NEAR(onSurface, 2 * radius, 1.0);
  EXPECT_NEAR(ms[0]->data().pointsMm[0][2], ms[0]->data().pointsMm[1][2], 0.5);

  // The overview (looking from anterior, along y) shows a ruler across the tube in x: one picked
  // above and below the view's centre (the camera's up is across the tube), in its colour.
  auto* overview = w.findChild<QOpenGLWidget*>("OverviewView");
  ASSERT_NE(overview, nullptr);
  auto yellowCount = [](const QImage& img0) {
    const QImage img = img0.convertToFormat(QImage::Format_RGB32);
    int n = 0;
    for (int yy = 0; yy < img.height(); ++yy)
      for (int xx = 0; xx < img.width(); ++xx) {
        const QColor c = img.pixelColor(xx, yy);
        n += c.red() > 200 && c.green() > 160 && c.blue() < 80;
      }
    return n;
  };
  QTest::qWait(200);
  const int overviewBefore = yellowCount(overview->grabFramebuffer());
  const int cx = view->width() / 2;
  QTest::mouseClick(view, Qt::LeftButton, Qt::ControlModifier, {cx, view->height() / 10});
  QTest::mouseClick(view, Qt::LeftButton, Qt::ControlModifier, {cx, view->height() * 9 / 10});
  ASSERT_EQ(measurements(w).size(), 2u);
  const auto across = measurements(w)[1]->data().pointsMm;
  std::printf("second wall ruler from %.2f %.2f %.2f to %.2f %.2f %.2f: %.3f mm\n", across[0][0],
              across[0][1], across[0][2], across[1][0], across[1][1], across[1][2],
              distance(across[0], across[1]));
  QTest::qWait(300);
  const QImage overviewImage = overview->grabFramebuffer();
  overviewImage.save(QString::fromStdString((dir / "overview_wall_ruler.png").string()));
  const int overviewAfter = yellowCount(overviewImage);
  std::printf("overview: %d pixels of the ruler colour before, %d after\n", overviewBefore,
              overviewAfter);
  EXPECT_GT(overviewAfter, overviewBefore + 10);
}

// Segment statistics of the active label map from the pane's button, computed as a background
// job: a box of 10 x 8 x 6 voxels of label 1 and 4 x 4 x 4 of label 2 on the 2.2 x 2.2 x 3.5 mm
// phantom (16.94 mm3 a voxel): 480 voxels = 8.131 ml and 64 voxels = 1.084 ml.
TEST_F(MeasurementGui, SegmentStatisticsOfTheActiveLabelMap) {
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  auto ct = w.study().itemAs<VolumeItem>(w.study().activeVolume());
  ASSERT_TRUE(ct);
  auto labels = LabelMapItem::emptyLike(*ct->volume());
  const auto& g = labels->volume()->geometry();
  auto set = [&](std::int64_t i0, std::int64_t j0, std::int64_t k0, Index3 n, std::uint8_t v) {
    for (std::int64_t k = k0; k < k0 + n[2]; ++k)
      for (std::int64_t j = j0; j < j0 + n[1]; ++j)
        for (std::int64_t i = i0; i < i0 + n[0]; ++i)
          labels->voxels()[i + g.dimensions[0] * (j + g.dimensions[1] * k)] = v;
  };
  set(20, 20, 15, {10, 8, 6}, 1);
  set(40, 40, 30, {4, 4, 4}, 2);
  labels->labels().push_back(Label{2, "Polyp", {200, 80, 80}, true});
  w.study().addItem(labels);
  QObject* pane = measurementPane(w);
  ASSERT_NE(pane, nullptr);
  auto* button = w.findChild<QPushButton*>("SegmentStatisticsButton");
  ASSERT_NE(button, nullptr);
  QTest::mouseClick(button, Qt::LeftButton);
  EXPECT_TRUE(w.isBusy());  // a background job, not the GUI thread
  test::waitIdle(w);
  QTest::qWait(30);
  auto* table = w.findChild<QTableWidget*>("SegmentStatisticsTable");
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->rowCount(), 2);
  const double voxelMl = 2.2 * 2.2 * 3.5 / 1000;
  EXPECT_EQ(table->item(0, 0)->text(), "1");
  EXPECT_EQ(table->item(0, 2)->text(), "480");
  EXPECT_NEAR(table->item(0, 3)->text().toDouble(), 480 * voxelMl, 0.005);
  EXPECT_EQ(table->item(1, 1)->text(), "Polyp");
  EXPECT_EQ(table->item(1, 2)->text(), "64");
  EXPECT_NEAR(table->item(1, 3)->text().toDouble(), 64 * voxelMl, 0.005);
  // A surface area and the HU mean of the phantom's voxels under each label.
  EXPECT_GT(table->item(0, 4)->text().toDouble(), 0);
  EXPECT_FALSE(table->item(0, 5)->text().isEmpty());
  std::printf("segment 1: %s ml, %s mm2, mean %s HU\n", qPrintable(table->item(0, 3)->text()),
              qPrintable(table->item(0, 4)->text()), qPrintable(table->item(0, 5)->text()));
}

// Along the path: two points placed in the axial view near a straight path along x (from
// x = -40 mm) are listed at their arc lengths, s = x + 40; "Length along path" with both rows
// selected adds a curve following the path between them, as long as the difference.
TEST_F(MeasurementGui, DistanceAlongThePathAndLengthBetweenTwoMarks) {
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  const double z = w.viewer().crosshair()[2];
  PathData pd;
  pd.pointsMm = {{-40, 0, z}, {0, 0, z}, {40, 0, z}};
  w.study().addItem(std::make_shared<PathItem>(pd));
  findAction(&w, "Measure point")->trigger();
  SliceView* axial = w.sliceView(0);
  QTest::qWait(50);
  const SliceFrame f = axial->frame();
  click(axial, f.worldToScreen({-20, 5, z}).toPoint());
  click(axial, f.worldToScreen({30, -5, z}).toPoint());
  auto ms = measurements(w);
  ASSERT_EQ(ms.size(), 2u);
  const double s0 = ms[0]->data().pointsMm[0][0] + 40, s1 = ms[1]->data().pointsMm[0][0] + 40;
  EXPECT_NEAR(s0, 20, 1 / f.pixelsPerMm);
  EXPECT_NEAR(s1, 70, 1 / f.pixelsPerMm);
  QTest::qWait(30);
  auto* table = w.findChild<QTableWidget*>("MeasurementTable");
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->rowCount(), 2);
  EXPECT_EQ(table->item(0, 5)->text(), QString::number(s0, 'f', 1));
  EXPECT_EQ(table->item(1, 5)->text(), QString::number(s1, 'f', 1));
  table->selectionModel()->select(table->model()->index(0, 0),
                                  QItemSelectionModel::Select | QItemSelectionModel::Rows);
  table->selectionModel()->select(table->model()->index(1, 0),
                                  QItemSelectionModel::Select | QItemSelectionModel::Rows);
  auto* along = w.findChild<QPushButton*>("PathLengthButton");
  ASSERT_NE(along, nullptr);
  along->click();
  ms = measurements(w);
  ASSERT_EQ(ms.size(), 3u);
  EXPECT_EQ(ms[2]->data().kind, MeasurementKind::Curve);
  EXPECT_NEAR(measurementValue(ms[2]->data())->value, s1 - s0, 1e-9);
  // It follows the path: its ends on the path at s0 and s1, its corner the path's point.
  ASSERT_EQ(ms[2]->data().pointsMm.size(), 3u);
  EXPECT_LT(distance(ms[2]->data().pointsMm[1], {0, 0, z}), 1e-9);
  std::printf("points at s = %.2f and %.2f mm; length along the path %.2f mm\n", s0, s1,
              measurementValue(ms[2]->data())->value);
  w.study().undoStack().undo();
  EXPECT_EQ(measurements(w).size(), 2u);
}
