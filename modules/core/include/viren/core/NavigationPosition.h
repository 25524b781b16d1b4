#pragma once
/// \file NavigationPosition.h
/// Where the endoscope camera is along the path, for every pane that shows it (the lumen
/// profile's marker, the cross-section at the camera, the CPR's row), and the way such a pane
/// asks the camera to go somewhere (a click on the profile). Plugins do not know each other: the
/// navigation (the rendering plugin, which owns the camera) publishes its position here and obeys
/// moveRequested(); the others read position() and call requestMove(). Without a navigation
/// (its plugin absent) nothing obeys the request, and the requester shows the point itself.
///
/// One instance per workstation, owned by the slice viewer's shared state
/// (SliceViewerModel::navigation()); QtCore only, so headless presenters take it too.

#include <QObject>
#include <optional>
#include <string>
#include <vector>

#include "viren/core/Finding.h"
#include "viren/core/StudyItem.h"
#include "viren/core/Vec3.h"

namespace viren {

/// A velocity command for the endoscope from an input device (a 6-DOF controller; the input
/// module's InputProfile turns the device's axes into it), in camera axes: translation in mm/s
/// (x right, y up, z forward) and rotation in rad/s (yaw, positive left; pitch, positive up;
/// roll). The camera's owner applies it for `seconds` (the time since the input module's previous
/// command, measured on its own clock, so the speed does not depend on the rendering's frame
/// rate) through nav::NavigationController::drive, in the navigation mode that is on.
struct NavigationMotion {
  Vec3 translationMmPerS{0, 0, 0};
  Vec3 rotationRadPerS{0, 0, 0};
  double seconds = 0;
};

/// What an input device's button (or any other source) can ask of the navigation. The names
/// (navigationActionName) are what input profiles store.
enum class NavigationAction {
  None = 0,
  ToggleAutopilot,  ///< start / stop the autopilot
  Reverse,          ///< reverse the flight direction
  MarkFinding,      ///< mark a finding at the wall in the centre of the view
  ResetView,        ///< look along the path again
  NextFinding,      ///< fly to the next finding along the travel direction
  PreviousFinding,  ///< fly to the previous finding
  ToggleMode,       ///< next navigation mode (planned, guided on path, guided soft, manual)
};
/// Every action except None, in the order the input settings list them.
const std::vector<NavigationAction>& navigationActions();
/// "autopilot", "reverse", "mark-finding", "reset-view", "next-finding", "previous-finding",
/// "toggle-mode"; "none" for None.
std::string navigationActionName(NavigationAction a);
/// What the user reads ("Start / stop the autopilot").
std::string navigationActionTitle(NavigationAction a);
/// The action named `name` (navigationActionName); nullopt for an unknown name.
std::optional<NavigationAction> navigationActionFromName(const std::string& name);

class NavigationPosition : public QObject {
  Q_OBJECT
  Q_PROPERTY(double arcLength READ arcLengthMm)
  Q_PROPERTY(qulonglong pathId READ pathIdValue)
 public:
  explicit NavigationPosition(QObject* parent = nullptr) : QObject(parent) {}

  /// The path item the camera flies along (0: no path, the position means nothing).
  ItemId pathId() const { return pathId_; }
  /// The camera's arc length on that path (mm from its start; the nearest path point when the
  /// camera flies off the path).
  double arcLengthMm() const { return s_; }
  /// The camera's world position (LPS mm).
  const Vec3& pointMm() const { return point_; }
  bool valid() const { return pathId_ != 0; }

  /// The camera's owner reports where it is; emits changed() when anything differs.
  void publish(ItemId path, double sMm, const Vec3& pointMm);
  /// The camera's full pose (position, view direction, up, field of view), which a finding
  /// marked anywhere keeps; the owner publishes it with every move (no signal of its own: read
  /// it on changed()). Without a navigation it stays the default. A pose that differs from the
  /// last one makes the next publish() emit changed() even at the same place (the camera turned
  /// on the spot: the coverage follows the view, not only the position).
  const CameraPose& camera() const { return camera_; }
  void publishCamera(const CameraPose& pose) {
    if (pose == camera_) return;
    camera_ = pose;
    cameraMoved_ = true;
  }
  /// The camera's owner has no path any more.
  void clear() {
    camera_ = CameraPose{};
    publish(0, 0, {0, 0, 0});
  }
  /// Asks the camera's owner to go to arc length `sMm` on `path` (emits moveRequested; the
  /// position changes once the camera has moved).
  Q_INVOKABLE void requestMove(qulonglong path, double sMm);

  /// Asks the camera's owner to fly `path` and put the camera exactly at `pose` (a finding's
  /// camera restored: its arc length `sMm` on the path, its position and view), emitting
  /// poseRequested.
  void requestPose(ItemId path, double sMm, const CameraPose& pose);

  /// Asks the plugin that keeps findings (the report plugin) to mark one at `pointMm` (world
  /// LPS mm), emitting findingRequested. `fromCamera`: the point was picked in the endoscopic
  /// view, so the finding keeps the camera's pose as it is (camera()); otherwise it gets a camera
  /// on the path looking at the point. Nothing happens without such a plugin.
  void requestFinding(const Vec3& pointMm, bool fromCamera = false) {
    emit findingRequested(pointMm, fromCamera);
  }
  /// Asks the camera's owner to pick the wall point at the centre of its view and to
  /// requestFinding() it (fromCamera). Returns whether one was requested (false: no navigation,
  /// no path, or no wall at the centre), so the caller can mark elsewhere (the crosshair).
  bool requestFindingAtView() {
    bool picked = false;
    emit findingAtViewRequested(&picked);
    return picked;
  }

  /// An input device asks the camera's owner to move (emits motionRequested; applied at once
  /// by a direct connection). Nothing happens without a navigation.
  void requestMotion(const NavigationMotion& motion) { emit motionRequested(motion); }
  /// An input device's button asks for `action` (emits actionRequested).
  void requestAction(NavigationAction action) { emit actionRequested(static_cast<int>(action)); }

  /// What the camera's owner says about its flight, for a head-up display elsewhere and for the
  /// input settings (the mode's name, the autopilot's speed in mm/s); set with every state change.
  const std::string& modeName() const { return modeName_; }
  double speedMmPerS() const { return speed_; }
  void publishState(const std::string& modeName, double speedMmPerS) {
    modeName_ = modeName;
    speed_ = speedMmPerS;
  }

  qulonglong pathIdValue() const { return pathId_; }

 signals:
  void changed();
  void moveRequested(qulonglong path, double sMm);
  void poseRequested(qulonglong path, double sMm, const viren::CameraPose& pose);
  void findingRequested(const viren::Vec3& pointMm, bool fromCamera);
  /// The receiver (direct connection) sets `*picked` when it requested a finding.
  void findingAtViewRequested(bool* picked);
  void motionRequested(const viren::NavigationMotion& motion);
  /// `action`: a NavigationAction.
  void actionRequested(int action);

 private:
  ItemId pathId_ = 0;
  double s_ = 0;
  Vec3 point_{0, 0, 0};
  CameraPose camera_;
  bool cameraMoved_ = false;  ///< publishCamera changed the pose since the last changed()
  std::string modeName_;
  double speed_ = 0;
};

}  // namespace viren
