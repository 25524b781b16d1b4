#pragma once
/// \file SegmentationSession.h
/// State the segmentation pane and its slice tools share: which label map and label are being
/// edited, the seed list, brush size and mode. Every edit goes through the study's undo stack
/// as a LabelEditCommand holding only the changed voxels.

#include <QObject>
#include <functional>
#include <memory>
#include <vector>

#include "viren/core/LabelMap.h"

namespace viren {

class Study;
class SliceViewerModel;
struct UiContext;

class SegmentationSession : public QObject {
  Q_OBJECT
 public:
  explicit SegmentationSession(UiContext& ui);

  UiContext& ui() { return ui_; }
  Study& study();
  SliceViewerModel& viewer();

  /// The active volume (what is segmented), or null.
  std::shared_ptr<VolumeItem> activeVolume() const;
  /// The label map being edited; created (undoably) for the active volume when `create`.
  std::shared_ptr<LabelMapItem> labelMap(bool create);
  /// The seed list of the active volume; created when `create`.
  std::shared_ptr<SeedsItem> seeds(bool create);

  std::uint8_t currentLabel() const { return label_; }
  void setCurrentLabel(std::uint8_t v) { label_ = v; }
  double brushRadiusMm() const { return brushMm_; }
  void setBrushRadiusMm(double r) { brushMm_ = r; }
  bool eraseMode() const { return erase_; }
  void setEraseMode(bool e) { erase_ = e; }

  /// Applies `changes` to the current label map as one undoable edit named `text`.
  void commitChanges(std::vector<LabelChange> changes, const std::string& text);
  /// Replaces the current label's voxels by `mask` (1 = label) as one undoable edit; other labels
  /// are kept unless `overwriteOthers`.
  void commitMask(const Volume& mask, const std::string& text, bool overwriteOthers = false);
  /// The current label as a 0/1 mask.
  Volume currentMask();

  void setSeedPoints(std::vector<Vec3> points, const std::string& text);

 signals:
  void changed();

 private:
  UiContext& ui_;
  ItemId labelMap_ = 0, seeds_ = 0;
  std::uint8_t label_ = 1;
  double brushMm_ = 3.0;
  bool erase_ = false;
};

}  // namespace viren
