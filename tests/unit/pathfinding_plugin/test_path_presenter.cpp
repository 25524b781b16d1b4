// The Centerline pane's presenter without a display: a fake PathViewModel (crosshair, markers,
// job slot) and a study with a tube's label map. Start and target from the crosshair, compute in
// the background, the result published as lumen + surface + path in one undo step (provenance,
// ids, the numbers the panes show), undo/redo with the same ids, a recomputation replacing the
// published items undoably, several volumes (only the active one's masks and seeds), and a study
// closed while a job runs.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <map>

#include "PathPresenter.h"
#include "PathViewModel.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/LabelMap.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"

using namespace viren;

namespace {

QCoreApplication& app() {
  static int argc = 1;
  static char name[] = "viren_pathfinding_plugin_tests";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* a = QCoreApplication::instance() ? QCoreApplication::instance()
                                                            : new QCoreApplication(argc, argv);
  return *a;
}

/// The slice viewer as the presenter sees it: a crosshair, the markers by id, jobs started at once.
class FakeView : public PathViewModel {
 public:
  Vec3 cross{0, 0, 0};
  std::map<QString, PathMarker> markers;
  int jobsStarted = 0;
  bool refuseJobs = false;

  Vec3 crosshair() const override { return cross; }
  void setMarker(PathMarker m) override { markers[m.id] = std::move(m); }
  void removeMarker(const QString& id) override { markers.erase(id); }
  /// The path polylines drawn (one marker per path item, "pathfinding.path/<id>").
  std::size_t pathMarkers() const {
    std::size_t n = 0;
    for (const auto& [id, m] : markers)
      n += id.startsWith(QString(PathPresenter::kPathOverlay) + "/") && m.polyline ? 1 : 0;
    return n;
  }
  void runJob(BackgroundJob* job) override {
    QObject::connect(job, &BackgroundJob::finished, job, &QObject::deleteLater);
    if (refuseJobs) {
      job->refuse("another job runs");
      return;
    }
    ++jobsStarted;
    job->start();
  }
};

/// A tube of radius 5 mm along z (24 x 24 x 40 voxels of 1 x 1 x 1.5 mm) with one enclosed
/// background voxel in its wall region (a cavity the lumen fills).
std::shared_ptr<Volume> tubeMask() {
  ImageGeometry g;
  g.dimensions = {24, 24, 40};
  g.spacing = {1.0, 1.0, 1.5};
  g.origin = {-11.5, -11.5, -29.25};
  auto v = std::make_shared<Volume>(g, ScalarType::UInt8);
  std::uint8_t* m = v->dataAs<std::uint8_t>();
  for (int k = 2; k < 38; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 24; ++i) {
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        m[(std::int64_t(k) * 24 + j) * 24 + i] = w[0] * w[0] + w[1] * w[1] <= 25.0;
      }
  m[(std::int64_t(20) * 24 + 12) * 24 + 15] = 0;  // (3.5, 0.5): inside, off the axis
  return v;
}

struct Fixture {
  Study study;
  ModuleContext modules;
  FakeView view;
  ItemId ct = 0, labels = 0;
  std::unique_ptr<PathPresenter> presenter;

  Fixture() {
    app();
    const auto mask = tubeMask();
    auto ctVolume = std::make_shared<Volume>(mask->geometry(), ScalarType::Int16);
    auto ctItem = std::make_shared<VolumeItem>(ctVolume);
    ctItem->setName("CT");
    ct = study.addItem(ctItem);
    auto lm = std::make_shared<LabelMapItem>(mask);
    lm->setName("airway");
    lm->setProvenance({{ct}, "segment", ""});
    labels = study.addItem(lm);
    presenter = std::make_unique<PathPresenter>(study, modules, view);
  }

  /// Sets start and target through the crosshair, as the pane's buttons do.
  void setEnds(double zStart = -21, double zTarget = 21) {
    view.cross = {0.5, 0.5, zStart};
    presenter->setStartAtCrosshair();
    view.cross = {0.5, 0.5, zTarget};
    presenter->setTargetAtCrosshair();
  }

