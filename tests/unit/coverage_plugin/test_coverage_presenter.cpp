// The live coverage's presenter without a display: a study with a tube's surface (the coverage
// logic's phantom, with an annular fold) and a straight path along it, a NavigationPosition
// standing for the endoscope, and jobs started at once. Poses published grow the seen area (the
// passes on the worker thread, the item's notifications throttled), the patches are listed
// largest first and add up to the unseen area, a selected patch asks the camera to its view,
// reviewed marks, reset and the fly-through's result are undo steps, the session's state comes
// back (and a surface of another triangle count refuses it), a surface removed takes its coverage
// with it (and an undo brings both back), and a study closed meanwhile is forgotten.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QJsonDocument>
#include <cmath>

#include "../coverage/CoveragePhantoms.h"
#include "CoveragePresenter.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/StudyCommands.h"

using namespace viren;

namespace {

QCoreApplication& app() {
  static int argc = 1;
  static char name[] = "viren_coverage_plugin_tests";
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
  while (!done() && t.elapsed() < 20000) QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  return done();
}

coverage::test::TubeSpec foldedTube() {
  coverage::test::TubeSpec s;
  s.fold = true;
  return s;
}

/// The tube's mesh, built once per spacing (the slowest part of a test).
vtkSmartPointer<vtkPolyData> tubeMesh(double spacing) {
  static std::map<double, vtkSmartPointer<vtkPolyData>> meshes;
  auto& m = meshes[spacing];
  if (!m)
    m = surface::extractSurface(
            coverage::test::tubeMask(foldedTube(), coverage::test::Grid::Isotropic, spacing))
            .mesh;
  return m;
}

struct Fixture {
  Study study;
  NavigationPosition navigation;
  CoveragePresenter::RunJob runJob = [this](BackgroundJob* job) {
    ++jobsRun;
    job->setParent(&study);  // owned, as the main window owns its job
    job->start();
  };
  int jobsRun = 0;
  ItemId surfaceId = 0, pathId = 0;
  std::vector<Vec3> path = coverage::test::axisPath(foldedTube());

  explicit Fixture(double spacing = 0.5) {
    app();
    auto mesh = tubeMesh(spacing);
    surfaceId = study.addItem(std::make_shared<SurfaceItem>(mesh, 0.0, 0.0));
    PathData d;
    d.pointsMm = path;
    d.surfaceId = surfaceId;
    pathId = study.addItem(std::make_shared<PathItem>(d));
  }
  /// The camera at arc length s looking along the path (+z) or back (-z).
  void fly(double s, int direction = 1, double fov = 90) {
    CameraPose pose;
    pose.positionMm = {0, 0, path.front()[2] + s};
    pose.forward = {0, 0, static_cast<double>(direction)};
    pose.up = {0, 1, 0};
    pose.fieldOfViewDeg = fov;
    navigation.publishCamera(pose);
    navigation.publish(pathId, s, pose.positionMm);
  }
};

bool idle(const CoveragePresenter& p) { return p.passesPending() == 0; }

}  // namespace

TEST(CoveragePresenter, SaysWhatIsMissingUntilTheWallIsReady) {
  Fixture f;
  CoveragePresenter p(f.study, f.navigation, f.runJob);
  EXPECT_FALSE(p.ready());
  EXPECT_TRUE(p.hint().startsWith("No path flown")) << p.hint().toStdString();
  f.fly(0);
  EXPECT_EQ(p.pathItem(), f.pathId);
  EXPECT_EQ(p.surfaceItem(), f.surfaceId);
  ASSERT_TRUE(waitFor([&] { return p.ready(); }));
  EXPECT_TRUE(p.hint().isEmpty());
  ASSERT_NE(p.item(), nullptr);
  EXPECT_EQ(p.item()->surfaceId(), f.surfaceId);
  EXPECT_EQ(p.item()->provenance().sources, std::vector<ItemId>{f.surfaceId});
  EXPECT_EQ(coverageOfSurface(f.study, f.surfaceId), p.item());
  EXPECT_GT(p.wallAreaMm2(), 2 * M_PI * 10 * 50);  // the tube's side alone is 3770 mm2
  // Derived data: no undo step.
  EXPECT_FALSE(f.study.undoStack().canUndo());
  // A path without a surface.
  PathData bare;
  bare.pointsMm = f.path;
  const ItemId other = f.study.addItem(std::make_shared<PathItem>(bare));
  f.navigation.publish(other, 0, {0, 0, 0});
  EXPECT_FALSE(p.ready());
  EXPECT_TRUE(p.hint().contains("not prepared")) << p.hint().toStdString();
}

