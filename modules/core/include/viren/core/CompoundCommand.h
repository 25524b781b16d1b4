#pragma once
/// \file CompoundCommand.h
/// Several undo commands as one step (Qt's QUndoCommand children, which core cannot use): redo
/// runs them in order, undo in reverse order. Publishing a centerline (lumen, surface, path) or
/// deleting an item with what was derived from it is one step the user undoes at once.

#include <memory>
#include <string>
#include <vector>

#include "viren/core/UndoStack.h"

namespace viren {

class CompoundCommand : public UndoCommand {
 public:
  explicit CompoundCommand(std::string text) : text_(std::move(text)) {}
  void add(std::unique_ptr<UndoCommand> c) { children_.push_back(std::move(c)); }
  bool empty() const { return children_.empty(); }
  std::string text() const override { return text_; }
  /// A child that throws undoes the ones before it, so a failed step leaves nothing applied
  /// (UndoStack::push then records nothing).
  void redo() override {
    std::size_t done = 0;
    try {
      for (; done < children_.size(); ++done) children_[done]->redo();
    } catch (...) {
      while (done > 0) children_[--done]->undo();
      throw;
    }
  }
  void undo() override {
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) (*it)->undo();
  }

 private:
  std::string text_;
  std::vector<std::unique_ptr<UndoCommand>> children_;
};

}  // namespace viren
