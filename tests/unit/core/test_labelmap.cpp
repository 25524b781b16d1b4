#include <gtest/gtest.h>

#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"

using namespace viren;

TEST(LabelMap, EditUndoRedoStoresOnlyChanges) {
  Study s;
  ImageGeometry g;
  g.dimensions = {100, 100, 100};
  Volume ref(g, ScalarType::Int16);
  auto lm = LabelMapItem::emptyLike(ref);
  const ItemId id = s.addItem(lm);
  std::vector<std::uint8_t> after(lm->voxels(), lm->voxels() + g.voxelCount());
  for (int i = 0; i < 500; ++i) after[i * 37] = 1;
  auto changes = LabelEditCommand::diff(lm->voxels(), after.data(), g.voxelCount());
  EXPECT_EQ(changes.size(), 500u);
  s.undoStack().push(std::make_unique<LabelEditCommand>(s, id, std::move(changes), "Grow"));
  EXPECT_EQ(lm->voxels()[37], 1);
  EXPECT_EQ(lm->volume()->range().second, 1);
  s.undoStack().undo();
  EXPECT_EQ(lm->voxels()[37], 0);
  EXPECT_EQ(lm->volume()->range().second, 0);
  s.undoStack().redo();
  EXPECT_EQ(lm->voxels()[499 * 37], 1);
  EXPECT_EQ(s.undoStack().undoText(), "Grow");
}

TEST(LabelMap, SeedsEditUndo) {
  Study s;
  auto seeds = std::make_shared<SeedsItem>();
  const ItemId id = s.addItem(seeds);
  s.undoStack().push(
      std::make_unique<SeedsEditCommand>(s, id, std::vector<Vec3>{{1, 2, 3}}, "Add seed"));
  s.undoStack().push(std::make_unique<SeedsEditCommand>(
      s, id, std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}, "Add seed"));
  EXPECT_EQ(seeds->points().size(), 2u);
  s.undoStack().undo();
  ASSERT_EQ(seeds->points().size(), 1u);
  EXPECT_DOUBLE_EQ(seeds->points()[0][2], 3);
  s.undoStack().undo();
  EXPECT_TRUE(seeds->points().empty());
}

TEST(LabelMap, RequiresUInt8) {
  ImageGeometry g;
  g.dimensions = {2, 2, 2};
  EXPECT_THROW(LabelMapItem(std::make_shared<Volume>(g, ScalarType::Int16)), std::exception);
}
