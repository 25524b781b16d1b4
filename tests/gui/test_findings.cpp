// Findings through the workstation as a reader marks them (issue 14): M in the endoscopic view
// on a straight tube marks the wall point under the mouse (its distance from the path is the
// tube's radius) with five key images (endoscopic, axial, coronal, sagittal, overview, all
// PNGs); selecting the finding in the Findings pane after flying elsewhere puts the camera back
// at the stored pose; undo of the mark removes it; the slice view's right-click menu marks at
// the clicked point; the Mark finding action is on the Tools tool bar; the lumen profile's
// right-click menu marks at the path point of that arc length, and the edit dialog is one undo
// step.
#include <gtest/gtest.h>

#include <QAbstractScrollArea>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QContextMenuEvent>
#include <QCursor>
#include <QMenu>
#include <QOpenGLWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <QToolBar>
#include <cmath>
#include <cstdio>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "StenosisTube.h"
#include "TubeFlight.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/Finding.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {

class FindingsGui : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("gui_findings"); }
};

std::vector<std::shared_ptr<FindingItem>> findings(MainWindow& w) {
  return w.study().itemsOf<FindingItem>();
}

/// Triggers the entry `text` of the popup menu that opens next (a menu's exec() blocks).
void chooseFromNextPopup(const QString& text, bool* found) {
  QTimer::singleShot(300, [text, found] {
    auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
    if (!menu) return;
    for (QAction* a : menu->actions())
      if (a->text() == text) {
        *found = true;
        a->trigger();
      }
    menu->close();
  });
}

}  // namespace

