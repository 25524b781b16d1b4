#include <gtest/gtest.h>

#include <QSignalSpy>

#include "viren/core/Study.h"
#include "viren/core/Volume.h"

using namespace viren;

namespace {
std::shared_ptr<VolumeItem> makeVolumeItem(const std::string& name) {
  ImageGeometry g;
  g.dimensions = {2, 2, 2};
  auto item = std::make_shared<VolumeItem>(std::make_shared<Volume>(g, ScalarType::Int16));
  item->setName(name);
  return item;
}

/// An edit that changes one int, as later modules' label edits do.
class SetValueCommand : public UndoCommand {
 public:
  SetValueCommand(int& target, int value) : target_(target), value_(value) {}
  std::string text() const override { return "Set value"; }
  void redo() override {
    old_ = target_;
    target_ = value_;
  }
  void undo() override { target_ = old_; }

 private:
  int& target_;
  int value_, old_ = 0;
};
}  // namespace

TEST(Study, AddAssignsIdsAndSignals) {
  Study s;
  QSignalSpy added(&s, &Study::itemAdded);
  QSignalSpy active(&s, &Study::activeVolumeChanged);
  const ItemId a = s.addItem(makeVolumeItem("CT"));
  const ItemId b = s.addItem(makeVolumeItem("CT smoothed"));
  EXPECT_NE(a, 0u);
  EXPECT_NE(a, b);
  EXPECT_EQ(added.count(), 2);
  EXPECT_EQ(active.count(), 1);
  EXPECT_EQ(s.activeVolume(), a);
  EXPECT_EQ(s.item(b)->name(), "CT smoothed");
  EXPECT_EQ(s.itemsOf<VolumeItem>().size(), 2u);
  EXPECT_EQ(s.item(12345), nullptr);
}

TEST(Study, ProvenanceAndDerivations) {
  Study s;
  const ItemId a = s.addItem(makeVolumeItem("CT"));
  auto derived = makeVolumeItem("CT median");
  derived->setProvenance({{a}, "median filter", "radius=2"});
  const ItemId b = s.addItem(derived);
  EXPECT_EQ(s.derivedFrom(a), std::vector<ItemId>{b});
  EXPECT_TRUE(s.derivedFrom(b).empty());
  EXPECT_EQ(s.item(b)->provenance().operation, "median filter");
}

TEST(Study, UndoableAddRemoveRename) {
  Study s;
  const ItemId a = s.addItemUndoable(makeVolumeItem("CT"));
  EXPECT_TRUE(s.isModified());
  EXPECT_EQ(s.items().size(), 1u);
  s.undoStack().undo();
  EXPECT_EQ(s.items().size(), 0u);
  EXPECT_EQ(s.activeVolume(), 0u);
  s.undoStack().redo();
  ASSERT_EQ(s.items().size(), 1u);
  EXPECT_EQ(s.items()[0]->id(), a);  // the same id after redo
  EXPECT_EQ(s.activeVolume(), a);

  const ItemId b = s.addItemUndoable(makeVolumeItem("second"));
  s.renameItemUndoable(a, "renamed");
  EXPECT_EQ(s.item(a)->name(), "renamed");
  s.removeItemUndoable(a);
  EXPECT_EQ(s.item(a), nullptr);
  EXPECT_EQ(s.activeVolume(), b);
  s.undoStack().undo();  // remove
  ASSERT_NE(s.item(a), nullptr);
  EXPECT_EQ(s.items()[0]->id(), a);  // back at its old position
  s.undoStack().undo();              // rename
  EXPECT_EQ(s.item(a)->name(), "CT");
  EXPECT_EQ(s.undoStack().undoText(), "Add second");
  EXPECT_THROW(s.removeItemUndoable(999), std::exception);
  EXPECT_TRUE(s.undoStack().canRedo());  // a failed push leaves the history alone
}

TEST(UndoStack, CleanStateAndRedoHistory) {
  UndoStack u;
  int value = 0;
  QSignalSpy clean(&u, &UndoStack::cleanChanged);
  EXPECT_TRUE(u.isClean());
  u.push(std::make_unique<SetValueCommand>(value, 1));
  u.push(std::make_unique<SetValueCommand>(value, 2));
  EXPECT_EQ(value, 2);
  EXPECT_FALSE(u.isClean());
  u.setClean();
  EXPECT_TRUE(u.isClean());
  u.undo();
  EXPECT_EQ(value, 1);
  EXPECT_FALSE(u.isClean());
  u.redo();
  EXPECT_TRUE(u.isClean());
  u.undo();
  u.push(std::make_unique<SetValueCommand>(value, 5));  // drops the redo history
  EXPECT_FALSE(u.canRedo());
  EXPECT_EQ(u.count(), 2u);
  EXPECT_FALSE(u.isClean());
  u.undo();
  EXPECT_EQ(value, 1);
  EXPECT_FALSE(u.isClean());  // the saved state (value 2) is gone for good
  EXPECT_GE(clean.count(), 3);
}
