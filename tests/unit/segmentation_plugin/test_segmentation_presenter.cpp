// The Segmentation pane's presenter and the label map loader its plugin registers, without a
// display or a main window: seeds placed and undone, region growing in the background committed
// as one undoable edit, a job of a closed study committing nothing, and "labelmap" loading a
// seg.nrrd (segment names kept) in the background, undoably, refusing another grid.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>

#include "LabelMapLoader.h"
#include "SegmentationPresenter.h"
#include "SegmentationViewModel.h"
#include "TestData.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Study.h"
#include "viren/seg/LabelMapIO.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

using namespace viren;

namespace {

QCoreApplication& app() {
  static int argc = 1;
  static char name[] = "viren_segmentation_plugin_tests";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* a = QCoreApplication::instance() ? QCoreApplication::instance()
                                                            : new QCoreApplication(argc, argv);
  return *a;
}

class FakeView : public SegmentationViewModel {
 public:
  int redraws = 0, jobs = 0;
  bool preview = false;
  void labelsChanged() override { ++redraws; }
  void setThresholdPreview(bool on, double, double) override { preview = on; }
  void runJob(BackgroundJob* job) override {
    QObject::connect(job, &BackgroundJob::finished, job, &QObject::deleteLater);
    ++jobs;
    job->start();
  }
};

/// Waits until no job runs (the event loop delivers their ends).
void waitForJobs() {
  QElapsedTimer t;
  t.start();
  while (BackgroundJob::runningCount() > 0 && t.elapsed() < 60000)
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  QCoreApplication::processEvents();
}

/// 0 HU with an air cylinder (-1000 HU, radius 4 mm) along z: 20 x 20 x 12 voxels of 1 mm.
std::shared_ptr<Volume> airCylinder() {
  ImageGeometry g;
  g.dimensions = {20, 20, 12};
  g.origin = {-9.5, -9.5, 0};
  auto v = std::make_shared<Volume>(g, ScalarType::Int16);
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) {
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        v->dataAs<std::int16_t>()[(k * 20 + j) * 20 + i] =
            w[0] * w[0] + w[1] * w[1] <= 16 ? -1000 : 0;
      }
  return v;
}

struct Fixture {
  Study study;
  FakeView view;
  ItemId ct = 0;
  std::unique_ptr<SegmentationPresenter> presenter;
  Fixture() {
    app();
    auto item = std::make_shared<VolumeItem>(airCylinder());
    item->setName("CT");
    ct = study.addItem(item);
    presenter = std::make_unique<SegmentationPresenter>(study, view);
  }
};

}  // namespace

TEST(SegmentationPresenter, SeedsGrowUndoRedo) {
  Fixture f;
  GrowSettings g;
  g.lower = -1100;
  g.upper = -900;
  QString failure;
  QObject::connect(f.presenter.get(), &SegmentationPresenter::failed,
                   [&](const QString&, const QString& m) { failure = m; });
  f.presenter->grow(g);  // no seeds yet
  EXPECT_TRUE(failure.contains("seed")) << failure.toStdString();
  EXPECT_EQ(f.view.jobs, 0);

  f.presenter->setSeedPoints({{0.5, 0.5, 5}}, "Place seed");
  ASSERT_NE(f.presenter->seeds(false), nullptr);
  EXPECT_EQ(f.presenter->seeds(false)->points().size(), 1u);
  EXPECT_EQ(f.study.sourceVolumeOf(f.presenter->seeds(false)->id()), f.ct);

  QString committed;
  QObject::connect(f.presenter.get(), &SegmentationPresenter::committed,
                   [&](const QString& t) { committed = t; });
  f.presenter->grow(g);
  EXPECT_TRUE(f.presenter->isRunning());
  waitForJobs();
  EXPECT_FALSE(f.presenter->isRunning());
  EXPECT_EQ(committed, "Region growing");
  // The cylinder: 12 slices of the disc of radius 4 mm (52 voxel centres).
  const std::int64_t grown = f.presenter->currentLabelVoxels();
  EXPECT_EQ(grown, 12 * 52);
  EXPECT_DOUBLE_EQ(f.presenter->currentLabelMl(), grown / 1000.0);
  EXPECT_EQ(f.study.undoStack().undoText(), "Region growing");

  f.study.undoStack().undo();
  EXPECT_EQ(f.presenter->currentLabelVoxels(), 0);
  f.study.undoStack().redo();
  EXPECT_EQ(f.presenter->currentLabelVoxels(), grown);
  // Back to before the seed: the undo history holds seed list, seed, label map and growing.
  while (f.study.undoStack().canUndo()) f.study.undoStack().undo();
  EXPECT_EQ(f.presenter->seeds(false), nullptr);
  EXPECT_EQ(f.presenter->labelMap(false), nullptr);
}

