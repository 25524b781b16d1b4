#pragma once
/// \file ToolBar.h
/// The slice tools as one exclusive group of checkable actions, shown in the Tools menu and in the
/// "Tools" tool bar, built from the tool registry (navigate, then every SliceTool a module
/// registered: seeds, paint, eraser, contours, and later tools the same way), so a module's new
/// tool gets its button without the window knowing it. The active tool is always visible: its
/// button is checked and a status bar label names it (highlighted while an edit tool is on, as an
/// edit tool that stayed active unseen placed seeds where the user meant to navigate). Esc goes
/// back to navigate from anywhere in the application (an application-wide shortcut).

#include <QObject>

#include "viren/ui/UiModuleInterface.h"

class QAction;
class QActionGroup;
class QLabel;
class QMainWindow;
class QMenu;
class QToolBar;

namespace viren {

class SliceViewerModel;

class ToolActions : public QObject {
  Q_OBJECT
 public:
  /// Creates the actions, the tool bar (added to `window`, object name "ToolsToolBar") and the
  /// indicator (object name "ActiveToolIndicator", for the status bar); the actions go into
  /// `menu` too. Everything has `window` as its Qt parent.
  ToolActions(QMainWindow& window, SliceViewerModel& viewer, const ToolRegistry& tools,
              QMenu* menu);

  QToolBar* toolBar() const { return toolBar_; }
  QLabel* indicator() const { return indicator_; }
  /// The action of `tool` (null: navigate).
  QAction* actionFor(const SliceTool* tool) const;
  /// A module's action in `menu`, triggering it with `ui`; also on the tool bar when the
  /// entry asks (ActionEntry::toolBar).
  QAction* addModuleAction(QMenu* menu, ActionEntry& entry, UiContext& ui);

 private:
  /// Checks the active tool's action and names it in the indicator (the viewer's tool may change
  /// without the actions: a study closed, a pane that switches tools).
  void sync();
  /// What the indicator says for the tool `name` (an edit tool also names the way back).
  static QString indicatorText(const QString& name, bool editTool);

  SliceViewerModel& viewer_;
  QActionGroup* group_;
  QToolBar* toolBar_;
  QLabel* indicator_;
  QAction* navigate_;
};

}  // namespace viren
