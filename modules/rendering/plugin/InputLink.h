#pragma once
/// \file InputLink.h
/// What the rendering plugin does for input devices (issue 17), which the input plugin reads:
/// the plugins know each other only through core (NavigationPosition.h).
/// - motionRequested is applied to the camera at once (NavigationPresenter::drive, in the mode
///   that is on), with the seconds the input module measured;
/// - actionRequested: the autopilot, reverse, mark a finding at the view's centre, look along the
///   path, fly to the next or previous finding along the travel direction (its stored camera, or
///   its path point), the next navigation mode;
/// - the mode's name and the autopilot's speed are published with every state change
///   (NavigationPosition::publishState).

#include <string>

namespace viren {

class NavigationPresenter;
struct UiContext;

void registerInputLink(UiContext& ui, NavigationPresenter& navigation);

}  // namespace viren
