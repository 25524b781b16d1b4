// The analysis panes' presenter without a display: a study with the stenosis tube (CT, lumen,
// path), a NavigationPosition standing for the camera, and jobs started at once. What the panes
// say without a path or lumen, the profile's job and its numbers, the threshold regrading the
// stenoses, the position following the camera and asking it to move, the cross-section and its
// plane image, the CPR (synchronous and in the background), and a study closed meanwhile.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <cmath>

#include "AnalysisPresenter.h"
#include "StenosisTube.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/Study.h"

using namespace viren;

namespace {

QCoreApplication& app() {
  static int argc = 1;
  static char name[] = "viren_measurement_plugin_tests";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* a = QCoreApplication::instance() ? QCoreApplication::instance()
                                                            : new QCoreApplication(argc, argv);
  return *a;
}

/// Processes events until `done` or 20 s.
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
  int jobsRun = 0;
  AnalysisPresenter::RunJob runJob = [this](BackgroundJob* job) {
    ++jobsRun;
    job->setParent(&study);  // owned, as the main window owns its job
    job->start();
  };
  ItemId volumeId = 0, lumenId = 0, pathId = 0;

  Fixture() {
    app();
    volumeId = study.addItem(std::make_shared<VolumeItem>(tube.ct));
    study.setActiveVolume(volumeId);
  }
  void addLumenAndPath(bool withLumen = true) {
    PathData d = test::StenosisTube::path();
    if (withLumen) {
      lumenId = study.addItem(std::make_shared<LumenItem>(tube.lumen, LumenParameters{}));
      d.lumenId = lumenId;
    }
    pathId = study.addItem(std::make_shared<PathItem>(std::move(d)));
  }
};

}  // namespace

TEST(AnalysisPresenter, SaysWhatIsMissing) {
  Fixture f;
  AnalysisPresenter p(f.study, f.navigation, f.runJob);
  EXPECT_TRUE(p.hint().startsWith("No path yet")) << p.hint().toStdString();
  f.addLumenAndPath(false);
  EXPECT_EQ(p.pathItem(), f.pathId);
  EXPECT_TRUE(p.hint().startsWith("The path has no lumen yet")) << p.hint().toStdString();
  EXPECT_FALSE(p.computing());  // nothing to compute the profile on
  EXPECT_EQ(p.section(), nullptr);
  // The CPR needs no lumen: the volume along the path.
  ASSERT_NE(p.cpr(), nullptr);
  EXPECT_GT(p.cpr()->rows, 0);
}

TEST(AnalysisPresenter, ProfileOfTheTubeWithItsStenosis) {
  Fixture f;
  AnalysisPresenter p(f.study, f.navigation, f.runJob);
  f.addLumenAndPath();
  EXPECT_TRUE(p.hint().isEmpty());
  // Started on its own for the new path, as a job of its own (not the workstation's slot).
  EXPECT_TRUE(p.computing());
  EXPECT_EQ(f.jobsRun, 0);
  ASSERT_TRUE(waitFor([&] { return p.profile() != nullptr; }));
  EXPECT_FALSE(p.computing());
  // Compute (the button) goes through the workstation's job slot.
  p.computeProfile();
  EXPECT_EQ(f.jobsRun, 1);
  ASSERT_TRUE(waitFor([&] { return !p.computing(); }));
  ASSERT_NE(p.profile(), nullptr);
  const measure::LumenProfile& pr = *p.profile();
  EXPECT_NEAR(pr.lengthMm, test::StenosisTube::kLengthMm, 1e-6);
  EXPECT_EQ(pr.samples.size(), 81u);
  for (const auto& s : pr.samples)
    if (s.sMm >= 5 && s.sMm <= 30) {
      EXPECT_NEAR(s.section.equivalentDiameterMm, 12.0, 0.35) << "s = " << s.sMm;
      EXPECT_NEAR(s.section.areaMm2, 36 * M_PI, 6.0) << "s = " << s.sMm;
    }
  ASSERT_EQ(pr.stenoses.size(), 1u);
  EXPECT_NEAR(pr.stenoses[0].sMm, test::StenosisTube::kNarrowS, 1.0);
  EXPECT_NEAR(pr.stenoses[0].diameterStenosisPercent, 50, 5);
  EXPECT_NEAR(pr.stenoses[0].areaStenosisPercent, 75, 5);
  // A threshold above the narrowing grades it away without a new job.
  p.setMinStenosisPercent(60);
  EXPECT_TRUE(p.profile()->stenoses.empty());
  EXPECT_EQ(f.jobsRun, 1);
  // A new step computes again (on its own).
  p.setStepMm(2);
  EXPECT_TRUE(p.computing());
  ASSERT_TRUE(waitFor([&] { return p.profile() && p.profile()->samples.size() == 41u; }));
}

