#pragma once
/// \file AnalysisUi.h
/// The measurement plugin's workstation side: the Lumen profile, Cross-section and CPR panes
/// (views: they dock beside the slices and save in layouts), the Tools > Measure menu's entries
/// and the "Vessel analysis" layout preset, all around one AnalysisPresenter.

#include <memory>
#include <string>

namespace viren {

class AnalysisPresenter;
class LayoutManager;
struct UiContext;

/// Pane ids (saved layouts refer to them).
inline constexpr const char* kProfilePaneId = "viren.measurement.profile";
inline constexpr const char* kCrossSectionPaneId = "viren.measurement.cross_section";
inline constexpr const char* kCprPaneId = "viren.measurement.cpr";

/// Creates the presenter (on the study, the slice viewer's NavigationPosition and
/// UiContext::runJob) and registers the panes, actions and preset on behalf of `owner`. The
/// caller keeps the presenter until shutdown: the pane factories refer to it.
std::unique_ptr<AnalysisPresenter> registerAnalysisPanes(UiContext& ui, const std::string& owner);

/// The "Vessel analysis" layout: the CPR tall on the left, the lumen profile over the
/// cross-section and the axial slice in the middle, the tool panes tabbed on the right.
void arrangeVesselAnalysis(LayoutManager& layouts);

}  // namespace viren
