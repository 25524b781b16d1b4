#pragma once
/// \file NumericParameter.h
/// A module parameter's one definition: name, inclusive range, default, unit, decimals, step and
/// help. A module keeps a table of them (pathfinding: CenterlineParameters.h, segmentation:
/// SegmentParameters.h) that its CLI command checks options against, its pane's spin boxes take
/// their limits from and its file readers check values with, so the three never disagree.

#include <QString>
#include <string>

#include "viren/core/Error.h"

namespace viren {

struct NumericParameter {
  const char* name;     ///< the CLI option without dashes ("close-mm")
  double min;           ///< smallest accepted value
  double max;           ///< largest accepted value
  double defaultValue;  ///< equals the module's options' default (each table tests it)
  const char* unit;     ///< "mm", "HU", "x radius" (the CLI's messages, the pane's suffix)
  int decimals;         ///< what the pane shows
  double step;          ///< the pane's spin box step
  const char* help;     ///< one sentence: the CLI's usage line and the pane's tool tip

  bool accepts(double v) const { return v >= min && v <= max; }  // false for NaN
  /// "0 to 50 mm" (the limits in their shortest form, as a person types them).
  std::string rangeText() const {
    return QString::number(min).toStdString() + " to " + QString::number(max).toStdString() +
           (*unit ? std::string(" ") + unit : std::string());
  }
  /// Throws viren::Error "`what` must be <rangeText()>" unless accepts(v).
  void check(double v, const std::string& what) const {
    if (!accepts(v)) throw Error(what + " must be " + rangeText());
  }
};

}  // namespace viren