  /// compute() and wait for the job (the GUI thread's event loop delivers its end).
  bool computeAndWait() {
    presenter->compute();
    QElapsedTimer t;
    t.start();
    while (presenter->isComputing() && t.elapsed() < 60000)
      QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    return !presenter->isComputing();
  }

  double maskMl() const {
    const auto lm = study.itemAs<LabelMapItem>(labels);
    const auto& g = lm->volume()->geometry();
    std::int64_t n = 0;
    for (std::int64_t i = 0; i < g.voxelCount(); ++i) n += lm->volume()->dataAs<std::uint8_t>()[i];
    return n * g.spacing[0] * g.spacing[1] * g.spacing[2] / 1000.0;
  }
};

}  // namespace

TEST(PathPresenter, StartTargetComputePublishUndoRedo) {
  Fixture f;
  EXPECT_EQ(f.presenter->maskItem(), f.labels);
  f.setEnds();
  ASSERT_TRUE(f.presenter->start() && f.presenter->target());
  EXPECT_EQ((*f.presenter->start())[2], -21.0);
  // The end points are drawn over the slices; no path yet.
  EXPECT_EQ(f.view.markers.count(PathPresenter::kStartOverlay), 1u);
  EXPECT_EQ(f.view.markers.at(PathPresenter::kTargetOverlay).label, "T");
  EXPECT_EQ(f.view.pathMarkers(), 0u);

  const std::size_t undoBefore = f.study.undoStack().count();
  ASSERT_TRUE(f.computeAndWait());
  EXPECT_EQ(f.view.jobsStarted, 1);
  ASSERT_NE(f.presenter->result(), nullptr);
  EXPECT_GT(f.presenter->result()->result.path.lengthMm, 35.0);
  EXPECT_EQ(f.view.pathMarkers(), 1u);
  EXPECT_EQ(f.view.markers.count(PathPresenter::kSkeletonOverlay), 1u);

  // One undo step put three items in, referring to each other, with their provenance.
  EXPECT_EQ(f.study.undoStack().count(), undoBefore + 1);
  const PublishedCenterline pub = f.presenter->published();
  const auto lumen = f.study.itemAs<LumenItem>(pub.lumen);
  const auto mesh = f.study.itemAs<SurfaceItem>(pub.surface);
  const auto path = f.study.itemAs<PathItem>(pub.path);
  ASSERT_TRUE(lumen && mesh && path);
  EXPECT_EQ(lumen->provenance().sources, (std::vector<ItemId>{f.labels}));
  // The mask as it was, so that the surface export can tell an edit since.
  const auto labelMap = f.study.itemAs<LabelMapItem>(f.labels);
  EXPECT_NE(lumen->provenance().parameters.find(
                "\"mask_fingerprint\":\"" +
                std::to_string(surface::maskFingerprint(*labelMap->volume())) + "\""),
            std::string::npos)
      << lumen->provenance().parameters;
  EXPECT_EQ(mesh->provenance().sources, (std::vector<ItemId>{pub.lumen}));
  EXPECT_EQ(path->provenance().sources, (std::vector<ItemId>{pub.lumen}));
  EXPECT_EQ(path->data().lumenId, pub.lumen);
  EXPECT_EQ(path->data().surfaceId, pub.surface);
  EXPECT_EQ(path->name(), "Centerline of airway");
  EXPECT_EQ(f.study.sourceVolumeOf(pub.path), f.ct);
  EXPECT_TRUE(f.study.belongsToActiveVolume(pub.surface));
  EXPECT_EQ(path->data().pointsMm.size(), f.presenter->result()->result.path.pointsMm.size());
  // The lumen is the mask with its cavity filled: one voxel (1.5 ul) more than the mask.
  EXPECT_NEAR(lumen->volumeMl() - f.maskMl(), 1.5e-3, 1e-9);
  // The mesh is the one the 3D view shows; it encloses about the lumen's volume.
  EXPECT_EQ(mesh->mesh(), f.presenter->result()->surface.mesh.Get());
  EXPECT_NEAR(mesh->enclosedVolumeMl(), lumen->volumeMl(), 0.1 * lumen->volumeMl());
  EXPECT_GT(mesh->areaMm2(), 0.0);

  // One undo removes the three; redo restores them with the same ids.
  const std::size_t items = f.study.items().size();
  f.study.undoStack().undo();
  EXPECT_EQ(f.study.items().size(), items - 3);
  EXPECT_FALSE(f.study.item(pub.lumen) || f.study.item(pub.surface) || f.study.item(pub.path));
  EXPECT_EQ(f.presenter->published().path, 0u);
  f.study.undoStack().redo();
  EXPECT_EQ(f.study.items().size(), items);
  EXPECT_EQ(f.study.itemAs<PathItem>(pub.path), path);
  EXPECT_EQ(f.study.itemAs<LumenItem>(pub.lumen), lumen);
  EXPECT_EQ(f.study.itemAs<SurfaceItem>(pub.surface), mesh);
  EXPECT_EQ(f.presenter->published().path, pub.path);
}

