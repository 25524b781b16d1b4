#include "SliceViewerSegmentationModel.h"

#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

void SliceViewerSegmentationModel::labelsChanged() { ui_.viewer.labelsChanged(); }

void SliceViewerSegmentationModel::setThresholdPreview(bool on, double lower, double upper) {
  ui_.viewer.setThresholdPreview(on, lower, upper);
}

void SliceViewerSegmentationModel::runJob(BackgroundJob* job) { ui_.runJob(job); }

}  // namespace viren
