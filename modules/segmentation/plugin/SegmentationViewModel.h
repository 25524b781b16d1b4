#pragma once
/// \file SegmentationViewModel.h
/// What the segmentation presenter needs of the workstation's views, without QtWidgets: a redraw
/// of the label overlays after voxels changed in place, the live threshold overlay, and the slot
/// that runs a background job. The workstation's implementation forwards to the SliceViewerModel
/// and UiContext::runJob; tests give a fake one.

namespace viren {

class BackgroundJob;

class SegmentationViewModel {
 public:
  virtual ~SegmentationViewModel() = default;
  /// Label voxels, names, colours or opacity changed in place: redraw the overlays.
  virtual void labelsChanged() = 0;
  /// Colours voxels whose value lies in [lower, upper] when `on`.
  virtual void setThresholdPreview(bool on, double lower, double upper) = 0;
  /// Starts `job` and takes ownership; may refuse it (BackgroundJob::refuse).
  virtual void runJob(BackgroundJob* job) = 0;
};

}  // namespace viren
