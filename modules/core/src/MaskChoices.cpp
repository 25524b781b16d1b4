#include "viren/core/MaskChoices.h"

#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"

namespace viren {

// What the panes offer as a mask: every label map, then every uint8 volume (a mask opened
// as a plain file). The flag says which of the two kinds each choice is.
std::vector<MaskChoice> maskChoices(const Study& study) {
  std::vector<MaskChoice> out;
  for (const auto& lm : study.itemsOf<LabelMapItem>())
    out.push_back({lm->id(), QString::fromStdString(lm->name()), true});
  for (const auto& v : study.itemsOf<VolumeItem>())
    if (v->volume() && v->volume()->scalarType() == ScalarType::UInt8)
      out.push_back({v->id(), QString::fromStdString(v->name()), false});
  return out;
}

// Preferably a label map made on the volume being shown; else the first choice; 0 if none.
ItemId defaultMaskChoice(const Study& study) {
  const ItemId active = study.activeVolume();
  for (const auto& lm : study.itemsOf<LabelMapItem>()) {
    const auto& src = lm->provenance().sources;
    if (!src.empty() && src[0] == active) return lm->id();
  }
  const std::vector<MaskChoice> choices = maskChoices(study);
  return choices.empty() ? 0 : choices.front().id;
}

// Shares the item's voxels (no copy): callers that hand them to a background job keep the
// shared pointer, so the item may be removed meanwhile. Null for an item that is not a
// uint8 mask (or no longer in the study).
std::shared_ptr<Volume> maskVoxels(const Study& study, ItemId id, QString* name) {
  std::shared_ptr<Volume> src;
  std::string n;
  if (auto lm = study.itemAs<LabelMapItem>(id)) {
    src = lm->volume();
    n = lm->name();
  } else if (auto v = study.itemAs<VolumeItem>(id)) {
    src = v->volume();
    n = v->name();
  }
  if (!src || src->scalarType() != ScalarType::UInt8) return nullptr;
  if (name) *name = QString::fromStdString(n);
  return src;
}

}  // namespace viren
