#include "viren/core/UndoStack.h"

namespace viren {

UndoStack::UndoStack(QObject* parent) : QObject(parent) {}
UndoStack::~UndoStack() = default;

void UndoStack::emitChanged(bool wasClean) {
  emit changed();
  if (wasClean != isClean()) emit cleanChanged(isClean());
}

void UndoStack::push(std::unique_ptr<UndoCommand> cmd) {
  const bool wasClean = isClean();
  cmd->redo();  // may throw: then nothing is recorded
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

void UndoStack::setClean() {
  const bool wasClean = isClean();
  cleanIndex_ = index_;
  if (!wasClean) emit cleanChanged(true);
}

void UndoStack::clear() {
  const bool wasClean = isClean();
  commands_.clear();
  index_ = 0;
  cleanIndex_ = 0;
  emitChanged(wasClean);
}

}  // namespace viren
