#include "ModuleActions.h"

#include <QAction>
#include <QMenu>

#include "viren/core/Study.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

QAction* addModuleAction(QMenu* menu, const ActionEntry& entry, UiContext& ui) {
  const ActionEntry* e = &entry;
  auto* action = new QAction(entry.text, menu);
  action->setShortcut(entry.shortcut);
  QObject::connect(action, &QAction::triggered, menu, [e, &ui] { e->trigger(ui); });
  // Before the menu's anchor (the File menu's "ModuleActionsAnchor" separator after the saves),
  // else before the separator above Quit (or before Quit itself), else at the end (null).
  QAction* before = nullptr;
  const QList<QAction*> actions = menu->actions();
  for (int i = 0; i < actions.size() && !before; ++i)
    if (actions[i]->objectName() == "ModuleActionsAnchor") before = actions[i];
  for (int i = 0; i < actions.size() && !before; ++i)
    if (!actions[i]->shortcut().isEmpty() &&
        actions[i]->shortcut() == QKeySequence(QKeySequence::Quit))
      before = i > 0 && actions[i - 1]->isSeparator() ? actions[i - 1] : actions[i];
  menu->insertAction(before, action);
  if (entry.enabled) {
    auto refresh = [action, e, &ui] { action->setEnabled(e->enabled(ui)); };
    QObject::connect(menu, &QMenu::aboutToShow, action, refresh);
    // The study's changes too: a shortcut works without the menu ever opening.
    for (auto signal : {&Study::itemAdded, &Study::itemRemoved, &Study::activeVolumeChanged})
      QObject::connect(&ui.study, signal, action, refresh);
    QObject::connect(&ui.study, &Study::cleared, action, refresh);
    refresh();
  }
  return action;
}

}  // namespace viren
