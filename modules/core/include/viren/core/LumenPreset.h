#pragma once
/// \file LumenPreset.h
/// What fills the lumen a view looks through, and where its wall begins, in CT values (HU):
/// an air-filled lumen (colon, airway) and a contrast-filled one (aorta). The one place of these
/// numbers: the endoscopic view's transfer functions (rendering logic) ramp the opacity between
/// lumenHu and wallHu, and the unfolded views (coverage logic) find the wall where the value
/// crosses threshold(), the middle of that ramp.

#include <string>

namespace viren {

enum class LumenPreset { Air, Contrast };

/// "air" / "contrast" (throws viren::Error naming both otherwise).
LumenPreset parseLumenPreset(const std::string& name);
/// The name parseLumenPreset reads.
std::string lumenPresetName(LumenPreset preset);

struct LumenWall {
  double lumenHu = 0;  ///< the lumen's side of the wall: fully transparent here
  double wallHu = 0;   ///< the wall's side: opaque from here
  /// The wall's level: half way between the two.
  double threshold() const { return (lumenHu + wallHu) / 2; }
  /// True where a value lies on the wall's side of threshold() (above it for air, below it for
  /// contrast).
  bool isWall(double hu) const { return wallHu > lumenHu ? hu >= threshold() : hu <= threshold(); }
};

/// Air: transparent below -700 HU, the mucosa opaque from -500 HU. Contrast: the blood
/// transparent above 180 HU, the wall and soft tissue opaque below 120 HU.
inline LumenWall lumenWall(LumenPreset preset) {
  return preset == LumenPreset::Air ? LumenWall{-700, -500} : LumenWall{180, 120};
}

}  // namespace viren
