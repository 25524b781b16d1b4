/// \file CoveragePresenter.cpp
/// The live part of the coverage: what it follows, the wall's job, the visibility passes on the
/// worker thread and their merge into the CoverageItem. Patches, the automatic fly-through, the
/// undo steps and the session are in CoveragePatchesPresenter.cpp.
#include "CoveragePresenter.h"

#include <condition_variable>
#include <mutex>
#include <thread>

#include <vtkPolyData.h>

#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/nav/PathFrames.h"

namespace viren {

/// The worker thread of the visibility passes: one pass at a time, and of the poses submitted
/// while it runs only the latest waits (the others are dropped: the view moved on).
class LiveVisibility {
 public:
  /// Called on the worker thread after each pass.
  using Done = std::function<void(unsigned generation, std::vector<std::int32_t> ids)>;
  explicit LiveVisibility(Done done) : done_(std::move(done)), thread_([this] { run(); }) {}
  ~LiveVisibility() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  LiveVisibility(const LiveVisibility&) = delete;
  LiveVisibility& operator=(const LiveVisibility&) = delete;

  /// Queues a pass; true when it replaced one still waiting (so no new result will come of it).
  bool submit(std::shared_ptr<const coverage::VisibilityRenderer> renderer, const CameraPose& pose,
              int size, const coverage::ViewCriteria& criteria, unsigned generation) {
    bool replaced = false;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      replaced = waiting_.has_value();
      waiting_ = Pass{std::move(renderer), pose, size, criteria, generation};
    }
    wake_.notify_one();
    return replaced;
  }

 private:
  struct Pass {
    std::shared_ptr<const coverage::VisibilityRenderer> renderer;
    CameraPose pose;
    int size = 0;
    coverage::ViewCriteria criteria;
    unsigned generation = 0;
  };
  void run() {
    for (;;) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || waiting_.has_value(); });
      if (stop_) return;
      Pass pass = std::move(*waiting_);
      waiting_.reset();
      lock.unlock();
      std::vector<std::int32_t> ids;
      try {
        ids = pass.renderer->visibleTriangles(pass.pose, pass.size, pass.size, pass.criteria);
      } catch (const std::exception&) {
        ids.clear();  // a degenerate pose (zero direction): nothing seen
      }
      done_(pass.generation, std::move(ids));
    }
  }

  Done done_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Pass> waiting_;
  bool stop_ = false;
  std::thread thread_;
};

CoveragePresenter::CoveragePresenter(Study& study, NavigationPosition& navigation, RunJob runJob,
                                     QObject* parent)
    : QObject(parent), study_(study), navigation_(navigation), runJob_(std::move(runJob)) {
  worker_ =
      std::make_unique<LiveVisibility>([this](unsigned generation, std::vector<std::int32_t> ids) {
        // Back to the GUI thread; dropped with the presenter (its context object).
        QMetaObject::invokeMethod(
            this, [this, generation, ids = std::move(ids)] { onPassDone(generation, ids); },
            Qt::QueuedConnection);
      });
  notifyTimer_.setSingleShot(true);
  notifyTimer_.setInterval(250);  // at most four item notifications a second
  connect(&notifyTimer_, &QTimer::timeout, this, &CoveragePresenter::notifyNow);
  restTimer_.setSingleShot(true);
  restTimer_.setInterval(600);
  connect(&restTimer_, &QTimer::timeout, this, [this] {
    if (patchesDirty_ && ready()) startPatches();
  });
  connect(&study_, &Study::itemAdded, this, [this](ItemId id) {
    // A surface back (an undo of its removal): its coverage with it.
    if (const auto it = orphans_.find(id); it != orphans_.end() && study_.itemAs<SurfaceItem>(id)) {
      const auto items = std::move(it->second);
      orphans_.erase(it);
      for (const auto& c : items) study_.addItem(c);
    }
    resolve();
  });
  connect(&study_, &Study::itemRemoved, this, [this](ItemId id) {
    if (item_ && id == item_->id()) {
      // The coverage item was deleted: a fresh one for the same wall.
      item_.reset();
      if (renderer_) adoptWall(renderer_);
    }
    resolve();
    // A surface gone (replaced by a new centerline's, or undone): its coverage leaves the study
    // with it and comes back with it. (Study::clear removes derived items first: none then.)
    if (clearing_) return;
    std::vector<std::shared_ptr<CoverageItem>> gone;
    for (const auto& c : study_.itemsOf<CoverageItem>())
      if (c->surfaceId() == id) gone.push_back(c);
    for (const auto& c : gone) study_.removeItem(c->id());
    if (!gone.empty()) orphans_[id] = std::move(gone);
  });
  connect(&study_, &Study::itemChanged, this, &CoveragePresenter::onItemChanged);
  connect(&study_, &Study::activeVolumeChanged, this, [this] { resolve(); });
  connect(&study_, &Study::aboutToClear, this, [this] {
    clearing_ = true;
    forget();
  });
  connect(&study_, &Study::cleared, this, [this] { clearing_ = false; });
  connect(&navigation_, &NavigationPosition::changed, this,
          &CoveragePresenter::onNavigationChanged);
  resolve();
}