TEST(CoveragePresenter, PosesPublishedGrowTheSeenAreaWithThrottledNotifications) {
  Fixture f;
  CoveragePresenter p(f.study, f.navigation, f.runJob);
  f.fly(0);
  ASSERT_TRUE(waitFor([&] { return p.ready() && idle(p) && p.frames() > 0; }));
  const double first = p.seenPercent();
  EXPECT_GT(first, 1);
  int notifications = 0;
  QObject::connect(&f.study, &Study::itemChanged, [&](ItemId id) {
    if (id == p.item()->id()) ++notifications;
  });
  // A fast flight: poses far quicker than the passes; the latest waits, the rest are dropped.
  QElapsedTimer t;
  t.start();
  for (double s = 1; s <= 28; s += 0.5) {
    f.fly(s);
    EXPECT_LE(p.passesPending(), 2);  // one running, one waiting
    QCoreApplication::processEvents();
  }
  ASSERT_TRUE(waitFor([&] { return idle(p); }));
  QCoreApplication::processEvents(QEventLoop::AllEvents, 400);
  waitFor([&] { return notifications > 0 && t.elapsed() > 600; });
  EXPECT_GT(p.seenPercent(), first + 10);
  EXPECT_GE(p.frames(), 2);
  EXPECT_LE(notifications, t.elapsed() / 250 + 2) << "over " << t.elapsed() << " ms";
  // The item's numbers are the presenter's.
  const auto& states = p.item()->states();
  double seen = 0;
  for (std::size_t i = 0; i < states.size(); ++i)
    if (states[i] == CoverageItem::kSeen) seen += p.renderer()->wall().areaMm2[i];
  EXPECT_NEAR(seen, p.seenAreaMm2(), 1e-6 * seen);
  // ... and the item's own (what the report shows).
  EXPECT_NEAR(p.item()->seenAreaMm2(), p.seenAreaMm2(), 1e-6 * seen);
  EXPECT_NEAR(p.item()->seenPercent(), p.seenPercent(), 1e-9);
  // Turning on the spot is a new view too.
  const double before = p.seenPercent();
  const int frames = p.frames();
  f.fly(28, -1);
  ASSERT_TRUE(waitFor([&] { return idle(p) && p.frames() > frames; }));
  EXPECT_GT(p.seenPercent(), before);
  // Live off: moves are ignored.
  p.setLive(false);
  const int off = p.frames();
  f.fly(10, -1);
  QCoreApplication::processEvents(QEventLoop::AllEvents, 100);
  ASSERT_TRUE(waitFor([&] { return idle(p); }));
  EXPECT_EQ(p.frames(), off);
  EXPECT_FALSE(f.study.undoStack().canUndo());  // live marking is no undo step
}

