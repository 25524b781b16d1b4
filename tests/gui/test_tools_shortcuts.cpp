// Tools, picking and shortcuts as a radiologist meets them (issue 13): the tool bar shows and
// switches the active tool and Esc goes back to navigate from any widget; the click that focuses
// a view places no seed; the shortcuts work without a click into a view, even from a floating
// pane; Help > Keyboard Shortcuts lists what is registered; the segmentation presets set the
// range and the automatic range says what it used; the Centerline pane proposes the tube's two
// ends and sets an end from a click on the surface in its 3D view.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <cmath>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "ShortcutsDialog.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

using namespace viren;

namespace {

/// For a look at a pane or the window as the user sees it: build/tests/output/NAME.
void saveGrab(QWidget* w, const char* name) {
  const QString dir = QString(VIREN_BINARY_DIR) + "/tests/output";
  QDir().mkpath(dir);
  w->grab().save(dir + "/" + name);
}

class ToolsAndShortcuts : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() {
    setUpSuite("gui_tools_shortcuts");
    // The curved tube phantom (60 x 60 x 40 voxels of 1 x 1 x 2 mm) and its lumen as a mask.
    PhantomOptions o;
    o.kind = "tube";
    o.dimensions = {60, 60, 40};
    o.spacing = {1.0, 1.0, 2.0};
    o.noiseHu = 15;
    tubePath = (dir / "tube.nrrd").string();
    writeVolume(modules->writers, makePhantom(o), tubePath, nullProgress().range());
    o.noiseHu = 0;
    const Volume clean = makePhantom(o);
    Volume lumen(clean.geometry(), ScalarType::UInt8);
    for (std::int64_t i = 0; i < clean.geometry().voxelCount(); ++i)
      lumen.dataAs<std::uint8_t>()[i] = clean.dataAs<std::int16_t>()[i] < -500;
    lumenPath = (dir / "lumen.nrrd").string();
    writeVolume(modules->writers, lumen, lumenPath, nullProgress().range());
    halfZ = (o.dimensions[2] - 1) * o.spacing[2] / 2;
  }
  /// The window shown, active (shortcuts need an active window) and with `file` open.
  static bool open(MainWindow& w, const std::string& file) {
    w.resize(1400, 900);
    w.show();
    // Without a window manager nobody activates the window: as a click into it would.
    QApplication::setActiveWindow(&w);
    const bool active = QApplication::activeWindow() == &w;
    EXPECT_TRUE(active);
    return test::openAndWait(w, QString::fromStdString(file)).first && active;
  }
  /// Centre of the phantom tube at height z (as modules/io/logic/Phantoms.cpp draws it).
  static Vec3 tubeCentre(double z) {
    const double t = z / halfZ;
    return {18 * std::sin(t * M_PI), 10 * std::sin(t * M_PI * 0.5), z};
  }
  static inline std::string tubePath, lumenPath;
  static inline double halfZ = 0;
};

double dist(const Vec3& a, const Vec3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/// "x, y, z" as the Centerline pane writes points.
Vec3 parsePoint(const QString& text) {
  const QStringList p = text.split(QRegularExpression("[,;\\s]+"), Qt::SkipEmptyParts);
  EXPECT_EQ(p.size(), 3) << text.toStdString();
  if (p.size() != 3) return {1e9, 1e9, 1e9};
  return {p[0].toDouble(), p[1].toDouble(), p[2].toDouble()};
}

QWidget* dockedPane(MainWindow& w, const char* paneName) {
  QWidget* pane = w.findChild<QWidget*>(paneName);
  EXPECT_NE(pane, nullptr) << paneName;
  for (QWidget* p = pane; p; p = p->parentWidget())
    if (auto* d = qobject_cast<QDockWidget*>(p)) {
      d->show();
      d->raise();
    }
  return pane;
}

std::size_t seedCount(Study& s) {
  std::size_t n = 0;
  for (const auto& item : s.itemsOf<SeedsItem>()) n += item->points().size();
  return n;
}

}  // namespace