TEST(PathPresenter, RecomputingReplacesThePublishedItemsUndoably) {
  Fixture f;
  f.setEnds();
  ASSERT_TRUE(f.computeAndWait());
  const PublishedCenterline first = f.presenter->published();
  const std::size_t items = f.study.items().size();
  // A shorter path: the earlier one is replaced in one step, not dropped.
  f.setEnds(-12, 12);
  f.presenter->options().preparation.closeHandlesMm = 1.0;
  ASSERT_TRUE(f.computeAndWait());
  const PublishedCenterline second = f.presenter->published();
  EXPECT_NE(second.path, first.path);
  EXPECT_EQ(f.study.items().size(), items);
  EXPECT_FALSE(f.study.item(first.path) || f.study.item(first.lumen) ||
               f.study.item(first.surface));
  EXPECT_EQ(f.study.itemsOf<PathItem>().size(), 1u);
  EXPECT_EQ(f.study.itemAs<LumenItem>(second.lumen)->parameters().closeMm, 1.0);
  EXPECT_EQ(f.study.undoStack().undoText(), "Replace the centerline of airway");
  // Undo: the first path is back (nothing unsaved is lost), the second gone.
  f.study.undoStack().undo();
  EXPECT_TRUE(f.study.item(first.path) && f.study.item(first.lumen) && f.study.item(first.surface));
  EXPECT_FALSE(f.study.item(second.path));
  EXPECT_EQ(f.study.itemsOf<PathItem>().size(), 1u);
  EXPECT_EQ(f.presenter->published().path, first.path);
  f.study.undoStack().redo();
  EXPECT_EQ(f.presenter->published().path, second.path);
  EXPECT_FALSE(f.study.item(first.path));
}

TEST(PathPresenter, ErrorsArriveAsMessagesNotCrashes) {
  Fixture f;
  QString failure;
  QObject::connect(f.presenter.get(), &PathPresenter::failed,
                   [&](const QString& m) { failure = m; });
  f.presenter->compute();  // no start or target
  EXPECT_TRUE(failure.contains("start and a target")) << failure.toStdString();
  failure.clear();
  f.view.cross = {-10, -10, 0};  // outside the tube
  f.presenter->setStartAtCrosshair();
  f.view.cross = {0.5, 0.5, 20};
  f.presenter->setTargetAtCrosshair();
  ASSERT_TRUE(f.computeAndWait());
  EXPECT_TRUE(failure.contains("start point")) << failure.toStdString();
  EXPECT_EQ(f.presenter->result(), nullptr);
  EXPECT_TRUE(f.study.itemsOf<PathItem>().empty());
  // The main window's slot is busy: said so, nothing started.
  QString notStarted;
  QObject::connect(f.presenter.get(), &PathPresenter::notStarted,
                   [&](const QString& m) { notStarted = m; });
  f.view.refuseJobs = true;
  f.setEnds();
  f.computeAndWait();
  EXPECT_EQ(notStarted, "another job runs");
}