TEST(CoveragePresenter, PatchesLargestFirstSelectFliesThereAndReviewedIsUndoable) {
  Fixture f;
  CoveragePresenter p(f.study, f.navigation, f.runJob);
  p.setRestDelayMs(50);
  p.setBestViewCount(3);  // the views of the largest three
  for (double s = 0; s <= 30; s += 3) {
    f.fly(s);
    ASSERT_TRUE(waitFor([&] { return p.ready() && idle(p); }));
  }
  // The flight rests: the patches come on their own.
  ASSERT_TRUE(waitFor([&] { return p.patchCount() > 0 && !p.patchesComputing(); }));
  EXPECT_FALSE(p.patchesStale());
  double sum = 0;
  for (int i = 0; i < p.patchCount(); ++i) {
    const auto& patch = p.patches()[static_cast<std::size_t>(i)].patch;
    sum += patch.areaMm2;
    if (i > 0) {
      EXPECT_LE(patch.areaMm2, p.patches()[static_cast<std::size_t>(i - 1)].patch.areaMm2);
    }
  }
  EXPECT_NEAR(sum, p.wallAreaMm2() - p.seenAreaMm2(), 1e-6 * p.wallAreaMm2());
  const coverage::Patch& biggest = p.patches().front().patch;
  ASSERT_TRUE(biggest.hasView);
  // Select: the camera is asked to the patch's view.
  int requests = 0;
  CameraPose asked;
  double askedS = -1;
  QObject::connect(&f.navigation, &NavigationPosition::poseRequested,
                   [&](qulonglong path, double s, const CameraPose& pose) {
                     ++requests;
                     EXPECT_EQ(path, f.pathId);
                     askedS = s;
                     asked = pose;
                   });
  p.selectPatch(0);
  EXPECT_EQ(p.selectedPatch(), 0);
  ASSERT_EQ(requests, 1);
  EXPECT_EQ(asked, biggest.view);
  EXPECT_DOUBLE_EQ(askedS, biggest.viewArcMm);
  // Reviewed: an undo step; the patch is flagged, its area counted as reviewed.
  p.markReviewed(0);
  EXPECT_TRUE(p.patches().front().reviewed);
  EXPECT_NEAR(p.reviewedAreaMm2(), biggest.areaMm2, 1e-9 * biggest.areaMm2 + 1e-9);
  EXPECT_EQ(f.study.undoStack().undoText(), "Mark patch reviewed");
  if (p.patchCount() > 1) {
    EXPECT_EQ(p.selectNextUnreviewed(), 1);
    EXPECT_EQ(requests, p.patches()[1].patch.hasView ? 2 : 1);
  }
  f.study.undoStack().undo();
  EXPECT_FALSE(p.patches().front().reviewed);
  EXPECT_EQ(p.reviewedAreaMm2(), 0);
  f.study.undoStack().redo();
  EXPECT_TRUE(p.patches().front().reviewed);
  // Flying the patch's view sees (part of) it: seen beats reviewed.
  const double reviewed = p.reviewedAreaMm2();
  const CameraPose& v = biggest.view;
  f.navigation.publishCamera(v);
  f.navigation.publish(f.pathId, biggest.viewArcMm, v.positionMm);
  ASSERT_TRUE(waitFor([&] { return idle(p); }));
  QCoreApplication::processEvents(QEventLoop::AllEvents, 300);
  EXPECT_LT(p.reviewedAreaMm2(), reviewed);
}

TEST(CoveragePresenter, ResetAndTheFlightResultAreUndoSteps) {
  Fixture f;
  CoveragePresenter p(f.study, f.navigation, f.runJob);
  f.fly(5);
  ASSERT_TRUE(waitFor([&] { return p.ready() && idle(p) && p.frames() > 0; }));
  const double seen = p.seenAreaMm2();
  const std::vector<std::uint8_t> states = p.item()->states();
  EXPECT_GT(seen, 0);
  p.reset();
  EXPECT_EQ(p.seenAreaMm2(), 0);
  EXPECT_EQ(p.frames(), 0);
  EXPECT_EQ(f.study.undoStack().undoText(), "Reset coverage");
  f.study.undoStack().undo();
  EXPECT_DOUBLE_EQ(p.seenAreaMm2(), seen);
  EXPECT_EQ(p.item()->states(), states);
  // The automatic fly-through, both ways: through the job slot, its result one undo step, its
  // patches with their views at once.
  coverage::FlightOptions o;
  o.directions = coverage::Directions::Both;
  o.size = 64;
  o.stepMm = 2;
  o.maxPatchViews = 3;
  ASSERT_TRUE(p.runFlight(o));
  EXPECT_EQ(f.jobsRun, 1);
  EXPECT_FALSE(p.runFlight(o));  // one at a time
  ASSERT_TRUE(waitFor([&] { return !p.flightRunning(); }));
  EXPECT_EQ(f.study.undoStack().undoText(), "Automatic fly-through coverage");
  EXPECT_GT(p.seenPercent(), 90);
  EXPECT_GT(p.seenAreaMm2(), seen);
  EXPECT_NE(p.item()->flown().find("automatic fly-through both"), std::string::npos);
  EXPECT_GT(p.patchCount(), 0);
  EXPECT_FALSE(p.patchesStale());
  f.study.undoStack().undo();
  EXPECT_DOUBLE_EQ(p.seenAreaMm2(), seen);
}

