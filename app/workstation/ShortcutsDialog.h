#pragma once
/// \file ShortcutsDialog.h
/// Help > Keyboard Shortcuts: a table of every shortcut the window's menus register (the actions
/// themselves, read when the dialog opens), so the list cannot drift from what the keys do, and
/// the keys views handle themselves while they have the focus (the endoscopic view's flight
/// keys), from the KeyHelpRegistry the view's plugin fills from its own key table.

#include <QDialog>
#include <QList>
#include <QString>
#include <vector>

class QMenuBar;
class QTableWidget;

namespace viren {

struct KeyHelpEntry;

/// One registered shortcut: the keys (native text, alternatives joined by ", "), the action's
/// text and its menu path ("View > Window/Level").
struct ShortcutEntry {
  QString keys, action, menu;
};

/// Every action with a shortcut in `bar`'s menus and submenus, in menu order.
QList<ShortcutEntry> registeredShortcuts(const QMenuBar* bar);
/// A menu entry's text as the user reads it: without the '&' mnemonic markers and a
/// tab-separated accelerator text ("&Undo Paint\tCtrl+Z" -> "Undo Paint").
QString plainMenuText(QString text);

class ShortcutsDialog : public QDialog {
  Q_OBJECT
 public:
  /// `viewKeys`: the views' own keys, listed after the menus' shortcuts.
  explicit ShortcutsDialog(const QMenuBar* bar, const std::vector<KeyHelpEntry*>& viewKeys = {},
                           QWidget* parent = nullptr);
  QTableWidget* table() const { return table_; }

 private:
  QTableWidget* table_;
};

}  // namespace viren
