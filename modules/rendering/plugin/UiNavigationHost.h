#pragma once
/// \file UiNavigationHost.h
/// The workstation as the NavigationPresenter sees it: the study, and the slice views' shared
/// crosshair (SliceViewerModel). The presenter itself knows neither widgets nor viren_ui.

#include "NavigationPresenter.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class UiNavigationHost : public NavigationHost {
 public:
  explicit UiNavigationHost(UiContext& ui) : ui_(ui) {}
  Study& study() override { return ui_.study; }
  void setCrosshair(const Vec3& worldMm) override { ui_.viewer.setCrosshair(worldMm); }

 private:
  UiContext& ui_;
};

}  // namespace viren
