#include "viren/core/LabelMap.h"

#include "viren/core/Error.h"
#include "viren/core/Study.h"

namespace viren {

LabelMapItem::LabelMapItem(std::shared_ptr<Volume> labels, std::vector<Label> table)
    : volume_(std::move(labels)), labels_(std::move(table)) {
  if (!volume_ || volume_->scalarType() != ScalarType::UInt8)
    throw Error("a label map needs a uint8 volume");
}

const Label* LabelMapItem::label(std::uint8_t value) const {
  for (const Label& l : labels_)
    if (l.value == value) return &l;
  return nullptr;
}

std::shared_ptr<LabelMapItem> LabelMapItem::emptyLike(const Volume& reference) {
  auto v = std::make_shared<Volume>(reference.geometry(), ScalarType::UInt8);
  return std::make_shared<LabelMapItem>(v);
}

LabelEditCommand::LabelEditCommand(Study& study, ItemId labelMap, std::vector<LabelChange> changes,
                                   std::string text)
    : study_(study), labelMap_(labelMap), changes_(std::move(changes)), text_(std::move(text)) {}

void LabelEditCommand::apply(bool forward) {
  auto item = study_.itemAs<LabelMapItem>(labelMap_);
  if (!item) throw Error("the label map of this edit is no longer in the study");
  std::uint8_t* p = item->voxels();
  const std::int64_t n = item->volume()->geometry().voxelCount();
  for (const LabelChange& c : changes_)
    if (c.index >= 0 && c.index < n) p[c.index] = forward ? c.after : c.before;
  item->volume()->invalidateRange();
  study_.notifyItemChanged(labelMap_);
}

void LabelEditCommand::redo() { apply(true); }
void LabelEditCommand::undo() { apply(false); }

std::vector<LabelChange> LabelEditCommand::diff(const std::uint8_t* before,
                                                const std::uint8_t* after, std::int64_t count) {
  std::vector<LabelChange> out;
  for (std::int64_t i = 0; i < count; ++i)
    if (before[i] != after[i]) out.push_back({i, before[i], after[i]});
  return out;
}

SeedsEditCommand::SeedsEditCommand(Study& study, ItemId seeds, std::vector<Vec3> after,
                                   std::string text)
    : study_(study), seeds_(seeds), after_(std::move(after)), text_(std::move(text)) {
  if (auto s = study_.itemAs<SeedsItem>(seeds_)) before_ = s->points();
}

void SeedsEditCommand::redo() {
  auto s = study_.itemAs<SeedsItem>(seeds_);
  if (!s) throw Error("the seed list of this edit is no longer in the study");
  s->points() = after_;
  study_.notifyItemChanged(seeds_);
}

void SeedsEditCommand::undo() {
  auto s = study_.itemAs<SeedsItem>(seeds_);
  if (!s) throw Error("the seed list of this edit is no longer in the study");
  s->points() = before_;
  study_.notifyItemChanged(seeds_);
}

}  // namespace viren
