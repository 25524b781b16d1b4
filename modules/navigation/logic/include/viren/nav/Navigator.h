#pragma once
/// \file Navigator.h
/// One way of moving the endoscope, as the user's commands drive it (the paper's planned, guided
/// and manual navigation). NavigationController owns one Navigator at a time and builds a new one
/// from the current camera when the mode changes, so every mode starts where the last one left
/// the camera:
/// - PlannedNavigator: on the path, looking along it in the travel direction (an Autopilot holds
///   the position and direction); a turn of the view is kept relative to the path frame as the
///   camera moves on.
/// - GuidedOnPathNavigator: the position stays on the path (GuidedNavigator OnPath), the view
///   turns freely; moves count by their component along the path.
/// - GuidedSoftNavigator: the camera may leave the path, pulled back to it while the walls push
///   it away (GuidedNavigator Soft); never closer to the wall than the minimum clearance.
/// - ManualFlightNavigator: six degrees of freedom (ManualNavigator), collision optional.
/// Commands that cannot be done throw viren::Error and leave the navigator as it was.

#include <memory>

#include "viren/nav/Camera.h"
#include "viren/nav/Navigation.h"
#include "viren/nav/PathFrames.h"

namespace viren::nav {

enum class NavigationMode { Planned = 0, GuidedOnPath = 1, GuidedSoft = 2, Manual = 3 };

/// What every navigator works in: the path, the lumen's clearance (null until it is computed,
/// or without a lumen) and the collision settings.
struct NavigatorContext {
  std::shared_ptr<const PathFrames> path;      ///< never null
  std::shared_ptr<const Clearance> clearance;  ///< null: no collision field
  double minClearanceMm = 0.5;
  bool collision = true;  ///< manual flight: stop at the wall (needs the clearance)
};

/// Whether `mode` keeps the camera inside the lumen and so needs the clearance field.
bool modeNeedsClearance(NavigationMode mode, bool collision);

class Navigator {
 public:
  virtual ~Navigator() = default;
  virtual NavigationMode mode() const = 0;
  virtual const Camera& camera() const = 0;
  /// Arc length (mm) of the camera's place on the path: where it is for the modes on the path,
  /// the nearest path point for the free ones.
  virtual double pathPosition() const = 0;
  /// +1: travelling towards the path's end, -1 towards its start.
  int direction() const { return direction_; }

  /// Along the path by `mm` in the travel direction (negative: back).
  virtual void step(double mm) = 0;
  /// A move in camera axes (x right, y up, z forward), mm.
  virtual void move(const dvec3& localMm) = 0;
  /// Turns the view (radians, camera axes; positive yaw left, positive pitch up).
  virtual void turn(double yaw, double pitch, double roll) = 0;
  /// Reverses the travel direction; the view turns half round about the camera's up.
  virtual void reverse() = 0;
  /// To arc length `s` (clamped), looking along the path in the travel direction.
  virtual void jumpTo(double s) = 0;

 protected:
  explicit Navigator(int direction) : direction_(direction >= 0 ? 1 : -1) {}
  int direction_ = 1;
};

/// The navigator for `mode`, starting from `from` (guided and planned modes at the path point
/// nearest to it, the view kept; manual flight at `from`, or on the path when `from` breaks the
/// clearance). Throws viren::Error when the mode cannot start (no clearance field where it is
/// needed, no path point keeps the clearance).
std::unique_ptr<Navigator> makeNavigator(NavigationMode mode, const NavigatorContext& context,
                                         const Camera& from, int direction);

class PlannedNavigator : public Navigator {
 public:
  PlannedNavigator(const NavigatorContext& context, const Camera& from, int direction);
  NavigationMode mode() const override { return NavigationMode::Planned; }
  const Camera& camera() const override { return camera_; }
  double pathPosition() const override { return autopilot_.position(); }
  void step(double mm) override;
  void move(const dvec3& localMm) override;
  void turn(double yaw, double pitch, double roll) override;
  void reverse() override;
  void jumpTo(double s) override;

 private:
  void place();
  std::shared_ptr<const PathFrames> path_;
  Autopilot autopilot_;           ///< the position on the path and the direction
  dquat viewOffset_{1, 0, 0, 0};  ///< the view's turn relative to the path frame
  Camera camera_;
};

/// The two guided modes (GuidedNavigator, OnPath or Soft).
class GuidedModeNavigator : public Navigator {
 public:
  const Camera& camera() const override { return guided_.camera(); }
  double pathPosition() const override { return guided_.pathPosition(); }
  void step(double mm) override { guided_.alongPath(direction_ * mm); }
  void move(const dvec3& localMm) override { guided_.move(localMm); }
  void turn(double yaw, double pitch, double roll) override { guided_.turn(yaw, pitch, roll); }
  void reverse() override;
  void jumpTo(double s) override;

 protected:
  GuidedModeNavigator(const NavigatorContext& context, const Camera& from, int direction,
                      GuidedNavigator::Mode mode);
  std::shared_ptr<const PathFrames> path_;
  GuidedNavigator guided_;
};

class GuidedOnPathNavigator : public GuidedModeNavigator {
 public:
  GuidedOnPathNavigator(const NavigatorContext& context, const Camera& from, int direction)
      : GuidedModeNavigator(context, from, direction, GuidedNavigator::Mode::OnPath) {}
  NavigationMode mode() const override { return NavigationMode::GuidedOnPath; }
};

class GuidedSoftNavigator : public GuidedModeNavigator {
 public:
  GuidedSoftNavigator(const NavigatorContext& context, const Camera& from, int direction)
      : GuidedModeNavigator(context, from, direction, GuidedNavigator::Mode::Soft) {}
  NavigationMode mode() const override { return NavigationMode::GuidedSoft; }
};

class ManualFlightNavigator : public Navigator {
 public:
  ManualFlightNavigator(const NavigatorContext& context, const Camera& from, int direction);
  NavigationMode mode() const override { return NavigationMode::Manual; }
  const Camera& camera() const override { return manual_->camera(); }
  double pathPosition() const override { return s_; }
  /// Towards the path point `mm` further along the path (from the camera's nearest), stopped at
  /// the wall when collision is on.
  void step(double mm) override;
  void move(const dvec3& localMm) override;
  void turn(double yaw, double pitch, double roll) override;
  void reverse() override;
  void jumpTo(double s) override;

 private:
  /// Flies on from `c`; throws (and keeps the camera) when `c` breaks the clearance.
  void place(const Camera& c);
  void updatePathPosition() { s_ = context_.path->nearestS(manual_->camera().position); }
  NavigatorContext context_;
  std::unique_ptr<ManualNavigator> manual_;
  double s_ = 0;
};

/// The nearest position on the path to arc length s that keeps the minimum clearance (throws
/// viren::Error when no path point does).
dvec3 pathPointKeepingClearance(const NavigatorContext& context, double s);

}  // namespace viren::nav
