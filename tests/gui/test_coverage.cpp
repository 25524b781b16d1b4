// The live coverage through the workstation (issue 16): a straight tube with one narrowing
// (tests/common/StenosisTube.h) opened as the CT, its lumen and the path along its axis in the
// study, the Coverage layout (endoscopic view, overview, Coverage pane). The pane says what is
// missing without a path; after a short forward flight it shows the seen percentage and the
// unseen patches largest first; a row flies the camera to the patch's view; Mark reviewed and
// Edit > Undo; the overview coloured seen / unseen (green / red) against a stored baseline; Reset.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QOpenGLWidget>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <cmath>

#include "GuiTestSupport.h"
#include "ImageCompare.h"
#include "MainWindow.h"
#include "StenosisTube.h"
#include "TestData.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {

template <typename F>
bool waitFor(F done, int ms = 20000) {
  for (int i = 0; i < ms / 20 && !done(); ++i) QTest::qWait(20);
  return done();
}

}  // namespace

TEST(CoverageGui, LiveCoveragePatchesAndTheColouredOverviewOfATube) {
  PluginManager plugins;
  ModuleContext modules;
  test::loadPlugins(plugins, modules);
  for (const char* name : {"coverage", "rendering"}) {
    const PluginSpec* spec = plugins.plugin(name);
    ASSERT_NE(spec, nullptr) << name;
    ASSERT_EQ(spec->state, PluginState::Running) << spec->errorString.toStdString();
  }
  const test::StenosisTube tube;
  const std::string ctPath = (test::scratchDir("gui_coverage") / "tube.nrrd").string();
  writeVolume(modules.writers, *tube.ct, ctPath, nullProgress().range());

  MainWindow w(modules, plugins, {false, false});
  w.resize(1100, 760);  // small: the endoscopic view renders in software under Xvfb
  w.show();
  ASSERT_TRUE(w.layouts().presetNames().contains("Coverage"));
  ASSERT_TRUE(w.layouts().applyPreset("Coverage"));
  QDockWidget* dock = w.layouts().dock("viren.coverage.coverage");
  ASSERT_NE(dock, nullptr);
  EXPECT_TRUE(dock->isVisible());
  EXPECT_TRUE(w.layouts().dock("viren.rendering.overview")->isVisible());
  auto* pane = w.findChild<QWidget*>("CoveragePane");
  ASSERT_NE(pane, nullptr);
  QObject* p = pane->property("presenter").value<QObject*>();
  ASSERT_NE(p, nullptr);
  auto* hint = w.findChild<QLabel*>("CoverageHint");
  auto* summary = w.findChild<QLabel*>("CoverageSummary");
  auto* table = w.findChild<QTableWidget*>("CoveragePatchTable");
  ASSERT_TRUE(hint && summary && table);

  // A CT without a path: the pane says what to do.
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ctPath)).first);
  QTest::qWait(50);
  EXPECT_TRUE(hint->text().startsWith("No path flown")) << hint->text().toStdString();
  EXPECT_FALSE(p->property("ready").toBool());

  // The lumen and the path as the Centerline pane publishes them: the navigation extracts the
  // surface, the coverage builds its wall, both in the background.
  PathData pd = test::StenosisTube::path();
  pd.lumenId = w.study().addItem(std::make_shared<LumenItem>(tube.lumen, LumenParameters{}));
  const ItemId pathId = w.study().addItem(std::make_shared<PathItem>(std::move(pd)));
  test::waitIdle(w);
  ASSERT_TRUE(waitFor([&] { return p->property("ready").toBool(); }));
  EXPECT_TRUE(hint->isHidden());
  ASSERT_EQ(w.study().itemsOf<CoverageItem>().size(), 1u);
  const auto coverage = w.study().itemsOf<CoverageItem>().front();
  const auto surface = w.study().itemsOf<SurfaceItem>().front();
  EXPECT_EQ(coverage->surfaceId(), surface->id());

  // A short forward flight, 4 mm a step to 40 mm (before the narrowing), each view counted.
  QObject* nav =
      w.findChild<QOpenGLWidget*>("EndoscopicView")->property("navigation").value<QObject*>();
  ASSERT_NE(nav, nullptr);
  int frames = p->property("frames").toInt();
  for (double s = 0; s <= 40; s += 4) {
    QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, s));
    ASSERT_TRUE(waitFor([&] {
      return p->property("passesPending").toInt() == 0 && p->property("frames").toInt() > frames;
    })) << "s = "
        << s;
    frames = p->property("frames").toInt();
  }
  const double seen = p->property("seenPercent").toDouble();
  EXPECT_GT(seen, 20);
  EXPECT_LT(seen, 90);  // the far end, behind the narrowing and the start cap stay unseen
  // The pane follows the item's throttled notifications (at most four a second).
  EXPECT_TRUE(waitFor(
      [&] { return summary->text().startsWith(QString("Seen %1 %").arg(seen, 0, 'f', 1)); }, 3000))
      << summary->text().toStdString() << " vs " << seen;

  // The flight rests: the patches are listed, largest first.
  ASSERT_TRUE(waitFor([&] {
    return p->property("patchCount").toInt() > 0 && !p->property("patchesComputing").toBool();
  }));
  // The table lists the patches of at least the smallest area listed (1 mm2 by default); 0
  // lists every one.
  auto* minArea = w.findChild<QDoubleSpinBox*>("CoverageMinPatchArea");
  ASSERT_NE(minArea, nullptr);
  EXPECT_DOUBLE_EQ(minArea->value(), 1);
  EXPECT_LE(table->rowCount(), p->property("patchCount").toInt());
  for (int r = 0; r < table->rowCount(); ++r)
    EXPECT_GE(table->item(r, 1)->data(Qt::UserRole).toDouble(), 1);
  minArea->setValue(0);
  ASSERT_EQ(table->rowCount(), p->property("patchCount").toInt());
  for (int r = 1; r < table->rowCount(); ++r)
    EXPECT_GE(table->item(r - 1, 1)->data(Qt::UserRole).toDouble(),
              table->item(r, 1)->data(Qt::UserRole).toDouble());
  // A row flies the camera to the patch's view (on the path, at its arc length).
  const double viewS = table->item(0, 2)->text().toDouble();
  table->selectRow(0);
  QTest::qWait(50);
  EXPECT_NEAR(w.viewer().navigation().arcLengthMm(), viewS, 0.1);
  EXPECT_EQ(w.viewer().navigation().pathId(), pathId);
  // Mark reviewed, then Edit > Undo.
  auto* review = w.findChild<QPushButton*>("CoverageMarkReviewed");
  ASSERT_TRUE(waitFor([&] { return p->property("passesPending").toInt() == 0; }));
  QTest::qWait(700);  // the view of the patch counted, the patches listed again
  ASSERT_TRUE(waitFor([&] { return !p->property("patchesComputing").toBool(); }));
  table->selectRow(0);
  QTest::qWait(50);
  ASSERT_TRUE(review->isEnabled());
  QTest::mouseClick(review, Qt::LeftButton);
  EXPECT_EQ(table->item(0, 3)->text(), "yes");
  EXPECT_GT(p->property("reviewedAreaMm2").toDouble(), 0);
  EXPECT_EQ(w.study().undoStack().undoText(), "Mark patch reviewed");
  w.study().undoStack().undo();
  EXPECT_EQ(table->item(0, 3)->text(), "no");

  // The whole layout, for a look (not compared: the pane's text depends on the fonts).
  const QString outDir = QString(VIREN_BINARY_DIR) + "/tests/output";
  w.grab().save(outDir + "/coverage_layout.png");

  // The overview coloured by the coverage: green seen, red unseen; off, as before.
  auto* overview = w.findChild<QOpenGLWidget*>("OverviewView");
  auto* colour = w.findChild<QCheckBox*>("OverviewShowCoverage");
  ASSERT_TRUE(overview && colour);
  EXPECT_FALSE(colour->isChecked());
  EXPECT_FALSE(overview->property("coverageShown").toBool());
  // Back to a fixed pose, so the image does not depend on the patch the row flew to.
  QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, 40.0));
  ASSERT_TRUE(waitFor([&] { return p->property("passesPending").toInt() == 0; }));
  QTest::qWait(400);
  overview->setFixedSize(320, 320);
  w.findChild<QCheckBox*>("OverviewShowCamera")->setChecked(false);
  QTest::mouseClick(w.findChild<QPushButton*>("OverviewResetView"), Qt::LeftButton);
  QTest::qWait(300);
  const QImage plain = overview->grabFramebuffer();
  colour->setChecked(true);
  EXPECT_TRUE(overview->property("coverageShown").toBool());
  QTest::qWait(300);
  const QImage coloured = overview->grabFramebuffer();
  auto count = [](const QImage& img, bool red) {
    int n = 0;
    const QImage rgb = img.convertToFormat(QImage::Format_RGB32);
    for (int y = 0; y < rgb.height(); ++y)
      for (int x = 0; x < rgb.width(); ++x) {
        const QRgb c = rgb.pixel(x, y);
        const int r = qRed(c), g = qGreen(c), b = qBlue(c);
        n += red ? (r > g + 40 && r > b + 40) : (g > r + 30 && g > b + 30);
      }
    return n;
  };
  EXPECT_GT(count(coloured, false), 500) << "seen wall (green)";
  EXPECT_GT(count(coloured, true), 500) << "unseen wall (red)";
  EXPECT_LT(count(plain, false), 50);  // the plain surface is tan, never green
  const std::string msg = test::checkBaseline(coloured, "coverage_overview_tube", 30, 0.03);
  EXPECT_TRUE(msg.empty()) << msg;

  // Reset: nothing seen; the colours follow (all red); Undo brings it back.
  QMetaObject::invokeMethod(p, "reset");
  QTest::qWait(300);
  EXPECT_EQ(p->property("seenPercent").toDouble(), 0);
  EXPECT_LT(count(overview->grabFramebuffer(), false), 50);
  w.study().undoStack().undo();
  QTest::qWait(300);
  EXPECT_NEAR(p->property("seenPercent").toDouble(), seen, 30);
  EXPECT_GT(count(overview->grabFramebuffer(), false), 500);
  colour->setChecked(false);
  EXPECT_FALSE(overview->property("coverageShown").toBool());

  // The criteria: the next passes count with them, and the item says so.
  auto* angle = w.findChild<QDoubleSpinBox*>("CoverageMaxAngle");
  ASSERT_NE(angle, nullptr);
  EXPECT_EQ(coverage->criteria().maxAngleDeg, 80);
  angle->setValue(60);
  frames = p->property("frames").toInt();
  QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, 30.0));
  ASSERT_TRUE(waitFor([&] {
    return p->property("passesPending").toInt() == 0 && p->property("frames").toInt() > frames;
  }));
  EXPECT_EQ(coverage->criteria().maxAngleDeg, 60);
  overview->setMinimumSize(0, 0);
  overview->setMaximumSize(QWIDGETSIZE_MAX, QWIDGETSIZE_MAX);
}
