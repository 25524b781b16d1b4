#pragma once
/// \file FindingsPane.h
/// The Findings pane: the active volume's findings in order along the path (number, category,
/// location along the path in mm, size in mm, confidence, note, key-image thumbnails). Selecting
/// a row flies there (the finding's camera restored through NavigationPosition::requestPose)
/// and puts the slice views' crosshair on the finding; Edit (or a double-click) opens the
/// finding dialog, applied as one FindingEditCommand; Delete removes it (undoable); Categories
/// edits the configured list. The table follows the study (undo, redo, load, close).

#include <QWidget>
#include <vector>

#include "viren/core/StudyItem.h"

class QTableWidget;

namespace viren {

class FindingsPresenter;
struct UiContext;

class FindingsPane : public QWidget {
  Q_OBJECT
 public:
  FindingsPane(UiContext& ui, FindingsPresenter& presenter, QWidget* parent = nullptr);
  enum Column { Number, Category, Along, Size, Confidence, Note, Images, Count };
  /// Opens the edit dialog of finding `id` (the selected one when 0).
  void editFinding(ItemId id = 0);
  /// Opens the categories dialog (one per line).
  void editCategories();

 private:
  void refresh();
  void deleteSelected();
  std::vector<ItemId> selectedIds() const;
  UiContext& ui_;
  FindingsPresenter& presenter_;
  QTableWidget* table_ = nullptr;
  bool refreshing_ = false;
};

}  // namespace viren
