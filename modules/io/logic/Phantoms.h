#pragma once
/// \file Phantoms.h
/// Synthetic CT-like phantoms the project generates itself, with known geometry and a known true
/// lumen, for tests, demos and benchmarks.

#include <string>
#include <vector>

#include "viren/core/Volume.h"

namespace viren {

struct PhantomOptions {
  std::string kind = "head";  ///< "head" or "tube"
  std::array<std::int64_t, 3> dimensions{128, 128, 96};
  Vec3 spacing{1.0, 1.0, 1.5};
  Vec3 origin{0, 0, 0};  ///< 0,0,0 = centre the volume on the world origin
  bool oblique = false;  ///< rotate the grid 20 degrees about z and mirror x
  double noiseHu = 20;   ///< standard deviation of Gaussian noise (HU)
  unsigned seed = 1;
};

/// Names accepted by `kind`.
std::vector<std::string> phantomKinds();

/// Generates an int16 HU volume:
///  - "head": air outside, an ellipsoidal head (soft tissue 40 HU, brain 30 HU) in a 1000 HU
///    skull, two air-filled maxillary sinuses and a nasal airway of -1000 HU.
///  - "tube": a curved air-filled tube (radius 6 mm) in soft tissue, open at both ends.
/// Throws viren::Error for an unknown kind or absurd sizes.
Volume makePhantom(const PhantomOptions& options);

}  // namespace viren
