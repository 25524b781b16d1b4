// The Endoscopic view pane through the workstation as a user drives it: a tube phantom with its
// lumen as label map and a path along the tube; the Endoscopy layout; the view renders (full
// quality at rest, coarse while moving); keys move the camera (Page Up/Down along the path,
// Space autopilot, R reverse, arrows turn) and the slice views follow; guided and manual flight
// with collision keep the camera inside the lumen for random key sequences; surface and side by
// side modes, stereo, field of view, subvolume, frame-time toggle, keyframes; a bad PATH.json
// gives a message; the view from inside the tube against a stored baseline.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QMessageBox>
#include <QOpenGLWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QTest>
#include <QTimer>
#include <QVector3D>
#include <cmath>
#include <fstream>
#include <random>

#include "GuiTestSupport.h"
#include "ImageCompare.h"
#include "MainWindow.h"
#include "TestData.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/LabelMap.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {

/// Centre of the phantom tube (radius 6 mm) at height z (as modules/io/logic/Phantoms.cpp draws
/// it) for a grid of half height `halfZ` mm.
Vec3 tubeCentre(double z, double halfZ) {
  const double t = z / halfZ;
  return {18 * std::sin(t * M_PI), 10 * std::sin(t * M_PI * 0.5), z};
}

double dist(const QVector3D& a, const Vec3& b) {
  return std::hypot(a.x() - b[0], a.y() - b[1], a.z() - b[2]);
}

struct Fixture {
  PluginManager plugins;
  ModuleContext modules;
  std::string ctPath, maskPath;
  std::shared_ptr<Volume> lumen;
  double halfZ = 0;
  Fixture() {
    test::loadPlugins(plugins, modules);
    const auto dir = test::scratchDir("gui_endoscopic");
    PhantomOptions o;
    o.kind = "tube";
    o.dimensions = {60, 60, 40};
    o.spacing = {1.0, 1.0, 2.0};
    o.noiseHu = 0;
    ctPath = (dir / "tube.nrrd").string();
    maskPath = (dir / "lumen.nrrd").string();
    const Volume ct = makePhantom(o);
    writeVolume(modules.writers, ct, ctPath, nullProgress().range());
    lumen = std::make_shared<Volume>(ct.geometry(), ScalarType::UInt8);
    for (std::int64_t i = 0; i < ct.geometry().voxelCount(); ++i)
      lumen->dataAs<std::uint8_t>()[i] = ct.dataAs<std::int16_t>()[i] < -500;
    writeVolume(modules.writers, *lumen, maskPath, nullProgress().range());
    halfZ = (o.dimensions[2] - 1) * o.spacing[2] / 2;
  }
  bool inside(const QVector3D& p) const {
    const ImageGeometry& g = lumen->geometry();
    const Index3 n = g.worldToNearestIndex({p.x(), p.y(), p.z()});
    return g.contains(n) &&
           lumen->dataAs<std::uint8_t>()[n[0] + g.dimensions[0] * (n[1] + g.dimensions[1] * n[2])];
  }
  PathData path() const {
    PathData d;
    for (double z = -34; z <= 34.001; z += 0.5) d.pointsMm.push_back(tubeCentre(z, halfZ));
    d.radiusMm.assign(d.pointsMm.size(), 6.0);
    return d;
  }
};

}  // namespace

