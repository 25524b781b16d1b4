#pragma once
/// \file Navigation.h
/// The three ways to move the endoscope (the paper's planned, guided and manual navigation) and
/// what they share: the lumen's clearance (distance to the wall) and collision prevention.
///
/// - Planned: Autopilot runs the camera along the path forward or backward at a speed in mm/s
///   (pause, step, reverse); Keyframes interpolate stored camera poses (Catmull-Rom positions,
///   slerp orientations).
/// - Guided: GuidedNavigator keeps the camera on the path (OnPath) or lets it leave the path but
///   pulls it back towards it while the walls push it away (Soft); the view turns freely.
/// - Manual: ManualNavigator flies with six degrees of freedom, collision optional.
/// Collision is prevented, not drawn: a move that would end closer to the wall than the minimum
/// clearance, or cross a wall, is cut short at the last position that keeps the clearance.

#include <functional>
#include <memory>
#include <vector>

#include "viren/core/Volume.h"
#include "viren/nav/Camera.h"
#include "viren/nav/PathFrames.h"

namespace viren::nav {

/// Clearance of the lumen at a world point, mm: the distance to the nearest wall; 0 or less
/// outside the lumen.
class Clearance {
 public:
  virtual ~Clearance() = default;
  virtual double at(const dvec3& worldMm) const = 0;
};

/// Clearance of a mask (nonzero = lumen): the exact Euclidean distance transform of the
/// background (anisotropic spacing, direction matrix), interpolated trilinearly, and 0 where the
/// nearest voxel is background or outside the grid. Only the lumen's bounding box (with a wall
/// margin) is kept, so a small organ in a large study costs little.
class MaskClearance : public Clearance {
 public:
  explicit MaskClearance(const Volume& mask);
  double at(const dvec3& worldMm) const override;

 private:
  ImageGeometry geometry_;
  std::vector<std::uint8_t> mask_;
  std::vector<float> distance_;  ///< mm
};

/// The end of a move from `from` towards `to` that keeps at least `minClearance`: `to` when the
/// whole segment keeps it (sampled every `sampleMm`, so a move cannot tunnel through a thin wall),
/// otherwise the last sample that did. `from` must keep it (else `from` is returned).
dvec3 constrainMove(const Clearance& c, const dvec3& from, const dvec3& to, double minClearance,
                    double sampleMm = 0.25);

class Autopilot {
 public:
  explicit Autopilot(std::shared_ptr<const PathFrames> path);
  void setSpeed(double mmPerSecond);  ///< >= 0
  double speed() const { return speed_; }
  void setDirection(int direction);  ///< +1 forward, -1 backward
  int direction() const { return direction_; }
  void reverse() { direction_ = -direction_; }
  void play() { playing_ = true; }
  void pause() { playing_ = false; }
  void toggle() { playing_ = !playing_; }
  bool playing() const { return playing_; }
  double position() const { return s_; }  ///< arc length, mm
  void setPosition(double s);
  /// Moves `mm` along the path in the current direction (a manual step; works while paused).
  void step(double mm);
  /// Advances by speed x seconds while playing; stops (pauses) at the end it runs into.
  void advance(double seconds);
  bool atEnd() const;
  Camera camera() const { return path_->cameraAt(s_, direction_); }

 private:
  std::shared_ptr<const PathFrames> path_;
  double s_ = 0, speed_ = 10;
  int direction_ = 1;
  bool playing_ = false;
};

struct Keyframe {
  double time = 0;  ///< seconds (or any increasing parameter)
  Camera camera;
};
/// The camera at `time` between keyframes sorted by time: positions by a Catmull-Rom spline
/// (end segments mirrored), orientations by slerp along the shorter arc; clamped outside.
/// Throws viren::Error for no keyframes.
Camera interpolateKeyframes(const std::vector<Keyframe>& keys, double time);

class GuidedNavigator {
 public:
  enum class Mode { OnPath, Soft };
  struct Options {
    Mode mode = Mode::OnPath;
    double minClearanceMm = 1.0;  ///< never closer to the wall than this
    double pull = 0.3;            ///< Soft: fraction of the distance to the path undone per move
    double comfortMm = 3.0;       ///< Soft: walls push when the clearance is below this
    double push = 0.5;            ///< Soft: push strength (mm per mm of missing comfort)
  };
  GuidedNavigator(std::shared_ptr<const PathFrames> path, std::shared_ptr<const Clearance> lumen,
                  const Options& options);
  GuidedNavigator(std::shared_ptr<const PathFrames> path, std::shared_ptr<const Clearance> lumen)
      : GuidedNavigator(std::move(path), std::move(lumen), Options{}) {}

  const Camera& camera() const { return camera_; }
  double pathPosition() const { return s_; }
  /// Along the path by `mm` (OnPath: the position follows the path, the view keeps its
  /// orientation relative to the path frame; Soft: a move along the path's tangent).
  void alongPath(double mm);
  /// A move in camera axes (x right, y up, z forward). OnPath: only its component along the
  /// path counts. Soft: free, pulled to the path, pushed from the walls, never into them.
  void move(const dvec3& localMm);
  /// Turns the view (radians); the position stays.
  void turn(double yaw, double pitch, double roll = 0);
  /// Back on the path at the nearest point, looking along it.
  void recentre();
  /// On the path at arc length s (or the nearest point to it that keeps the clearance), the view
  /// kept relative to the path frame (both modes).
  void jumpTo(double s);
  /// Sets the view direction (the position stays); OnPath keeps it relative to the path frame.
  void setOrientation(const dquat& orientation);

 private:
  void recentre(double s);
  void placeOnPath(double s);
  std::shared_ptr<const PathFrames> path_;
  std::shared_ptr<const Clearance> lumen_;
  Options options_;
  Camera camera_;
  double s_ = 0;
  dquat relative_{1, 0, 0, 0};  ///< OnPath: orientation relative to the path frame
};

class ManualNavigator {
 public:
  ManualNavigator(const Camera& start, std::shared_ptr<const Clearance> lumen,
                  double minClearanceMm = 1.0, bool collision = true);
  const Camera& camera() const { return camera_; }
  void setCollision(bool on) { collision_ = on; }
  bool collision() const { return collision_; }
  void move(const dvec3& localMm);  ///< six degrees of freedom: translation in camera axes
  void turn(double yaw, double pitch, double roll);

 private:
  Camera camera_;
  std::shared_ptr<const Clearance> lumen_;
  double minClearance_ = 1.0;
  bool collision_ = true;
};

}  // namespace viren::nav
