#pragma once
/// \file Study.h
/// The single source of truth of a session: every item, with ids, names, provenance and change
/// signals. Views observe it and own no data. User edits go through undoStack().

#include <memory>
#include <string>
#include <vector>

#include <QObject>

#include "viren/core/StudyItem.h"
#include "viren/core/UndoStack.h"

namespace viren {

class Study : public QObject {
  Q_OBJECT
 public:
  explicit Study(QObject* parent = nullptr);
  ~Study() override;

  /// Adds an item directly (not undoable; loading uses this). Returns its new id.
  ItemId addItem(std::shared_ptr<StudyItem> item);
  /// Removes an item directly (not undoable). Returns the removed item or null.
  std::shared_ptr<StudyItem> removeItem(ItemId id);

  /// Undoable add/remove/rename through the undo stack.
  ItemId addItemUndoable(std::shared_ptr<StudyItem> item, const std::string& text = {});
  void removeItemUndoable(ItemId id);
  /// Removes `id` and every item derived from it (descendantsOf) as one undoable step.
  void removeItemWithDerivedUndoable(ItemId id);
  void renameItemUndoable(ItemId id, const std::string& newName);

  /// Tell observers an item's content changed (edits call this after modifying data).
  void notifyItemChanged(ItemId id);

  std::shared_ptr<StudyItem> item(ItemId id) const;
  template <typename T>
  std::shared_ptr<T> itemAs(ItemId id) const {
    return std::dynamic_pointer_cast<T>(item(id));
  }
  const std::vector<std::shared_ptr<StudyItem>>& items() const { return items_; }
  /// All items of one class, in insertion order.
  template <typename T>
  std::vector<std::shared_ptr<T>> itemsOf() const {
    std::vector<std::shared_ptr<T>> out;
    for (const auto& it : items_)
      if (auto t = std::dynamic_pointer_cast<T>(it)) out.push_back(t);
    return out;
  }
  /// Items whose provenance lists `id` as a source.
  std::vector<ItemId> derivedFrom(ItemId id) const;
  /// Every item derived from `id`, directly or through others (depth first, each once).
  std::vector<ItemId> descendantsOf(ItemId id) const;
  /// The volume an item derives from: itself for a VolumeItem without sources, else the first
  /// VolumeItem found by following the first source of each provenance; 0 when there is none.
  /// Panes use it to act on the active volume's items only.
  ItemId sourceVolumeOf(ItemId id) const;
  /// Whether `id` is the active volume, derives from it, or names no source volume at all.
  bool belongsToActiveVolume(ItemId id) const;

  /// The item views show by default (the first volume, or what the user selected).
  ItemId activeVolume() const { return activeVolume_; }
  void setActiveVolume(ItemId id);

  UndoStack& undoStack() { return undo_; }
  /// True when nothing changed since the last save / load.
  bool isModified() const { return !undo_.isClean(); }

  /// Closes the study: aboutToClear(), every item removed (itemRemoved each), the undo history
  /// cleared, then cleared(). Panes reset their state (points, markers, results, jobs) on these.
  void clear();

 signals:
  void itemAdded(viren::ItemId id);
  void itemRemoved(viren::ItemId id);
  void itemChanged(viren::ItemId id);
  void activeVolumeChanged(viren::ItemId id);
  /// Before clear() removes the items: background work on them should stop.
  void aboutToClear();
  /// After clear(): the study is empty.
  void cleared();

 private:
  /// Re-inserts an item with its old id at its old position (used by undo of remove).
  void reinsert(std::shared_ptr<StudyItem> item, std::size_t position);
  friend class StudyAddCommand;
  friend class StudyRemoveCommand;

  std::vector<std::shared_ptr<StudyItem>> items_;
  ItemId nextId_ = 1;
  ItemId activeVolume_ = 0;
  UndoStack undo_;
};

}  // namespace viren
