#include "viren/core/NavigationPosition.h"

namespace viren {

void NavigationPosition::publish(ItemId path, double sMm, const Vec3& pointMm) {
  if (path == pathId_ && sMm == s_ && pointMm == point_ && !cameraMoved_) return;
  cameraMoved_ = false;
  pathId_ = path;
  s_ = sMm;
  point_ = pointMm;
  emit changed();
}

void NavigationPosition::requestMove(qulonglong path, double sMm) { emit moveRequested(path, sMm); }

void NavigationPosition::requestPose(ItemId path, double sMm, const CameraPose& pose) {
  emit poseRequested(path, sMm, pose);
}

}  // namespace viren

namespace viren {

namespace {
struct ActionName {
  NavigationAction action;
  const char* name;
  const char* title;
};
constexpr ActionName kActions[] = {
    {NavigationAction::ToggleAutopilot, "autopilot", "Start / stop the autopilot"},
    {NavigationAction::Reverse, "reverse", "Reverse the flight direction"},
    {NavigationAction::MarkFinding, "mark-finding", "Mark a finding at the centre of the view"},
    {NavigationAction::ResetView, "reset-view", "Look along the path again"},
    {NavigationAction::NextFinding, "next-finding", "Fly to the next finding"},
    {NavigationAction::PreviousFinding, "previous-finding", "Fly to the previous finding"},
    {NavigationAction::ToggleMode, "toggle-mode", "Next navigation mode"},
};
}  // namespace

const std::vector<NavigationAction>& navigationActions() {
  static const std::vector<NavigationAction> all = [] {
    std::vector<NavigationAction> v;
    for (const ActionName& a : kActions) v.push_back(a.action);
    return v;
  }();
  return all;
}

std::string navigationActionName(NavigationAction a) {
  for (const ActionName& n : kActions)
    if (n.action == a) return n.name;
  return "none";
}

std::string navigationActionTitle(NavigationAction a) {
  for (const ActionName& n : kActions)
    if (n.action == a) return n.title;
  return "None";
}

std::optional<NavigationAction> navigationActionFromName(const std::string& name) {
  if (name == "none") return NavigationAction::None;
  for (const ActionName& n : kActions)
    if (name == n.name) return n.action;
  return std::nullopt;
}

}  // namespace viren
