#include "viren/core/MaskChoices.h"

#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"

namespace viren {

std::vector<MaskChoice> maskChoices(const Study& study) {
  std::vector<MaskChoice> out;
  for (const auto& lm : study.itemsOf<LabelMapItem>())
    out.push_back({lm->id(), QString::fromStdString(lm->name()), true});
  for (const auto& v : study.itemsOf<VolumeItem>())
    if (v->volume() && v->volume()->scalarType() == ScalarType::UInt8)
      out.push_back({v->id(), QString::fromStdString(v->name()), false});
  return out;
}

ItemId defaultMaskChoice(const Study& study) {
  const ItemId active = study.activeVolume();
  for (const auto& lm : study.itemsOf<LabelMapItem>()) {
    const auto& src = lm->provenance().sources;
    if (!src.empty() && src[0] == active) return lm->id();
  }
  const std::vector<MaskChoice> choices = maskChoices(study);
  return choices.empty() ? 0 : choices.front().id;
}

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
