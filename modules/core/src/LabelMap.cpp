#include "viren/core/LabelMap.h"

#include "viren/core/Error.h"
#include "viren/core/Study.h"

namespace viren {

LabelMapItem::LabelMapItem(std::shared_ptr<Volume> labels, std::vector<Label> table)
    : volume_(std::move(labels)), labels_(std::move(table)) {
  // uint8 by design: values 1..255 are labels, 0 is background, and the overlay renderer and
  // the edit commands index the voxels as bytes.
  if (!volume_ || volume_->scalarType() != ScalarType::UInt8)
    throw Error("a label map needs a uint8 volume");
}

// A linear search: a label table holds a few entries. Null for a value with no entry.
const Label* LabelMapItem::label(std::uint8_t value) const {
  for (const Label& l : labels_)
    if (l.value == value) return &l;
  return nullptr;
}

// Same grid as the reference volume (voxel for voxel), all background.
std::shared_ptr<LabelMapItem> LabelMapItem::emptyLike(const Volume& reference) {
  auto v = std::make_shared<Volume>(reference.geometry(), ScalarType::UInt8);
  return std::make_shared<LabelMapItem>(v);
}

LabelEditCommand::LabelEditCommand(Study& study, ItemId labelMap, std::vector<LabelChange> changes,
                                   std::string text)
    : study_(study), labelMap_(labelMap), changes_(std::move(changes)), text_(std::move(text)) {}

// An edit is stored as a sparse list of changed voxels (index, before, after) rather than a
// copy of the whole map, so the undo history of many brush strokes stays small. The item is
// looked up by id each time, because undo may run after the map was removed and re-added.
void LabelEditCommand::apply(bool forward) {
  auto item = study_.itemAs<LabelMapItem>(labelMap_);
  if (!item) throw Error("the label map of this edit is no longer in the study");
  std::uint8_t* p = item->voxels();
  const std::int64_t n = item->volume()->geometry().voxelCount();
  // The range check guards against a change list recorded for another grid.
  for (const LabelChange& c : changes_)
    if (c.index >= 0 && c.index < n) p[c.index] = forward ? c.after : c.before;
  // The voxels changed under the cached min/max; notifying repaints the overlays.
  item->volume()->invalidateRange();
  study_.notifyItemChanged(labelMap_);
}

void LabelEditCommand::redo() { apply(true); }
void LabelEditCommand::undo() { apply(false); }

// The change list between two versions of a map (e.g. before and after a region grow).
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
  // The "before" state is captured when the command is made, i.e. before push() redoes it.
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
