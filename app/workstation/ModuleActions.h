#pragma once
/// \file ModuleActions.h
/// The modules' menu actions (ActionEntry) in the main window's menus.

class QAction;
class QMenu;

namespace viren {

struct ActionEntry;
struct UiContext;

/// Adds `entry` to `menu` (which the window owns, as it owns the registry that holds `entry` and
/// `ui`): before the menu's separator named "ModuleActionsAnchor" (the File menu's, after the
/// saves), else before the section of a Quit action, so Quit stays last, else at the end. An entry
/// with `enabled` is enabled as that says whenever the menu opens and whenever the study's items or
/// its active volume change.
QAction* addModuleAction(QMenu* menu, const ActionEntry& entry, UiContext& ui);

}  // namespace viren
