// The rendering plugin's NavigationPresenter without a display (no QApplication, no widget, no
// viren_ui: it links QtCore and QtGui only): a straight tube as a label map and a path through it;
// the presenter prepares the lumen and its surface from the label map and publishes them, the
// crosshair follows the camera, the autopilot runs on the presenter's timer, the camera rests,
// and closing the study forgets everything.

#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <functional>
#include <memory>

#include "NavigationPresenter.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"

using namespace viren;

namespace {

QCoreApplication& app() {
  static int argc = 1;
  static char name[] = "navigation_presenter_test";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* a =
      QCoreApplication::instance() ? nullptr : new QCoreApplication(argc, argv);
  return a ? *a : *QCoreApplication::instance();
}

bool runUntil(const std::function<bool()>& done, int ms) {
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  return done();
}

/// The study and a crosshair that remembers where it was put.
class FakeHost : public NavigationHost {
 public:
  Study& study() override { return study_; }
  void setCrosshair(const Vec3& worldMm) override {
    crosshair = worldMm;
    ++crosshairMoves;
  }
  Study study_;
  Vec3 crosshair{0, 0, 0};
  int crosshairMoves = 0;
};

/// A tube of radius 5 mm along z (z 2 .. 58 mm) in a 30 x 30 x 60 grid of 1 mm voxels.
std::shared_ptr<Volume> tubeMask() {
  ImageGeometry g;
  g.dimensions = {30, 30, 60};
  auto v = std::make_shared<Volume>(g, ScalarType::UInt8);
  auto* m = v->dataAs<std::uint8_t>();
  for (int k = 2; k <= 58; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 30; ++i) m[i + 30 * (j + 30 * k)] = std::hypot(i - 15.0, j - 15.0) <= 5;
  return v;
}

}  // namespace

TEST(NavigationPresenter, PreparesPublishesFliesAndForgetsWithoutADisplay) {
  app();
  FakeHost host;
  NavigationPresenter nav(host);
  Study& study = host.study_;
  const ItemId labels = study.addItem(std::make_shared<LabelMapItem>(tubeMask()));
  PathData d;
  for (double z = 6; z <= 54; z += 1) d.pointsMm.push_back({15, 15, z});
  auto path = std::make_shared<PathItem>(d);
  Provenance prov;
  prov.sources = {labels};
  path->setProvenance(prov);
  const ItemId pathId = study.addItem(path);
  EXPECT_EQ(nav.pathItem(), pathId);
  EXPECT_TRUE(nav.preparing());
  ASSERT_TRUE(runUntil([&] { return nav.prepared() && nav.surface(); }, 60000));
  EXPECT_FALSE(nav.preparing());
  ASSERT_NE(nav.lumen(), nullptr);
  EXPECT_EQ(path->data().lumenId, nav.lumen()->id());
  EXPECT_EQ(nav.lumen()->provenance().sources, std::vector<ItemId>{labels});
  // pi 5^2 mm2 x 57 mm of voxels: about 4.5 ml (the digital disc is a little smaller).
  EXPECT_NEAR(nav.lumenVolumeMl(), 4.48, 0.4);
  EXPECT_GT(nav.surfaceEnclosedVolumeMl(), 3.5);
  EXPECT_EQ(host.crosshairMoves, 0);  // a new path leaves the slices where the user had them

  // Keys become controller commands; the crosshair follows the camera.
  nav.stepAlongPath(10);
  EXPECT_NEAR(nav.pathPosition(), 10, 1e-9);
  EXPECT_NEAR(host.crosshair[2], 16, 1e-9);
  EXPECT_TRUE(nav.moving());
  nav.setMode(NavigationPresenter::Mode::GuidedSoft);
  EXPECT_EQ(nav.mode(), NavigationPresenter::Mode::GuidedSoft);
  nav.moveLocal({3, 0, 0});
  EXPECT_GE(nav.clearance()->at(nav.camera().position), nav.minClearanceMm());

  // The autopilot runs on the presenter's timer; the camera rests once it stops.
  nav.setMode(NavigationPresenter::Mode::Planned);
  nav.setSpeed(40);
  nav.toggleAutopilot();
  EXPECT_TRUE(nav.autopilotRunning());
  const double from = nav.pathPosition();
  ASSERT_TRUE(runUntil([&] { return nav.pathPosition() > from + 4; }, 5000));
  nav.toggleAutopilot();
  EXPECT_FALSE(nav.autopilotRunning());
  EXPECT_TRUE(runUntil([&] { return !nav.moving(); }, 2000));

  // A device driving into the wall in manual flight: stopped there, and told once a second as
  // driveRefused (a status-bar line), not failed (a message box).
  int refused = 0, failures = 0;
  QObject::connect(&nav, &NavigationPresenter::driveRefused, [&](const QString&) { ++refused; });
  QObject::connect(&nav, &NavigationPresenter::failed, [&](const QString&) { ++failures; });
  nav.setMode(NavigationPresenter::Mode::Manual);
  for (int i = 0; i < 40; ++i) nav.drive({40, 0, 0}, {0, 0, 0}, 0.05);
  EXPECT_GE(nav.clearance()->at(nav.camera().position), nav.minClearanceMm());
  EXPECT_EQ(refused, 1);
  EXPECT_EQ(failures, 0);
  nav.setMode(NavigationPresenter::Mode::Planned);

  // Closing the study forgets the path and all that went with it.
  study.clear();
  EXPECT_EQ(nav.path(), nullptr);
  EXPECT_EQ(nav.frames(), nullptr);
  EXPECT_EQ(nav.clearance(), nullptr);
  EXPECT_EQ(nav.surface(), nullptr);
  EXPECT_EQ(nav.lumen(), nullptr);
  EXPECT_FALSE(nav.canPrepare());
}
