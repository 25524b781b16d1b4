// The Unfolded and Unfolded cube panes through the workstation: the colon phantom (96 x 96 x 72
// voxels) opened as the CT, its lumen (the air below -600 HU) and its centre curve
// (colonLayout) as the path in the study, the "Unfolded" layout. The unfolded image has one row
// per 0.5 mm of path, the marker follows the endoscope camera, a click on the wall puts the
// camera on the path looking at that wall point, the cube follows the camera, and a click on
// the cube's right face turns the camera to the path frame's binormal. The Unfolded view
// against a stored baseline.
#include <gtest/gtest.h>

#include <QLabel>
#include <QOpenGLWidget>
#include <QTest>
#include <cmath>

#include "GuiTestSupport.h"
#include "ImageCompare.h"
#include "MainWindow.h"
#include "TestData.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"
#include "viren/nav/PathFrames.h"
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

TEST(UnfoldGui, UnfoldedAndCubePanesOnTheColonPhantom) {
  PluginManager plugins;
  ModuleContext modules;
  test::loadPlugins(plugins, modules);
  for (const char* name : {"coverage", "rendering"}) {
    const PluginSpec* spec = plugins.plugin(name);
    ASSERT_NE(spec, nullptr) << name;
    ASSERT_EQ(spec->state, PluginState::Running) << spec->errorString.toStdString();
  }
  PhantomOptions o;
  o.kind = "colon";
  o.dimensions = {96, 96, 72};
  const Volume ct = makePhantom(o);
  const ColonLayout layout = colonLayout(o);
  const std::string ctPath = (test::scratchDir("gui_unfold") / "colon.nrrd").string();
  writeVolume(modules.writers, ct, ctPath, nullProgress().range());
  auto lumen = std::make_shared<Volume>(ct.geometry(), ScalarType::UInt8);
  for (std::int64_t i = 0; i < ct.geometry().voxelCount(); ++i)
    lumen->dataAs<std::uint8_t>()[i] = ct.dataAs<std::int16_t>()[i] < -600 ? 1 : 0;

  MainWindow w(modules, plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(w.layouts().presetNames().contains("Unfolded"));
  ASSERT_TRUE(w.layouts().applyPreset("Unfolded"));
  auto* unfolded = w.findChild<QWidget*>("UnfoldedPane");
  auto* cube = w.findChild<QWidget*>("UnfoldCubePane");
  auto* endo = w.findChild<QOpenGLWidget*>("EndoscopicView");
  ASSERT_TRUE(unfolded && cube && endo);
  for (QWidget* pane : {unfolded, cube, static_cast<QWidget*>(endo)})
    EXPECT_TRUE(pane->isVisible());

  // A CT without a path: the panes say what to do.
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ctPath)).first);
  QTest::qWait(50);
  EXPECT_TRUE(w.findChild<QLabel*>("UnfoldedHint")->text().startsWith("No path yet"));
  EXPECT_TRUE(w.findChild<QLabel*>("UnfoldCubeHint")->text().startsWith("No path yet"));

  // The lumen and the path, as the Centerline pane publishes them: the unfolding starts on its
  // own, in the background.
  PathData pd;
  pd.pointsMm = layout.curveMm;
  pd.lumenId = w.study().addItem(std::make_shared<LumenItem>(lumen, LumenParameters{}));
  const ItemId pathId = w.study().addItem(std::make_shared<PathItem>(pd));
  ASSERT_TRUE(waitFor([&] { return unfolded->property("imageRows").toInt() > 0; }));
  test::waitIdle(w);
  const nav::PathFrames frames(pd.pointsMm);
  const double L = frames.length();
  const int H = unfolded->property("imageRows").toInt();
  EXPECT_EQ(H, static_cast<int>(std::lround(L / 0.5)) + 1);
  EXPECT_EQ(unfolded->property("imageColumns").toInt(), 360);
  EXPECT_FALSE(w.findChild<QLabel*>("UnfoldedHint")->isVisible());
  auto rowOf = [&](double s) { return static_cast<int>(std::lround(s / L * (H - 1))); };

  // The marker follows the endoscope camera.
  QObject* nav = endo->property("navigation").value<QObject*>();
  ASSERT_NE(nav, nullptr);
  QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, 40.0));
  QTest::qWait(20);
  EXPECT_EQ(w.viewer().navigation().pathId(), pathId);
  EXPECT_NEAR(unfolded->property("cameraRow").toInt(), rowOf(40), 1);
  QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, 95.0));
  QTest::qWait(20);
  EXPECT_NEAR(unfolded->property("cameraRow").toInt(), rowOf(95), 1);

  // A click on the wall at s = 100 mm, 90 degrees around from the frame's normal: the camera
  // stands on the path there and looks along that ray (towards the frame's binormal).
  const int row = rowOf(100.0), column = 90;
  const double s = L * row / (H - 1);
  QPoint at;
  QMetaObject::invokeMethod(unfolded, "viewPoint", Q_RETURN_ARG(QPoint, at), Q_ARG(int, column),
                            Q_ARG(int, row));
  auto* view = w.findChild<QWidget*>("UnfoldedView");
  ASSERT_TRUE(view->rect().contains(at)) << at.x() << "," << at.y();
  QTest::mouseClick(view, Qt::LeftButton, {}, at);
  QTest::qWait(20);
  EXPECT_NEAR(nav->property("pathPosition").toDouble(), s, 0.5);
  const nav::PathFrame f = frames.at(s);
  const Vec3 n = nav::fromGlm(f.normal), b = nav::fromGlm(glm::cross(f.tangent, f.normal));
  const Vec3 expected =
      add(scale(n, std::cos(2 * M_PI * column / 360)), scale(b, std::sin(2 * M_PI * column / 360)));
  const CameraPose& camera = w.viewer().navigation().camera();
  EXPECT_GT(dot(camera.forward, expected), 0.99);
  EXPECT_LT(distance(camera.positionMm, nav::fromGlm(f.position)), 0.5);
  EXPECT_NEAR(unfolded->property("cameraRow").toInt(), row, 1);

  // The cube follows the camera (off the GUI thread, the latest position).
  ASSERT_TRUE(waitFor([&] {
    return !cube->property("computing").toBool() &&
           std::abs(cube->property("position").toDouble() - s) < 0.5;
  }));
  const QImage faces = cube->property("image").value<QImage>();
  ASSERT_EQ(faces.size(), QSize(512, 384));
  // A click on the right face's centre: the camera turns to the binormal.
  QPoint right;
  QMetaObject::invokeMethod(cube, "viewPoint", Q_RETURN_ARG(QPoint, right),
                            Q_ARG(int, 2 * 128 + 64), Q_ARG(int, 128 + 64));
  QTest::mouseClick(w.findChild<QWidget*>("CubeView"), Qt::LeftButton, {}, right);
  QTest::qWait(20);
  const nav::PathFrame g = frames.at(cube->property("position").toDouble());
  EXPECT_GT(
      dot(w.viewer().navigation().camera().forward, nav::fromGlm(glm::cross(g.tangent, g.normal))),
      0.98);

  // The Unfolded view at a fixed size (the image's deterministic CPU ray cast with the camera's
  // marker) against the baseline.
  view->setFixedSize(360, 320);
  QTest::qWait(50);
  const std::string msg = test::checkBaseline(view->grab().toImage(), "unfolded_colon", 30, 0.03);
  EXPECT_TRUE(msg.empty()) << msg;
}
