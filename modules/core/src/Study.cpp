#include "viren/core/Study.h"

#include <algorithm>
#include <functional>

#include "viren/core/Error.h"
#include "viren/core/StudyCommands.h"

namespace viren {

/// Undoable add: redo inserts the item (keeping its id after the first time), undo removes it.
class StudyAddCommand : public UndoCommand {
 public:
  StudyAddCommand(Study& s, std::shared_ptr<StudyItem> item, std::string text)
      : study_(s), item_(std::move(item)), text_(std::move(text)) {}
  std::string text() const override { return text_; }
  void redo() override {
    // The first redo (the push) assigns an id; later redos put the same item back with that id,
    // so commands further up the stack that refer to it by id stay valid.
    if (item_->id() == 0)
      study_.addItem(item_);
    else
      // Appended: the item was the newest when it was first added.
      study_.reinsert(item_, study_.items().size());
  }
  void undo() override { study_.removeItem(item_->id()); }
  ItemId id() const { return item_->id(); }

 private:
  Study& study_;
  std::shared_ptr<StudyItem> item_;
  std::string text_;
};

/// Undoable remove: keeps the item alive and its position for undo.
class StudyRemoveCommand : public UndoCommand {
 public:
  StudyRemoveCommand(Study& s, ItemId id) : study_(s), id_(id) {}
  std::string text() const override { return "Delete " + name_; }
  void redo() override {
    const auto& items = study_.items();
    auto it =
        std::find_if(items.begin(), items.end(), [&](const auto& p) { return p->id() == id_; });
    if (it == items.end()) throw Error("no item with id " + std::to_string(id_));
    // Looked up at redo time, not at construction: earlier commands may have moved the item.
    position_ = static_cast<std::size_t>(it - items.begin());
    name_ = (*it)->name();
    item_ = study_.removeItem(id_);
  }
  void undo() override { study_.reinsert(item_, position_); }

 private:
  Study& study_;
  ItemId id_;
  std::shared_ptr<StudyItem> item_;
  std::size_t position_ = 0;
  std::string name_;
};

class StudyRenameCommand : public UndoCommand {
 public:
  StudyRenameCommand(Study& s, ItemId id, std::string name)
      : study_(s), id_(id), newName_(std::move(name)) {}
  std::string text() const override { return "Rename to " + newName_; }
  // The old name is captured on each redo, so redo after undo restores exactly what was there.
  void redo() override { apply(newName_, &oldName_); }
  void undo() override { apply(oldName_, nullptr); }

