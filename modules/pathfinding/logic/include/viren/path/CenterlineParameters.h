#pragma once
/// \file CenterlineParameters.h
/// The one definition of each numeric centerline parameter: its name, range, default, unit and
/// help. `viren-cli centerline` / `skeleton` check their options against it, the Centerline
/// pane's spin boxes take their limits, defaults, steps and tool tips from it, and the PATH.json
/// reader (readPathJson) checks "preparation.close_mm" with it, so a file the CLI writes is
/// always one the workstation reads (before this table the three disagreed: close-mm was 0-100 in
/// the CLI, 0-20 in the pane and 0-50 in the reader). Tests check both directions.

#include <string>
#include <vector>

#include "viren/core/NumericParameter.h"
#include "viren/core/PathItem.h"

namespace viren::path {

using viren::NumericParameter;

/// --prune-factor: a terminal branch shorter than this many lumen radii at its junction...
extern const NumericParameter kPruneFactor;
/// --prune-min-mm: ...and shorter than this many mm is pruned.
extern const NumericParameter kPruneMinMm;
/// --step-mm: spacing of the output path's points.
extern const NumericParameter kStepMm;
/// --close-mm: radius of the morphological closing of the lumen (0 = off); PATH.json
/// "preparation.close_mm".
extern const NumericParameter kCloseMm;
/// --centring-iterations: rounds of centring the path (CenterlineOptions::centringIterations).
extern const NumericParameter kCentringIterations;

/// Every numeric parameter above, in the CLI's usage order.
const std::vector<const NumericParameter*>& centerlineParameters();

/// Reads a PATH.json written by `viren-cli centerline` or the Centerline pane (the core reader
/// viren::readPathJson parses it) and checks its parameters against the table: a close_mm outside
/// kCloseMm is refused with the range. Throws viren::IoError with the reason.
PathData readPathJson(const std::string& file);

}  // namespace viren::path