TEST(AnalysisPresenter, PositionFollowsTheCameraAndAsksItToMove) {
  Fixture f;
  AnalysisPresenter p(f.study, f.navigation, f.runJob);
  f.addLumenAndPath();
  double requested = -1;
  qulonglong requestedPath = 0;
  QObject::connect(&f.navigation, &NavigationPosition::moveRequested,
                   [&](qulonglong path, double s) {
                     requestedPath = path;
                     requested = s;
                   });
  // The camera at s = 20 (what the navigation publishes): the section follows.
  f.navigation.publish(f.pathId, 20, {0, 0, -20});
  EXPECT_DOUBLE_EQ(p.positionMm(), 20);
  ASSERT_NE(p.section(), nullptr);
  EXPECT_NEAR(p.section()->pointMm[2], -20, 1e-6);
  EXPECT_NEAR(p.section()->areaMm2, 36 * M_PI, 6.0);
  // At the narrowing: a quarter of the area.
  p.setPosition(50);
  EXPECT_EQ(requestedPath, f.pathId);
  EXPECT_DOUBLE_EQ(requested, 50);
  EXPECT_NEAR(p.section()->equivalentDiameterMm, 6.0, 0.4);
  // Clamped to the path.
  p.setPosition(500);
  EXPECT_DOUBLE_EQ(p.positionMm(), 80);
  // The plane image: lumen (-1000 HU) at the centre, tissue (40 HU) 15 mm out.
  p.setPosition(20);
  const PlaneImage img = p.sectionImage(15, 61);
  ASSERT_EQ(img.size, 61);
  EXPECT_NEAR(img.at(30, 30), -1000, 1);
  EXPECT_NEAR(img.at(0, 30), 40, 1);
  EXPECT_NEAR(img.at(30, 60), 40, 1);
}

TEST(AnalysisPresenter, CprInTheBackgroundWhenLarge) {
  Fixture f;
  AnalysisPresenter p(f.study, f.navigation, f.runJob);
  f.addLumenAndPath();
  ASSERT_NE(p.cpr(), nullptr);  // 101 x 76 pixels: at once
  const measure::CprImage& small = *p.cpr();
  const int centre = static_cast<int>(std::lround(small.pathColumn[10]));
  EXPECT_NEAR(small.pathColumn[10], (small.columns - 1) / 2.0, 0.51);
  EXPECT_NEAR(small.at(centre, 10), -1000, 1);
  EXPECT_NEAR(small.at(0, 10), 40, 1);
  // A fine spacing: more pixels than the GUI thread computes; a job with progress.
  measure::CprOptions o = p.cprOptions();
  o.spacingMm = 0.05;
  o.widthMm = 40;
  bool sawJob = false;
  QObject::connect(&p, &AnalysisPresenter::cprComputingChanged, [&](bool on) { sawJob |= on; });
  p.setCprOptions(o);
  EXPECT_TRUE(sawJob);
  EXPECT_TRUE(p.cprComputing());
  ASSERT_TRUE(waitFor([&] { return !p.cprComputing(); }));
  ASSERT_NE(p.cpr(), nullptr);
  EXPECT_NEAR(p.cpr()->spacingMm, 0.05, 1e-9);
  // Canceled: the earlier image stays, no failure.
  o.angleDeg = 90;
  o.spacingMm = 0.02;  // 8 million pixels: still running when canceled
  QString failure;
  QObject::connect(&p, &AnalysisPresenter::failed, [&](const QString& m) { failure = m; });
  p.setCprOptions(o);
  ASSERT_TRUE(p.cprComputing());
  p.cancelCpr();
  ASSERT_TRUE(waitFor([&] { return !p.cprComputing(); }));
  EXPECT_TRUE(failure.isEmpty()) << failure.toStdString();
  EXPECT_NEAR(p.cpr()->angleDeg, 0, 1e-9);
}

TEST(AnalysisPresenter, StudyClosedForgetsEverything) {
  Fixture f;
  AnalysisPresenter p(f.study, f.navigation, f.runJob);
  f.addLumenAndPath();
  f.study.clear();
  EXPECT_EQ(p.pathItem(), 0u);
  EXPECT_EQ(p.profile(), nullptr);
  EXPECT_EQ(p.cpr(), nullptr);
  EXPECT_EQ(p.section(), nullptr);
  // The profile job that ran for the closed study reports nothing.
  waitFor([] { return BackgroundJob::runningCount() == 0; });
  EXPECT_EQ(p.profile(), nullptr);
}
