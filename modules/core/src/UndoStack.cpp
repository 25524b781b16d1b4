#include "viren/core/UndoStack.h"

namespace viren {

UndoStack::UndoStack(QObject* parent) : QObject(parent) {}
UndoStack::~UndoStack() = default;

// changed() refreshes the Undo/Redo menu texts; cleanChanged() only fires on a real
// transition, which drives the "* " (unsaved) mark of the title.
void UndoStack::emitChanged(bool wasClean) {
  emit changed();
  if (wasClean != isClean()) emit cleanChanged(isClean());
}

void UndoStack::push(std::unique_ptr<UndoCommand> cmd) {
  const bool wasClean = isClean();
  cmd->redo();  // may throw: then nothing is recorded
  // A new command discards the redo history beyond the current position, as in every editor.
  commands_.resize(index_);
  // A clean state that lay in the discarded redo history can never be reached again.
  if (cleanIndex_ > index_) cleanIndex_ = static_cast<std::size_t>(-1);
  commands_.push_back(std::move(cmd));
  ++index_;
  emitChanged(wasClean);
}

void UndoStack::undo() {
  if (!canUndo()) return;
  const bool wasClean = isClean();
  // index_ is only moved after the command succeeded, so a throwing undo leaves the stack where
  // it was.
  commands_[index_ - 1]->undo();
  --index_;
  emitChanged(wasClean);
}

void UndoStack::redo() {
  if (!canRedo()) return;
  const bool wasClean = isClean();
  commands_[index_]->redo();
  ++index_;
  emitChanged(wasClean);
}

std::string UndoStack::undoText() const { return canUndo() ? commands_[index_ - 1]->text() : ""; }
std::string UndoStack::redoText() const { return canRedo() ? commands_[index_]->text() : ""; }

// Marks the current position as saved: undoing past it makes the study modified again.
void UndoStack::setClean() {
  const bool wasClean = isClean();
  cleanIndex_ = index_;
  if (!wasClean) emit cleanChanged(true);
}

void UndoStack::resetClean() {
  const bool wasClean = isClean();
  // No index reaches it: the stack never holds this many commands.
  cleanIndex_ = static_cast<std::size_t>(-1);
  if (wasClean) emit cleanChanged(false);
}

void UndoStack::clear() {
  const bool wasClean = isClean();
  commands_.clear();
  index_ = 0;
  // An emptied stack is clean: used when a study is closed, not as "saved".
  cleanIndex_ = 0;
  emitChanged(wasClean);
}

}  // namespace viren