TEST_F(FindingsGui, MarkInTheEndoscopicViewFlyBackUndoAndSliceMenu) {
  const test::StenosisTube tube;
  MainWindow w(*modules, *plugins, {false, false});
  const ItemId pathId = test::openTubeFlight(w, *modules, dir, tube);
  ASSERT_NE(pathId, 0u);
  auto* view = w.findChild<QOpenGLWidget*>("EndoscopicView");
  ASSERT_NE(view, nullptr);
  test::waitIdle(w);
  // The action is in the Tools menu and on the Tools tool bar.
  auto* toolBar = w.findChild<QToolBar*>("ToolsToolBar");
  ASSERT_NE(toolBar, nullptr);
  bool onToolBar = false;
  for (QAction* a : toolBar->actions()) onToolBar |= a->text() == "Mark finding";
  EXPECT_TRUE(onToolBar);

  // 15 mm into the tube (radius 6 mm there), a full-quality frame.
  view->setFocus();
  for (int i = 0; i < 3; ++i) QTest::keyClick(view, Qt::Key_PageUp);
  QTest::qWait(700);
  const NavigationPosition& nav = w.viewer().navigation();
  ASSERT_TRUE(nav.valid());
  const CameraPose atMark = nav.camera();
  // The mouse over the right part of the view, at mid height: the wall is under it.
  const QPoint local(view->width() / 2 + view->width() * 2 / 5, view->height() / 2);
  QCursor::setPos(view->mapToGlobal(local));
  QTest::qWait(50);
  ASSERT_EQ(view->mapFromGlobal(QCursor::pos()), local) << "the display moves no cursor";
  const std::size_t stepsBefore = w.study().undoStack().count();
  QTest::keyClick(view, Qt::Key_M);
  auto fs = findings(w);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(w.study().undoStack().count(), stepsBefore + 1);
  const FindingData d = fs[0]->data();
  const double r = std::hypot(d.pointMm[0], d.pointMm[1]);
  std::printf("finding at %.2f %.2f %.2f, %.3f mm from the path (tube radius %.1f)\n", d.pointMm[0],
              d.pointMm[1], d.pointMm[2], r, test::StenosisTube::kRadiusMm);
  EXPECT_NEAR(r, test::StenosisTube::kRadiusMm, 1.0) << "the point is on the wall";
  EXPECT_GT(d.pointMm[2], atMark.positionMm[2]) << "ahead of the camera";
  EXPECT_EQ(d.pathId, pathId);
  EXPECT_NEAR(d.arcLengthMm, d.pointMm[2] + 40, 1e-6);
  EXPECT_NEAR(d.distanceFromStartMm,
              distance(d.pointMm, test::StenosisTube::path().pointsMm.front()), 1e-9);
  EXPECT_TRUE(d.hasCamera);
  EXPECT_EQ(d.camera, atMark);
  EXPECT_NEAR(d.cameraArcLengthMm, 15, 1e-6);
  ASSERT_EQ(d.keyImages.size(), 5u);
  const char* views[5] = {"endoscopic", "axial", "coronal", "sagittal", "overview"};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(d.keyImages[i].view, views[i]);
    QImage image;
    EXPECT_TRUE(image.loadFromData(reinterpret_cast<const uchar*>(d.keyImages[i].png.data()),
                                   static_cast<int>(d.keyImages[i].png.size()), "PNG"))
        << views[i];
    EXPECT_FALSE(image.isNull()) << views[i];
    std::printf("key image %s: %dx%d, %zu bytes\n", views[i], image.width(), image.height(),
                d.keyImages[i].png.size());
    image.save(QString::fromStdString((dir / (std::string("key_") + views[i] + ".png")).string()));
  }
  // Drawn in the slice views (a world overlay at the point).
  bool inSlices = false;
  for (const WorldOverlay& ov : w.viewer().overlays().world)
    inSlices |= ov.id == QString("finding.%1").arg(fs[0]->id()) && ov.points.size() == 1 &&
                ov.points[0] == d.pointMm;
  EXPECT_TRUE(inSlices);

  // Fly elsewhere (farther along, turned), then select the finding: the camera comes back.
  for (int i = 0; i < 4; ++i) QTest::keyClick(view, Qt::Key_PageUp);
  QTest::keyClick(view, Qt::Key_A);
  QTest::qWait(50);
  ASSERT_GT(distance(nav.camera().positionMm, atMark.positionMm), 10);
  auto* table = w.findChild<QTableWidget*>("FindingsTable");
  ASSERT_NE(table, nullptr);
  QTest::qWait(50);  // the table follows the study after the event loop
  ASSERT_EQ(table->rowCount(), 1);
  EXPECT_EQ(table->item(0, 1)->text(), "polyp");
  EXPECT_EQ(table->item(0, 2)->text(), QString::number(d.arcLengthMm, 'f', 1));
  table->clearSelection();
  table->selectRow(0);
  QTest::qWait(50);
  const CameraPose back = nav.camera();
  std::printf("camera back at the finding: %.3g mm from the stored position\n",
              distance(back.positionMm, atMark.positionMm));
  EXPECT_LT(distance(back.positionMm, atMark.positionMm), 1e-6);
  EXPECT_LT(distance(back.forward, atMark.forward), 1e-6);
  EXPECT_LT(distance(back.up, atMark.up), 1e-6);
  EXPECT_LT(distance(w.viewer().crosshair(), d.pointMm), 1e-6) << "the crosshair on the finding";

  // Undo of the mark removes it (and its marker).
  w.study().undoStack().undo();
  EXPECT_TRUE(findings(w).empty());
  QTest::qWait(50);
  EXPECT_EQ(table->rowCount(), 0);
  for (const WorldOverlay& ov : w.viewer().overlays().world)
    EXPECT_FALSE(ov.id.startsWith("finding.")) << ov.id.toStdString();

  // The axial view's right-click menu marks at the clicked point.
  SliceView* axial = w.sliceView(0);
  const QPoint at = axial->frame().worldToScreen({4, -3, w.viewer().crosshair()[2]}).toPoint();
  const Vec3 world = axial->frame().screenToWorld(at);
  bool found = false;
  chooseFromNextPopup("Mark finding here", &found);
  QTest::mouseClick(axial, Qt::RightButton, Qt::NoModifier, at);
  QTest::qWait(50);
  EXPECT_TRUE(found) << "the slice view's menu has the entry";
  fs = findings(w);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_LT(distance(fs[0]->data().pointMm, world), 1e-9);
  // Marked from a slice: a camera on the path at the nearest point, looking at it.
  EXPECT_TRUE(fs[0]->data().hasCamera);
  EXPECT_NEAR(fs[0]->data().camera.positionMm[2], world[2], 1e-6);
}