TEST_F(ToolsAndShortcuts, ToolBarSwitchesToolsAndEscReturnsToNavigate) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(open(w, tubePath));
  auto* bar = w.findChild<QToolBar*>("ToolsToolBar");
  ASSERT_NE(bar, nullptr);
  EXPECT_TRUE(bar->isVisible());
  auto* indicator = w.findChild<QLabel*>("ActiveToolIndicator");
  ASSERT_NE(indicator, nullptr);
  EXPECT_TRUE(indicator->isVisible());
  EXPECT_TRUE(indicator->text().contains("Navigate")) << indicator->text().toStdString();
  // Built from the registry: navigate and the segmentation module's tools all have a button.
  QStringList ids;
  for (QAction* a : bar->actions()) ids << a->objectName();
  for (const char* id : {"tool:navigate", "tool:segmentation.seed", "tool:segmentation.brush",
                         "tool:segmentation.eraser"})
    EXPECT_TRUE(ids.contains(id)) << id << " in " << ids.join(' ').toStdString();
  QAction* navigate = w.findChild<QAction*>("tool:navigate");
  QAction* seeds = w.findChild<QAction*>("tool:segmentation.seed");
  ASSERT_TRUE(navigate && seeds);
  EXPECT_TRUE(navigate->isChecked());

  // A click on the tool bar's button, as the user does it.
  auto* button = qobject_cast<QToolButton*>(bar->widgetForAction(seeds));
  ASSERT_NE(button, nullptr);
  QTest::mouseClick(button, Qt::LeftButton);
  ASSERT_NE(w.viewer().activeTool(), nullptr);
  EXPECT_EQ(w.viewer().activeTool()->id(), "segmentation.seed");
  EXPECT_TRUE(seeds->isChecked());
  EXPECT_FALSE(navigate->isChecked());
  EXPECT_TRUE(indicator->text().contains("Seeds")) << indicator->text().toStdString();
  // The whole text fits: the status bar does not cut the tool's name off.
  EXPECT_GE(indicator->width(), indicator->fontMetrics().horizontalAdvance(indicator->text()));
  saveGrab(&w, "workstation_seeds_tool.png");

  // Esc from a spin box of the Segmentation pane (not a view): back to navigate.
  QWidget* pane = dockedPane(w, "SegmentationPane");
  auto* lower = pane->findChild<QDoubleSpinBox*>("SegmentLower");
  ASSERT_NE(lower, nullptr);
  lower->setFocus();
  QTest::keyClick(lower, Qt::Key_Escape);
  EXPECT_EQ(w.viewer().activeTool(), nullptr);
  EXPECT_TRUE(navigate->isChecked());
  EXPECT_TRUE(indicator->text().contains("Navigate")) << indicator->text().toStdString();

  // In a dialog that is not modal Esc is the dialog's: the tool stays.
  seeds->trigger();
  QDialog box(&w);
  auto* edit = new QLineEdit(&box);
  box.show();
  QApplication::setActiveWindow(&box);
  edit->setFocus();
  QTest::keyClick(edit, Qt::Key_Escape);
  EXPECT_NE(w.viewer().activeTool(), nullptr);
  EXPECT_FALSE(box.isVisible());  // QDialog closes on Esc
}

TEST_F(ToolsAndShortcuts, FocusClickPlacesNoSeed) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(open(w, tubePath));
  w.findChild<QAction*>("tool:segmentation.seed")->trigger();
  SliceView* coronal = w.sliceView(1);
  w.sliceView(0)->setFocus();  // the keyboard in another view (the window may start with any)
  QTest::qWait(50);
  ASSERT_NE(QApplication::focusWidget(), coronal);
  const Vec3 before = w.viewer().crosshair();
  const QPoint p = coronal->frame().worldToScreen({0, before[1], 0}).toPoint();
  QTest::mouseClick(coronal, Qt::LeftButton, Qt::NoModifier, p);
  EXPECT_EQ(QApplication::focusWidget(), coronal);  // the click focused the view ...
  EXPECT_EQ(seedCount(w.study()), 0u);              // ... and placed nothing
  EXPECT_EQ(w.viewer().crosshair(), before);
  QTest::mouseClick(coronal, Qt::LeftButton, Qt::NoModifier, p);
  EXPECT_EQ(seedCount(w.study()), 1u);  // the next click edits
}

