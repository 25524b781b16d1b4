#pragma once
/// \file CoverageUi.h
/// The coverage plugin's workstation side: the CoveragePresenter (on the study, the slice
/// viewer's NavigationPosition and UiContext::runJob), the Coverage pane, the Navigate menu's
/// "Automatic fly-through coverage...", the session's "coverage" state and the presenter's
/// warnings in the main window's status bar.

#include <memory>
#include <string>

namespace viren {

class CoveragePresenter;
struct UiContext;

/// Pane id (saved layouts refer to it).
inline constexpr const char* kCoveragePaneId = "viren.coverage.coverage";

/// Creates the presenter and registers the pane, the action and the session state on behalf of
/// `owner`. The caller keeps the presenter until shutdown: the factories refer to it.
std::unique_ptr<CoveragePresenter> registerCoverageUi(UiContext& ui, const std::string& owner);

}  // namespace viren
