#include "viren/core/NavigationPosition.h"

namespace viren {

void NavigationPosition::publish(ItemId path, double sMm, const Vec3& pointMm) {
  if (path == pathId_ && sMm == s_ && pointMm == point_ && !cameraMoved_) return;
  cameraMoved_ = false;
  pathId_ = path;
  s_ = sMm;
  point_ = pointMm;
  emit changed();
}

void NavigationPosition::requestMove(qulonglong path, double sMm) { emit moveRequested(path, sMm); }

void NavigationPosition::requestPose(ItemId path, double sMm, const CameraPose& pose) {
  emit poseRequested(path, sMm, pose);
}

}  // namespace viren
