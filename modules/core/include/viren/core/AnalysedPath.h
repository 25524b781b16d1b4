#pragma once
/// \file AnalysedPath.h
/// Which path of the study a pane that works along a path (the lumen profile, the CPR, the
/// unfolded views) follows: the one the endoscope flies (NavigationPosition) when it belongs to
/// the active volume, else the newest path of the active volume. One rule, so that every such
/// pane shows the same path.

#include "viren/core/StudyItem.h"

namespace viren {

class NavigationPosition;
class Study;

/// The path item to analyse (0: the active volume has none).
ItemId analysedPath(const Study& study, const NavigationPosition& navigation);

}  // namespace viren