TEST(SegmentationPresenter, AJobOfAClosedStudyCommitsNothing) {
  Fixture f;
  f.presenter->setSeedPoints({{0.5, 0.5, 5}}, "Place seed");
  GrowSettings g;
  g.lower = -1100;
  g.upper = -900;
  f.presenter->grow(g);
  ASSERT_TRUE(f.presenter->isRunning());
  f.study.clear();
  EXPECT_FALSE(f.presenter->isRunning());
  waitForJobs();
  EXPECT_TRUE(f.study.items().empty());
  EXPECT_FALSE(f.study.undoStack().canUndo());
}

TEST(LabelMapLoader, LoadsSegNrrdInTheBackgroundUndoably) {
  Fixture f;
  const auto dir = test::scratchDir("labelmap_loader");
  const auto ct = f.study.itemAs<VolumeItem>(f.ct)->volume();
  Volume labels(ct->geometry(), ScalarType::UInt8);
  for (std::int64_t i = 0; i < 200; ++i) labels.dataAs<std::uint8_t>()[i] = 2;
  const std::string file = (dir / "airway.seg.nrrd").string();
  seg::saveLabelMap(labels, {{2, "Airway", {0.1, 0.8, 0.2}}}, file);

  // The loader as the plugin registers it, called as the workstation calls it.
  SliceViewerModel viewer;
  ModuleContext modules;
  PaneRegistry panes;
  ActionRegistry actions;
  ToolRegistry tools;
  ItemLoaderRegistry loaders;
  UiContext ui{f.study,  viewer, modules, panes,
               actions,  tools,  nullptr, [&](BackgroundJob* j) { f.view.runJob(j); },
               &loaders, nullptr};
  const auto loader = makeLabelMapLoader();
  EXPECT_EQ(loader->option, "labelmap");
  EXPECT_LT(loader->order, 20);  // before the paths
  bool done = false, ok = false;
  QString error;
  loader->load(ui, QString::fromStdString(file), [&](bool o, const QString& e) {
    done = true;
    ok = o;
    error = e;
  });
  EXPECT_FALSE(done);  // in the background
  waitForJobs();
  ASSERT_TRUE(done);
  ASSERT_TRUE(ok) << error.toStdString();
  const auto maps = f.study.itemsOf<LabelMapItem>();
  ASSERT_EQ(maps.size(), 1u);
  ASSERT_NE(maps[0]->label(2), nullptr);
  EXPECT_EQ(maps[0]->label(2)->name, "Airway");  // the seg.nrrd segment name kept
  // Colours rounded, not truncated: 0.1 * 255 = 25.5 is 26 (truncation gave 25).
  EXPECT_EQ(maps[0]->label(2)->color, (std::array<std::uint8_t, 3>{26, 204, 51}));
  EXPECT_EQ(maps[0]->name(), "airway.seg.nrrd");
  EXPECT_EQ(maps[0]->provenance().sources, (std::vector<ItemId>{f.ct}));
  EXPECT_EQ(f.study.undoStack().undoText(), "Load label map");
  f.study.undoStack().undo();
  EXPECT_TRUE(f.study.itemsOf<LabelMapItem>().empty());

  // Another grid: refused with the reason, nothing added.
  ImageGeometry other = ct->geometry();
  other.dimensions = {10, 10, 10};
  const std::string wrong = (dir / "wrong.seg.nrrd").string();
  seg::saveLabelMap(Volume(other, ScalarType::UInt8), {}, wrong);
  done = false;
  loader->load(ui, QString::fromStdString(wrong), [&](bool o, const QString& e) {
    done = true;
    ok = o;
    error = e;
  });
  waitForJobs();
  ASSERT_TRUE(done);
  EXPECT_FALSE(ok);
  EXPECT_TRUE(error.contains("grid differs")) << error.toStdString();
  EXPECT_TRUE(f.study.itemsOf<LabelMapItem>().empty());
}
