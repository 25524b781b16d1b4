#include "PathSession.h"

#include <fstream>

#include "PathView3D.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/LabelMap.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {
/// Colours of the overlays (slice views and 3D view use the same).
const QColor kSkeletonColor(170, 110, 255);
const QColor kPathColor(0, 230, 255);
const QColor kStartColor(60, 230, 90);
const QColor kTargetColor(255, 70, 70);
}  // namespace

QColor pathOverlayColor(const char* which) {
  const QString w = which;
  if (w == PathSession::kSkeletonOverlay) return kSkeletonColor;
  if (w == PathSession::kStartOverlay) return kStartColor;
  if (w == PathSession::kTargetOverlay) return kTargetColor;
  return kPathColor;
}

PathSession::PathSession(UiContext& ui) : ui_(ui) {
  connect(&ui_.study, &Study::itemAdded, this, [this](ItemId) { emit inputsChanged(); });
  connect(&ui_.study, &Study::itemRemoved, this, [this](ItemId id) {
    if (id == mask_) mask_ = 0;
    emit inputsChanged();
  });
  connect(&ui_.study, &Study::itemChanged, this, [this](ItemId) { emit inputsChanged(); });
  connect(&ui_.study, &Study::activeVolumeChanged, this, [this](ItemId id) {
    // A result on another grid would be drawn over the wrong images: drop it.
    auto v = ui_.study.itemAs<VolumeItem>(id);
    if (result_ && (!v || !v->volume()->geometry().approxEquals(result_->mask->geometry(), 1e-4)))
      clearResult();
    emit inputsChanged();
  });
}

PathSession::~PathSession() = default;

Study& PathSession::study() { return ui_.study; }

std::vector<PathSession::MaskChoice> PathSession::maskChoices() const {
  return viren::maskChoices(ui_.study);
}

ItemId PathSession::maskItem() const {
  for (const MaskChoice& c : maskChoices())
    if (c.id == mask_) return mask_;
  return defaultMaskChoice(ui_.study);
}

void PathSession::setMaskItem(ItemId id) {
  if (id == mask_) return;
  mask_ = id;
  label_ = 0;
  emit inputsChanged();
}

void PathSession::setMaskLabel(int value) {
  if (value == label_ && labelFor_ == maskItem()) return;
  label_ = value;
  labelFor_ = maskItem();
  emit inputsChanged();
}

std::shared_ptr<const Volume> PathSession::maskSnapshot() const {
  const ItemId id = maskItem();
  const std::shared_ptr<const Volume> src = maskVoxels(ui_.study, id);
  // The label chosen applies to the item it was chosen for; when the mask item changed without
  // setMaskItem (the chosen one removed, the active volume changed) all labels are used, as the
  // pane then shows.
  const int label = ui_.study.itemAs<LabelMapItem>(id) && labelFor_ == id ? label_ : 0;
  if (!src || src->scalarType() != ScalarType::UInt8)
    throw Error(
        "There is no mask: segment the organ first (Segmentation pane) or load a label "
        "map or a uint8 mask volume.");
  auto mask = std::make_shared<Volume>(src->geometry(), ScalarType::UInt8);
  const std::uint8_t* in = src->dataAs<std::uint8_t>();
  std::uint8_t* out = mask->dataAs<std::uint8_t>();
  const std::int64_t n = src->geometry().voxelCount();
  for (std::int64_t i = 0; i < n; ++i) out[i] = label ? in[i] == label : in[i] != 0;
  return mask;
}

void PathSession::setStart(std::optional<Vec3> world) {
  start_ = world;
  updateOverlays();
  emit inputsChanged();
}

void PathSession::setTarget(std::optional<Vec3> world) {
  target_ = world;
  updateOverlays();
  emit inputsChanged();
}

void PathSession::setStartAtCrosshair() { setStart(ui_.viewer.crosshair()); }
void PathSession::setTargetAtCrosshair() { setTarget(ui_.viewer.crosshair()); }

bool PathSession::takeSeeds() {
  std::shared_ptr<SeedsItem> seeds;
  for (const auto& s : ui_.study.itemsOf<SeedsItem>()) {
    if (s->points().empty()) continue;
    const auto& src = s->provenance().sources;
    if (!seeds || (!src.empty() && src[0] == ui_.study.activeVolume())) seeds = s;
  }
  if (!seeds) return false;
  start_ = seeds->points().front();
  if (seeds->points().size() > 1) target_ = seeds->points().back();
  updateOverlays();
  emit inputsChanged();
  return true;
}

void PathSession::compute() {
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
  if (auto item = ui_.study.item(maskItem())) job->maskName = QString::fromStdString(item->name());
  job->start = *start_;
  job->target = *target_;
  const path::CenterlineOptions options = options_;
  auto* bg = new BackgroundJob(tr("Centerline"), [job, options](Progress& p) {
    job->result =
        path::computeCenterline(*job->mask, job->start, job->target, options, p.range(0, 0.9));
    for (const auto& [stage, s] : job->result.seconds) job->totalSeconds += s;
    p.throwIfCanceled();
    p.setMessage("mask surface for the 3D view");
    job->surface = extractMaskSurface(*job->mask, p.range(0.9, 1));
  });
  computing_ = true;
  emit computingChanged(true);
  connect(bg, &BackgroundJob::finished, this,
          [this, job, bg](bool ok, bool wasCanceled, const QString& error) {
            computing_ = false;
            emit computingChanged(false);
            if (bg->wasRefused()) {  // another job holds the main window's slot
              emit notStarted(error);
            } else if (ok) {
              result_ = job;
              publishPath();
              updateOverlays();
              emit resultChanged();
            } else if (wasCanceled) {
              emit canceled();
            } else {
              emit failed(error);
            }
          });
  ui_.runJob(bg);
}

