#pragma once
/// \file SliceViewerPathModel.h
/// The workstation's PathViewModel: the crosshair and world overlays of the SliceViewerModel, and
/// the main window's job slot (UiContext::runJob).

#include "PathViewModel.h"

namespace viren {

struct UiContext;

class SliceViewerPathModel : public PathViewModel {
 public:
  explicit SliceViewerPathModel(UiContext& ui) : ui_(ui) {}
  Vec3 crosshair() const override;
  void setMarker(PathMarker marker) override;
  void removeMarker(const QString& id) override;
  void runJob(BackgroundJob* job) override;

 private:
  UiContext& ui_;
};

}  // namespace viren