TEST_F(ToolsAndShortcuts, ShortcutsWorkWithoutAClickIntoAView) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(open(w, tubePath));
  // The focus in a push button of a pane: no slice view was clicked.
  QWidget* pane = dockedPane(w, "SegmentationPane");
  auto* grow = pane->findChild<QPushButton*>("GrowButton");
  ASSERT_NE(grow, nullptr);
  grow->setFocus();
  const Vec3 before = w.viewer().crosshair();
  QTest::keyClick(grow, Qt::Key_Up);  // next slice, in the current (here: some) slice view
  EXPECT_NE(w.viewer().crosshair(), before);
  QTest::keyClick(grow, Qt::Key_Down);
  EXPECT_EQ(w.viewer().crosshair(), before);

  // From a floating pane (a window of its own): F2 = lung window, as from the main window.
  QDockWidget* dock = nullptr;
  for (QWidget* p = pane; p && !dock; p = p->parentWidget()) dock = qobject_cast<QDockWidget*>(p);
  ASSERT_NE(dock, nullptr);
  dock->setFloating(true);
  dock->show();
  QApplication::setActiveWindow(dock);
  ASSERT_EQ(QApplication::activeWindow(), dock);
  grow->setFocus();
  QTest::keyClick(grow, Qt::Key_F2);
  EXPECT_EQ(w.viewer().windowLevel().window, 1500);
  EXPECT_EQ(w.viewer().windowLevel().level, -600);
  // Every menu shortcut is application-wide (other windows of the application than the main
  // window and its docks, e.g. a tool window, get them too).
  int withKeys = 0;
  for (QAction* a : w.menuBar()->findChildren<QAction*>())
    if (!a->shortcut().isEmpty()) {
      ++withKeys;
      EXPECT_EQ(a->shortcutContext(), Qt::ApplicationShortcut) << a->text().toStdString();
    }
  EXPECT_GT(withKeys, 0);
  // A spin box keeps Up for itself: its value steps, the slice does not.
  auto* lower = pane->findChild<QDoubleSpinBox*>("SegmentLower");
  lower->setFocus();
  const double value = lower->value();
  QTest::keyClick(lower, Qt::Key_Up);
  EXPECT_GT(lower->value(), value);
  EXPECT_EQ(w.viewer().crosshair(), before);
}

TEST_F(ToolsAndShortcuts, ShortcutDialogListsTheRegisteredShortcuts) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(open(w, tubePath));
  const QList<ShortcutEntry> all = registeredShortcuts(w.menuBar());
  auto has = [&](const QString& keys, const QString& action) {
    for (const ShortcutEntry& e : all)
      if (e.keys.split(", ").contains(keys) && e.action.contains(action)) return true;
    return false;
  };
  EXPECT_TRUE(has("F2", "Lung"));
  EXPECT_TRUE(has("Esc", "Back to navigate"));
  EXPECT_TRUE(has("Up", "Next slice"));
  EXPECT_TRUE(has("Ctrl+1", "Slices"));
  ShortcutsDialog d(w.menuBar());
  ASSERT_EQ(d.table()->rowCount(), all.size());
  bool listed = false;
  for (int r = 0; r < d.table()->rowCount(); ++r)
    listed |=
        d.table()->item(r, 0)->text() == "F2" && d.table()->item(r, 1)->text().contains("Lung");
  EXPECT_TRUE(listed);
  saveGrab(&d, "shortcuts_dialog.png");

  // Help > Keyboard Shortcuts as the user opens it: the menus' shortcuts and the endoscopic
  // view's flight keys (from the table its key handling uses).
  QAction* help = nullptr;
  for (QAction* m : w.menuBar()->actions())
    if (m->menu())
      for (QAction* a : m->menu()->actions())
        if (a->text().contains("Keyboard Shortcuts")) help = a;
  ASSERT_TRUE(help);
  int rows = 0;
  bool flight = false, space = false;
  QTimer::singleShot(200, [&] {
    auto* dialog = qobject_cast<ShortcutsDialog*>(QApplication::activeModalWidget());
    if (!dialog) return;
    rows = dialog->table()->rowCount();
    for (int r = 0; r < rows; ++r) {
      const QString keys = dialog->table()->item(r, 0)->text();
      const QString where = dialog->table()->item(r, 2)->text();
      flight |= keys.split(", ").contains("W") && where.contains("Endoscopic view");
      space |= keys == "Space" && dialog->table()->item(r, 1)->text().contains("autopilot");
    }
    dialog->accept();
  });
  help->trigger();
  EXPECT_GT(rows, all.size()) << "the view keys follow the menus' shortcuts";
  EXPECT_TRUE(flight);
  EXPECT_TRUE(space);
}

