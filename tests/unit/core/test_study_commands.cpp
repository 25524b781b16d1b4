// The study's add and remove commands combined into one undo step (StudyCommands.h): redo keeps
// the ids an undo took away, the steps run in order and undo in reverse (positions restored), and
// a step that fails undoes the ones before it so that nothing is recorded.
#include <gtest/gtest.h>

#include "viren/core/Error.h"
#include "viren/core/Study.h"
#include "viren/core/StudyCommands.h"
#include "viren/core/Volume.h"

using namespace viren;

namespace {

std::shared_ptr<VolumeItem> volumeItem(const std::string& name) {
  ImageGeometry g;
  g.dimensions = {2, 2, 2};
  auto item = std::make_shared<VolumeItem>(std::make_shared<Volume>(g, ScalarType::Int16));
  item->setName(name);
  return item;
}

std::vector<std::string> names(const Study& s) {
  std::vector<std::string> out;
  for (const auto& it : s.items()) out.push_back(it->name());
  return out;
}

/// Records the id the first item got, as a publishing command wires references.
class Wiring : public CompoundCommand {
 public:
  Wiring(std::shared_ptr<StudyItem> first, std::shared_ptr<StudyItem> second)
      : CompoundCommand("wire"), first_(std::move(first)), second_(std::move(second)) {}
  int calls = 0;

 protected:
  void afterFirstRedo(std::size_t index) override {
    ++calls;
    if (index == 0) second_->setProvenance({{first_->id()}, "derived", ""});
  }

 private:
  std::shared_ptr<StudyItem> first_, second_;
};

}  // namespace

TEST(StudyCommands, OneStepAddsAndRemovesKeepingIdsAndPositions) {
  Study s;
  const ItemId a = s.addItem(volumeItem("a"));
  const ItemId b = s.addItem(volumeItem("b"));
  s.addItem(volumeItem("c"));
  auto x = volumeItem("x"), y = volumeItem("y");
  auto cmd = std::make_unique<Wiring>(x, y);
  cmd->append(makeAddItemCommand(s, x, "add x"));
  cmd->append(makeAddItemCommand(s, y, "add y"));
  cmd->append(makeRemoveItemCommand(s, b));
  cmd->append(makeRemoveItemCommand(s, a));
  Wiring* raw = cmd.get();
  s.undoStack().push(std::move(cmd));
  EXPECT_EQ(s.undoStack().count(), 1u);
  EXPECT_EQ(names(s), (std::vector<std::string>{"c", "x", "y"}));
  EXPECT_EQ(y->provenance().sources, (std::vector<ItemId>{x->id()}));
  const ItemId xid = x->id(), yid = y->id();

  s.undoStack().undo();
  EXPECT_EQ(names(s), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(s.items()[0]->id(), a);
  s.undoStack().redo();
  EXPECT_EQ(names(s), (std::vector<std::string>{"c", "x", "y"}));
  EXPECT_EQ(x->id(), xid);
  EXPECT_EQ(y->id(), yid);
  EXPECT_EQ(s.itemAs<VolumeItem>(xid), x);
  EXPECT_EQ(raw->calls, 4);  // once per step, on the first redo only
}

TEST(StudyCommands, AFailingStepLeavesTheStudyAsItWas) {
  Study s;
  const ItemId a = s.addItem(volumeItem("a"));
  auto cmd = std::make_unique<CompoundCommand>("fails");
  cmd->append(makeRemoveItemCommand(s, a));
  cmd->append(makeAddItemCommand(s, volumeItem("x"), "add x"));
  cmd->append(makeRemoveItemCommand(s, 999));  // not in the study
  EXPECT_THROW(s.undoStack().push(std::move(cmd)), Error);
  EXPECT_EQ(names(s), (std::vector<std::string>{"a"}));
  EXPECT_EQ(s.items()[0]->id(), a);
  EXPECT_EQ(s.undoStack().count(), 0u);
  EXPECT_THROW(makeAddItemCommand(s, nullptr, "empty"), Error);
}