 private:
  void apply(const std::string& name, std::string* previous) {
    auto item = study_.item(id_);
    if (!item) throw Error("no item with id " + std::to_string(id_));
    if (previous) *previous = item->name();
    item->setName(name);
    // Renaming changes no data, but the study pane and the window title show the name.
    study_.notifyItemChanged(id_);
  }
  Study& study_;
  ItemId id_;
  std::string newName_, oldName_;
};

std::unique_ptr<UndoCommand> makeAddItemCommand(Study& study, std::shared_ptr<StudyItem> item,
                                                std::string text) {
  if (!item) throw Error("cannot add an empty item");
  return std::make_unique<StudyAddCommand>(study, std::move(item), std::move(text));
}

std::unique_ptr<UndoCommand> makeRemoveItemCommand(Study& study, ItemId id) {
  return std::make_unique<StudyRemoveCommand>(study, id);
}

// All or nothing: if a step throws, the steps already redone are undone in reverse order
// before the exception propagates, so the study is never left half-changed.
void CompoundCommand::redo() {
  std::size_t done = 0;
  try {
    for (; done < steps_.size(); ++done) {
      steps_[done]->redo();
      // Lets a subclass pass the id an added item got on to later steps (first redo only).
      if (!redoneOnce_) afterFirstRedo(done);
    }
  } catch (...) {
    while (done > 0) steps_[--done]->undo();
    throw;
  }
  redoneOnce_ = true;
}

// Reverse order: later steps may depend on what earlier ones did.
void CompoundCommand::undo() {
  for (std::size_t i = steps_.size(); i > 0; --i) steps_[i - 1]->undo();
}

Study::Study(QObject* parent) : QObject(parent) {
  // Needed for queued connections (signals crossing threads) that carry an ItemId.
  qRegisterMetaType<viren::ItemId>("viren::ItemId");
}
Study::~Study() = default;

// Ids are never reused within a study (nextId_ only grows), so a stale id can never name a
// different item; 0 means "no item".
ItemId Study::addItem(std::shared_ptr<StudyItem> item) {
  if (!item) throw Error("cannot add an empty item");
  if (item->id_ != 0 && this->item(item->id_)) throw Error("item is already in the study");
  item->id_ = nextId_++;
  items_.push_back(item);
  emit itemAdded(item->id_);
  // The first volume of a study becomes the one shown.
  if (activeVolume_ == 0 && dynamic_cast<VolumeItem*>(item.get())) setActiveVolume(item->id_);
  return item->id_;
}

// Undo's counterpart of removeItem: the item keeps its id and goes back to its old place in
// the list (the study pane's order).
void Study::reinsert(std::shared_ptr<StudyItem> item, std::size_t position) {
  position = std::min(position, items_.size());
  items_.insert(items_.begin() + static_cast<std::ptrdiff_t>(position), item);
  emit itemAdded(item->id_);
  if (activeVolume_ == 0 && dynamic_cast<VolumeItem*>(item.get())) setActiveVolume(item->id_);
}

std::shared_ptr<StudyItem> Study::removeItem(ItemId id) {
  auto it =
      std::find_if(items_.begin(), items_.end(), [&](const auto& p) { return p->id() == id; });
  if (it == items_.end()) return nullptr;
  auto item = *it;
  items_.erase(it);
  emit itemRemoved(id);
  // Removing the shown volume shows the first remaining one, or nothing.
  if (activeVolume_ == id) {
    auto vols = itemsOf<VolumeItem>();
    setActiveVolume(vols.empty() ? 0 : vols.front()->id());
  }
  return item;
}

// push() runs the command's redo, which adds the item and assigns its id.
ItemId Study::addItemUndoable(std::shared_ptr<StudyItem> item, const std::string& text) {
  auto cmd =
      std::make_unique<StudyAddCommand>(*this, item, text.empty() ? "Add " + item->name() : text);
  auto* raw = cmd.get();
  undo_.push(std::move(cmd));
  return raw->id();
}

void Study::removeItemUndoable(ItemId id) {
  undo_.push(std::make_unique<StudyRemoveCommand>(*this, id));
}

void Study::removeItemWithDerivedUndoable(ItemId id) {
  auto root = item(id);
  if (!root) throw Error("no item with id " + std::to_string(id));
  std::vector<ItemId> ids = descendantsOf(id);
  if (ids.empty()) {
    removeItemUndoable(id);
    return;
  }
  // Derived items first (latest first), so that undo restores the source before its derivations.
  std::sort(ids.begin(), ids.end(), std::greater<>());
  ids.push_back(id);
  auto group = std::make_unique<CompoundCommand>("Delete " + root->name() + " and " +
                                                 std::to_string(ids.size() - 1) + " derived");
  for (ItemId d : ids) group->append(std::make_unique<StudyRemoveCommand>(*this, d));
  undo_.push(std::move(group));
}

void Study::renameItemUndoable(ItemId id, const std::string& newName) {
  undo_.push(std::make_unique<StudyRenameCommand>(*this, id, newName));
}

void Study::notifyItemChanged(ItemId id) { emit itemChanged(id); }

std::shared_ptr<StudyItem> Study::item(ItemId id) const {
  for (const auto& it : items_)
    if (it->id() == id) return it;
  return nullptr;
}

// Direct derivations only (items naming `id` among their provenance sources).
std::vector<ItemId> Study::derivedFrom(ItemId id) const {
  std::vector<ItemId> out;
  for (const auto& it : items_) {
    const auto& src = it->provenance().sources;
    if (std::find(src.begin(), src.end(), id) != src.end()) out.push_back(it->id());
  }
  return out;
}

// The signal fires only on a real change, so observers can reload without checking.
void Study::setActiveVolume(ItemId id) {
  if (id == activeVolume_) return;
  activeVolume_ = id;
  emit activeVolumeChanged(id);
}

// Transitive closure over provenance, iterative; the `out` check makes it terminate on a
// provenance graph with cycles or shared descendants.
std::vector<ItemId> Study::descendantsOf(ItemId id) const {
  std::vector<ItemId> out;
  std::vector<ItemId> todo = derivedFrom(id);
  while (!todo.empty()) {
    const ItemId d = todo.back();
    todo.pop_back();
    if (d == id || std::find(out.begin(), out.end(), d) != out.end()) continue;
    out.push_back(d);
    for (ItemId e : derivedFrom(d)) todo.push_back(e);
  }
  return out;
}

ItemId Study::sourceVolumeOf(ItemId id) const {
  // Follows first sources; a provenance cycle (impossible through the API, but a file could
  // describe one) ends after as many steps as there are items.
  ItemId cur = id;
  for (std::size_t steps = 0; steps <= items_.size(); ++steps) {
    const auto it = item(cur);
    if (!it) return 0;
    if (std::dynamic_pointer_cast<VolumeItem>(it) && it->provenance().sources.empty()) return cur;
    if (it->provenance().sources.empty())
      return std::dynamic_pointer_cast<VolumeItem>(it) ? cur : 0;
    cur = it->provenance().sources.front();
  }
  return 0;
}

bool Study::belongsToActiveVolume(ItemId id) const {
  if (activeVolume_ == 0 || !item(id)) return false;
  // An item that names no source volume (added without provenance: a test, an old file) is
  // not another volume's: it goes with whichever volume is active.
  const ItemId source = sourceVolumeOf(id);
  return id == activeVolume_ || source == 0 || source == sourceVolumeOf(activeVolume_);
}

// aboutToClear lets panes stop their jobs and drop their references first. Clearing is not
// undoable, so the undo stack (whose commands hold items) goes too.
void Study::clear() {
  emit aboutToClear();
  // Derived items first (they were added after their sources), so that no observer sees an item
  // whose source is already gone.
  while (!items_.empty()) removeItem(items_.back()->id());
  undo_.clear();
  activeVolume_ = 0;
  emit cleared();
}

}  // namespace viren
