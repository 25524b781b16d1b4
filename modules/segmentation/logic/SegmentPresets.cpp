#include "viren/seg/SegmentPresets.h"

#include <cmath>

namespace viren::seg {

const std::vector<ThresholdPreset>& thresholdPresets() {
  static const std::vector<ThresholdPreset> all{
      {"air", "Colon / airway air", -1100, -700,
       "Lumen air of a distended colon or of the large airways (about -1000 HU); the upper limit "
       "-700 HU takes in the partial-volume rim at the wall and stays far below soft tissue "
       "(-100..100 HU). In aerated lung the parenchyma (about -850 HU) is inside this range: "
       "there use \"Airway in aerated lung\" or the leak guard."},
      {"lung-airway", "Airway in aerated lung", -1100, -930,
       "Air of the bronchial tree without the lung parenchyma around it (about -900..-800 HU), "
       "so the growing does not leak into the lung; `viren-cli segment`'s default range."},
      {"cta", "CTA lumen (contrast)", 150, 600,
       "Contrast-enhanced arterial lumen of a CT angiogram (diagnostic studies aim at 250 HU or "
       "more, typically 300..500 HU): 150 HU stays above unenhanced blood, thrombus and soft "
       "tissue (30..100 HU), 600 HU below most calcified plaque and cortical bone (700 HU and "
       "more). Raise the lower limit for a dense bolus, lower it for a weak one."},
  };
  return all;
}

const ThresholdPreset* presetForRange(double lower, double upper) {
  for (const ThresholdPreset& p : thresholdPresets())
    if (std::abs(p.lower - lower) < 0.01 && std::abs(p.upper - upper) < 0.01) return &p;
  return nullptr;
}

const ThresholdPreset* presetById(const std::string& id) {
  for (const ThresholdPreset& p : thresholdPresets())
    if (id == p.id) return &p;
  return nullptr;
}

std::string presetIdList() {
  std::string list;
  for (const ThresholdPreset& p : thresholdPresets())
    list += (list.empty() ? "" : ", ") + std::string(p.id);
  return list;
}

}  // namespace viren::seg
