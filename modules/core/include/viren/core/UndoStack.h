#pragma once
/// \file UndoStack.h
/// Undo/redo without QtWidgets (QUndoStack lives in QtWidgets in Qt 5). Every user edit of a
/// Study goes through an UndoCommand pushed here, so undo/redo and "unsaved changes" share one
/// mechanism.

#include <memory>
#include <string>
#include <vector>

#include <QObject>

namespace viren {

/// One reversible edit. Store what changed, not whole copies of large data.
class UndoCommand {
 public:
  virtual ~UndoCommand() = default;
  virtual std::string text() const = 0;
  /// Apply the edit (called once on push, again after each undo).
  virtual void redo() = 0;
  /// Revert the edit.
  virtual void undo() = 0;
};

class UndoStack : public QObject {
  Q_OBJECT
 public:
  explicit UndoStack(QObject* parent = nullptr);
  ~UndoStack() override;

  /// Runs cmd->redo() and records it; drops any redo history. If redo throws, nothing is
  /// recorded and the exception propagates.
  void push(std::unique_ptr<UndoCommand> cmd);
  bool canUndo() const { return index_ > 0; }
  bool canRedo() const { return index_ < commands_.size(); }
  void undo();
  void redo();
  std::string undoText() const;
  std::string redoText() const;
  std::size_t count() const { return commands_.size(); }
  std::size_t index() const { return index_; }

  /// Marks the current state as saved; isClean() is true until the next change.
  void setClean();
  bool isClean() const { return index_ == cleanIndex_; }
  /// No state is the saved one any more (work recovered after a crash, never saved as it is):
  /// isClean() stays false until the next setClean().
  void resetClean();
  void clear();

 signals:
  void changed();
  void cleanChanged(bool clean);

 private:
  void emitChanged(bool wasClean);
  std::vector<std::unique_ptr<UndoCommand>> commands_;
  std::size_t index_ = 0;
  std::size_t cleanIndex_ = 0;
};

}  // namespace viren
