#include "SegmentationPresenter.h"

#include "SegmentationViewModel.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/Study.h"
#include "viren/seg/Morphology.h"
#include "viren/seg/RegionGrower.h"

namespace viren {

SegmentationPresenter::SegmentationPresenter(Study& study, SegmentationViewModel& view)
    : study_(study), view_(view) {
  // labelMap_ and seeds_ are cached ids, found again (or recreated) on the next use; a removed item
  // (undo of its creation) or another active volume invalidates them.
  connect(&study_, &Study::itemRemoved, this, [this](ItemId id) {
    if (id == labelMap_) labelMap_ = 0;
    if (id == seeds_) seeds_ = 0;
    emit changed();
  });
  connect(&study_, &Study::itemChanged, this, [this](ItemId) { emit changed(); });
  connect(&study_, &Study::itemAdded, this, [this](ItemId) { emit changed(); });
  connect(&study_, &Study::activeVolumeChanged, this, [this] {
    labelMap_ = 0;
    seeds_ = 0;
    emit changed();
  });
  // A job's result belongs to the study it was started for.
  connect(&study_, &Study::aboutToClear, this, [this] {
    ++generation_;
    if (job_) job_->cancel();
    job_ = nullptr;
    labelMap_ = 0;
    seeds_ = 0;
  });
  // Signal to signal: the pane refreshes once the study is empty.
  connect(&study_, &Study::cleared, this, &SegmentationPresenter::changed);
}

std::shared_ptr<VolumeItem> SegmentationPresenter::activeVolume() const {
  return study_.itemAs<VolumeItem>(study_.activeVolume());
}

std::shared_ptr<LabelMapItem> SegmentationPresenter::labelMap(bool create) {
  if (auto lm = study_.itemAs<LabelMapItem>(labelMap_)) return lm;
  auto vol = activeVolume();
  if (!vol) return nullptr;
  // Reuse a label map derived from the active volume with the same grid.
  // Found by provenance (its first source is the volume) and by grid, so a label map loaded or
  // created earlier for this volume is edited instead of a second one being made.
  for (const auto& lm : study_.itemsOf<LabelMapItem>()) {
    const auto& src = lm->provenance().sources;
    if (!src.empty() && src[0] == vol->id() &&
        lm->volume()->geometry() == vol->volume()->geometry()) {
      labelMap_ = lm->id();
      return lm;
    }
  }
  if (!create) return nullptr;
  // Created through the undo stack, so undoing the first edit's creation leaves no empty label map.
  auto lm = LabelMapItem::emptyLike(*vol->volume());
  lm->setName("Segmentation of " + vol->name());
  lm->setProvenance({{vol->id()}, "new label map", ""});
  labelMap_ = study_.addItemUndoable(lm, "New label map");
  emit changed();
  return lm;
}

std::shared_ptr<SeedsItem> SegmentationPresenter::seeds(bool create) {
  if (auto s = study_.itemAs<SeedsItem>(seeds_)) return s;
  auto vol = activeVolume();
  if (!vol) return nullptr;
  for (const auto& s : study_.itemsOf<SeedsItem>()) {
    const auto& src = s->provenance().sources;
    if (!src.empty() && src[0] == vol->id()) {
      seeds_ = s->id();
      return s;
    }
  }
  if (!create) return nullptr;
  auto s = std::make_shared<SeedsItem>();
  s->setName("Seeds");
  s->setProvenance({{vol->id()}, "seeds", ""});
  seeds_ = study_.addItemUndoable(s, "New seed list");
  return s;
}

void SegmentationPresenter::commitChanges(std::vector<LabelChange> changes,
                                          const std::string& text) {
  auto lm = labelMap(true);
  // An edit that changes nothing is not pushed: it would only add an empty step to the undo
  // history.
  if (!lm || changes.empty()) return;
  study_.undoStack().push(
      std::make_unique<LabelEditCommand>(study_, lm->id(), std::move(changes), text));
}

void SegmentationPresenter::commitMask(const Volume& mask, const std::string& text,
                                       bool overwriteOthers) {
  auto lm = labelMap(true);
  if (!lm) return;
  // Only the changed voxels are recorded (LabelEditCommand), which keeps the undo history small
  // even for a CT-sized label map.
  if (!(mask.geometry().dimensions == lm->volume()->geometry().dimensions) ||
      mask.scalarType() != ScalarType::UInt8)
    throw Error("the mask does not match the label map's grid");
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  const std::uint8_t* l = lm->voxels();
  const std::int64_t n = mask.geometry().voxelCount();
  std::vector<LabelChange> changes;
  for (std::int64_t i = 0; i < n; ++i) {
    const std::uint8_t before = l[i];
    std::uint8_t after = before;
    if (m[i]) {
      // Painting the label over background or itself; voxels of another label are kept unless
      // asked, so growing one organ does not eat a neighbouring one.
      if (before == 0 || before == label_ || overwriteOthers) after = label_;
    } else if (before == label_) {
      after = 0;
    }
    if (after != before) changes.push_back({i, before, after});
  }
  commitChanges(std::move(changes), text);
}

Volume SegmentationPresenter::currentMask() {
  auto lm = labelMap(false);
  auto vol = activeVolume();
  if (!vol) throw Error("no volume is open");
  Volume mask(vol->volume()->geometry(), ScalarType::UInt8);
  if (lm) {
    const std::uint8_t* l = lm->voxels();
    std::uint8_t* m = mask.dataAs<std::uint8_t>();
    const std::int64_t n = mask.geometry().voxelCount();
    // Without a label map the mask is empty: the operations then start from nothing.
    for (std::int64_t i = 0; i < n; ++i) m[i] = l[i] == label_;
  }
  return mask;
}

std::int64_t SegmentationPresenter::currentLabelVoxels() {
  auto lm = labelMap(false);
  if (!lm) return 0;
  const std::uint8_t* p = lm->voxels();
  const std::int64_t total = lm->volume()->geometry().voxelCount();
  std::int64_t count = 0;
  for (std::int64_t i = 0; i < total; ++i) count += p[i] == label_;
  return count;
}

double SegmentationPresenter::currentLabelMl() {
  auto lm = labelMap(false);
  if (!lm) return 0;
  const auto& sp = lm->volume()->geometry().spacing;
  // mm^3 per voxel from the spacing; 1 ml = 1000 mm^3.
  return static_cast<double>(currentLabelVoxels()) * sp[0] * sp[1] * sp[2] / 1000.0;
}

void SegmentationPresenter::setSeedPoints(std::vector<Vec3> points, const std::string& text) {
  auto s = seeds(true);
  if (!s) return;
  study_.undoStack().push(
      std::make_unique<SeedsEditCommand>(study_, s->id(), std::move(points), text));
}

void SegmentationPresenter::grow(const GrowSettings& settings) {
  auto vol = activeVolume();
  auto s = seeds(false);
  if (!vol || !s || s->points().empty()) {
    emit failed(tr("Grow"), tr("Place at least one seed first (Tools > Seeds)."));
    return;
  }
  // Everything the worker needs is copied into the lambda (seed points in world LPS mm, options),
  // so it never reads the study from the worker thread.
  const std::vector<Vec3> pts = s->points();
  seg::GrowOptions o;
  o.lower = settings.lower;
  o.upper = settings.upper;
  o.connectivity = settings.connectivity;
  o.maxDistanceMm = settings.maxDistanceMm;
  o.fillHoles = settings.fillHoles;
  const bool automatic = settings.automatic;
  const double mult = settings.multiplier;
  // The range the automatic growing used: written by the worker, read on the GUI thread once the
  // job has ended (the range, mean and SD; the mask goes to the commit).
  auto used = std::make_shared<seg::ConfidenceResult>();
  auto report = [this, used, automatic] {
    if (automatic) emit automaticRangeUsed(used->lower, used->upper, used->mean, used->stddev);
  };
  runMaskJob(
      tr("Region growing"),
      [=](const Volume& image, const Volume&, Progress& p) {
        if (automatic) {
          // The hole filling after the growing has its own share of the bar (it ran at 100 %).
          auto r =
              seg::growConfidenceConnected(image, pts, mult, 4, 1, o.connectivity, o.maxDistanceMm,
                                           o.fillHoles ? p.range(0, 0.8) : p.range());
          if (o.fillHoles) {
            p.setMessage("filling holes");
            r.mask = seg::fillHoles(r.mask, 6, p.range(0.8, 1));
          }
          used->lower = r.lower;
          used->upper = r.upper;
          used->mean = r.mean;
          used->stddev = r.stddev;
          return std::move(r.mask);
        }
        // The grow functions return the whole region; commitMask turns it into the label's changes.
        return seg::growConnectedThreshold(image, pts, o, p.range());
      },
      report);
}

void SegmentationPresenter::runMaskJob(
    const QString& title, std::function<Volume(const Volume&, const Volume&, Progress&)> op,
    std::function<void()> onCommitted) {
  auto vol = activeVolume();
  if (!vol) {
    emit failed(title, tr("Open a volume to segment it."));
    return;
  }
  // The image is shared, not copied (it is the largest thing in the study); the job's reference
  // keeps it alive even if its item is removed while the job runs.
  std::shared_ptr<const Volume> image = vol->volume();
  // Copies: the label map may be edited while the job runs; the job sees it as it was.
  auto mask = std::make_shared<Volume>(currentMask());
  // Written by the worker, read in the finished handler on the GUI thread, after the worker ended.
  auto result = std::make_shared<Volume>();
  auto* job = new BackgroundJob(
      title, [image, mask, result, op](Progress& p) { *result = op(*image, *mask, p); });
  const int generation = generation_;
  job_ = job;
  // finished is delivered on the GUI thread, so committing into the study is safe here. The label
  // map and label are looked up at commit time (commitMask).
  connect(job, &BackgroundJob::finished, this,
          [this, title, result, job, generation, onCommitted](bool ok, bool canceled,
                                                              const QString& error) {
            if (generation != generation_) return;  // the study was closed meanwhile
            if (job_ == job) job_ = nullptr;
            if (ok) {
              try {
                commitMask(*result, title.toStdString());
                if (onCommitted) onCommitted();
                emit committed(title);
              } catch (const std::exception& e) {
                emit failed(title, QString::fromUtf8(e.what()));
              }
            } else if (!canceled) {
              // Canceled or refused (the main window's status bar says why): no message box,
              // which would block the running job's Cancel button.
              emit failed(title, error);
            }
          });
  // The view model takes ownership of the job (the main window's job slot).
  view_.runJob(job);
}

}  // namespace viren
