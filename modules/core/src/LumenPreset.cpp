#include "viren/core/LumenPreset.h"

#include "viren/core/Error.h"

namespace viren {

// The names are what the CLI and the panes' settings use; an unknown one is an error rather than
// a silent default, so a typo in a script does not render with the wrong lumen.
LumenPreset parseLumenPreset(const std::string& name) {
  if (name == "air") return LumenPreset::Air;
  if (name == "contrast") return LumenPreset::Contrast;
  throw Error("unknown lumen preset '" + name + "' (use air or contrast)");
}

std::string lumenPresetName(LumenPreset preset) {
  return preset == LumenPreset::Air ? "air" : "contrast";
}

}  // namespace viren
