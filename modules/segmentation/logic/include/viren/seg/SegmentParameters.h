#pragma once
/// \file SegmentParameters.h
/// The one definition of each numeric region-growing parameter that `viren-cli segment` and the
/// Segmentation pane share: the CLI checks its options against these ranges and the pane's spin
/// boxes take their limits, defaults, steps and tool tips from them (tested both ways). Before,
/// the pane stopped at -3000..5000 HU while the CLI took any threshold, and the CLI took any
/// multiplier and distance the pane could not show.

#include <vector>

#include "viren/core/NumericParameter.h"

namespace viren::seg {

/// --lower / --upper: the inclusive threshold range in image units (HU for CT). Wide enough for
/// MR and float images; the defaults are the pane's air range.
extern const NumericParameter kLower;
extern const NumericParameter kUpper;
/// --max-distance: the leak guard (straight-line mm from the nearest seed), 0 = off.
extern const NumericParameter kMaxDistanceMm;
/// --multiplier: confidence connected's range, mean +- multiplier x SD.
extern const NumericParameter kMultiplier;
/// --iterations and --radius of confidence connected (the pane uses the defaults).
extern const NumericParameter kIterations;
extern const NumericParameter kSeedRadius;

/// Every parameter above, in the CLI's usage order.
const std::vector<const NumericParameter*>& segmentParameters();

}  // namespace viren::seg
