// The segmentation editor through the workstation as a user drives it: place a seed with the
// Seeds tool, grow, undo, redo; the overlay is compared with a baseline.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QMenuBar>
#include <QPushButton>
#include <QTest>

#include "GuiTestSupport.h"
#include "ImageCompare.h"
#include "MainWindow.h"
#include "TestData.h"
#include "viren/core/LabelMap.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PluginManager.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {
using test::findAction;

std::int64_t labelCount(Study& s) {
  auto maps = s.itemsOf<LabelMapItem>();
  if (maps.empty()) return 0;
  std::int64_t n = 0;
  const std::uint8_t* p = maps[0]->voxels();
  for (std::int64_t i = 0; i < maps[0]->volume()->geometry().voxelCount(); ++i) n += p[i] != 0;
  return n;
}
}  // namespace

TEST(SegmentationGui, SeedGrowUndoRedo) {
  PluginManager plugins;
  ModuleContext modules;
  test::loadPlugins(plugins, modules);
  const PluginSpec* seg = plugins.plugin("segmentation");
  ASSERT_NE(seg, nullptr);
  ASSERT_EQ(seg->state, PluginState::Running) << seg->errorString.toStdString();

  const auto dir = test::scratchDir("gui_segmentation");
  PhantomOptions o;
  o.kind = "tube";
  o.dimensions = {60, 60, 40};
  o.spacing = {1.0, 1.0, 2.0};
  o.noiseHu = 15;
  const std::string path = (dir / "tube.nrrd").string();
  writeVolume(modules.writers, makePhantom(o), path, nullProgress().range());
  {
    MainWindow w(modules, plugins, {false, false});
    w.resize(1400, 800);
    w.show();
    ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(path)).first);

    QAction* seedTool = findAction(&w, "Seeds");
    ASSERT_NE(seedTool, nullptr);
    seedTool->trigger();
    SliceView* axial = w.sliceView(0);
    QTest::qWait(50);
    const QPointF p = axial->frame().worldToScreen({0, 0, w.viewer().crosshair()[2]});
    // The first click into a view without the keyboard focus only focuses it: no stray seed.
    // (The window active, as a user's click makes it; without a window manager nobody does.)
    QApplication::setActiveWindow(&w);
    w.sliceView(1)->setFocus();
    QTest::mouseClick(axial, Qt::LeftButton, Qt::NoModifier, p.toPoint());
    EXPECT_EQ(w.window()->focusWidget(), axial);
    for (const auto& s : w.study().itemsOf<SeedsItem>()) EXPECT_TRUE(s->points().empty());
    QTest::mouseClick(axial, Qt::LeftButton, Qt::NoModifier, p.toPoint());
    auto seeds = w.study().itemsOf<SeedsItem>();
    ASSERT_EQ(seeds.size(), 1u);
    ASSERT_EQ(seeds[0]->points().size(), 1u);

    auto* grow = w.findChild<QPushButton*>("GrowButton");
    ASSERT_NE(grow, nullptr);
    QTest::mouseClick(grow, Qt::LeftButton);
    for (int i = 0; i < 500 && w.isBusy(); ++i) QTest::qWait(20);
    ASSERT_FALSE(w.isBusy());
    const std::int64_t grown = labelCount(w.study());
    // The tube is 6 mm in radius over 78 mm: about pi*36*78 = 8800 mm3 = 4400 voxels of 2 mm3.
    EXPECT_GT(grown, 3000);
    EXPECT_LT(grown, 6000);

    // A view of fixed size on the same viewer state, so the picture does not depend on how the
    // window manager laid out the docks.
    SliceView fixedView(w.viewer(), SliceOrientation::Axial);
    fixedView.resize(300, 300);
    const std::string why =
        test::checkBaseline(fixedView.grab().toImage(), "segmentation_grow_axial", 24, 0.01);
    EXPECT_TRUE(why.empty()) << why;

    w.study().undoStack().undo();
    EXPECT_EQ(labelCount(w.study()), 0);
    w.study().undoStack().redo();
    EXPECT_EQ(labelCount(w.study()), grown);

    // Paint brush: a drag across the axial view adds label voxels in one undoable edit.
    QAction* brush = findAction(&w, "Paint brush");
    ASSERT_NE(brush, nullptr);
    brush->trigger();
    const SliceFrame f = axial->frame();
    const QPoint a = f.worldToScreen({-20, 20, w.viewer().crosshair()[2]}).toPoint();
    const QPoint b = f.worldToScreen({20, 20, w.viewer().crosshair()[2]}).toPoint();
    // Grow took the keyboard focus: the stroke's press would only focus the view (see above).
    axial->setFocus();
    QTest::mousePress(axial, Qt::LeftButton, Qt::NoModifier, a);
    for (int i = 1; i <= 10; ++i) {
      QMouseEvent move(QEvent::MouseMove, QPointF(a + (b - a) * i / 10), Qt::LeftButton,
                       Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(axial, &move);
    }
    QTest::mouseRelease(axial, Qt::LeftButton, Qt::NoModifier, b);
    const std::int64_t painted = labelCount(w.study());
    // A 40 mm stroke with a 3 mm brush on 1 mm pixels: at least 40 x 5 voxels.
    EXPECT_GT(painted - grown, 200);
    EXPECT_EQ(QString::fromStdString(w.study().undoStack().undoText()), "Paint");
    w.study().undoStack().undo();
    EXPECT_EQ(labelCount(w.study()), grown);

    // Polygon contour: four clicks and a click on the first vertex fill a 20 x 10 mm rectangle.
    QAction* polygon = findAction(&w, "Polygon contour (fill)");
    ASSERT_NE(polygon, nullptr);
    polygon->trigger();
    const double z = w.viewer().crosshair()[2];
    for (Vec3 c : {Vec3{-10, -25, z}, Vec3{10, -25, z}, Vec3{10, -15, z}, Vec3{-10, -15, z},
                   Vec3{-10, -25, z}})
      QTest::mouseClick(axial, Qt::LeftButton, Qt::NoModifier, f.worldToScreen(c).toPoint());
    const std::int64_t filled = labelCount(w.study()) - grown;
    EXPECT_GT(filled, 150);  // about 200 voxels of 1 x 1 mm
    EXPECT_LT(filled, 260);
    EXPECT_EQ(QString::fromStdString(w.study().undoStack().undoText()), "Fill contour");
  }
  plugins.shutdown(modules);
}
