#pragma once
/// \file DerivedItems.h
/// Study items computed from a label map, shared by the modules that need them instead of each
/// preparing its own copy (as MITK's DataStorage keeps derived nodes under their source):
/// - LumenItem: the lumen a centerline was computed in (the mask's object with enclosed cavities
///   filled and small handles closed, cropped to its box), with the parameters that made it. The
///   navigation's collision field, the measurement and the coverage modules take it as it is.
/// - SurfaceItem: the triangle mesh of a lumen (marching cubes, world LPS mm), with its area and
///   the volume it encloses.
/// - CoverageItem: which triangles of a SurfaceItem's mesh the reader has seen (issue 16).
/// Their provenance names the item they were derived from (label map -> lumen -> surface ->
/// coverage), so the
/// study pane can show the derivation tree and closing a study removes them with their source.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "viren/core/StudyItem.h"
#include "viren/core/Volume.h"

namespace viren {

class Study;

/// How a lumen was prepared from its mask (PATH.json "preparation").
struct LumenParameters {
  bool fillCavities = true;  ///< enclosed background filled
  double closeMm = 0;        ///< morphological closing radius in mm (0 = off)
  bool operator==(const LumenParameters& o) const {
    return fillCavities == o.fillCavities && closeMm == o.closeMm;
  }
};

class LumenItem : public StudyItem {
 public:
  LumenItem(std::shared_ptr<const Volume> lumen, LumenParameters parameters)
      : lumen_(std::move(lumen)), parameters_(parameters) {}
  std::string typeName() const override { return "lumen"; }
  /// 0/1 uint8 mask in world LPS mm (cropped: its geometry's origin is the box's corner).
  const std::shared_ptr<const Volume>& lumen() const { return lumen_; }
  const LumenParameters& parameters() const { return parameters_; }
  /// Object voxels times the voxel volume, in ml (what "lumen volume" means everywhere).
  double volumeMl() const;

 private:
  std::shared_ptr<const Volume> lumen_;
  LumenParameters parameters_;
};

class SurfaceItem : public StudyItem {
 public:
  SurfaceItem(vtkSmartPointer<vtkPolyData> mesh, double areaMm2, double enclosedVolumeMl)
      : mesh_(std::move(mesh)), areaMm2_(areaMm2), enclosedVolumeMl_(enclosedVolumeMl) {}
  std::string typeName() const override { return "surface"; }
  /// Triangles in world LPS mm. Shared, never modified once published.
  vtkPolyData* mesh() const { return mesh_; }
  double areaMm2() const { return areaMm2_; }
  /// Volume the closed mesh encloses (divergence theorem), in ml.
  double enclosedVolumeMl() const { return enclosedVolumeMl_; }

 private:
  vtkSmartPointer<vtkPolyData> mesh_;
  double areaMm2_ = 0;
  double enclosedVolumeMl_ = 0;
};

/// The wall coverage of one SurfaceItem (its provenance's only source): one byte per triangle of
/// the surface's mesh, in its cell order (the coverage module's WallMesh), the criteria that
/// counted a triangle as seen and what was flown. The coverage module's presenter owns the
/// updates (on the GUI thread, through CoverageItem::setStates or states() followed by
/// Study::notifyItemChanged); the overview colours the surface from it. Not kept as a session
/// item: the session's "coverage" state stores it, and it is restored once its surface is
/// prepared again.
class CoverageItem : public StudyItem {
 public:
  /// Values of states().
  static constexpr std::uint8_t kUnseen = 0;
  static constexpr std::uint8_t kSeen = 1;
  static constexpr std::uint8_t kReviewed = 2;  ///< unseen, but the reader marked it reviewed
  /// When a triangle in the camera's id buffer counted as seen (coverage::ViewCriteria) and the
  /// id buffer's edge (pixels).
  struct Criteria {
    double maxAngleDeg = 80;
    double maxDistanceMm = 100;
    int passSize = 160;
    bool operator==(const Criteria& o) const = default;
  };

  CoverageItem(ItemId surfaceId, std::size_t triangles)
      : surfaceId_(surfaceId), states_(triangles, kUnseen) {
    setProvenance({{surfaceId}, "wall coverage", {}});
  }
  std::string typeName() const override { return "coverage"; }
  /// The SurfaceItem whose triangles states() describes.
  ItemId surfaceId() const { return surfaceId_; }
  std::size_t triangleCount() const { return states_.size(); }
  const std::vector<std::uint8_t>& states() const { return states_; }
  std::vector<std::uint8_t>& states() { return states_; }
  /// Replaces the states (same size: anything else is refused and returns false).
  bool setStates(std::vector<std::uint8_t> states) {
    if (states.size() != states_.size()) return false;
    states_ = std::move(states);
    return true;
  }
  const Criteria& criteria() const { return criteria_; }
  void setCriteria(const Criteria& c) { criteria_ = c; }
  /// What was flown, as a sentence ("live flight, 240 frames"; "automatic fly-through both
  /// directions, 90 degrees, step 1 mm").
  const std::string& flown() const { return flown_; }
  void setFlown(std::string text) { flown_ = std::move(text); }
  /// Frames (visibility passes) merged into the states.
  int frames() const { return frames_; }
  void setFrames(int n) { frames_ = n; }
  /// The wall's area and the areas seen and reviewed (mm2), as the coverage module last counted
  /// them with the states (what the report shows); 0 until counted.
  double wallAreaMm2() const { return wallMm2_; }
  double seenAreaMm2() const { return seenMm2_; }
  double reviewedAreaMm2() const { return reviewedMm2_; }
  void setAreas(double wallMm2, double seenMm2, double reviewedMm2) {
    wallMm2_ = wallMm2;
    seenMm2_ = seenMm2;
    reviewedMm2_ = reviewedMm2;
  }
  /// Seen area over the wall's (percent); -1 before the areas are counted.
  double seenPercent() const { return wallMm2_ > 0 ? 100.0 * seenMm2_ / wallMm2_ : -1.0; }

 private:
  ItemId surfaceId_ = 0;
  std::vector<std::uint8_t> states_;
  Criteria criteria_;
  std::string flown_;
  int frames_ = 0;
  double wallMm2_ = 0, seenMm2_ = 0, reviewedMm2_ = 0;
};

/// The newest CoverageItem of `surface` in `study` whose triangle count matches the surface's
/// mesh (null: none, or `surface` is 0 or not a SurfaceItem).
std::shared_ptr<CoverageItem> coverageOfSurface(const Study& study, ItemId surface);

}  // namespace viren