TEST_F(ToolsAndShortcuts, SegmentationPresetSetsTheRangeAndAutoShowsItsRange) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(open(w, tubePath));
  QWidget* pane = dockedPane(w, "SegmentationPane");
  auto* preset = pane->findChild<QComboBox*>("SegmentPreset");
  auto* lower = pane->findChild<QDoubleSpinBox*>("SegmentLower");
  auto* upper = pane->findChild<QDoubleSpinBox*>("SegmentUpper");
  ASSERT_TRUE(preset && lower && upper);
  // The CLI's default range is the lung airway preset.
  EXPECT_EQ(preset->currentData().toString(), "lung-airway");
  const int cta = preset->findData(QString("cta"));
  ASSERT_GE(cta, 0);
  emit preset->activated(cta);  // what choosing it in the list does
  EXPECT_EQ(lower->value(), 150);
  EXPECT_EQ(upper->value(), 600);
  EXPECT_EQ(preset->currentData().toString(), "cta");
  emit preset->activated(preset->findData(QString("air")));
  EXPECT_EQ(lower->value(), -1100);
  EXPECT_EQ(upper->value(), -700);
  lower->setValue(-1050);  // an edit of the range: Custom
  EXPECT_EQ(preset->currentText(), "Custom");
  lower->setValue(-1100);  // back on a preset's range: the preset again
  EXPECT_EQ(preset->currentData().toString(), "air");

  // The automatic range from a seed in the tube's air shows what it used.
  auto* autoRange = pane->findChild<QCheckBox*>("SegmentAutoRange");
  auto* used = pane->findChild<QLabel*>("AutoRangeUsed");
  ASSERT_TRUE(autoRange && used);
  EXPECT_FALSE(used->isVisible());
  SliceView* axial = w.sliceView(0);
  w.findChild<QAction*>("tool:segmentation.seed")->trigger();
  const double z = w.viewer().crosshair()[2];
  const QPoint p = axial->frame().worldToScreen(tubeCentre(z)).toPoint();
  axial->setFocus();
  QTest::mouseClick(axial, Qt::LeftButton, Qt::NoModifier, p);  // places the seed
  ASSERT_EQ(seedCount(w.study()), 1u);
  autoRange->setChecked(true);
  QTest::mouseClick(pane->findChild<QPushButton*>("GrowButton"), Qt::LeftButton);
  test::waitIdle(w);
  EXPECT_TRUE(used->isVisible());
  // "Automatic range used: LO..HI HU (mean M, SD S)": air, around -1000 HU.
  const QRegularExpressionMatch m =
      QRegularExpression("(-?\\d+)\\.\\.(-?\\d+) HU").match(used->text());
  ASSERT_TRUE(m.hasMatch()) << used->text().toStdString();
  EXPECT_LT(m.captured(1).toDouble(), -900);
  EXPECT_GT(m.captured(2).toDouble(), m.captured(1).toDouble());
  EXPECT_LT(m.captured(2).toDouble(), -600);
  saveGrab(pane, "segmentation_pane_presets.png");
}

