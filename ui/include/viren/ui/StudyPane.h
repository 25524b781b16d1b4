#pragma once
/// \file StudyPane.h
/// Shows the study as its derivation tree (volume -> label map -> lumen -> path, surface: each
/// item under the item it was derived from) with type, what it holds and, as a tooltip, the
/// provenance. Selecting a volume shows it in the slice views; rename and delete (with what was
/// derived from the item) go through the undo stack.

#include <QWidget>

#include "viren/core/StudyItem.h"

class QTreeWidget;
class QTreeWidgetItem;

namespace viren {

class Study;

class StudyPane : public QWidget {
  Q_OBJECT
 public:
  explicit StudyPane(Study& study, QWidget* parent = nullptr);
  /// The tree (for tests).
  QTreeWidget* tree() const { return tree_; }

 private:
  void rebuild();
  void showContextMenu(const QPoint& pos);
  ItemId idOf(QTreeWidgetItem* item) const;
  Study& study_;
  QTreeWidget* tree_;
};

}  // namespace viren
