#include "viren/path/CenterlineParameters.h"

#include "viren/core/Error.h"

namespace viren::path {

// Ranges: the CLI's (the older, scripted contract) where it had one; the pane's where the CLI
// only refused negative values. The closing radius: 50 mm, far above any useful value (about one
// voxel cleans a noisy mask) and what the reader accepted before.
const NumericParameter kPruneFactor{
    "prune-factor",
    0,
    20,
    3,
    "x radius",
    1,
    0.5,
    "A terminal branch shorter than this many lumen radii (at its junction) and shorter than "
    "the minimum length is pruned, repeatedly"};
const NumericParameter kPruneMinMm{
    "prune-min-mm", 0, 500, 20,
    "mm",           1, 1,   "Minimum length in mm a terminal branch needs to be kept"};
const NumericParameter kStepMm{"step-mm", 0.01, 100, 1,
                               "mm",      2,    0.1, "Spacing of the points of the output path"};
const NumericParameter kCloseMm{
    "close-mm",
    0,
    50,
    0,
    "mm",
    1,
    0.5,
    "Close handles (tunnels) narrower than about twice this radius with a morphological closing "
    "before thinning (0 = off)"};

// Centring converges in two or three rounds on the phantoms of tools/compare_paths.py (each round
// only re-aims the cross-sections after the previous one straightened the path); 4 leaves a
// margin, 20 is far beyond any use and bounds the cost (about 20 ms a round on a 1.3 m colon).
const NumericParameter kCentringIterations{
    "centring-iterations",
    0,
    20,
    4,
    "",
    0,
    1,
    "Rounds of centring the path in the lumen's cross-sections after the route on the skeleton, "
    "the path extended to the start and target beyond the skeleton's ends (0 = off)"};

const std::vector<const NumericParameter*>& centerlineParameters() {
  static const std::vector<const NumericParameter*> all{&kPruneFactor, &kPruneMinMm, &kStepMm,
                                                        &kCloseMm, &kCentringIterations};
  return all;
}

PathData readPathJson(const std::string& file) {
  PathData d = viren::readPathJson(file);
  if (!kCloseMm.accepts(d.closeMm))
    throw IoError(file + ": preparation.close_mm must be " + kCloseMm.rangeText());
  return d;
}

}  // namespace viren::path