TEST(EndoscopicGui, FlyThroughTheTubeWithEveryControl) {
  Fixture f;
  const PluginSpec* spec = f.plugins.plugin("rendering");
  ASSERT_NE(spec, nullptr);
  ASSERT_EQ(spec->state, PluginState::Running) << spec->errorString.toStdString();

  MainWindow w(f.modules, f.plugins, {false, false});
  w.resize(1200, 800);
  w.show();
  ASSERT_TRUE(w.layouts().presetNames().contains("Endoscopy"));
  ASSERT_TRUE(w.layouts().applyPreset("Endoscopy"));
  ASSERT_NE(w.layouts().dock("viren.rendering.endoscopic"), nullptr);
  ASSERT_NE(w.layouts().dock("viren.rendering.overview"), nullptr);
  auto* view = w.findChild<QOpenGLWidget*>("EndoscopicView");
  ASSERT_NE(view, nullptr);
  QObject* s = view->property("navigation").value<QObject*>();
  ASSERT_NE(s, nullptr);

  // No path yet: the view says what to do.
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(f.ctPath)).first);
  QTest::qWait(100);
  EXPECT_TRUE(view->property("hint").toString().startsWith("No path yet"))
      << view->property("hint").toString().toStdString();

  // The path as the Centerline pane publishes it, naming its lumen (a study item); the
  // navigation builds the collision field from that lumen and, as the path names no surface,
  // extracts the surface and publishes it (derived from the lumen), in its own background job.
  const Vec3 crosshairBefore = w.viewer().crosshair();
  auto lumenItem = std::make_shared<LumenItem>(f.lumen, LumenParameters{});
  lumenItem->setName("tube lumen");
  PathData pd = f.path();
  pd.lumenId = w.study().addItem(lumenItem);
  auto item = std::make_shared<PathItem>(std::move(pd));
  item->setName("tube centre");
  w.study().addItem(item);
  test::waitIdle(w);
  ASSERT_TRUE(s->property("prepared").toBool());
  EXPECT_EQ(w.study().itemsOf<LumenItem>().size(), 1u);  // the lumen taken as it is
  ASSERT_EQ(w.study().itemsOf<SurfaceItem>().size(), 1u);
  const auto surfaceItem = w.study().itemsOf<SurfaceItem>().front();
  EXPECT_EQ(item->data().surfaceId, surfaceItem->id());
  EXPECT_EQ(item->data().lumenId, lumenItem->id());
  EXPECT_EQ(surfaceItem->provenance().sources, std::vector<ItemId>{lumenItem->id()});
  EXPECT_FALSE(surfaceItem->provenance().operation.empty());
  EXPECT_GT(surfaceItem->areaMm2(), 0);
  QTest::qWait(400);  // rest: a full-quality frame
  EXPECT_TRUE(view->property("hint").toString().isEmpty());
  EXPECT_GT(view->property("framesRendered").toInt(), 0);
  EXPECT_FALSE(view->property("lastFrameCoarse").toBool());
  const double length = s->property("pathLength").toDouble();
  EXPECT_NEAR(length, item->data().lengthMm(), 0.5);
  EXPECT_NEAR(s->property("pathPosition").toDouble(), 0.0, 1e-6);
  const QImage first = view->grabFramebuffer();
  EXPECT_GT(test::meanLevel(first), 15.0);  // the wall, lit, not a black frame
  // A new path does not move the slice views' crosshair (the user may be elsewhere); moving the
  // camera does (below).
  EXPECT_EQ(w.viewer().crosshair(), crosshairBefore);

  // Keys: Page Up goes 5 mm along the path; the frame right after a move is coarse, the one
  // after the camera rests is full quality; the slices follow.
  view->setFocus();
  QTest::keyClick(view, Qt::Key_PageUp);
  EXPECT_NEAR(s->property("pathPosition").toDouble(), 5.0, 0.05);
  QTest::qWait(30);
  EXPECT_TRUE(view->property("lastFrameCoarse").toBool());
  EXPECT_TRUE(view->property("frameTimeText").toString().contains("ms"))
      << view->property("frameTimeText").toString().toStdString();
  QTest::qWait(500);
  EXPECT_FALSE(view->property("lastFrameCoarse").toBool());
  EXPECT_TRUE(view->property("frameTimeText").toString().startsWith("full quality"));
  EXPECT_LT(dist(s->property("cameraPosition").value<QVector3D>(), w.viewer().crosshair()), 0.01);
  QTest::keyClick(view, Qt::Key_PageDown);
  EXPECT_NEAR(s->property("pathPosition").toDouble(), 0.0, 0.05);

  // Space runs the autopilot (10 mm/s), Space stops it; R turns the view around.
  QTest::keyClick(view, Qt::Key_Space);
  EXPECT_TRUE(s->property("autopilot").toBool());
  QTest::qWait(800);
  QTest::keyClick(view, Qt::Key_Space);
  EXPECT_FALSE(s->property("autopilot").toBool());
  const double ran = s->property("pathPosition").toDouble();
  EXPECT_GT(ran, 3.0);
  EXPECT_LT(ran, 20.0);
  const QVector3D fwd = s->property("cameraForward").value<QVector3D>();
  QTest::keyClick(view, Qt::Key_R);
  EXPECT_EQ(s->property("direction").toInt(), -1);
  EXPECT_LT(QVector3D::dotProduct(fwd, s->property("cameraForward").value<QVector3D>()), -0.99);
  QTest::keyClick(view, Qt::Key_R);
  // Arrows turn the view (3 degrees a press), the position stays.
  const QVector3D pos = s->property("cameraPosition").value<QVector3D>();
  const QVector3D f0 = s->property("cameraForward").value<QVector3D>();
  for (int i = 0; i < 5; ++i) QTest::keyClick(view, Qt::Key_Left);
  EXPECT_NEAR(
      std::acos(std::clamp(
          QVector3D::dotProduct(f0, s->property("cameraForward").value<QVector3D>()), -1.f, 1.f)) *
          180 / M_PI,
      15.0, 0.1);
  EXPECT_LT((pos - s->property("cameraPosition").value<QVector3D>()).length(), 1e-4);
  QTest::keyClick(view, Qt::Key_Home);

  // Guided (on the path, soft) and manual flight with collision: random key sequences never
  // take the camera out of the lumen. Manual without collision does leave it.
  auto* mode = w.findChild<QComboBox*>("EndoMode");
  ASSERT_NE(mode, nullptr);
  const std::vector<int> keys = {Qt::Key_W,    Qt::Key_S,     Qt::Key_A,      Qt::Key_D,
                                 Qt::Key_Q,    Qt::Key_E,     Qt::Key_Up,     Qt::Key_Down,
                                 Qt::Key_Left, Qt::Key_Right, Qt::Key_PageUp, Qt::Key_PageDown,
                                 Qt::Key_Z,    Qt::Key_X,     Qt::Key_R};
  std::mt19937 rng(11);
  for (int m : {1, 2, 3}) {
    mode->setCurrentIndex(m);
    emit mode->activated(m);
    ASSERT_EQ(s->property("mode").toInt(), m);
    int outside = 0;
    for (int i = 0; i < 150; ++i) {
      const int k = keys[rng() % keys.size()];
      const Qt::KeyboardModifiers mod = rng() % 3 == 0 ? Qt::ShiftModifier : Qt::NoModifier;
      QTest::keyClick(view, static_cast<Qt::Key>(k), mod);
      outside += !f.inside(s->property("cameraPosition").value<QVector3D>());
    }
    EXPECT_EQ(outside, 0) << "mode " << m;
  }
  auto* collision = w.findChild<QCheckBox*>("EndoCollision");
  ASSERT_NE(collision, nullptr);
  collision->setChecked(false);
  for (int i = 0; i < 15; ++i) QTest::keyClick(view, Qt::Key_Q, Qt::ShiftModifier);  // 75 mm up
  EXPECT_FALSE(f.inside(s->property("cameraPosition").value<QVector3D>()));
  collision->setChecked(true);  // back inside: the manual start snaps to the path
  EXPECT_TRUE(f.inside(s->property("cameraPosition").value<QVector3D>()));
  mode->setCurrentIndex(0);
  emit mode->activated(0);
  QMetaObject::invokeMethod(s, "jumpTo", Q_ARG(double, 20.0));
  QTest::qWait(500);

  auto grabAtRest = [&] {
    QTest::qWait(400);
    QMetaObject::invokeMethod(view, "renderNow");
    return view->grabFramebuffer();
  };
  // The view from inside the tube, 8 mm along the path, at a fixed size, against the baseline.
  // (The frame-time readout, whose digits vary, is hidden for it.)
  view->setFixedSize(320, 320);
  w.findChild<QCheckBox*>("EndoFrameTime")->setChecked(false);
  QMetaObject::invokeMethod(s, "jumpTo", Q_ARG(double, 8.0));
  const QImage rest = grabAtRest();
  w.findChild<QCheckBox*>("EndoFrameTime")->setChecked(true);
  // The overview at the same moment: surface, skeleton-less path and the camera's frustum 8 mm
  // along it, from anterior.
  auto* overview = w.findChild<QOpenGLWidget*>("OverviewView");
  ASSERT_NE(overview, nullptr);
  overview->setFixedSize(320, 320);
  QTest::mouseClick(w.findChild<QPushButton*>("OverviewResetView"), Qt::LeftButton);
  QTest::qWait(300);
  const std::string omsg =
      test::checkBaseline(overview->grabFramebuffer(), "overview_pane_tube", 30, 0.03);
  EXPECT_TRUE(omsg.empty()) << omsg;
  overview->setMinimumSize(0, 0);
  overview->setMaximumSize(QWIDGETSIZE_MAX, QWIDGETSIZE_MAX);
  const std::string msg = test::checkBaseline(rest, "endoscopic_pane_tube", 30, 0.03);
  EXPECT_TRUE(msg.empty()) << msg;

  // Field of view: 40 degrees magnifies (the image changes), the session has it.
  auto* fov = w.findChild<QSpinBox*>("EndoFov");
  ASSERT_NE(fov, nullptr);
  fov->setValue(40);
  EXPECT_DOUBLE_EQ(s->property("fieldOfView").toDouble(), 40.0);
  const QImage narrow = grabAtRest();
  EXPECT_GT(test::compareImages(narrow, rest, 30).fractionDifferent, 0.1);
  fov->setValue(100);

  // Surface rendering and side by side: lit walls too.
  auto* display = w.findChild<QComboBox*>("EndoDisplay");
  ASSERT_NE(display, nullptr);
  display->setCurrentIndex(1);
  emit display->activated(1);
  const QImage surface = grabAtRest();
  EXPECT_GT(test::meanLevel(surface), 15.0);
  display->setCurrentIndex(2);
  emit display->activated(2);
  const QImage both = grabAtRest();
  EXPECT_GT(test::meanLevel(both.copy(0, 0, both.width() / 2, both.height())), 10.0);
  EXPECT_GT(test::meanLevel(both.copy(both.width() / 2, 0, both.width() / 2, both.height())), 10.0);
  display->setCurrentIndex(0);
  emit display->activated(0);

  // Stereo anaglyph: the left eye in red, the right in cyan, so red and blue differ at edges.
  auto* stereo = w.findChild<QComboBox*>("EndoStereo");
  ASSERT_NE(stereo, nullptr);
  stereo->setCurrentIndex(1);
  emit stereo->activated(1);
  const QImage ana = grabAtRest().convertToFormat(QImage::Format_RGB32);
  EXPECT_GT(test::compareImages(ana, rest, 30).fractionDifferent, 0.05);
  // Side by side: the two eyes' images in the two halves, each lit, different from mono.
  stereo->setCurrentIndex(2);
  emit stereo->activated(2);
  const QImage sbs = grabAtRest();
  EXPECT_GT(test::compareImages(sbs, rest, 30).fractionDifferent, 0.05);
  EXPECT_GT(test::meanLevel(sbs.copy(0, 0, sbs.width() / 2, sbs.height())), 15.0);
  EXPECT_GT(test::meanLevel(sbs.copy(sbs.width() / 2, 0, sbs.width() / 2, sbs.height())), 15.0);
  stereo->setCurrentIndex(0);
  emit stereo->activated(0);

  // Subvolume: a 40 mm cube around the camera holds fewer voxels than the whole volume.
  const qlonglong whole = view->property("voxelsSent").toLongLong();
  EXPECT_EQ(whole, 60LL * 60 * 40);
  auto* sub = w.findChild<QDoubleSpinBox*>("EndoSubvolume");
  ASSERT_NE(sub, nullptr);
  sub->setValue(40);
  const QImage subImg = grabAtRest();
  EXPECT_LT(view->property("voxelsSent").toLongLong(), whole / 2);
  EXPECT_GT(test::meanLevel(subImg), 15.0);
  sub->setValue(0);
  grabAtRest();
  EXPECT_EQ(view->property("voxelsSent").toLongLong(), whole);

  // The frame-time readout toggles.
  auto* frameTime = w.findChild<QCheckBox*>("EndoFrameTime");
  ASSERT_NE(frameTime, nullptr);
  frameTime->setChecked(false);
  EXPECT_FALSE(view->property("frameTimeShown").toBool());
  frameTime->setChecked(true);

  // Keyframes: two stored poses, played back, end at the second.
  QMetaObject::invokeMethod(s, "jumpTo", Q_ARG(double, 5.0));
  QTest::mouseClick(w.findChild<QPushButton*>("EndoStoreKey"), Qt::LeftButton);
  QMetaObject::invokeMethod(s, "jumpTo", Q_ARG(double, 30.0));
  const QVector3D second = s->property("cameraPosition").value<QVector3D>();
  QTest::mouseClick(w.findChild<QPushButton*>("EndoStoreKey"), Qt::LeftButton);
  EXPECT_EQ(s->property("keyframeCount").toInt(), 2);
  QMetaObject::invokeMethod(s, "jumpTo", Q_ARG(double, 60.0));
  QTest::mouseClick(w.findChild<QPushButton*>("EndoPlayKeys"), Qt::LeftButton);
  for (int i = 0; i < 200 && s->property("autopilot").toBool() == false &&
                  w.findChild<QPushButton*>("EndoPlayKeys")->text() == "Stop";
       ++i)
    QTest::qWait(20);
  EXPECT_LT((s->property("cameraPosition").value<QVector3D>() - second).length(), 0.01);
  // Clear during a playback stops it (the poses are gone); a key during one takes over.
  QTest::mouseClick(w.findChild<QPushButton*>("EndoStoreKey"), Qt::LeftButton);
  QMetaObject::invokeMethod(s, "jumpTo", Q_ARG(double, 50.0));
  QTest::mouseClick(w.findChild<QPushButton*>("EndoStoreKey"), Qt::LeftButton);
  QTest::mouseClick(w.findChild<QPushButton*>("EndoPlayKeys"), Qt::LeftButton);
  QTest::qWait(150);
  QTest::mouseClick(w.findChild<QPushButton*>("EndoClearKeys"), Qt::LeftButton);
  EXPECT_EQ(s->property("keyframeCount").toInt(), 0);
  QTest::qWait(150);
  EXPECT_EQ(w.findChild<QPushButton*>("EndoPlayKeys")->text(), "Play");
  EXPECT_TRUE(f.inside(s->property("cameraPosition").value<QVector3D>()));

  view->setMinimumSize(0, 0);
  view->setMaximumSize(QWIDGETSIZE_MAX, QWIDGETSIZE_MAX);
  QTest::qWait(300);
  w.grab().save(QString(VIREN_BINARY_DIR) + "/tests/output/endoscopy_layout_tube.png");

  // A file that is not a path: a message, the flight goes on along the old path.
  const auto bad = test::scratchDir("gui_endoscopic") / "bad.json";
  std::ofstream(bad) << "{\"points_mm\": [[0, 0, 0]]}";
  ASSERT_NE(w.findChild<QPushButton*>("EndoOpenPath"), nullptr);
  // Nothing above was refused (no message box).
  for (QMessageBox* b : w.findChildren<QMessageBox*>("EndoErrorBox"))
    EXPECT_FALSE(b->isVisible()) << b->text().toStdString();
  // Through the session (the button's file dialog is the user's): the error box opens.
  QMetaObject::invokeMethod(s, "openPathFile",
                            Q_ARG(QString, QString::fromStdString(bad.string())));
  QTest::qWait(100);
  QMessageBox* box = nullptr;
  for (QMessageBox* b : w.findChildren<QMessageBox*>("EndoErrorBox"))
    if (b->isVisible()) box = b;
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->text().contains("at least two")) << box->text().toStdString();
  box->close();
  EXPECT_NEAR(s->property("pathLength").toDouble(), length, 0.5);
}
