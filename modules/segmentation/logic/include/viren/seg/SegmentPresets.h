#pragma once
/// \file SegmentPresets.h
/// Threshold ranges per task for region growing, offered by the Segmentation pane as presets
/// (the pane's "Custom" is any other range). A colon or an airway is air in the lumen; a CT
/// angiogram's lumen is contrast-enhanced blood: one default range cannot serve both, and the
/// airway's range used to be the pane's only one. `viren-cli segment --preset ID` takes the same
/// table (its --lower/--upper override a preset's limit), so a batch run (the cohort workflow,
/// packaging/workflows/cohort) names the task instead of copying the numbers.

#include <string>
#include <vector>

namespace viren::seg {

struct ThresholdPreset {
  const char* id;    ///< stable key ("air", "lung-airway", "cta")
  const char* name;  ///< what the pane lists
  double lower;      ///< inclusive, HU
  double upper;      ///< inclusive, HU
  const char* help;  ///< why this range (the pane's tool tip)
};

/// The presets in the pane's order. The first whose range equals the CLI's default
/// (kLower..kUpper) is what the pane starts with.
const std::vector<ThresholdPreset>& thresholdPresets();

/// The preset whose range is [lower, upper] (to 0.01 HU), or null: a custom range.
const ThresholdPreset* presetForRange(double lower, double upper);

/// The preset with this id ("air", ...), or null.
const ThresholdPreset* presetById(const std::string& id);

/// The ids in the table's order, comma separated ("air, lung-airway, cta"), for messages.
std::string presetIdList();

}  // namespace viren::seg