void PathSession::publishPath() {
  PathData d;
  d.pointsMm = result_->result.path.pointsMm;
  d.radiusMm = result_->result.path.radiusMm;
  for (const auto& b : result_->result.skeleton.branches)
    if (!b.removed && b.pointsMm.size() >= 2) d.skeletonMm.push_back(b.pointsMm);
  d.lumenMask = result_->mask;
  d.fillCavities = result_->result.preparation.fillCavities;
  d.closeMm = result_->result.preparation.closeHandlesMm;
  Provenance prov;
  prov.sources = {maskItem()};
  prov.operation = "centerline";
  prov.parameters = QString("start %1,%2,%3 target %4,%5,%6")
                        .arg(result_->start[0])
                        .arg(result_->start[1])
                        .arg(result_->start[2])
                        .arg(result_->target[0])
                        .arg(result_->target[1])
                        .arg(result_->target[2])
                        .toStdString();
  Study& st = ui_.study;
  const std::string name = ("Centerline of " + result_->maskName).toStdString();
  if (auto item = st.itemAs<PathItem>(published_)) {
    item->setData(std::move(d));
    item->setName(name);
    item->setProvenance(prov);
    st.notifyItemChanged(published_);
    return;
  }
  auto item = std::make_shared<PathItem>(std::move(d));
  item->setName(name);
  item->setProvenance(prov);
  published_ = st.addItem(item);
}

void PathSession::clearResult() {
  if (!result_) return;
  result_.reset();
  updateOverlays();
  emit resultChanged();
}

void PathSession::setShowSkeleton(bool on) {
  if (on == showSkeleton_) return;
  showSkeleton_ = on;
  updateOverlays();
  emit resultChanged();
}

void PathSession::setShowPath(bool on) {
  if (on == showPath_) return;
  showPath_ = on;
  updateOverlays();
  emit resultChanged();
}

void PathSession::updateOverlays() {
  SliceViewerModel& v = ui_.viewer;
  auto marker = [&v](const char* id, const std::optional<Vec3>& p, const QString& label) {
    if (!p) {
      v.removeWorldOverlay(id);
      return;
    }
    WorldOverlay o;
    o.id = id;
    o.points = {*p};
    o.color = pathOverlayColor(id);
    o.pointSize = 9;
    o.fadeMm = 1e9;  // always shown: faded away from its slice
    o.label = label;
    v.setWorldOverlay(std::move(o));
  };
  marker(kStartOverlay, start_, tr("S"));
  marker(kTargetOverlay, target_, tr("T"));

  if (result_ && showSkeleton_ && !result_->result.skeleton.branches.empty()) {
    WorldOverlay o;
    o.id = kSkeletonOverlay;
    o.color = pathOverlayColor(kSkeletonOverlay);
    o.pointSize = 4;
    o.fadeMm = 0;  // only the skeleton voxels in the slice
    for (const auto& b : result_->result.skeleton.branches)
      if (!b.removed) o.points.insert(o.points.end(), b.pointsMm.begin(), b.pointsMm.end());
    for (const auto& n : result_->result.skeleton.nodes)
      if (n.kind == path::SkeletonNode::Kind::Isolated) o.points.push_back(n.positionMm);
    v.setWorldOverlay(std::move(o));
  } else {
    v.removeWorldOverlay(kSkeletonOverlay);
  }
  if (result_ && showPath_ && !result_->result.path.pointsMm.empty()) {
    WorldOverlay o;
    o.id = kPathOverlay;
    o.polyline = true;
    o.points = result_->result.path.pointsMm;
    o.color = pathOverlayColor(kPathOverlay);
    o.lineWidth = 2.5;
    o.fadeMm = 1e9;  // the whole route projected, faded off the slice
    v.setWorldOverlay(std::move(o));
  } else {
    v.removeWorldOverlay(kPathOverlay);
  }
}

void PathSession::savePath(const std::string& file) const {
  if (!result_) throw Error("There is no centerline to save yet.");
  writeFileAtomically(file, path::centerlineToJson(result_->result));
}

std::vector<std::string> PathSession::skeletonOutputFiles(const std::string& file) const {
  return volumeOutputFiles(ui_.modules.writers, file);
}

void PathSession::saveSkeleton(const std::string& file) const {
  if (!result_) throw Error("There is no skeleton to save yet.");
  const std::vector<std::uint8_t> grid = path::rasterizeSkeleton(result_->result.skeleton);
  Volume v(result_->mask->geometry(), ScalarType::UInt8);
  if (static_cast<std::int64_t>(grid.size()) != v.geometry().voxelCount())
    throw Error("The skeleton grid does not match the mask's grid.");
  std::copy(grid.begin(), grid.end(), v.dataAs<std::uint8_t>());
  v.metadata().seriesDescription = "skeleton of " + result_->maskName.toStdString();
  writeVolume(ui_.modules.writers, v, file, nullProgress().range());
}

}  // namespace viren
