// Findings: the validity rules, the size from a linked ruler, the order along the path, and the
// undo of an edit.
#include <gtest/gtest.h>

#include "viren/core/Error.h"
#include "viren/core/Finding.h"
#include "viren/core/Measurement.h"
#include "viren/core/Study.h"

using namespace viren;

namespace {
std::shared_ptr<FindingItem> finding(const std::string& category, double arc, ItemId path = 7) {
  FindingData d;
  d.category = category;
  d.pathId = path;
  d.arcLengthMm = arc;
  auto f = std::make_shared<FindingItem>(d);
  f->setName(category);
  return f;
}
}  // namespace

TEST(Findings, ProblemsAndNames) {
  FindingData f;
  EXPECT_EQ(findingProblem(f), "");
  f.category.clear();
  EXPECT_NE(findingProblem(f).find("category"), std::string::npos);
  f.category = "polyp";
  f.sizeMm = -1;
  EXPECT_NE(findingProblem(f).find("size"), std::string::npos);
  f.sizeMm = 6;
  f.pointMm[1] = std::nan("");
  EXPECT_NE(findingProblem(f).find("point"), std::string::npos);
  for (auto c : {FindingConfidence::Unspecified, FindingConfidence::Low, FindingConfidence::Medium,
                 FindingConfidence::High})
    EXPECT_EQ(confidenceFromName(confidenceName(c)), c);
  EXPECT_EQ(confidenceFromName("HIGH"), FindingConfidence::High);
  EXPECT_EQ(confidenceFromName("certain"), FindingConfidence::Unspecified);
  EXPECT_EQ(defaultFindingCategories().size(), 5u);
}

TEST(Findings, SizeFromTheLinkedRulerAndOrderAlongThePath) {
  Study study;
  MeasurementData r;
  r.kind = MeasurementKind::Ruler;
  r.pointsMm = {{0, 0, 0}, {3, 4, 0}};
  const ItemId ruler = study.addItem(std::make_shared<MeasurementItem>(r));
  FindingData f;
  f.sizeMm = 9;
  EXPECT_DOUBLE_EQ(findingSizeMm(study, f), 9);
  f.sizeRulerId = ruler;
  EXPECT_DOUBLE_EQ(findingSizeMm(study, f), 5);
  f.sizeRulerId = 999;  // gone: the typed size
  EXPECT_DOUBLE_EQ(findingSizeMm(study, f), 9);

  study.addItem(finding("c", 300));
  study.addItem(finding("none", -1, 0));
  study.addItem(finding("a", 10));
  study.addItem(finding("b", 120));
  std::string order;
  for (auto& it : findingsInPathOrder(study)) order += it->name() + " ";
  EXPECT_EQ(order, "a b c none ");
}

TEST(Findings, EditIsOneUndoStepAndBadEditsAreRefused) {
  Study study;
  const ItemId id = study.addItemUndoable(finding("polyp", 42));
  FindingData after = study.itemAs<FindingItem>(id)->data();
  after.note = "pedunculated";
  after.sizeMm = 8.5;
  study.undoStack().push(std::make_unique<FindingEditCommand>(study, id, after, "Edit finding"));
  EXPECT_EQ(study.itemAs<FindingItem>(id)->data().note, "pedunculated");
  study.undoStack().undo();
  EXPECT_EQ(study.itemAs<FindingItem>(id)->data().note, "");
  EXPECT_DOUBLE_EQ(study.itemAs<FindingItem>(id)->data().sizeMm, 0);
  study.undoStack().redo();
  EXPECT_DOUBLE_EQ(study.itemAs<FindingItem>(id)->data().sizeMm, 8.5);
  after.category.clear();
  EXPECT_THROW(FindingEditCommand(study, id, after, "x"), Error);
  EXPECT_THROW(FindingEditCommand(study, 12345, after, "x"), Error);
}
