#pragma once
/// \file PathItem.h
/// A centerline in the study: the optimal path the pathfinding module computed (or a PATH.json
/// read from disk), with the lumen radius along it, the skeleton's branches for the overview,
/// and the lumen mask it was computed in (the navigation's collision field; may be absent for a
/// path read from a file). Everything is in world LPS mm. The pathfinding module publishes its
/// result as one of these; the rendering module's endoscopic and overview panes fly along it.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "viren/core/ImageGeometry.h"
#include "viren/core/StudyItem.h"

namespace viren {

struct PathData {
  std::vector<Vec3> pointsMm;                 ///< the path, first point = the start
  std::vector<double> radiusMm;               ///< lumen radius per point (may be empty)
  std::vector<std::vector<Vec3>> skeletonMm;  ///< live skeleton branches as polylines
  /// The study items the path was computed in and flown through (DerivedItems.h), 0 = none (a
  /// path read from a file before its lumen was prepared).
  ItemId lumenId = 0;
  ItemId surfaceId = 0;
  /// How the path's lumen was prepared from the mask (PATH.json "preparation"): enclosed
  /// cavities filled, handles closed with this radius (mm). The navigation prepares the mask
  /// the same way, so the collision field agrees with the path.
  bool fillCavities = true;
  double closeMm = 0;
  double lengthMm() const;  ///< polyline length of pointsMm
};

class PathItem : public StudyItem {
 public:
  explicit PathItem(PathData data) : data_(std::move(data)) {}
  std::string typeName() const override { return "path"; }
  const PathData& data() const { return data_; }
  /// Replaces the content (the owner then calls Study::notifyItemChanged).
  void setData(PathData data) { data_ = std::move(data); }

 private:
  PathData data_;
};

/// Reads a PATH.json written by `viren-cli centerline` (points_mm, radius_mm when present,
/// skeleton.branches[].points_mm and preparation {fill_cavities, close_mm} when present). Throws
/// viren::IoError with the reason for an unreadable file, bad JSON, fewer than two points or a
/// negative close_mm. The range of close_mm is checked by path::readPathJson (pathfinding logic,
/// CenterlineParameters.h), which the workstation's "path" item loader uses.
PathData readPathJson(const std::string& file);
/// readPathJson of PATH.json text held in memory (a session's entry); `file` names it in messages.
PathData parsePathJson(std::string_view text, const std::string& file);
/// The PATH.json text of `d` (points_mm, radius_mm when there are radii, length_mm,
/// preparation, skeleton.branches), lengths rounded to `decimals` places (the workstation's
/// Save Study Work writes 4, as centerlineToJson does) or, with -1, in full double precision,
/// which readPathJson reads back exactly (the session's paths). The lumen and surface ids are
/// not written (they name items of a study).
std::string pathJsonText(const PathData& d, int decimals = -1);

}  // namespace viren