CoveragePresenter::~CoveragePresenter() {
  worker_.reset();  // joins the pass in flight; its queued result dies with us
  for (BackgroundJob* job : {wallJob_.data(), patchJob_.data()})
    if (job) {
      job->cancel();
      job->wait();
    }
  // The fly-through is the main window's job (it ends it); its result reaches nobody.
  if (flightJob_) flightJob_->cancel();
}

QString CoveragePresenter::hint() const {
  if (pathId_ == 0)
    return tr(
        "No path flown: compute a centerline (Centerline pane) or open a PATH.json "
        "(Navigate > Open path) and fly it in the endoscopic view.");
  if (!surface_)
    return tr(
        "The path's wall is not prepared yet: the endoscopic view prepares its surface when it "
        "flies the path.");
  if (preparing()) return tr("Preparing the wall for the coverage...");
  if (!renderer_) return tr("The wall of this surface has no triangles: no coverage.");
  if (!item_) return tr("No coverage item.");
  return {};
}

double CoveragePresenter::wallAreaMm2() const {
  return renderer_ ? renderer_->wall().totalAreaMm2 : 0.0;
}

double CoveragePresenter::seenPercent() const {
  const double total = wallAreaMm2();
  return total > 0 ? 100.0 * seenMm2_ / total : 0.0;
}

void CoveragePresenter::resolve() {
  const ItemId path = navigation_.valid() ? navigation_.pathId() : 0;
  auto pathItem = study_.itemAs<PathItem>(path);
  auto surface = pathItem ? study_.itemAs<SurfaceItem>(pathItem->data().surfaceId) : nullptr;
  if (surface && !surface->mesh()) surface.reset();
  const ItemId pathId = pathItem ? path : 0;
  std::shared_ptr<const nav::PathFrames> frames = frames_;
  if (!pathItem) {
    frames.reset();
    pathPoints_.clear();
  } else if (pathId != pathId_ || pathItem->data().pointsMm != pathPoints_) {
    pathPoints_ = pathItem->data().pointsMm;
    try {
      frames = std::make_shared<nav::PathFrames>(pathPoints_);
    } catch (const std::exception&) {
      frames.reset();  // fewer than two distinct points: no best views, no fly-through
    }
  }
  if (pathId == pathId_ && surface == surface_ && frames == frames_) return;
  const bool newSurface = surface != surface_;
  pathId_ = pathId;
  frames_ = frames;
  if (newSurface) {
    ++generation_;
    for (BackgroundJob* job : {wallJob_.data(), patchJob_.data()})
      if (job) job->cancel();
    if (flightJob_) flightJob_->cancel();
    surface_ = surface;
    surfaceId_ = surface ? surface->id() : 0;
    renderer_.reset();
    item_.reset();
    patches_.clear();
    patchesDirty_ = false;
    selected_ = -1;
    seenMm2_ = reviewedMm2_ = 0;
    if (surface_) startWall();
    emit coverageChanged();
    emit patchesChanged();
    emit selectionChanged(-1);
  }
  emit stateChanged();
}

void CoveragePresenter::forget() {
  ++generation_;
  for (BackgroundJob* job : {wallJob_.data(), patchJob_.data()})
    if (job) job->cancel();
  if (flightJob_) flightJob_->cancel();
  notifyTimer_.stop();
  restTimer_.stop();
  pathId_ = surfaceId_ = 0;
  surface_.reset();
  frames_.reset();
  pathPoints_.clear();
  renderer_.reset();
  item_.reset();
  patches_.clear();
  patchesDirty_ = false;
  selected_ = -1;
  seenMm2_ = reviewedMm2_ = 0;
  restore_.reset();
  orphans_.clear();
  emit coverageChanged();
  emit patchesChanged();
  emit selectionChanged(-1);
  emit stateChanged();
}

