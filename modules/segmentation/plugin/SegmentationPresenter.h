#pragma once
/// \file SegmentationPresenter.h
/// The presenter the segmentation pane and its slice tools share: which label map and label are
/// being edited, the seed list, brush size and mode, region growing and the other mask
/// operations as background jobs, and loading label maps (also the workstation's "labelmap"
/// item loader). It knows the study and a SegmentationViewModel, not QWidget or the slice viewer,
/// so tests run it without a display. Every edit goes through the study's undo stack as a
/// LabelEditCommand holding only the changed voxels. With several volumes open it edits the
/// active volume's label map and seeds; closing the study (Study::aboutToClear) stops its job.

#include <QObject>
#include <QPointer>
#include <QString>
#include <functional>
#include <memory>
#include <vector>

#include "viren/core/BackgroundJob.h"
#include "viren/core/LabelMap.h"

namespace viren {

class Progress;
class SegmentationViewModel;
class Study;

/// The pane's region-growing settings (the parameter table's ranges: SegmentParameters.h).
struct GrowSettings {
  double lower = -1100, upper = -930;  ///< HU range (threshold mode)
  int connectivity = 6;                ///< 6 or 26
  double maxDistanceMm = 0;            ///< leak guard, 0 = off
  bool fillHoles = false;
  bool automatic = false;   ///< confidence connected: the range from the seeds
  double multiplier = 2.5;  ///< automatic: mean +- multiplier x SD
};

class SegmentationPresenter : public QObject {
  Q_OBJECT
 public:
  SegmentationPresenter(Study& study, SegmentationViewModel& view);

  Study& study() { return study_; }
  SegmentationViewModel& view() { return view_; }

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
  /// Voxels of the current label and their volume in ml (the "mask" volume the pane shows).
  std::int64_t currentLabelVoxels();
  double currentLabelMl();

  void setSeedPoints(std::vector<Vec3> points, const std::string& text);

  /// Region growing from the active volume's seeds with `settings`, in a background job; the
  /// result replaces the current label as one undoable edit. No seeds: failed() says so.
  void grow(const GrowSettings& settings);
  /// Runs `op` on the active volume and the current label's mask in a background job and commits
  /// its result as one undoable edit named `title`; failures arrive as failed(title, message).
  /// `onCommitted` runs on the GUI thread after the commit (what the job found besides the mask).
  void runMaskJob(const QString& title,
                  std::function<Volume(const Volume& image, const Volume& mask, Progress&)> op,
                  std::function<void()> onCommitted = {});
  bool isRunning() const { return job_ != nullptr; }

 signals:
  void changed();
  /// An operation could not start or failed (not when canceled).
  void failed(const QString& title, const QString& message);
  /// An operation's result was committed.
  void committed(const QString& title);
  /// The automatic range (confidence connected) grew with [lower, upper], from the region's
  /// `mean` and standard deviation `sd` (image units); after its result was committed.
  void automaticRangeUsed(double lower, double upper, double mean, double sd);

 private:
  Study& study_;
  SegmentationViewModel& view_;
  ItemId labelMap_ = 0, seeds_ = 0;
  std::uint8_t label_ = 1;
  double brushMm_ = 3.0;
  bool erase_ = false;
  QPointer<BackgroundJob> job_;
  int generation_ = 0;  ///< counts study closes: a job of a closed study commits nothing
};

}  // namespace viren
