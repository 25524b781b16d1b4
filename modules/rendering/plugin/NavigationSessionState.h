#pragma once
/// \file NavigationSessionState.h
/// The flight a session keeps (UiContext::sessionState, key "navigation"): the path flown (its
/// item id), the camera pose, arc length, travel direction, mode, field of view, autopilot speed
/// and the stored keyframes. Restoring flies the same path, puts the camera and keyframes back at
/// once and the mode once the path's collision field is prepared (guided modes need it).

#include <string>

namespace viren {

class NavigationPresenter;
struct UiContext;

void registerNavigationState(UiContext& ui, const std::string& moduleName,
                             NavigationPresenter& presenter);

}  // namespace viren
