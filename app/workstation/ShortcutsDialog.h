#pragma once
/// \file ShortcutsDialog.h
/// Help > Keyboard Shortcuts: a table of every shortcut the window's menus register (the actions
/// themselves, read when the dialog opens), so the list cannot drift from what the keys do. Keys
/// that belong to one widget while it has the focus (the endoscopic view's flight keys) are that
/// view's own and not in the table; its pane says them.

#include <QDialog>
#include <QList>
#include <QString>

class QMenuBar;
class QTableWidget;

namespace viren {

/// One registered shortcut: the keys (native text, alternatives joined by ", "), the action's
/// text and its menu path ("View > Window/Level").
struct ShortcutEntry {
  QString keys, action, menu;
};

/// Every action with a shortcut in `bar`'s menus and submenus, in menu order.
QList<ShortcutEntry> registeredShortcuts(const QMenuBar* bar);

class ShortcutsDialog : public QDialog {
  Q_OBJECT
 public:
  explicit ShortcutsDialog(const QMenuBar* bar, QWidget* parent = nullptr);
  QTableWidget* table() const { return table_; }

 private:
  QTableWidget* table_;
};

}  // namespace viren
