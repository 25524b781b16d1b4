#pragma once
/// \file StudyCommands.h
/// The study's own undoable edits as commands, for a caller that makes several of them one undo
/// step (publishing a centerline adds its lumen, surface and path and removes the ones they
/// replace: one Undo takes all of it back). Study::addItemUndoable and removeItemUndoable push
/// the same commands one by one.

#include <memory>
#include <string>
#include <vector>

#include "viren/core/StudyItem.h"
#include "viren/core/UndoStack.h"

namespace viren {

class Study;

/// Adds `item` on redo (a new id the first time, the same id after an undo), removes it on undo.
std::unique_ptr<UndoCommand> makeAddItemCommand(Study& study, std::shared_ptr<StudyItem> item,
                                                std::string text);
/// Removes item `id` on redo (throws viren::Error when it is not in the study), puts it back with
/// its id at its old position on undo.
std::unique_ptr<UndoCommand> makeRemoveItemCommand(Study& study, ItemId id);

/// Several commands as one undo step: redo runs them in order, undo in reverse. When a step's
/// redo throws, the steps already done are undone and the exception propagates (UndoStack::push
/// then records nothing), so the study is as it was.
class CompoundCommand : public UndoCommand {
 public:
  explicit CompoundCommand(std::string text) : text_(std::move(text)) {}
  void append(std::unique_ptr<UndoCommand> step) { steps_.push_back(std::move(step)); }
  std::string text() const override { return text_; }
  void redo() override;
  void undo() override;

 protected:
  /// Called after step `index` was redone for the first time (lets a subclass pass the id an
  /// added item got on to the items of later steps).
  virtual void afterFirstRedo(std::size_t /*index*/) {}

 private:
  std::string text_;
  std::vector<std::unique_ptr<UndoCommand>> steps_;
  bool redoneOnce_ = false;
};

}  // namespace viren
