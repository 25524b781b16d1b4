#pragma once
/// \file CoverageUi.h
/// The coverage plugin's workstation side: the CoveragePresenter (on the study, the slice
/// viewer's NavigationPosition and UiContext::runJob), the Coverage pane, the Navigate menu's
/// "Automatic fly-through coverage...", the "Coverage" layout preset, the session's "coverage"
/// state and the presenter's warnings in the main window's status bar. The pane is a view (it
/// shows in the Coverage layout and from View > Panes), not one of the tool column's tabs.

#include <memory>
#include <string>

namespace viren {

class CoveragePresenter;
class LayoutManager;
struct UiContext;

/// Pane id (saved layouts refer to it).
inline constexpr const char* kCoveragePaneId = "viren.coverage.coverage";
/// The rendering plugin's panes the "Coverage" layout arranges (by id: plugins never include
/// each other; the preset is offered only when they exist).
inline constexpr const char* kEndoscopicPaneId = "viren.rendering.endoscopic";
inline constexpr const char* kOverviewPaneId = "viren.rendering.overview";

/// Creates the presenter and registers the pane, the action and the session state on behalf of
/// `owner`. The caller keeps the presenter until shutdown: the factories refer to it.
std::unique_ptr<CoveragePresenter> registerCoverageUi(UiContext& ui, const std::string& owner);

/// The "Coverage" layout: the endoscopic view on the left, the overview over the Coverage pane in
/// the middle, the tool panes tabbed on the right.
void arrangeCoverage(LayoutManager& layouts);

}  // namespace viren
