#pragma once
/// \file UnfoldUi.h
/// The coverage plugin's unfolded views in the workstation: the Unfolded and Unfolded cube panes
/// (views: they dock beside the slices and save in layouts) and the "Unfolded" layout preset, all
/// around one UnfoldPresenter.

#include <memory>
#include <string>

namespace viren {

class LayoutManager;
class UnfoldPresenter;
struct UiContext;

/// Pane ids (saved layouts refer to them).
inline constexpr const char* kUnfoldedPaneId = "viren.coverage.unfolded";
inline constexpr const char* kUnfoldCubePaneId = "viren.coverage.unfolded_cube";

/// Creates the presenter (on the study and the slice viewer's NavigationPosition) and registers
/// the panes and the preset on behalf of `owner`. The caller keeps the presenter until shutdown:
/// the pane factories refer to it.
std::unique_ptr<UnfoldPresenter> registerUnfoldPanes(UiContext& ui, const std::string& owner);

/// The "Unfolded" layout: the unfolded view tall on the left, the endoscopic view over the
/// unfolded cube in the middle, the overview beside the endoscopic view, the tool panes tabbed
/// on the right.
void arrangeUnfolded(LayoutManager& layouts);

}  // namespace viren
