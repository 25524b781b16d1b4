#pragma once
/// \file Finding.h
/// A finding of a reading (a polyp, a stenosis, ...): where it is (world LPS mm, along the path,
/// in the slices), how the reader saw it (the endoscope camera's pose), what it is (category,
/// size, confidence, note) and the key images taken when it was marked. Findings are study items
/// like measurements: the report module marks, lists and reports them, the session keeps them,
/// and every edit after the mark goes through FindingEditCommand (undo).
///
/// Lengths in mm. The finding's provenance names the volume it was marked on (its first source).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "viren/core/StudyItem.h"
#include "viren/core/UndoStack.h"
#include "viren/core/Vec3.h"

namespace viren {

class Study;

/// The endoscope camera when the finding was marked (world LPS mm; unit vectors).
struct CameraPose {
  Vec3 positionMm{0, 0, 0};
  Vec3 forward{0, 0, 1};
  Vec3 up{0, -1, 0};
  double fieldOfViewDeg = 60;  ///< vertical
  bool operator==(const CameraPose& o) const = default;
};

/// One key image: the view it shows and the PNG bytes.
struct KeyImage {
  /// "endoscopic", "axial", "coronal", "sagittal", "overview" (the sources' ids, KeyImageSource)
  std::string view;
  std::string png;  ///< encoded PNG
  bool operator==(const KeyImage& o) const = default;
};

/// How sure the reader is.
enum class FindingConfidence { Unspecified, Low, Medium, High };

/// Stable lower-case names: "unspecified", "low", "medium", "high".
std::string confidenceName(FindingConfidence c);
/// The confidence of a name confidenceName gives (case-insensitive); Unspecified for other text.
FindingConfidence confidenceFromName(const std::string& name);

/// The categories a finding may have by default: polyp, mass, stenosis, diverticulum, other.
/// The workstation's list is configurable (settings); any non-empty category is accepted.
std::vector<std::string> defaultFindingCategories();
/// The colour (RGB) a finding of `category` is drawn in (markers in the overview and the slice
/// views, the Findings pane): fixed for the default categories, a stable hash colour for others.
std::array<std::uint8_t, 3> findingCategoryColor(const std::string& category);

struct FindingData {
  std::string category = "other";
  Vec3 pointMm{0, 0, 0};  ///< the finding's world point (the wall point, the crosshair)
  bool hasCamera = false;
  CameraPose camera;  ///< meaningful when hasCamera
  /// The path it was located on (0: none; then the two distances below are -1).
  ItemId pathId = 0;
  /// Arc length (mm from the path's start) of the path point nearest to pointMm: the location
  /// "along the path" of the findings table, the order of the findings pane.
  double arcLengthMm = -1;
  /// Straight-line distance (mm) from the path's first point to pointMm.
  double distanceFromStartMm = -1;
  /// Arc length of the camera on the path when it was marked (-1: not marked from the camera).
  double cameraArcLengthMm = -1;
  /// The nearest voxel (i, j, k) of the volume it was marked on; -1 when unknown.
  std::array<std::int64_t, 3> sliceIndex{-1, -1, -1};
  /// Size in mm as typed (0: none); when sizeRulerId names a measurement of the study, the
  /// ruler's length is the size (reports and panes read it from the ruler).
  double sizeMm = 0;
  ItemId sizeRulerId = 0;
  FindingConfidence confidence = FindingConfidence::Unspecified;
  std::string note;
  std::vector<KeyImage> keyImages;
  bool operator==(const FindingData& o) const = default;
};

/// Why `f` is not a valid finding ("" when it is): an empty category, a non-finite point or
/// camera, a negative or non-finite size.
std::string findingProblem(const FindingData& f);

class FindingItem : public StudyItem {
 public:
  explicit FindingItem(FindingData data = {}) : data_(std::move(data)) {}
  std::string typeName() const override { return "finding"; }
  const FindingData& data() const { return data_; }
  /// Direct change without undo (loading, key images added when a report renders them); edits
  /// use FindingEditCommand.
  void setData(FindingData d) { data_ = std::move(d); }

 private:
  FindingData data_;
};

/// The size a report shows: the linked ruler's length when sizeRulerId names a ruler of the
/// study, else sizeMm; 0 when there is none.
double findingSizeMm(const Study& study, const FindingData& f);

/// The study's findings on the volume `volume` (all when 0), in order along the path (by
/// arcLengthMm; those without a path last, in study order).
std::vector<std::shared_ptr<FindingItem>> findingsInPathOrder(const Study& study,
                                                              ItemId volume = 0);

/// The finding next along `path` from arc length `sMm` in the travel `direction` (+1: towards the
/// path's end), among findingsInPathOrder(study, volume) located on that path: the nearest one
/// whose arcLengthMm lies more than `skipMm` ahead (so the finding the camera stands at is
/// passed by "next"). `number` is its place in that order, from 1 (the Findings pane's and the
/// report's number). Null when there is none.
struct FindingAhead {
  std::shared_ptr<FindingItem> finding;
  int number = 0;
  double distanceMm = 0;  ///< along the path, >= 0
};
FindingAhead nextFindingAlongPath(const Study& study, ItemId volume, ItemId path, double sMm,
                                  int direction, double skipMm = 0.5);

/// Undoable change of a finding (stores the data before and after). Throws viren::Error when
/// the item is not a finding of the study or findingProblem(after) is not empty.
class FindingEditCommand : public UndoCommand {
 public:
  FindingEditCommand(Study& study, ItemId finding, FindingData after, std::string text);
  std::string text() const override { return text_; }
  void redo() override;
  void undo() override;

 private:
  void apply(const FindingData& d);
  Study& study_;
  ItemId id_;
  FindingData before_, after_;
  std::string text_;
};

}  // namespace viren
