#pragma once
/// \file SliceViewerSegmentationModel.h
/// The workstation's SegmentationViewModel: the SliceViewerModel's label redraw and threshold
/// overlay, and the main window's job slot (UiContext::runJob).

#include "SegmentationViewModel.h"

namespace viren {

struct UiContext;

class SliceViewerSegmentationModel : public SegmentationViewModel {
 public:
  explicit SliceViewerSegmentationModel(UiContext& ui) : ui_(ui) {}
  void labelsChanged() override;
  void setThresholdPreview(bool on, double lower, double upper) override;
  void runJob(BackgroundJob* job) override;

 private:
  UiContext& ui_;
};

}  // namespace viren