void CoveragePresenter::startWall() {
  // A copy for the worker: VTK builds cell links lazily, which must not race the GUI's renders.
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->DeepCopy(surface_->mesh());
  auto result = std::make_shared<std::shared_ptr<const coverage::VisibilityRenderer>>();
  auto* job = new BackgroundJob(
      tr("Coverage wall"),
      [mesh, result](Progress& p) {
        p.setBusy("wall triangles and their grid");
        auto wall = std::make_shared<const coverage::WallMesh>(coverage::wallMeshFrom(mesh));
        *result = std::make_shared<const coverage::VisibilityRenderer>(wall);
      },
      this);
  wallJob_ = job;
  const unsigned generation = generation_;
  connect(job, &BackgroundJob::finished, this,
          [this, job, result, generation](bool ok, bool canceled, const QString& error) {
            if (wallJob_ == job) wallJob_ = nullptr;
            job->deleteLater();
            if (generation != generation_) return;
            if (ok) {
              adoptWall(*result);
            } else if (!canceled) {
              emit failed(tr("The wall cannot be prepared for the coverage: %1").arg(error));
            }
            emit stateChanged();
          });
  job->start();
}

void CoveragePresenter::adoptWall(std::shared_ptr<const coverage::VisibilityRenderer> renderer) {
  renderer_ = std::move(renderer);
  const std::size_t n = renderer_->wall().size();
  // The surface's coverage from before (a redo, a path flown again), else a new one.
  for (const auto& c : study_.itemsOf<CoverageItem>())
    if (c->surfaceId() == surfaceId_ && c->triangleCount() == n) item_ = c;
  if (!item_) {
    auto item = std::make_shared<CoverageItem>(surfaceId_, n);
    item->setName("Coverage of " + surface_->name());
    item->setCriteria(criteria_);
    // Derived data, not an edit of the reader's: no undo step (as the surface's preparation).
    study_.addItem(item);
    item_ = item;
  }
  recount();
  applyPendingRestore();
  emit stateChanged();
  emit coverageChanged();
  if (live_) submitPass();
  patchesDirty_ = true;
  restTimer_.start();
}

void CoveragePresenter::onNavigationChanged() {
  if ((navigation_.valid() ? navigation_.pathId() : 0) != pathId_) resolve();
  if (live_) submitPass();
}

void CoveragePresenter::submitPass() {
  if (!ready() || !navigation_.valid() || navigation_.pathId() != pathId_) return;
  const CameraPose pose = navigation_.camera();
  if (!(pose.fieldOfViewDeg > 0 && pose.fieldOfViewDeg < 180)) return;
  const coverage::ViewCriteria criteria{criteria_.maxAngleDeg, criteria_.maxDistanceMm};
  if (!worker_->submit(renderer_, pose, criteria_.passSize, criteria, generation_)) ++pending_;
}

void CoveragePresenter::onPassDone(unsigned generation, const std::vector<std::int32_t>& ids) {
  --pending_;
  if (generation != generation_ || !item_ || !live_) return;
  std::vector<std::uint8_t>& states = item_->states();
  const coverage::WallMesh& wall = renderer_->wall();
  double added = 0;
  for (const std::int32_t t : ids) {
    const auto i = static_cast<std::size_t>(t);
    if (i >= states.size() || states[i] == CoverageItem::kSeen) continue;
    if (states[i] == CoverageItem::kReviewed) reviewedMm2_ -= wall.areaMm2[i];
    states[i] = CoverageItem::kSeen;  // seen beats reviewed
    added += wall.areaMm2[i];
  }
  item_->setFrames(item_->frames() + 1);
  item_->setCriteria(criteria_);
  if (item_->flown().empty())
    item_->setFlown("live flight");
  else if (item_->flown().find("live flight") == std::string::npos)
    item_->setFlown(item_->flown() + ", then live flight");
  if (added > 0) {
    seenMm2_ += added;
    patchesDirty_ = true;
  }
  item_->setAreas(wall.totalAreaMm2, seenMm2_, reviewedMm2_);
  // The patches wait until the flight rests.
  restTimer_.start();
  scheduleNotify();
}

void CoveragePresenter::scheduleNotify() {
  if (!notifyTimer_.isActive()) notifyTimer_.start();
}

void CoveragePresenter::notifyNow() {
  if (item_ && study_.item(item_->id()) == item_) study_.notifyItemChanged(item_->id());
}

void CoveragePresenter::onItemChanged(ItemId id) {
  if (item_ && id == item_->id()) {
    recount();
    emit coverageChanged();
    return;
  }
  resolve();  // the path (its surface id) may have changed
}

void CoveragePresenter::setLive(bool on) {
  if (on == live_) return;
  live_ = on;
  if (live_) submitPass();
  emit stateChanged();
}

void CoveragePresenter::setCriteria(const CoverageItem::Criteria& c) {
  if (!(c.maxAngleDeg > 0 && c.maxAngleDeg <= 90) || !(c.maxDistanceMm > 0) ||
      !(c.passSize >= 16 && c.passSize <= 1024))
    return;
  criteria_ = c;
  emit stateChanged();
}

}  // namespace viren