TEST(CoveragePresenter, SessionStateComesBackOnASurfaceOfTheSameTriangleCount) {
  QJsonObject saved;
  std::vector<std::uint8_t> states;
  ItemId savedPath = 0;
  {
    Fixture f;
    CoveragePresenter p(f.study, f.navigation, f.runJob);
    EXPECT_TRUE(p.saveState().isEmpty());  // nothing yet
    f.fly(10);
    ASSERT_TRUE(waitFor([&] { return p.ready() && idle(p) && p.frames() > 0; }));
    p.item()->states()[0] = CoverageItem::kReviewed;
    states = p.item()->states();
    // Through JSON text, as the session's manifest keeps it.
    saved = QJsonDocument::fromJson(QJsonDocument(p.saveState()).toJson()).object();
    savedPath = f.pathId;
    EXPECT_LT(saved.value("states").toString().size(), static_cast<int>(states.size()) / 4);
  }
  {
    Fixture f;  // the same items again, under ids of the new study
    CoveragePresenter p(f.study, f.navigation, f.runJob);
    int warnings = 0;
    QObject::connect(&p, &CoveragePresenter::warning, [&] { ++warnings; });
    p.restoreState(saved, {{savedPath, f.pathId}});
    f.fly(0);
    ASSERT_TRUE(waitFor([&] { return p.ready() && idle(p); }));
    // The restored states, and the pass of the new camera on top.
    std::size_t lost = 0;
    for (std::size_t i = 0; i < states.size(); ++i)
      if (states[i] != CoverageItem::kUnseen && p.item()->states()[i] != states[i]) ++lost;
    EXPECT_EQ(lost, 0u);
    EXPECT_EQ(p.item()->states()[0] != CoverageItem::kUnseen, true);
    EXPECT_EQ(warnings, 0);
    // A path id the session does not know: ignored.
    p.restoreState(saved, {});
    EXPECT_EQ(warnings, 0);
  }
  {
    Fixture f(0.75);  // another mesh of the tube: another triangle count
    CoveragePresenter p(f.study, f.navigation, f.runJob);
    QString warning;
    QObject::connect(&p, &CoveragePresenter::warning, [&](const QString& m) { warning = m; });
    p.restoreState(saved, {{savedPath, f.pathId}});
    f.fly(0);
    ASSERT_TRUE(waitFor([&] { return p.ready() && !warning.isEmpty(); }));
    EXPECT_TRUE(warning.contains("not restored")) << warning.toStdString();
    // Damaged bytes: said, never applied.
    QJsonObject bad = saved;
    bad["states"] = "AAAA";
    warning.clear();
    p.restoreState(bad, {{savedPath, f.pathId}});
    EXPECT_TRUE(warning.contains("damaged")) << warning.toStdString();
  }
}

TEST(CoveragePresenter, StudyClosedMeanwhileIsForgotten) {
  Fixture f;
  CoveragePresenter p(f.study, f.navigation, f.runJob);
  f.fly(0);
  ASSERT_TRUE(waitFor([&] { return p.ready(); }));
  for (double s = 0; s < 20; s += 2) f.fly(s);  // passes in flight
  coverage::FlightOptions o;
  o.size = 64;
  ASSERT_TRUE(p.runFlight(o));
  f.study.clear();
  EXPECT_FALSE(p.ready());
  EXPECT_EQ(p.item(), nullptr);
  EXPECT_EQ(p.patchCount(), 0);
  EXPECT_EQ(p.seenAreaMm2(), 0);
  f.navigation.clear();
  EXPECT_TRUE(p.hint().startsWith("No path flown"));
  ASSERT_TRUE(waitFor([&] { return idle(p) && !p.flightRunning(); }));
  EXPECT_FALSE(f.study.undoStack().canUndo());
  EXPECT_TRUE(f.study.items().empty());
  // Its surface deleted from a study that stays: no coverage until it is back.
  Fixture g;
  CoveragePresenter q(g.study, g.navigation, g.runJob);
  g.fly(0);
  ASSERT_TRUE(waitFor([&] { return q.ready(); }));
  g.fly(4);
  ASSERT_TRUE(waitFor([&] { return idle(q) && q.frames() > 0; }));
  const auto states = q.item()->states();
  // Removed as a centerline's replacement is (undoably): its coverage leaves with it...
  g.study.undoStack().push(makeRemoveItemCommand(g.study, g.surfaceId));
  EXPECT_FALSE(q.ready());
  EXPECT_TRUE(g.study.itemsOf<CoverageItem>().empty());
  // ... and comes back with it.
  g.study.undoStack().undo();
  ASSERT_EQ(g.study.itemsOf<CoverageItem>().size(), 1u);
  ASSERT_TRUE(waitFor([&] { return q.ready() && idle(q); }));
  EXPECT_EQ(q.item(), g.study.itemsOf<CoverageItem>().front());
  std::size_t lost = 0;
  for (std::size_t i = 0; i < states.size(); ++i)
    lost += states[i] == CoverageItem::kSeen && q.item()->states()[i] != CoverageItem::kSeen;
  EXPECT_EQ(lost, 0u);
  g.study.removeItem(g.surfaceId);
  EXPECT_FALSE(q.ready());
}
