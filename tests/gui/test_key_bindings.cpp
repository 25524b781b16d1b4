// Key bindings in the workstation (issue 17): every menu action (the window's and the modules',
// with and without a default shortcut), the slice navigation keys and the endoscopic view's
// flight keys are KeyBindings commands; the defaults do not conflict; a menu action and a
// flight key rebound take effect at once (key events), and Help > Keyboard Shortcuts shows the
// new keys.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QOpenGLWidget>
#include <QTableWidget>
#include <QTest>
#include <QVector3D>
#include <cstdio>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "ShortcutsDialog.h"
#include "StenosisTube.h"
#include "TubeFlight.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"
#include "viren/ui/KeyBindings.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {

class KeyBindingsGui : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("gui_key_bindings"); }
};

/// The Keys column of the Help table's row whose Action column is `action` ("" when none).
QString helpKeysOf(MainWindow& w, const QString& action) {
  ShortcutsDialog d(w.menuBar(), w.uiContext().keyHelp->all(), &w);
  auto* table = d.findChild<QTableWidget*>("ShortcutsTable");
  if (!table) return "no table";
  for (int r = 0; r < table->rowCount(); ++r)
    if (table->item(r, 1)->text() == action) return table->item(r, 0)->text();
  return {};
}

}  // namespace

TEST_F(KeyBindingsGui, DefaultsAreRegisteredWithoutConflicts) {
  MainWindow w(*modules, *plugins, {false, false});
  KeyBindings* kb = w.uiContext().keyBindings;
  ASSERT_NE(kb, nullptr);
  const auto conflicts = kb->conflicts();
  for (const auto& c : conflicts)
    std::printf("conflict: %s between %s and %s\n",
                c.key.toString(QKeySequence::PortableText).toStdString().c_str(),
                c.first.toStdString().c_str(), c.second.toStdString().c_str());
  EXPECT_TRUE(conflicts.empty());
  std::printf("%zu commands registered\n", kb->commands().size());
  // An application-wide Shift+W would take the forward key's 5 mm step (Shift+W is not bound
  // in the endoscopic view): a conflict, though no command names Shift+W twice.
  ASSERT_NE(kb->command("edit:undo"), nullptr);
  const QKeySequence shiftW(static_cast<int>(Qt::SHIFT) | static_cast<int>(Qt::Key_W));
  const auto shifted = kb->conflicts({{"edit:undo", {shiftW}}});
  ASSERT_EQ(shifted.size(), 1u);
  EXPECT_EQ(shifted[0].key, shiftW);
  EXPECT_TRUE((shifted[0].first == "endoscopic.forward") !=
              (shifted[0].second == "endoscopic.forward"))
      << shifted[0].first.toStdString() << " / " << shifted[0].second.toStdString();
  // The window's actions by their object names, a module's action without a default key by
  // its menu path, the slice navigation keys and the flight keys with their contexts.
  ASSERT_NE(kb->command("edit:undo"), nullptr);
  EXPECT_EQ(kb->keys("edit:undo"), QList<QKeySequence>{QKeySequence(QKeySequence::Undo)});
  ASSERT_NE(kb->command("menu:Navigate/Reverse direction"), nullptr);
  EXPECT_TRUE(kb->keys("menu:Navigate/Reverse direction").isEmpty());
  EXPECT_EQ(kb->command("menu:Navigate/Reverse direction")->context, KeyBindings::kApplication);
  ASSERT_NE(kb->command("menu:View/Endoscopic view full screen"), nullptr);
  EXPECT_EQ(kb->keys("menu:View/Endoscopic view full screen"),
            QList<QKeySequence>{QKeySequence(Qt::Key_F11)});
  ASSERT_NE(kb->command("nav:next"), nullptr);
  EXPECT_EQ(kb->command("nav:next")->context, KeyBindings::kSliceViews);
  ASSERT_NE(kb->command("tool:navigate"), nullptr);
  ASSERT_NE(kb->command("BackToNavigate"), nullptr);
  ASSERT_NE(kb->command("endoscopic.forward"), nullptr);
  EXPECT_EQ(kb->command("endoscopic.forward")->context, KeyBindings::kEndoscopicView);
  EXPECT_EQ(kb->keys("endoscopic.forward"),
            (QList<QKeySequence>{QKeySequence(Qt::Key_W), QKeySequence(Qt::Key_Up)}));
  ASSERT_NE(kb->command("endoscopic.stereo"), nullptr);
  // Open Recent's entries come and go: not commands.
  for (const KeyCommand& c : kb->commands())
    EXPECT_FALSE(c.id.startsWith("menu:File/Open Recent")) << c.id.toStdString();
}

