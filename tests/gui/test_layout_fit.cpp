// Every layout preset fits the screen it runs on: run by ctest on 1366 x 768 and 1920 x 1080
// virtual screens, with a window manager (openbox: title bar and borders count) and without.
// Before, switching to Axial focus or Endoscopy grew the window past a 1200-pixel-high screen
// with the status bar off-screen, and the study pane took a quarter of the width.
#include <gtest/gtest.h>

#include <QDockWidget>
#include <QGuiApplication>
#include <QScreen>
#include <QStatusBar>
#include <QTest>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "viren/ui/LayoutManager.h"

using namespace viren;

namespace {

class LayoutFit : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("viren_layout_fit"); }
};

/// What must hold for the preset just applied: the window (with its frame) inside the screen's
/// available area, the status bar on screen, every shown pane large enough to use.
void expectFits(MainWindow& w, const QString& preset) {
  SCOPED_TRACE(preset.toStdString());
  const QRect avail = w.screen()->availableGeometry();
  const QRect frame = w.frameGeometry();
  EXPECT_TRUE(avail.contains(frame))
      << "window " << frame.width() << "x" << frame.height() << "+" << frame.x() << "+" << frame.y()
      << " on " << avail.width() << "x" << avail.height();
  const QRect bar(w.statusBar()->mapToGlobal(QPoint(0, 0)), w.statusBar()->size());
  EXPECT_TRUE(w.statusBar()->isVisible());
  EXPECT_LE(bar.bottom(), avail.bottom()) << "status bar below the screen";
  for (const QString& id : w.layouts().paneIds()) {
    QDockWidget* d = w.layouts().dock(id);
    if (!d->isVisible() || d->isFloating()) continue;
    // A tabbed pane behind another is visible but has no room of its own: judge the front one.
    if (d->visibleRegion().isEmpty()) continue;
    EXPECT_GE(d->width(), 120) << id.toStdString();
    EXPECT_GE(d->height(), 100) << id.toStdString();
  }
}

}  // namespace

TEST_F(LayoutFit, EveryPresetFitsTheScreen) {
  MainWindow w(*modules, *plugins, {false, false});
  const QRect avail = w.screen()->availableGeometry();
  std::cout << "screen " << avail.width() << "x" << avail.height() << "\n";
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  QTest::qWait(300);
  const QStringList presets = w.layouts().presetNames();
  EXPECT_TRUE(presets.contains("Endoscopy")) << "the rendering plugin's preset is missing";
  // Twice round, so each preset is also applied after every other one (the docks' sizes carry).
  for (int round = 0; round < 2; ++round)
    for (const QString& name : presets) {
      ASSERT_TRUE(w.layouts().applyPreset(name));
      QTest::qWait(300);
      expectFits(w, name);
      if (name == "Slices") {
        QDockWidget* study = w.layouts().dock("viren.study");
        EXPECT_LE(study->width(), w.width() / 5) << "the study pane takes too much width";
      }
    }
}
