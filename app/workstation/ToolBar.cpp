#include "ToolBar.h"

#include <QAction>
#include <QActionGroup>
#include <QFontMetrics>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QToolBar>
#include <algorithm>

#include "ModuleActions.h"
#include "viren/ui/SliceViewerModel.h"

namespace viren {

namespace {
// The action's data holds the tool (null for navigate), so sync() finds the action of any tool.
SliceTool* toolOf(const QAction* a) { return static_cast<SliceTool*>(a->data().value<void*>()); }
}  // namespace

ToolActions::ToolActions(QMainWindow& window, SliceViewerModel& viewer, const ToolRegistry& tools,
                         QMenu* menu)
    : QObject(&window), viewer_(viewer) {
  group_ = new QActionGroup(&window);
  group_->setExclusive(true);
  toolBar_ = window.addToolBar(tr("Tools"));
  toolBar_->setObjectName("ToolsToolBar");
  // Text, not icons: the tools' names are what the indicator and the menu say, and a module's
  // tool needs no icon to get a button.
  toolBar_->setToolButtonStyle(Qt::ToolButtonTextOnly);
  auto add = [&](const QString& id, const QString& name, const QString& tip, SliceTool* tool) {
    QAction* a = new QAction(name, &window);
    a->setObjectName("tool:" + id);
    a->setCheckable(true);
    a->setData(QVariant::fromValue(static_cast<void*>(tool)));
    a->setStatusTip(tip);
    a->setToolTip(tip.isEmpty() ? name : QString("%1: %2").arg(name, tip));
    group_->addAction(a);
    toolBar_->addAction(a);
    if (menu) menu->addAction(a);
    connect(a, &QAction::triggered, this, [this, tool] { viewer_.setActiveTool(tool); });
    return a;
  };
  navigate_ = add("navigate", tr("Navigate"),
                  tr("Left click and drag move the crosshair (Esc comes back here)"), nullptr);
  for (SliceTool* t : tools.all()) add(t->id(), t->name(), t->statusTip(), t);

  // Esc from any widget of any window of the application (not a modal dialog, which keeps its
  // own Esc): the way back from an edit tool never needs a click into a view first.
  QAction* back = new QAction(tr("Back to navigate"), &window);
  back->setObjectName("BackToNavigate");
  back->setShortcut(QKeySequence(Qt::Key_Escape));
  back->setShortcutContext(Qt::ApplicationShortcut);
  connect(back, &QAction::triggered, this, [this] { viewer_.setActiveTool(nullptr); });
  if (menu) {
    menu->addAction(back);
    menu->addSeparator();
  } else {
    window.addAction(back);
  }

  indicator_ = new QLabel(&window);
  indicator_->setObjectName("ActiveToolIndicator");
  // As wide as its longest text (bold, as an edit tool shows it): the status bar neither cuts the
  // name off nor jumps when the tool changes.
  QFont bold = indicator_->font();
  bold.setBold(true);
  const QFontMetrics metrics(bold);
  int width = 0;
  for (QAction* a : group_->actions())
    width = std::max(width, metrics.horizontalAdvance(indicatorText(a->text(), true)));
  indicator_->setMinimumWidth(width + 16);  // the style's 6 px padding on each side, and a margin
  connect(&viewer_, &SliceViewerModel::activeToolChanged, this, &ToolActions::sync);
  sync();
}

QString ToolActions::indicatorText(const QString& name, bool editTool) {
  return editTool ? tr("Tool: %1 (Esc: navigate)").arg(name) : tr("Tool: %1").arg(name);
}

QAction* ToolActions::actionFor(const SliceTool* tool) const {
  for (QAction* a : group_->actions())
    if (toolOf(a) == tool) return a;
  return nullptr;
}

QAction* ToolActions::addModuleAction(QMenu* menu, ActionEntry& entry, UiContext& ui) {
  // Placed and enabled as every module action (ModuleActions.h), then on the tool bar too.
  QAction* a = viren::addModuleAction(menu, entry, ui);
  if (entry.toolBar) {
    toolBar_->addSeparator();
    toolBar_->addAction(a);
  }
  return a;
}

void ToolActions::sync() {
  SliceTool* tool = viewer_.activeTool();
  QAction* a = actionFor(tool);
  // A tool from outside the registry has no button; the indicator still names it.
  if (a) a->setChecked(true);
  indicator_->setText(indicatorText(tool ? tool->name() : navigate_->text(), tool != nullptr));
  if (tool) {
    // The edit tools' state stands out: a click in a view edits the study.
    indicator_->setStyleSheet(
        "QLabel { background: #b06000; color: white; font-weight: bold; padding: 0 6px; }");
  } else {
    indicator_->setStyleSheet("QLabel { padding: 0 6px; }");
  }
}

}  // namespace viren