TEST_F(ToolsAndShortcuts, ProposeEndsFindsTheTubesEndsAndA3DClickSetsAnEnd) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(open(w, tubePath));
  bool loaded = false;
  w.loadItem("labelmap", QString::fromStdString(lumenPath),
             [&](bool ok, const QString&) { loaded = ok; });
  test::waitIdle(w);
  ASSERT_TRUE(loaded);
  QWidget* pane = dockedPane(w, "CenterlinePane");
  auto* propose = pane->findChild<QPushButton*>("ProposeEndsButton");
  auto* accept = pane->findChild<QPushButton*>("AcceptProposedEndsButton");
  auto* label = pane->findChild<QLabel*>("ProposedEndsLabel");
  ASSERT_TRUE(propose && accept && label);
  EXPECT_FALSE(accept->isVisible());
  QTest::mouseClick(propose, Qt::LeftButton);
  EXPECT_TRUE(w.isBusy());  // the skeleton is computed in a job (progress and Cancel)
  test::waitIdle(w);
  ASSERT_TRUE(accept->isVisible()) << label->text().toStdString();
  saveGrab(pane, "centerline_pane_proposed_ends.png");
  QTest::mouseClick(accept, Qt::LeftButton);
  const Vec3 s = parsePoint(pane->findChild<QLineEdit*>("PathStartEdit")->text());
  const Vec3 t = parsePoint(pane->findChild<QLineEdit*>("PathTargetEdit")->text());
  // The tube runs through the whole grid: its ends are at the bottom and top faces.
  const Vec3 bottom = tubeCentre(-halfZ), top = tubeCentre(halfZ);
  const double a = std::min(dist(s, bottom) + dist(t, top), dist(s, top) + dist(t, bottom));
  std::printf("proposed ends: %.1f mm from the tube's ends in total\n", a);
  EXPECT_LT(a, 8.0);
  EXPECT_FALSE(accept->isVisible());

  // Compute, then set the start with a click on the surface in the 3D view.
  QTest::mouseClick(pane->findChild<QPushButton*>("ComputePathButton"), Qt::LeftButton);
  test::waitIdle(w);
  auto* view = pane->findChild<QWidget*>("PathView3D");
  ASSERT_NE(view, nullptr);
  QTest::qWait(200);
  auto* pick = pane->findChild<QPushButton*>("PickStart3DButton");
  ASSERT_NE(pick, nullptr);
  pick->setChecked(true);
  // The camera fits the scene, whose box is centred on the tube's point at z = 0 (the curve is
  // symmetric): the ray through the view's centre meets the tube's front wall there.
  const Vec3 before = parsePoint(pane->findChild<QLineEdit*>("PathStartEdit")->text());
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, view->rect().center());
  const Vec3 picked = parsePoint(pane->findChild<QLineEdit*>("PathStartEdit")->text());
  std::printf("3D pick: start %.1f mm from the tube's axis point at z = 0\n",
              dist(picked, tubeCentre(0)));
  EXPECT_NE(picked, before);
  EXPECT_LT(dist(picked, tubeCentre(0)), 8.0);  // on the wall, snapped into the lumen (r 6 mm)
  EXPECT_FALSE(pick->isChecked());              // a pick disarms the button
  // Inside the lumen: the voxel at the picked start is object.
  const auto maps = w.study().itemsOf<LabelMapItem>();
  ASSERT_FALSE(maps.empty());
  const ImageGeometry& g = maps[0]->volume()->geometry();
  const Index3 v = g.worldToNearestIndex(picked);
  EXPECT_NE(maps[0]->voxels()[v[0] + g.dimensions[0] * (v[1] + g.dimensions[1] * v[2])], 0);
}
