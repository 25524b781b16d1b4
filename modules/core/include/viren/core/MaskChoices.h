#pragma once
/// \file MaskChoices.h
/// The study items a module can take as an organ mask (centerline, surface): label maps, then
/// uint8 volumes, and the default one the panes start with.

#include <QString>
#include <memory>
#include <vector>

#include "viren/core/StudyItem.h"

namespace viren {

class Study;
class Volume;

struct MaskChoice {
  ItemId id = 0;
  QString name;
  bool labelMap = false;
};

/// Label maps first, then uint8 volumes, in study order.
std::vector<MaskChoice> maskChoices(const Study& study);
/// The label map derived from the active volume, else the first choice; 0 when there is none.
ItemId defaultMaskChoice(const Study& study);
/// The voxels of a mask item (a label map's, or a uint8 volume's; shared, not copied) and its
/// name; null when `id` is neither.
std::shared_ptr<Volume> maskVoxels(const Study& study, ItemId id, QString* name = nullptr);

}  // namespace viren
