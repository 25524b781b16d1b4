// The unfolded views' presenter without a display: a study with the stenosis tube (CT and the
// path along its axis), a NavigationPosition standing for the camera. Nothing is computed for a
// hidden pane; the unfolding's size and its narrowing; the camera's row; a click asks for a pose
// on the path looking at the wall point; the cube follows the camera, coalesced to its latest
// position; a closed study forgets everything.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <cmath>

#include "StenosisTube.h"
#include "UnfoldPresenter.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/Study.h"

using namespace viren;

namespace {

QCoreApplication& app() {
  static int argc = 1;
  static char name[] = "viren_unfold_plugin_tests";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* a = QCoreApplication::instance() ? QCoreApplication::instance()
                                                            : new QCoreApplication(argc, argv);
  return *a;
}

template <typename F>
bool waitFor(F done) {
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < 20000) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  return done();
}

struct Fixture {
  test::StenosisTube tube;
  Study study;
  NavigationPosition navigation;
  ItemId pathId = 0;
  Fixture() {
    app();
    const ItemId v = study.addItem(std::make_shared<VolumeItem>(tube.ct));
    study.setActiveVolume(v);
  }
  void addPath() { pathId = study.addItem(std::make_shared<PathItem>(test::StenosisTube::path())); }
};

}  // namespace

TEST(UnfoldPresenter, UnfoldsTheTubeOnlyWhileShown) {
  Fixture f;
  UnfoldPresenter p(f.study, f.navigation);
  EXPECT_TRUE(p.hint().startsWith("No path yet")) << p.hint().toStdString();
  f.addPath();
  EXPECT_EQ(p.pathItem(), f.pathId);
  EXPECT_TRUE(p.hint().isEmpty());
  // Hidden: nothing runs.
  EXPECT_FALSE(p.computing());
  EXPECT_FALSE(p.cubeComputing());
  p.setUnfoldedShown(true);
  EXPECT_TRUE(p.computing());
  ASSERT_TRUE(waitFor([&] { return p.unfolded() != nullptr; }));
  const auto img = p.unfolded();
  EXPECT_EQ(img->width, 360);
  EXPECT_EQ(img->height, static_cast<int>(std::lround(test::StenosisTube::kLengthMm / 0.5)) + 1);
  EXPECT_EQ(p.unfoldedImage().size(), QSize(img->width, img->height));
  // The wall at the tube's radius, nearer at the narrowing (s = 50 mm, row 100).
  auto depth = [&](int c, int r) {
    const Vec3& h = img->hit(c, r);
    return std::hypot(h[0], h[1]);
  };
  EXPECT_NEAR(depth(45, 20), test::StenosisTube::kRadiusMm, 0.6);
  EXPECT_NEAR(depth(45, 100), test::StenosisTube::kNarrowRadiusMm, 0.6);
  // A new preset computes again; a canceled job leaves no image until compute().
  p.setRowMm(1.0);
  p.cancel();
  ASSERT_TRUE(waitFor([&] { return !p.computing(); }));
  p.compute();
  ASSERT_TRUE(waitFor([&] { return !p.computing() && p.unfolded() && p.unfolded() != img; }));
  EXPECT_EQ(p.unfolded()->height, 81);
  // No camera on this path: no row.
  EXPECT_EQ(p.cameraRow(), -1);
  f.study.clear();
  EXPECT_EQ(p.unfolded(), nullptr);
  EXPECT_EQ(p.pathItem(), 0u);
}

TEST(UnfoldPresenter, ClickAsksForAPoseAndTheCubeFollowsTheCamera) {
  Fixture f;
  f.addPath();
  UnfoldPresenter p(f.study, f.navigation);
  p.setUnfoldedShown(true);
  ASSERT_TRUE(waitFor([&] { return p.unfolded() != nullptr && !p.computing(); }));
  f.navigation.publish(f.pathId, 20, {0, 0, 20});
  EXPECT_EQ(p.cameraRow(), 40);

  std::vector<std::pair<double, CameraPose>> asked;
  QObject::connect(&f.navigation, &NavigationPosition::poseRequested,
                   [&](qulonglong path, double s, const CameraPose& pose) {
                     EXPECT_EQ(path, f.pathId);
                     asked.emplace_back(s, pose);
                   });
  // Column 90 of 360 is 90 degrees from the frame's normal, towards its binormal.
  ASSERT_TRUE(p.lookAtUnfolded(90, 60));
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_NEAR(asked[0].first, 30, 1e-9);
  const nav::PathFrame fr = p.frames()->at(30);
  const Vec3 b = nav::fromGlm(glm::cross(fr.tangent, fr.normal));
  EXPECT_GT(dot(asked[0].second.forward, b), 0.999);
  EXPECT_NEAR(dot(asked[0].second.up, nav::fromGlm(fr.tangent)), -1, 1e-9);
  EXPECT_LT(distance(asked[0].second.positionMm, nav::fromGlm(fr.position)), 1e-9);
  EXPECT_FALSE(p.lookAtUnfolded(360, 0));
  EXPECT_FALSE(p.lookAtUnfolded(0, -1));

  // The cube: shown, it follows the camera; a burst of moves is coalesced to the last one.
  int cubes = 0;
  QObject::connect(&p, &UnfoldPresenter::cubeChanged, [&] { ++cubes; });
  p.setCubeShown(true);
  for (int k = 0; k <= 20; ++k) f.navigation.publish(f.pathId, 15 + k, {0, 0, 15.0 + k});
  ASSERT_TRUE(waitFor([&] { return !p.cubeComputing() && p.cubePositionMm() == 35; }));
  EXPECT_LT(cubes, 5);
  ASSERT_NE(p.cube(), nullptr);
  EXPECT_EQ(p.cubeImage().size(), QSize(512, 384));
  // The right face's centre looks along the binormal.
  asked.clear();
  ASSERT_TRUE(p.lookAtCube(2 * 128 + 64, 128 + 64));
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_NEAR(asked[0].first, 35, 1e-9);
  const nav::PathFrame at35 = p.frames()->at(35);
  EXPECT_GT(dot(asked[0].second.forward, nav::fromGlm(glm::cross(at35.tangent, at35.normal))),
            0.999);
  EXPECT_FALSE(p.lookAtCube(5, 5));  // an unused cell of the cross
}
