#include "PathPresenter.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>

#include "PathViewModel.h"
#include "PublishCenterlineCommand.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/Error.h"
#include "viren/core/LabelMap.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"

namespace viren {

namespace {
/// Colours of the markers (slice views and 3D view use the same).
// Saturated colours, distinct from each other and from the grey of the images.
const QColor kSkeletonColor(170, 110, 255);
const QColor kPathColor(0, 230, 255);
const QColor kStartColor(60, 230, 90);
const QColor kTargetColor(255, 70, 70);
// Proposals are yellow: neither start nor target until accepted.
const QColor kProposalColor(255, 220, 0);
}  // namespace

QColor pathOverlayColor(const char* which) {
  const QString w = which;
  if (w == PathPresenter::kSkeletonOverlay) return kSkeletonColor;
  if (w == PathPresenter::kStartOverlay) return kStartColor;
  if (w == PathPresenter::kTargetOverlay) return kTargetColor;
  if (w == PathPresenter::kProposalOverlay) return kProposalColor;
  return kPathColor;
}

surface::SurfaceOptions publishedSurfaceOptions() { return surface::SurfaceOptions{}; }

PathPresenter::PathPresenter(Study& study, ModuleContext& modules, PathViewModel& view)
    : study_(study), modules_(modules), view_(view) {
  // The mask choices are derived from the study's items, so any change to them refreshes the pane.
  // The connections use `this` as context, so they end with the presenter.
  // The slice views draw the study's paths (computed here, read from a file, restored by an
  // undo), so the overlays follow the items too.
  connect(&study_, &Study::itemAdded, this, [this](ItemId) {
    updateOverlays();
    emit inputsChanged();
  });
  connect(&study_, &Study::itemRemoved, this, [this](ItemId id) {
    if (id == mask_) mask_ = 0;
    updateOverlays();
    emit inputsChanged();
  });
  connect(&study_, &Study::itemChanged, this, [this](ItemId) {
    updateOverlays();
    emit inputsChanged();
  });
  connect(&study_, &Study::activeVolumeChanged, this, [this](ItemId id) {
    // A result on another grid would be drawn over the wrong images: drop it.
    auto v = study_.itemAs<VolumeItem>(id);
    if (result_ && (!v || !v->volume()->geometry().approxEquals(result_->mask->geometry(), 1e-4)))
      clearResult();
    updateOverlays();
    emit inputsChanged();
  });
  // aboutToClear, not cleared: the job must be stopped and the results dropped while the items
  // they refer to still exist.
  connect(&study_, &Study::aboutToClear, this, &PathPresenter::forgetStudy);
  connect(&study_, &Study::cleared, this, &PathPresenter::inputsChanged);
}

PathPresenter::~PathPresenter() = default;

// Only masks on the active volume's grid: a path computed on another grid would be drawn over
// the wrong images.
std::vector<PathPresenter::MaskChoice> PathPresenter::maskChoices() const {
  const auto active = study_.itemAs<VolumeItem>(study_.activeVolume());
  std::vector<MaskChoice> out;
  for (const MaskChoice& c : viren::maskChoices(study_)) {
    if (c.labelMap) {
      if (study_.belongsToActiveVolume(c.id)) out.push_back(c);
      continue;
    }
    // A uint8 mask volume is read as a volume of its own (no source): it belongs to the active
    // volume when it is that volume or lies on its grid.
    const auto v = study_.itemAs<VolumeItem>(c.id);
    if (c.id == study_.activeVolume() ||
        (v && active && v->volume()->geometry().approxEquals(active->volume()->geometry(), 1e-4)))
      out.push_back(c);
  }
  return out;
}

ItemId PathPresenter::maskItem() const {
  // The user's choice while it is still offered; else the study's default mask (the label map of
  // the active volume) if it is a choice; else the first one.
  const std::vector<MaskChoice> choices = maskChoices();
  for (const MaskChoice& c : choices)
    if (c.id == mask_) return mask_;
  const ItemId preferred = defaultMaskChoice(study_);
  for (const MaskChoice& c : choices)
    if (c.id == preferred) return preferred;
  return choices.empty() ? 0 : choices.front().id;
}

void PathPresenter::setMaskItem(ItemId id) {
  if (id == mask_) return;
  mask_ = id;
  // A label value chosen for the previous item means nothing for the new one.
  label_ = 0;
  emit inputsChanged();
}

void PathPresenter::setMaskLabel(int value) {
  if (value == label_ && labelFor_ == maskItem()) return;
  label_ = value;
  labelFor_ = maskItem();
  emit inputsChanged();
}

std::shared_ptr<const Volume> PathPresenter::maskSnapshot() const {
  const ItemId id = maskItem();
  const std::shared_ptr<const Volume> src = id ? maskVoxels(study_, id) : nullptr;
  // The label chosen applies to the item it was chosen for; when the mask item changed without
  // setMaskItem (the chosen one removed, the active volume changed) all labels are used, as the
  // pane then shows.
  const int label = study_.itemAs<LabelMapItem>(id) && labelFor_ == id ? label_ : 0;
  if (!src || src->scalarType() != ScalarType::UInt8)
    throw Error(
        "There is no mask: segment the organ first (Segmentation pane) or load a label "
        "map or a uint8 mask volume.");
  // A fresh copy, not the item's voxels: the job runs on a worker thread while the user may go on
  // editing the label map on the GUI thread.
  auto mask = std::make_shared<Volume>(src->geometry(), ScalarType::UInt8);
  const std::uint8_t* in = src->dataAs<std::uint8_t>();
  std::uint8_t* out = mask->dataAs<std::uint8_t>();
  const std::int64_t n = src->geometry().voxelCount();
  for (std::int64_t i = 0; i < n; ++i) out[i] = label ? in[i] == label : in[i] != 0;
  return mask;
}

void PathPresenter::setStart(std::optional<Vec3> world) {
  start_ = world;
  updateOverlays();
  emit inputsChanged();
}

void PathPresenter::setTarget(std::optional<Vec3> world) {
  target_ = world;
  updateOverlays();
  emit inputsChanged();
}

void PathPresenter::setStartAtCrosshair() { setStart(view_.crosshair()); }
void PathPresenter::setTargetAtCrosshair() { setTarget(view_.crosshair()); }

// The first non-empty seed list of the active volume; with one seed only the start is set and the
// target is left as it was.
bool PathPresenter::takeSeeds() {
  std::shared_ptr<SeedsItem> seeds;
  for (const auto& s : study_.itemsOf<SeedsItem>())
    if (!s->points().empty() && study_.belongsToActiveVolume(s->id())) {
      seeds = s;
      break;
    }
  if (!seeds) return false;
  start_ = seeds->points().front();
  if (seeds->points().size() > 1) target_ = seeds->points().back();
  updateOverlays();
  emit inputsChanged();
  return true;
}

void PathPresenter::compute() {
  // One centerline job at a time: a second would race the first for publishing its result.
  if (computing_) {
    emit notStarted(
        tr("A centerline is being computed already: wait for it or press Cancel in "
           "the status bar."));
    return;
  }
  if (!start_ || !target_) {
    emit failed(
        tr("Set a start and a target inside the object first (move the crosshair there "
           "and press \"Set start here\" / \"Set target here\")."));
    return;
  }
  auto job = std::make_shared<PathComputation>();
  try {
    job->mask = maskSnapshot();
  } catch (const std::exception& e) {
    emit failed(QString::fromUtf8(e.what()));
    return;
  }
  job->maskItem = maskItem();
  job->maskLabel = maskLabel();
  if (auto item = study_.item(job->maskItem)) job->maskName = QString::fromStdString(item->name());
  job->start = *start_;
  job->target = *target_;
  // Everything the worker needs is copied into the lambda (the options) or held by the shared job
  // object (mask snapshot, points): the worker thread never touches the presenter or the study.
  const path::CenterlineOptions options = options_;
  auto* bg = new BackgroundJob(tr("Centerline"), [job, options](Progress& p) {
    // On the worker thread, like everything in this lambda.
    job->maskFingerprint = surface::maskFingerprint(*job->mask);
    job->result =
        path::computeCenterline(*job->mask, job->start, job->target, options, p.range(0, 0.9));
    for (const auto& [stage, s] : job->result.seconds) job->totalSeconds += s;
    p.throwIfCanceled();
    // One mesh for the 3D view, the overview and the export: the surface of the lumen the path
    // lies in (cavities filled, handles closed), in world mm.
    p.setMessage("lumen surface");
    job->surface =
        surface::extractSurface(*job->result.lumen, publishedSurfaceOptions(), p.range(0.9, 1));
  });
  computing_ = true;
  job_ = bg;
  // The generation detects a study closed while the job ran: forgetStudy() increments it, and the
  // finished handler then ignores the stale result instead of publishing into the new study.
  const int generation = generation_;
  emit computingChanged(true);
  // finished arrives on the GUI thread, so publishing into the study and emitting signals to the
  // pane is safe here. The lambda holds `job` (shared) so the result outlives the BackgroundJob.
  connect(bg, &BackgroundJob::finished, this,
          [this, job, bg, generation](bool ok, bool wasCanceled, const QString& error) {
            if (generation != generation_) return;  // the study was closed meanwhile
            computing_ = false;
            job_ = nullptr;
            emit computingChanged(false);
            if (bg->wasRefused()) {  // another job holds the main window's slot
              emit notStarted(error);
            } else if (ok) {
              result_ = job;
              try {
                publish();
              } catch (const std::exception& e) {
                emit failed(tr("The centerline could not be put into the study: %1")
                                .arg(QString::fromUtf8(e.what())));
              }
              updateOverlays();
              emit resultChanged();
            } else if (wasCanceled) {
              emit canceled();
            } else {
              emit failed(error);
            }
          });
  // Ownership of bg passes to the view model (the main window's job slot), which may refuse it;
  // a refusal also arrives through finished, handled above.
  view_.runJob(bg);
}

void PathPresenter::publish() {
  const PathComputation& c = *result_;
  // Items of the same volume that an earlier result published and that are still there: the new
  // ones replace them in the same undo step (Undo brings them back; nothing unsaved is lost).
  std::vector<ItemId> replaced;
  // Only this volume's earlier items are replaced, so paths of other volumes in the study stay.
  const ItemId volume = study_.sourceVolumeOf(c.maskItem);
  for (const PublishedCenterline& p : publishedSets_)
    if (study_.item(p.path) && study_.sourceVolumeOf(p.path) == volume)
      for (ItemId id : {p.path, p.surface, p.lumen})
        if (id && study_.item(id)) replaced.push_back(id);

  CenterlinePublication pub;
  pub.maskItem = c.maskItem;
  pub.name = c.maskName.toStdString();
  // The lumen shared with the result (no copy): it is immutable once the job has finished.
  pub.lumen = std::make_shared<LumenItem>(
      c.result.lumen,
      LumenParameters{c.result.preparation.fillCavities, c.result.preparation.closeHandlesMm});
  pub.lumenParameters =
      QJsonDocument(QJsonObject{{"label", c.maskLabel},
                                {"fill_cavities", c.result.preparation.fillCavities},
                                {"close_mm", c.result.preparation.closeHandlesMm},
                                // A string: JSON numbers are doubles, which lose 64-bit values.
                                {"mask_fingerprint", QString::number(c.maskFingerprint)}})
          .toJson(QJsonDocument::Compact)
          .toStdString();
  pub.surface =
      std::make_shared<SurfaceItem>(c.surface.mesh, c.surface.areaMm2, c.surface.volumeMl);
  pub.surfaceParameters = surface::surfaceOptionsJson(publishedSurfaceOptions());
  PathData d;
  d.pointsMm = c.result.path.pointsMm;
  d.radiusMm = c.result.path.radiusMm;
  for (const auto& b : c.result.skeleton.branches)
    // The published path keeps the pruned skeleton's branches for display; single points carry no
    // line to draw.
    if (!b.removed && b.pointsMm.size() >= 2) d.skeletonMm.push_back(b.pointsMm);
  d.fillCavities = c.result.preparation.fillCavities;
  d.closeMm = c.result.preparation.closeHandlesMm;
  pub.path = std::make_shared<PathItem>(std::move(d));
  pub.pathParameters = QString("start %1,%2,%3 target %4,%5,%6 method %7")
                           .arg(c.start[0])
                           .arg(c.start[1])
                           .arg(c.start[2])
                           .arg(c.target[0])
                           .arg(c.target[1])
                           .arg(c.target[2])
                           .arg(QString::fromLatin1(path::centerlineMethodName(c.result.method)))
                           .toStdString();
  auto cmd = std::make_unique<PublishCenterlineCommand>(study_, std::move(pub), replaced);
  // The undo stack takes ownership; the raw pointer is only read right after push(), which runs
  // the command's redo() and so gives the added items their ids.
  PublishCenterlineCommand* raw = cmd.get();
  study_.undoStack().push(std::move(cmd));
  publishedSets_.push_back(raw->published());
}

// The newest set whose path is still in the study: after an undo that is the earlier result.
PublishedCenterline PathPresenter::published() const {
  for (auto it = publishedSets_.rbegin(); it != publishedSets_.rend(); ++it)
    if (study_.item(it->path)) return *it;
  return {};
}

void PathPresenter::forgetStudy() {
  // The job's items belong to the study being closed: stop it and drop what it would publish.
  ++generation_;
  // Only asks the worker to stop: the job object belongs to the view model's job slot, not to the
  // presenter. The generation bump above makes its finished handler a no-op.
  if (job_) job_->cancel();
  job_ = nullptr;
  if (proposeJob_) proposeJob_->cancel();
  proposeJob_ = nullptr;
  proposing_ = false;
  proposal_.reset();
  const bool wasComputing = computing_;
  computing_ = false;
  mask_ = 0;
  label_ = 0;
  labelFor_ = 0;
  start_.reset();
  target_.reset();
  result_.reset();
  publishedSets_.clear();
  updateOverlays();
  if (wasComputing) emit computingChanged(false);
  emit resultChanged();
  emit inputsChanged();
}

void PathPresenter::clearResult() {
  if (!result_) return;
  result_.reset();
  updateOverlays();
  emit resultChanged();
}

void PathPresenter::setShowSkeleton(bool on) {
  if (on == showSkeleton_) return;
  showSkeleton_ = on;
  updateOverlays();
  emit resultChanged();
}

void PathPresenter::setShowPath(bool on) {
  if (on == showPath_) return;
  showPath_ = on;
  updateOverlays();
  emit resultChanged();
}

void PathPresenter::updateOverlays() {
  auto marker = [this](const char* id, const std::optional<Vec3>& p, const QString& label) {
    if (!p) {
      view_.removeMarker(id);
      return;
    }
    PathMarker o;
    o.id = id;
    o.points = {*p};
    o.color = pathOverlayColor(id);
    o.pointSize = 9;
    // Start and target are always visible, so the user can find them from any slice.
    o.fadeMm = 1e9;  // always shown: faded away from its slice
    o.label = label;
    view_.setMarker(std::move(o));
  };
  marker(kStartOverlay, start_, tr("S"));
  marker(kTargetOverlay, target_, tr("T"));
  if (proposal_) {
    PathMarker o;
    o.id = kProposalOverlay;
    o.points = {proposal_->startMm, proposal_->targetMm};
    o.color = pathOverlayColor(kProposalOverlay);
    o.pointSize = 9;
    o.fadeMm = 1e9;
    o.label = tr("proposed S, T");
    view_.setMarker(std::move(o));
  } else {
    view_.removeMarker(kProposalOverlay);
  }

  if (result_ && showSkeleton_ && !result_->result.skeleton.branches.empty()) {
    PathMarker o;
    o.id = kSkeletonOverlay;
    o.color = pathOverlayColor(kSkeletonOverlay);
    o.pointSize = 4;
    // Isolated skeleton voxels belong to no branch, so they are added from the nodes.
    o.fadeMm = 0;  // only the skeleton voxels in the slice
    for (const auto& b : result_->result.skeleton.branches)
      if (!b.removed) o.points.insert(o.points.end(), b.pointsMm.begin(), b.pointsMm.end());
    for (const auto& n : result_->result.skeleton.nodes)
      if (n.kind == path::SkeletonNode::Kind::Isolated) o.points.push_back(n.positionMm);
    view_.setMarker(std::move(o));
  } else {
    view_.removeMarker(kSkeletonOverlay);
  }
  // Every path of the active volume in the study (the published result is one of them): a
  // path read with --path or File > Open Item is drawn like a computed one.
  std::vector<QString> drawn;
  if (showPath_)
    for (const auto& item : study_.itemsOf<PathItem>()) {
      if (!study_.belongsToActiveVolume(item->id()) || item->data().pointsMm.size() < 2) continue;
      PathMarker o;
      o.id = QString("%1/%2").arg(kPathOverlay).arg(item->id());
      o.polyline = true;
      o.points = item->data().pointsMm;
      o.color = pathOverlayColor(kPathOverlay);
      o.lineWidth = 2.5;
      o.fadeMm = 1e9;  // the whole route projected, faded off the slice
      drawn.push_back(o.id);
      view_.setMarker(std::move(o));
    }
  for (const QString& old : pathMarkers_)
    if (std::find(drawn.begin(), drawn.end(), old) == drawn.end()) view_.removeMarker(old);
  pathMarkers_ = std::move(drawn);
}

void PathPresenter::savePath(const std::string& file) const {
  if (!result_) throw Error("There is no centerline to save yet.");
  // Atomic (write a temporary file, then rename): a failed save never leaves a half-written
  // PATH.json over an earlier good one.
  writeFileAtomically(file, path::centerlineToJson(result_->result));
}

std::vector<std::string> PathPresenter::skeletonOutputFiles(const std::string& file) const {
  return volumeOutputFiles(modules_.writers, file);
}

void PathPresenter::saveSkeleton(const std::string& file) const {
  if (!result_) throw Error("There is no skeleton to save yet.");
  // The graph is in the full mask's grid (computeCenterline moves it back from its crop box), so it
  // is written with the snapshot's geometry; the check guards against a mismatch anyway.
  const std::vector<std::uint8_t> grid = path::rasterizeSkeleton(result_->result.skeleton);
  Volume v(result_->mask->geometry(), ScalarType::UInt8);
  if (static_cast<std::int64_t>(grid.size()) != v.geometry().voxelCount())
    throw Error("The skeleton grid does not match the mask's grid.");
  std::copy(grid.begin(), grid.end(), v.dataAs<std::uint8_t>());
  v.metadata().seriesDescription = "skeleton of " + result_->maskName.toStdString();
  writeVolume(modules_.writers, v, file, nullProgress().range());
}

}  // namespace viren