TEST(PathPresenter, OnlyTheActiveVolumesMasksAndSeeds) {
  Fixture f;
  // A second volume on another grid, with its own label map and seeds.
  ImageGeometry g2;
  g2.dimensions = {10, 10, 10};
  auto other = std::make_shared<VolumeItem>(std::make_shared<Volume>(g2, ScalarType::Int16));
  other->setName("MR");
  const ItemId mr = f.study.addItem(other);
  auto lm2 = LabelMapItem::emptyLike(*other->volume());
  lm2->setName("other");
  lm2->setProvenance({{mr}, "new label map", ""});
  const ItemId labels2 = f.study.addItem(lm2);
  auto seeds2 = std::make_shared<SeedsItem>();
  seeds2->points() = {{1, 2, 3}, {4, 5, 6}};
  seeds2->setProvenance({{mr}, "seeds", ""});
  f.study.addItem(seeds2);

  auto ids = [&] {
    std::vector<ItemId> out;
    for (const auto& c : f.presenter->maskChoices()) out.push_back(c.id);
    return out;
  };
  EXPECT_EQ(ids(), (std::vector<ItemId>{f.labels}));
  EXPECT_FALSE(f.presenter->takeSeeds());  // the MR's seeds are not the CT's
  f.study.setActiveVolume(mr);
  EXPECT_EQ(ids(), (std::vector<ItemId>{labels2}));
  EXPECT_EQ(f.presenter->maskItem(), labels2);
  ASSERT_TRUE(f.presenter->takeSeeds());
  EXPECT_EQ(*f.presenter->start(), (Vec3{1, 2, 3}));
  EXPECT_EQ(*f.presenter->target(), (Vec3{4, 5, 6}));
}

TEST(PathPresenter, ClosingTheStudyStopsTheJobAndForgetsEverything) {
  Fixture f;
  f.setEnds();
  ASSERT_TRUE(f.computeAndWait());
  ASSERT_NE(f.presenter->result(), nullptr);
  // A second computation runs while the study is closed: it finishes into nothing.
  f.setEnds(-15, 15);
  f.presenter->compute();
  ASSERT_TRUE(f.presenter->isComputing());
  f.study.clear();
  EXPECT_FALSE(f.presenter->isComputing());
  EXPECT_FALSE(f.presenter->start() || f.presenter->target());
  EXPECT_EQ(f.presenter->result(), nullptr);
  EXPECT_TRUE(f.view.markers.empty());
  EXPECT_EQ(f.presenter->published().path, 0u);
  EXPECT_TRUE(f.presenter->maskChoices().empty());
  // Let the canceled job end: nothing is added to the empty study.
  QElapsedTimer t;
  t.start();
  while (BackgroundJob::runningCount() > 0 && t.elapsed() < 60000)
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  QCoreApplication::processEvents();
  EXPECT_TRUE(f.study.items().empty());
  EXPECT_EQ(f.presenter->result(), nullptr);
}

TEST(PathPresenter, PathsReadIntoTheStudyAreDrawnOverTheSlices) {
  Fixture f;
  PathData d;
  d.pointsMm = {{0, 0, -20}, {0, 0, 0}, {0, 0, 20}};
  auto item = std::make_shared<PathItem>(d);
  item->setProvenance({{f.study.activeVolume()}, "read PATH.json", ""});
  f.study.addItemUndoable(item);
  ASSERT_EQ(f.view.pathMarkers(), 1u) << "a path read from a file is drawn like a computed one";
  const PathMarker& m =
      f.view.markers.at(QString("%1/%2").arg(PathPresenter::kPathOverlay).arg(item->id()));
  EXPECT_EQ(m.points.size(), 3u);
  f.presenter->setShowPath(false);
  EXPECT_EQ(f.view.pathMarkers(), 0u);
  f.presenter->setShowPath(true);
  EXPECT_EQ(f.view.pathMarkers(), 1u);
  f.study.undoStack().undo();
  EXPECT_EQ(f.view.pathMarkers(), 0u) << "the undone path's line goes with it";
}
