#pragma once
/// \file LabelMap.h
/// Segmentation items of a study: label maps (uint8 labels with names and colours in the
/// geometry of their volume), seed points, and the undoable label edit that stores only the
/// voxels that changed.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "viren/core/StudyItem.h"
#include "viren/core/UndoStack.h"
#include "viren/core/Volume.h"

namespace viren {

class Study;

/// One label of a label map.
struct Label {
  std::uint8_t value = 1;
  std::string name = "Lumen";
  std::array<std::uint8_t, 3> color{230, 160, 40};
  bool visible = true;
};

/// uint8 labels (0 = background) with the geometry of the volume they segment.
class LabelMapItem : public StudyItem {
 public:
  /// `labels` must be a UInt8 volume.
  explicit LabelMapItem(std::shared_ptr<Volume> labels, std::vector<Label> table = {Label{}});
  std::string typeName() const override { return "labelmap"; }

  const std::shared_ptr<Volume>& volume() const { return volume_; }
  std::uint8_t* voxels() { return volume_->dataAs<std::uint8_t>(); }
  std::vector<Label>& labels() { return labels_; }
  const std::vector<Label>& labels() const { return labels_; }
  /// The entry for `value`, or null.
  const Label* label(std::uint8_t value) const;
  double opacity() const { return opacity_; }
  void setOpacity(double o) { opacity_ = o; }

  /// A zero label map with the geometry of `reference`.
  static std::shared_ptr<LabelMapItem> emptyLike(const Volume& reference);

 private:
  std::shared_ptr<Volume> volume_;
  std::vector<Label> labels_;
  double opacity_ = 0.45;
};

/// Seed points (world LPS mm) for region growing.
class SeedsItem : public StudyItem {
 public:
  std::string typeName() const override { return "seeds"; }
  std::vector<Vec3>& points() { return points_; }
  const std::vector<Vec3>& points() const { return points_; }

 private:
  std::vector<Vec3> points_;
};

/// The voxels one edit changed: linear index with the value before and after.
struct LabelChange {
  std::int64_t index;
  std::uint8_t before, after;
};

/// Undoable label edit. Holds the change list only (a region grown to a million voxels costs
/// 10 MB, not a copy of the label map).
class LabelEditCommand : public UndoCommand {
 public:
  LabelEditCommand(Study& study, ItemId labelMap, std::vector<LabelChange> changes,
                   std::string text);
  std::string text() const override { return text_; }
  void redo() override;
  void undo() override;
  std::size_t changeCount() const { return changes_.size(); }

  /// Changes that turn `before` into `after` (same size), for edits computed as a new mask.
  static std::vector<LabelChange> diff(const std::uint8_t* before, const std::uint8_t* after,
                                       std::int64_t count);

 private:
  void apply(bool forward);
  Study& study_;
  ItemId labelMap_;
  std::vector<LabelChange> changes_;
  std::string text_;
};

/// Undoable change of a seed list (small: stores both lists).
class SeedsEditCommand : public UndoCommand {
 public:
  SeedsEditCommand(Study& study, ItemId seeds, std::vector<Vec3> after, std::string text);
  std::string text() const override { return text_; }
  void redo() override;
  void undo() override;

 private:
  Study& study_;
  ItemId seeds_;
  std::vector<Vec3> before_, after_;
  std::string text_;
};

}  // namespace viren
