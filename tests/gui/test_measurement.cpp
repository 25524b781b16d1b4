// The Lumen profile, Cross-section and CPR panes through the workstation: a straight tube with
// one narrowing (tests/common/StenosisTube.h) opened as the CT, its lumen and the path along its
// axis in the study (as the Centerline pane publishes them), the "Vessel analysis" layout. The
// profile's curve has the tube's diameter and finds the narrowing, the marker follows the
// endoscope camera, a click on the plot and "Fly there" move the camera, the cross-section shows
// the tube's area and the CPR the path's column.
#include <gtest/gtest.h>

#include <QAbstractScrollArea>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QOpenGLWidget>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <cmath>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "StenosisTube.h"
#include "TestData.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/Measurement.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {

/// Grey level (0..255) of an image's pixel.
int grey(const QImage& img, int x, int y) { return qGray(img.pixel(x, y)); }

template <typename F>
bool waitFor(F done, int ms = 20000) {
  for (int i = 0; i < ms / 20 && !done(); ++i) QTest::qWait(20);
  return done();
}

}  // namespace

TEST(MeasurementGui, ProfileCrossSectionAndCprOfATube) {
  PluginManager plugins;
  ModuleContext modules;
  test::loadPlugins(plugins, modules);
  for (const char* name : {"measurement", "rendering"}) {
    const PluginSpec* spec = plugins.plugin(name);
    ASSERT_NE(spec, nullptr) << name;
    ASSERT_EQ(spec->state, PluginState::Running) << spec->errorString.toStdString();
  }
  const test::StenosisTube tube;
  const std::string ctPath = (test::scratchDir("gui_measurement") / "tube.nrrd").string();
  writeVolume(modules.writers, *tube.ct, ctPath, nullProgress().range());

  MainWindow w(modules, plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(w.layouts().presetNames().contains("Vessel analysis"));
  ASSERT_TRUE(w.layouts().applyPreset("Vessel analysis"));
  auto* profile = w.findChild<QWidget*>("ProfilePane");
  auto* section = w.findChild<QWidget*>("CrossSectionPane");
  auto* cpr = w.findChild<QWidget*>("CprPane");
  ASSERT_TRUE(profile && section && cpr);
  for (QWidget* pane : {profile, section, cpr}) EXPECT_TRUE(pane->isVisible());
  auto* hint = w.findChild<QLabel*>("ProfileHint");
  ASSERT_NE(hint, nullptr);

  // A CT without a path: each pane says what to do.
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ctPath)).first);
  QTest::qWait(50);
  EXPECT_TRUE(hint->text().startsWith("No path yet")) << hint->text().toStdString();
  EXPECT_TRUE(w.findChild<QLabel*>("CprHint")->text().startsWith("No path yet"));
  EXPECT_TRUE(w.findChild<QLabel*>("CrossSectionHint")->text().startsWith("No path yet"));

  // The lumen and the path, as the Centerline pane publishes them: the profile is computed in
  // the background on its own.
  auto lumen = std::make_shared<LumenItem>(tube.lumen, LumenParameters{});
  PathData pd = test::StenosisTube::path();
  pd.lumenId = w.study().addItem(lumen);
  const ItemId pathId = w.study().addItem(std::make_shared<PathItem>(std::move(pd)));
  ASSERT_TRUE(waitFor([&] { return profile->property("arcLengths").toList().size() == 81; }));
  test::waitIdle(w);

  // The curve: 12 mm where the tube is healthy, 6 mm at the narrowing; the area 36 pi.
  const QVariantList s = profile->property("arcLengths").toList();
  const QVariantList d = profile->property("equivalentDiameters").toList();
  const QVariantList a = profile->property("areas").toList();
  ASSERT_EQ(d.size(), 81);
  for (int k = 5; k <= 30; ++k) {
    EXPECT_NEAR(s[k].toDouble(), k, 1e-9);
    EXPECT_NEAR(d[k].toDouble(), 12.0, 0.35) << "s = " << k;
    EXPECT_NEAR(a[k].toDouble(), 36 * M_PI, 6.0) << "s = " << k;
  }
  EXPECT_NEAR(d[50].toDouble(), 6.0, 0.4);
  // The stenosis listed with its grading.
  auto* table = w.findChild<QTableWidget*>("ProfileStenoses");
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(profile->property("stenosisRows").toInt(), 1);
  EXPECT_NEAR(table->item(0, 0)->text().toDouble(), test::StenosisTube::kNarrowS, 1.0);
  EXPECT_NEAR(table->item(0, 3)->text().toDouble(), 50, 5);
  EXPECT_NEAR(table->item(0, 4)->text().toDouble(), 75, 5);

  // The marker follows the endoscope camera.
  QObject* nav =
      w.findChild<QOpenGLWidget*>("EndoscopicView")->property("navigation").value<QObject*>();
  ASSERT_NE(nav, nullptr);
  EXPECT_NEAR(nav->property("pathLength").toDouble(), test::StenosisTube::kLengthMm, 1e-6);
  QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, 20.0));
  QTest::qWait(20);
  EXPECT_EQ(w.viewer().navigation().pathId(), pathId);
  EXPECT_NEAR(w.viewer().navigation().arcLengthMm(), 20.0, 1e-6);
  EXPECT_NEAR(profile->property("markerS").toDouble(), 20.0, 1e-6);
  QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, 33.0));
  QTest::qWait(20);
  EXPECT_NEAR(profile->property("markerS").toDouble(), 33.0, 1e-6);

  // The cross-section at the camera: the tube's area, the lumen dark in the middle of the image
  // (soft-tissue window), the tissue grey at its edge.
  EXPECT_NEAR(section->property("position").toDouble(), 33.0, 1e-6);
  EXPECT_NEAR(section->property("areaMm2").toDouble(), 36 * M_PI, 6.0);
  EXPECT_NEAR(section->property("equivalentDiameterMm").toDouble(), 12.0, 0.35);
  const QImage plane = section->property("image").value<QImage>();
  ASSERT_FALSE(plane.isNull());
  EXPECT_LT(grey(plane, plane.width() / 2, plane.height() / 2), 10);
  EXPECT_GT(grey(plane, 2, plane.height() / 2), 100);
  EXPECT_TRUE(w.findChild<QLabel*>("CrossSectionNumbers")->text().contains("Min Feret"));

  // A click on the plot at s = 60 moves the camera there, and the marker with it.
  // The chart view is a QGraphicsView: its mouse events arrive at its viewport.
  auto* chart = w.findChild<QAbstractScrollArea*>("ProfileChart");
  ASSERT_NE(chart, nullptr);
  QPoint at;
  QMetaObject::invokeMethod(profile, "plotPointAt", Q_RETURN_ARG(QPoint, at), Q_ARG(double, 60.0));
  QTest::mouseClick(chart->viewport(), Qt::LeftButton, {}, at);
  QTest::qWait(20);
  EXPECT_NEAR(nav->property("pathPosition").toDouble(), 60.0, 0.5);
  EXPECT_NEAR(profile->property("markerS").toDouble(), nav->property("pathPosition").toDouble(),
              1e-6);

  // "Fly there" on the stenosis: the camera at the narrowing, the section a quarter of the area.
  table->selectRow(0);
  QTest::mouseClick(w.findChild<QPushButton*>("ProfileFlyThere"), Qt::LeftButton);
  QTest::qWait(20);
  EXPECT_NEAR(nav->property("pathPosition").toDouble(), test::StenosisTube::kNarrowS, 1.0);
  EXPECT_NEAR(section->property("areaMm2").toDouble(), 9 * M_PI, 3.0);

  // References the user picks: A at s = 30 and B at s = 70 (both healthy, 12 mm) grade the
  // narrowing between them (6 mm: 50 %); Automatic goes back to the automatic grading.
  auto* refA = w.findChild<QPushButton*>("ProfileReferenceA");
  auto* refB = w.findChild<QPushButton*>("ProfileReferenceB");
  auto* refAuto = w.findChild<QPushButton*>("ProfileReferenceAuto");
  ASSERT_TRUE(refA && refB && refAuto);
  EXPECT_FALSE(refB->isEnabled()) << "B only after A";
  QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, 30.0));
  QTest::qWait(20);
  QTest::mouseClick(refA, Qt::LeftButton);
  ASSERT_TRUE(refB->isEnabled());
  QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, 70.0));
  QTest::qWait(20);
  QTest::mouseClick(refB, Qt::LeftButton);
  ASSERT_EQ(table->rowCount(), 1);
  EXPECT_NEAR(table->item(0, 0)->text().toDouble(), test::StenosisTube::kNarrowS, 1.0);
  EXPECT_NEAR(table->item(0, 2)->text().toDouble(), 12, 0.5);
  EXPECT_NEAR(table->item(0, 3)->text().toDouble(), 50, 5);
  EXPECT_TRUE(w.findChild<QLabel*>("ProfileHint")->text().contains("references at 30.0 and 70.0"));
  QTest::mouseClick(refAuto, Qt::LeftButton);
  EXPECT_FALSE(w.findChild<QLabel*>("ProfileHint")->text().contains("references at"));
  ASSERT_EQ(table->rowCount(), 1);
  // The stenosis into the study's measurements: a point at the narrowing, graded in its name.
  QTest::mouseClick(w.findChild<QPushButton*>("ProfileStenosesToMeasurements"), Qt::LeftButton);
  const auto points = w.study().itemsOf<MeasurementItem>();
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0]->data().kind, MeasurementKind::Point);
  EXPECT_NE(points[0]->name().find("Stenosis 5"), std::string::npos) << points[0]->name();
  EXPECT_NE(points[0]->data().description.find("area stenosis"), std::string::npos);
  w.study().undoStack().undo();
  EXPECT_TRUE(w.study().itemsOf<MeasurementItem>().empty());
  table->selectRow(0);  // back to the narrowing for the CPR's camera row below
  QTest::mouseClick(w.findChild<QPushButton*>("ProfileFlyThere"), Qt::LeftButton);
  QTest::qWait(20);

  // The CPR: rows along the path, the lumen dark in the path's (centre) column, tissue beside it;
  // the camera's row marked.
  ASSERT_GT(cpr->property("imageRows").toInt(), 90);
  const int columns = cpr->property("imageColumns").toInt();
  const QImage straight = cpr->property("image").value<QImage>();
  ASSERT_FALSE(straight.isNull());
  double column = -1;
  QMetaObject::invokeMethod(cpr, "pathColumn", Q_RETURN_ARG(double, column), Q_ARG(int, 20));
  EXPECT_NEAR(column, (columns - 1) / 2.0, 0.51);
  EXPECT_LT(grey(straight, static_cast<int>(std::lround(column)), 20), 10);
  EXPECT_GT(grey(straight, 0, 20), 100);
  // Rows every 0.8 mm (the smallest spacing): the camera at s = 50 is row 62 or 63.
  EXPECT_NEAR(cpr->property("cameraRow").toInt(), 50 / 0.8, 1.0);

  // A click on the CPR's row of s = 20 mm (row 25) moves the camera there.
  QPoint rowPoint;
  QMetaObject::invokeMethod(cpr, "viewPointAtRow", Q_RETURN_ARG(QPoint, rowPoint), Q_ARG(int, 25));
  QTest::mouseClick(w.findChild<QWidget*>("CprView"), Qt::LeftButton, {}, rowPoint);
  QTest::qWait(20);
  EXPECT_NEAR(nav->property("pathPosition").toDouble(), 25 * 0.8, 0.01);
  EXPECT_EQ(cpr->property("cameraRow").toInt(), 25);
  EXPECT_NEAR(profile->property("markerS").toDouble(), 20.0, 0.01);

  // A threshold above the narrowing: no stenosis listed, the curve unchanged.
  w.findChild<QDoubleSpinBox*>("ProfileMinStenosis")->setValue(60);
  EXPECT_EQ(profile->property("stenosisRows").toInt(), 0);
  EXPECT_EQ(profile->property("arcLengths").toList().size(), 81);
}
