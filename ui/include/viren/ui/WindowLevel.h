#pragma once
/// \file WindowLevel.h
/// Window/level and the CT presets radiologists expect.

#include <QString>
#include <vector>

namespace viren {

struct WindowLevel {
  double window = 400;  ///< width of the displayed value range (HU)
  double level = 40;    ///< centre of the displayed value range (HU)
  bool operator==(const WindowLevel&) const = default;
};

struct WindowLevelPreset {
  QString name;
  WindowLevel wl;
  QString shortcut;  ///< e.g. "F1"
};

/// Soft tissue (400/40), lung (1500/-600), bone (2000/400), air/lumen (1000/-500) ...
const std::vector<WindowLevelPreset>& ctWindowPresets();

/// A starting window/level for a volume: the soft-tissue preset for CT-like ranges, otherwise
/// the 1st..99th percentile of its values.
class Volume;
WindowLevel defaultWindowLevel(const Volume& v);

}  // namespace viren
