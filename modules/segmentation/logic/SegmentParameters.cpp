#include "viren/seg/SegmentParameters.h"

namespace viren::seg {

const NumericParameter kLower{"lower", -1e6, 1e6, -1100,
                              "HU",    0,    10,  "Lowest value that joins the region (inclusive)"};
const NumericParameter kUpper{
    "upper", -1e6, 1e6, -930, "HU", 0, 10, "Highest value that joins the region (inclusive)"};
const NumericParameter kMaxDistanceMm{
    "max-distance",
    0,
    2000,
    0,
    "mm",
    0,
    5,
    "Leak guard: nothing farther than this from a seed is grown (0 = off)"};
const NumericParameter kMultiplier{
    "multiplier", 0.5, 10,  2.5,
    "x SD",       1,   0.1, "Automatic range: the region's mean +- this many standard deviations"};
const NumericParameter kIterations{
    "iterations", 0, 1000, 4, "", 0, 1, "Automatic range: times the range is re-estimated"};
const NumericParameter kSeedRadius{
    "radius",
    0,
    50,
    1,
    "voxels",
    0,
    1,
    "Automatic range: the first estimate uses the (2 radius + 1)^3 voxels around the seeds"};

const std::vector<const NumericParameter*>& segmentParameters() {
  static const std::vector<const NumericParameter*> all{&kLower,      &kUpper,      &kMaxDistanceMm,
                                                        &kMultiplier, &kIterations, &kSeedRadius};
  return all;
}

}  // namespace viren::seg
