// The endoscopic view full screen (issue 17): F11 moves the view into a window covering the
// main window's screen, with the navigation HUD (arc length, mode, speed, next finding, checked
// against the presenter and after adding a finding); it keeps rendering there (a new OpenGL
// context) in mono and both stereo modes (the flight key V cycles them); Esc (and F11) bring it
// back into its pane with the docks as they were, still rendering; the HUD toggle of the docked
// view (H). The full-screen view on the tube with the HUD is compared with a baseline.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QGuiApplication>
#include <QOpenGLWidget>
#include <QScreen>
#include <QTest>
#include <cstdio>

#include "GuiTestSupport.h"
#include "ImageCompare.h"
#include "MainWindow.h"
#include "StenosisTube.h"
#include "TubeFlight.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/Finding.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"
#include "viren/ui/LayoutManager.h"

using namespace viren;

namespace {

class FullScreenGui : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("gui_fullscreen"); }
};

/// Pixels clearly cyan (green and blue well above red): the anaglyph's right eye at edges.
int cyanPixels(const QImage& img0) {
  const QImage img = img0.convertToFormat(QImage::Format_RGB32);
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QRgb p = img.pixel(x, y);
      n += qGreen(p) > qRed(p) + 20 && qBlue(p) > qRed(p) + 20;
    }
  return n;
}

/// The mean level of a 9 x 9 box centred at the fractions (fx, fy) of the image.
double boxLevel(const QImage& img, double fx, double fy) {
  return test::meanLevel(img.copy(static_cast<int>(fx * img.width()) - 4,
                                  static_cast<int>(fy * img.height()) - 4, 9, 9));
}

/// Waits until the view has drawn a frame after `before` frames (at most 5 s); the frame count.
int waitForFrame(QOpenGLWidget* view, int before) {
  for (int i = 0; i < 100 && view->property("framesRendered").toInt() <= before; ++i)
    QTest::qWait(50);
  return view->property("framesRendered").toInt();
}

}  // namespace

