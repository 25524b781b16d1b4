#pragma once
/// \file SegmentPresets.h
/// Threshold ranges per task for region growing, offered by the Segmentation pane as presets
/// (the pane's "Custom" is any other range). A colon or an airway is air in the lumen; a CT
/// angiogram's lumen is contrast-enhanced blood: one default range cannot serve both, and the
/// airway's range used to be the pane's only one. `viren-cli segment` keeps its own defaults
/// (SegmentParameters.h): the presets are the pane's, the CLI contract is unchanged.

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

}  // namespace viren::seg