TEST_F(FindingsGui, LumenProfileMenuMarksAtThePathPoint) {
  const test::StenosisTube tube;
  const std::string ctPath = (dir / "tube_profile.nrrd").string();
  writeVolume(modules->writers, *tube.ct, ctPath, nullProgress().range());
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  QApplication::setActiveWindow(&w);
  ASSERT_TRUE(w.layouts().applyPreset("Vessel analysis"));
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ctPath)).first);
  PathData pd = test::StenosisTube::path();
  pd.lumenId = w.study().addItem(std::make_shared<LumenItem>(tube.lumen, LumenParameters{}));
  const ItemId pathId = w.study().addItem(std::make_shared<PathItem>(pd));
  test::waitIdle(w);
  auto* profile = w.findChild<QWidget*>("ProfilePane");
  auto* chart = w.findChild<QAbstractScrollArea*>("ProfileChart");
  ASSERT_TRUE(profile && chart);
  for (int i = 0; i < 500 && profile->property("arcLengths").toList().size() != 81; ++i)
    QTest::qWait(20);
  QPoint at;
  QMetaObject::invokeMethod(profile, "plotPointAt", Q_RETURN_ARG(QPoint, at), Q_ARG(double, 30.0));
  bool found = false;
  chooseFromNextPopup("Mark finding here", &found);
  // The chart view is a QGraphicsView: its events arrive at its viewport.
  QContextMenuEvent menu(QContextMenuEvent::Mouse, at, chart->viewport()->mapToGlobal(at));
  QApplication::sendEvent(chart->viewport(), &menu);
  QTest::qWait(50);
  EXPECT_TRUE(found) << "the profile's menu has the entry";
  const auto fs = findings(w);
  ASSERT_EQ(fs.size(), 1u);
  const FindingData& d = fs[0]->data();
  std::printf("finding from the profile at s = %.2f mm (asked 30), %.2g mm off the path\n",
              d.arcLengthMm, std::hypot(d.pointMm[0], d.pointMm[1]));
  EXPECT_EQ(d.pathId, pathId);
  EXPECT_NEAR(d.arcLengthMm, 30.0, 0.5);  // a pixel of the plot
  EXPECT_NEAR(std::hypot(d.pointMm[0], d.pointMm[1]), 0, 1e-9) << "on the path";
  EXPECT_NEAR(d.pointMm[2], d.arcLengthMm - 40, 1e-9);

  // Edited through the pane's dialog: one undo step, undone as one.
  auto* table = w.findChild<QTableWidget*>("FindingsTable");
  ASSERT_NE(table, nullptr);
  QTest::qWait(50);
  table->selectRow(0);
  const std::size_t steps = w.study().undoStack().count();
  bool edited = false;
  QTimer::singleShot(300, [&edited] {
    QWidget* dialog = QApplication::activeModalWidget();
    if (!dialog) return;
    auto* category = dialog->findChild<QComboBox*>("FindingCategory");
    auto* note = dialog->findChild<QPlainTextEdit*>("FindingNote");
    if (dialog->objectName() == "FindingDialog" && category && note) {
      category->setCurrentText("stenosis");
      note->setPlainText("narrowing");
      edited = true;
      QMetaObject::invokeMethod(dialog, "accept");
    } else {
      QMetaObject::invokeMethod(dialog, "reject");
    }
  });
  w.findChild<QPushButton*>("EditFindingButton")->click();
  ASSERT_TRUE(edited) << "the finding dialog opened";
  EXPECT_EQ(fs[0]->data().category, "stenosis");
  EXPECT_EQ(fs[0]->data().note, "narrowing");
  EXPECT_EQ(w.study().undoStack().count(), steps + 1);
  w.study().undoStack().undo();
  EXPECT_EQ(fs[0]->data().category, "polyp");
  EXPECT_TRUE(fs[0]->data().note.empty());
}