TEST_F(KeyBindingsGui, ReboundMenuActionAndFlightKeyTakeEffectAndHelpShowsThem) {
  const test::StenosisTube tube;
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_NE(test::openTubeFlight(w, *modules, dir, tube), 0u);
  auto* view = w.findChild<QOpenGLWidget*>("EndoscopicView");
  ASSERT_NE(view, nullptr);
  QObject* s = view->property("navigation").value<QObject*>();
  ASSERT_NE(s, nullptr);
  test::waitIdle(w);
  KeyBindings& kb = *w.uiContext().keyBindings;

  // A module's menu action without a default key, given Ctrl+Shift+J: it works from a slice
  // view (application-wide), and Help lists it.
  const QString reverse = "menu:Navigate/Reverse direction";
  EXPECT_EQ(helpKeysOf(w, "Reverse direction"), "");
  kb.setKeys(reverse, {QKeySequence("Ctrl+Shift+J")});
  EXPECT_EQ(s->property("direction").toInt(), 1);
  w.sliceView(0)->setFocus();
  QTest::keyClick(w.sliceView(0), Qt::Key_J, Qt::ControlModifier | Qt::ShiftModifier);
  EXPECT_EQ(s->property("direction").toInt(), -1) << "the rebound action ran";
  EXPECT_EQ(helpKeysOf(w, "Reverse direction"),
            QKeySequence("Ctrl+Shift+J").toString(QKeySequence::NativeText));
  QTest::keyClick(w.sliceView(0), Qt::Key_J, Qt::ControlModifier | Qt::ShiftModifier);
  EXPECT_EQ(s->property("direction").toInt(), 1);

  // A window action with a default: Ctrl+Z moved to Ctrl+Alt+U, the old key does nothing.
  kb.setKeys("edit:undo", {QKeySequence("Ctrl+Alt+U")});
  auto* undo = w.findChild<QAction*>("edit:undo");
  ASSERT_NE(undo, nullptr);
  EXPECT_EQ(undo->shortcuts(), QList<QKeySequence>{QKeySequence("Ctrl+Alt+U")});
  EXPECT_EQ(undo->shortcutContext(), Qt::ApplicationShortcut);

  // The flight key "forward": W and Up replaced by I. W no longer moves; I moves 1 mm, Shift+I
  // (not bound itself) the larger step of 5 mm; Help says I.
  const double at = s->property("pathPosition").toDouble();
  const auto z = [&] { return s->property("cameraPosition").value<QVector3D>().z(); };
  view->setFocus();
  const float z0 = z();
  kb.setKeys("endoscopic.forward", {QKeySequence(Qt::Key_I)});
  QTest::keyClick(view, Qt::Key_W);
  EXPECT_FLOAT_EQ(z(), z0) << "W is no longer forward";
  QTest::keyClick(view, Qt::Key_I);
  EXPECT_NEAR(z() - z0, 1.0, 1e-3);
  QTest::keyClick(view, Qt::Key_I, Qt::ShiftModifier);
  EXPECT_NEAR(z() - z0, 6.0, 1e-3);
  std::printf("forward by I: %.3f mm from s = %.1f\n", z() - z0, at);
  EXPECT_EQ(helpKeysOf(w, "Forward 1 mm (Shift: 5 mm)"),
            QKeySequence(Qt::Key_I).toString(QKeySequence::NativeText));
  // The slice navigation's Up (next slice) is the view's no more: Up still is not forward (the
  // view keeps it, as a navigation key of its own context, and does nothing with it).
  QTest::keyClick(view, Qt::Key_Up);
  EXPECT_NEAR(z() - z0, 6.0, 1e-3);

  // Back to the defaults: W is forward again.
  kb.resetToDefaults();
  QTest::keyClick(view, Qt::Key_W);
  EXPECT_NEAR(z() - z0, 7.0, 1e-3);
  EXPECT_EQ(undo->shortcuts(), QList<QKeySequence>{QKeySequence(QKeySequence::Undo)});
  EXPECT_TRUE(kb.keys(reverse).isEmpty());
}

TEST_F(KeyBindingsGui, ReboundSliceNavigationKey) {
  const std::string ctPath = (dir / "nav.nrrd").string();
  const test::StenosisTube tube;
  writeVolume(modules->writers, *tube.ct, ctPath, nullProgress().range());
  MainWindow w(*modules, *plugins, {false, false});
  w.show();
  QApplication::setActiveWindow(&w);
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ctPath)).first);
  KeyBindings& kb = *w.uiContext().keyBindings;
  SliceView* axial = w.sliceView(0);
  axial->setFocus();
  const double z0 = w.viewer().crosshair()[2];
  kb.setKeys("nav:next", {QKeySequence(Qt::Key_K)});
  QTest::keyClick(axial, Qt::Key_K);
  const double z1 = w.viewer().crosshair()[2];
  EXPECT_NE(z1, z0) << "K steps the axial view";
  QTest::keyClick(axial, Qt::Key_Up);
  EXPECT_EQ(w.viewer().crosshair()[2], z1) << "Up is no longer the next slice";
}
