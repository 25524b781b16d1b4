#include "SegmentationSession.h"

#include "viren/core/Error.h"
#include "viren/core/Study.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

SegmentationSession::SegmentationSession(UiContext& ui) : ui_(ui) {
  connect(&ui_.study, &Study::itemRemoved, this, [this](ItemId id) {
    if (id == labelMap_) labelMap_ = 0;
    if (id == seeds_) seeds_ = 0;
    emit changed();
  });
  connect(&ui_.study, &Study::itemChanged, this, [this](ItemId) { emit changed(); });
  connect(&ui_.study, &Study::itemAdded, this, [this](ItemId) { emit changed(); });
  connect(&ui_.study, &Study::activeVolumeChanged, this, [this] {
    labelMap_ = 0;
    seeds_ = 0;
    emit changed();
  });
}

Study& SegmentationSession::study() { return ui_.study; }
SliceViewerModel& SegmentationSession::viewer() { return ui_.viewer; }

std::shared_ptr<VolumeItem> SegmentationSession::activeVolume() const {
  return ui_.study.itemAs<VolumeItem>(ui_.study.activeVolume());
}

std::shared_ptr<LabelMapItem> SegmentationSession::labelMap(bool create) {
  if (auto lm = ui_.study.itemAs<LabelMapItem>(labelMap_)) return lm;
  auto vol = activeVolume();
  if (!vol) return nullptr;
  // Reuse a label map derived from the active volume with the same grid.
  for (const auto& lm : ui_.study.itemsOf<LabelMapItem>()) {
    const auto& src = lm->provenance().sources;
    if (!src.empty() && src[0] == vol->id() &&
        lm->volume()->geometry() == vol->volume()->geometry()) {
      labelMap_ = lm->id();
      return lm;
    }
  }
  if (!create) return nullptr;
  auto lm = LabelMapItem::emptyLike(*vol->volume());
  lm->setName("Segmentation of " + vol->name());
  lm->setProvenance({{vol->id()}, "new label map", ""});
  labelMap_ = ui_.study.addItemUndoable(lm, "New label map");
  emit changed();
  return lm;
}

std::shared_ptr<SeedsItem> SegmentationSession::seeds(bool create) {
  if (auto s = ui_.study.itemAs<SeedsItem>(seeds_)) return s;
  auto vol = activeVolume();
  if (!vol) return nullptr;
  for (const auto& s : ui_.study.itemsOf<SeedsItem>()) {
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
  seeds_ = ui_.study.addItemUndoable(s, "New seed list");
  return s;
}

void SegmentationSession::commitChanges(std::vector<LabelChange> changes, const std::string& text) {
  auto lm = labelMap(true);
  if (!lm || changes.empty()) return;
  ui_.study.undoStack().push(
      std::make_unique<LabelEditCommand>(ui_.study, lm->id(), std::move(changes), text));
}

void SegmentationSession::commitMask(const Volume& mask, const std::string& text,
                                     bool overwriteOthers) {
  auto lm = labelMap(true);
  if (!lm) return;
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
      if (before == 0 || before == label_ || overwriteOthers) after = label_;
    } else if (before == label_) {
      after = 0;
    }
    if (after != before) changes.push_back({i, before, after});
  }
  commitChanges(std::move(changes), text);
}

Volume SegmentationSession::currentMask() {
  auto lm = labelMap(false);
  auto vol = activeVolume();
  if (!vol) throw Error("no volume is open");
  Volume mask(vol->volume()->geometry(), ScalarType::UInt8);
  if (lm) {
    const std::uint8_t* l = lm->voxels();
    std::uint8_t* m = mask.dataAs<std::uint8_t>();
    const std::int64_t n = mask.geometry().voxelCount();
    for (std::int64_t i = 0; i < n; ++i) m[i] = l[i] == label_;
  }
  return mask;
}

void SegmentationSession::setSeedPoints(std::vector<Vec3> points, const std::string& text) {
  auto s = seeds(true);
  if (!s) return;
  ui_.study.undoStack().push(
      std::make_unique<SeedsEditCommand>(ui_.study, s->id(), std::move(points), text));
}

}  // namespace viren
