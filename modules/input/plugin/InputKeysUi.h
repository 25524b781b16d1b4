#pragma once
/// \file InputKeysUi.h
/// The Keys page of the Input settings: every KeyBindings command (context, what it does, its
/// keys) in a table; the selected command's two keys edited with QKeySequenceEdit (one key
/// each: a sequence of several chords keeps its first), cleared or reset to the command's
/// defaults. The page edits proposed bindings; the conflicts among them
/// (KeyBindings::conflicts) are listed at once in red, both commands named, and their rows are
/// red. The dialog applies the bindings on OK / Apply, refused while conflicts remain.

#include <QString>
#include <QWidget>
#include <vector>

#include "InputUi.h"
#include "viren/ui/KeyBindings.h"

class QKeySequenceEdit;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableWidget;

namespace viren {

class InputKeysPage : public QWidget {
  Q_OBJECT
 public:
  /// `bindings` null: the page says that this window has no rebindable keys.
  InputKeysPage(KeyBindings* bindings, QWidget* parent = nullptr);

  /// The proposed bindings shown (every command).
  void setBindings(const KeyMap& keys);
  const KeyMap& bindings() const { return keys_; }
  const std::vector<KeyBindings::Conflict>& conflicts() const { return conflicts_; }
  /// "Ctrl+O is both "Open..." and "Mark finding"" for each conflict, one a line.
  QString conflictText() const;

  /// The selected command's keys set (the editors do this; tests too).
  void setKeysOf(const QString& id, const QList<QKeySequence>& keys);

 signals:
  /// The proposed bindings changed (conflicts() is up to date).
  void edited();

 private:
  void rebuildTable();
  void updateRow(int row);
  void updateConflicts();
  void selectRow(int row);
  void editorsChanged();
  QString selectedId() const;
  QString nameOf(const QString& id) const;

  KeyBindings* bindings_;
  KeyMap keys_;
  std::vector<KeyBindings::Conflict> conflicts_;
  QLineEdit* filter_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* selected_ = nullptr;
  QKeySequenceEdit* edit1_ = nullptr;
  QKeySequenceEdit* edit2_ = nullptr;
  QPushButton* clear_ = nullptr;
  QPushButton* reset_ = nullptr;
  QLabel* conflictLabel_ = nullptr;
  bool updating_ = false;
};

}  // namespace viren
