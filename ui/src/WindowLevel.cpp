#include "viren/ui/WindowLevel.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "viren/core/Volume.h"

namespace viren {

// Common radiology windows as (width, level) in HU. "Air / lumen" is for virtual endoscopy:
// it spreads the range from air to soft tissue, where the lumen wall lies.
const std::vector<WindowLevelPreset>& ctWindowPresets() {
  static const std::vector<WindowLevelPreset> presets = {
      {"Soft tissue", {400, 40}, "F1"}, {"Lung", {1500, -600}, "F2"},
      {"Bone", {2000, 400}, "F3"},      {"Air / lumen", {1000, -500}, "F4"},
      {"Brain", {80, 40}, "F5"},
  };
  return presets;
}

WindowLevel defaultWindowLevel(const Volume& v) {
  const auto [mn, mx] = v.range();
  // Without a modality, a range from about air (-1000 HU) to tissue or bone, but not the large
  // values of an MR or a raw scanner count, is taken for a CT in HU.
  const bool ctLike = v.metadata().modality == "CT" || (mn <= -900 && mx >= 200 && mx < 5000);
  if (ctLike) return ctWindowPresets()[0].wl;
  // Percentiles from a strided sample of the voxels (fast on big volumes).
  const std::int64_t n = v.geometry().voxelCount();
  // About 200000 samples: plenty for stable percentiles.
  const std::int64_t stride = std::max<std::int64_t>(1, n / 200000);
  std::vector<double> s;
  s.reserve(static_cast<std::size_t>(n / stride + 1));
  dispatchScalar(v.scalarType(), const_cast<void*>(v.data()), [&](auto* p) {
    // Non-finite voxels (NaN in a float volume) are skipped: NaN breaks the ordering std::sort
    // needs, and the window would come out NaN.
    for (std::int64_t i = 0; i < n; i += stride) {
      const double x = static_cast<double>(p[i]);
      if (std::isfinite(x)) s.push_back(x);
    }
  });
  if (s.empty()) return {1, 0};
  std::sort(s.begin(), s.end());
  // The 1st and 99th percentiles, so a few extreme voxels (metal, padding) do not squeeze the
  // image into a narrow grey band.
  const double lo = s[s.size() / 100], hi = s[s.size() - 1 - s.size() / 100];
  const double w = std::max(hi - lo, 1e-6);
  return {w, (hi + lo) / 2};
}

}  // namespace viren