TEST_F(FullScreenGui, EnterHudStereoLeave) {
  const test::StenosisTube tube;
  MainWindow w(*modules, *plugins, {false, false});
  const ItemId pathId = test::openTubeFlight(w, *modules, dir, tube);
  ASSERT_NE(pathId, 0u);
  auto* view = w.findChild<QOpenGLWidget*>("EndoscopicView");
  ASSERT_NE(view, nullptr);
  QObject* s = view->property("navigation").value<QObject*>();
  ASSERT_NE(s, nullptr);
  test::waitIdle(w);
  // The lumen's surface from inside: a full-screen frame of the volume rendering takes seconds
  // on a software OpenGL (7 s on llvmpipe at 1600 x 1200), the surface milliseconds; the move
  // between OpenGL contexts is the same for both.
  auto* display = w.findChild<QComboBox*>("EndoDisplay");
  ASSERT_NE(display, nullptr);
  display->setCurrentIndex(1);
  emit display->activated(1);
  QTest::qWait(400);
  QWidget* pane = view->parentWidget();
  ASSERT_NE(pane, nullptr);
  EXPECT_FALSE(view->property("hudVisible").toBool()) << "the docked view has no HUD at first";
  const QByteArray docks = w.saveState();
  const QRect viewGeometry = view->geometry();

  // F11: full screen on the main window's screen, the view in a window of that screen's size.
  view->setFocus();
  int frames = view->property("framesRendered").toInt();
  QTest::keyClick(view, Qt::Key_F11);
  QTest::qWait(300);
  QWidget* fs = w.findChild<QWidget*>("EndoscopicFullScreen");
  ASSERT_NE(fs, nullptr);
  EXPECT_TRUE(fs->isVisible());
  EXPECT_TRUE(fs->isWindow());
  EXPECT_EQ(view->window(), fs);
  const QRect screen = w.screen()->geometry();
  EXPECT_EQ(fs->geometry(), screen);
  EXPECT_EQ(view->size(), screen.size());
  std::printf("full screen %dx%d on %s (%d screens)\n", fs->width(), fs->height(),
              w.screen()->name().toStdString().c_str(),
              static_cast<int>(QGuiApplication::screens().size()));
  frames = waitForFrame(view, frames);
  QTest::qWait(400);  // the full-quality frame
  EXPECT_GT(test::meanLevel(view->grabFramebuffer()), 15.0) << "the new context draws the wall";
  std::printf("full-screen frame: %.0f ms\n", view->property("lastFrameSeconds").toDouble() * 1000);

  // The HUD against the presenter: at the start of the path, planned, 10 mm/s, no finding.
  ASSERT_TRUE(view->property("hudVisible").toBool());
  const double length = s->property("pathLength").toDouble();
  auto hud = [&] { return view->property("hudText").toString(); };
  std::printf("HUD:\n%s\n", hud().toStdString().c_str());
  EXPECT_TRUE(hud().contains(QString("Arc length 0.0 of %1 mm").arg(length, 0, 'f', 1)))
      << hud().toStdString();
  ASSERT_EQ(s->property("mode").toInt(), 0);
  EXPECT_TRUE(hud().contains("Mode: Planned (autopilot)")) << hud().toStdString();
  EXPECT_TRUE(hud().contains("Speed 10.0 mm/s, autopilot off")) << hud().toStdString();
  EXPECT_TRUE(hud().contains("No finding ahead"));
  // Flown 15 mm (Page Up, 5 mm each): the arc length follows.
  for (int i = 0; i < 3; ++i) QTest::keyClick(view, Qt::Key_PageUp);
  EXPECT_NEAR(s->property("pathPosition").toDouble(), 15.0, 1e-6);
  EXPECT_TRUE(hud().contains(QString("Arc length 15.0 of %1 mm").arg(length, 0, 'f', 1)))
      << hud().toStdString();
  // A finding 12.3 mm ahead (at 27.3 mm) and one behind: the one ahead is named.
  for (double sMm : {5.0, 27.3}) {
    FindingData f;
    f.pointMm = {0, test::StenosisTube::kRadiusMm, sMm - 40};
    f.pathId = pathId;
    f.arcLengthMm = sMm;
    f.category = "polyp";
    auto item = std::make_shared<FindingItem>(f);
    item->setProvenance({{w.study().activeVolume()}, "marked", ""});
    w.study().addItem(item);
  }
  QTest::qWait(50);
  EXPECT_TRUE(hud().contains("Finding 2 (polyp) 12.3 mm ahead")) << hud().toStdString();
  // Reversed: the one behind is ahead now.
  QTest::keyClick(view, Qt::Key_R);
  EXPECT_TRUE(hud().contains("Finding 1 (polyp) 10.0 mm ahead")) << hud().toStdString();
  QTest::keyClick(view, Qt::Key_R);
  // The autopilot's state and speed follow too.
  QTest::keyClick(view, Qt::Key_Space);
  EXPECT_TRUE(hud().contains("autopilot on")) << hud().toStdString();
  QTest::keyClick(view, Qt::Key_Space);
  QMetaObject::invokeMethod(s, "jumpTo", Q_ARG(double, 15.0));
  EXPECT_TRUE(hud().contains("Arc length 15.0")) << hud().toStdString();

  // The screenshot of the full-screen view with the HUD (the frame time hidden: its digits vary).
  w.findChild<QCheckBox*>("EndoFrameTime")->setChecked(false);
  QTest::qWait(500);
  QMetaObject::invokeMethod(view, "renderNow");
  const QImage shot =
      fs->grab().toImage().scaled(640, 480, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
  const std::string msg = test::checkBaseline(shot, "endoscopic_fullscreen_hud_tube", 40, 0.04);
  EXPECT_TRUE(msg.empty()) << msg;
  w.findChild<QCheckBox*>("EndoFrameTime")->setChecked(true);

  // Stereo in full screen: V cycles mono -> anaglyph -> side by side -> mono, each one drawn.
  auto* stereo = w.findChild<QComboBox*>("EndoStereo");
  ASSERT_NE(stereo, nullptr);
  QTest::qWait(400);
  QMetaObject::invokeMethod(view, "renderNow");
  const QImage mono = view->grabFramebuffer();
  EXPECT_EQ(cyanPixels(mono), 0);
  EXPECT_GT(boxLevel(mono, 0.25, 0.5), 20.0) << "mono: the wall left of the lumen's hole";
  for (int mode : {1, 2, 0}) {
    frames = view->property("framesRendered").toInt();
    QTest::keyClick(view, Qt::Key_V);
    EXPECT_EQ(stereo->currentIndex(), mode) << "the pane's stereo box follows";
    EXPECT_GT(waitForFrame(view, frames), frames);
    QTest::qWait(400);
    QMetaObject::invokeMethod(view, "renderNow");
    const QImage img = view->grabFramebuffer();
    const double diff = test::compareImages(img, mono, 6).fractionDifferent;
    std::printf("stereo %d in full screen: %.1f %% of pixels differ from mono, %d cyan pixels\n",
                mode, diff * 100, cyanPixels(img));
    EXPECT_GT(test::meanLevel(img), 10.0);
    if (mode == 1) {
      // Anaglyph: the right eye's image in cyan, so the hole's edge has cyan fringes, and every
      // colour of the wall changes.
      EXPECT_GT(cyanPixels(img), 100);
      EXPECT_GT(diff, 0.5);
    } else if (mode == 2) {
      // Side by side: each half holds an eye's view, the lumen's dark hole at its centre.
      EXPECT_LT(boxLevel(img, 0.25, 0.5), 10.0);
      EXPECT_LT(boxLevel(img, 0.75, 0.5), 10.0);
    } else {
      EXPECT_LT(diff, 0.01) << "mono again";
    }
  }

  // Esc: back into the pane, where it was, the docks unchanged, and it still renders.
  frames = view->property("framesRendered").toInt();
  QTest::keyClick(view, Qt::Key_Escape);
  QTest::qWait(300);
  EXPECT_EQ(view->parentWidget(), pane);
  EXPECT_EQ(view->window(), &w);
  EXPECT_EQ(w.findChild<QWidget*>("EndoscopicFullScreen"), nullptr);
  EXPECT_EQ(w.saveState(), docks);
  EXPECT_EQ(view->geometry(), viewGeometry);
  EXPECT_FALSE(view->property("hudVisible").toBool());
  EXPECT_GT(waitForFrame(view, frames), frames);
  QTest::qWait(400);
  EXPECT_GT(test::meanLevel(view->grabFramebuffer()), 15.0) << "drawn again in the main window";

  // F11 twice (in and out) through the action; then the docked view's HUD toggle (H).
  QAction* toggle = test::findAction(&w, "Endoscopic view full screen");
  ASSERT_NE(toggle, nullptr);
  toggle->trigger();
  QTest::qWait(200);
  EXPECT_EQ(view->window()->objectName(), "EndoscopicFullScreen");
  toggle->trigger();
  QTest::qWait(200);
  EXPECT_EQ(view->window(), &w);
  EXPECT_EQ(w.saveState(), docks);
  view->setFocus();
  QTest::keyClick(view, Qt::Key_H);
  EXPECT_TRUE(view->property("hudVisible").toBool());
  EXPECT_TRUE(w.findChild<QCheckBox*>("EndoHud")->isChecked());
  EXPECT_TRUE(hud().contains("Finding 2 (polyp) 12.3 mm ahead")) << hud().toStdString();
  QTest::keyClick(view, Qt::Key_H);
  EXPECT_FALSE(view->property("hudVisible").toBool());
}

TEST_F(FullScreenGui, AnyScreenFromTheList) {
  MainWindow w(*modules, *plugins, {false, false});
  w.show();
  QApplication::setActiveWindow(&w);
  QAction* onScreen = test::findAction(&w, "Endoscopic view full screen on screen...");
  ASSERT_NE(onScreen, nullptr);
  const QList<QScreen*> screens = QGuiApplication::screens();
  ASSERT_FALSE(screens.isEmpty());
  // The last screen of the list is chosen (the only one under a one-screen Xvfb).
  test::withDialog(onScreen, [&](QDialog* d) {
    auto* combo = d->findChild<QComboBox*>();
    ASSERT_NE(combo, nullptr);
    EXPECT_EQ(combo->count(), screens.size());
    combo->setCurrentIndex(combo->count() - 1);
    d->accept();
  });
  QTest::qWait(200);
  QWidget* fs = w.findChild<QWidget*>("EndoscopicFullScreen");
  ASSERT_NE(fs, nullptr);
  EXPECT_EQ(fs->geometry(), screens.back()->geometry());
  test::findAction(&w, "Endoscopic view full screen")->trigger();
  QTest::qWait(100);
  EXPECT_EQ(w.findChild<QWidget*>("EndoscopicFullScreen"), nullptr);
}
