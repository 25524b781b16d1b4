// The panes' spin boxes take their limits, defaults, steps and decimals from the parameter
// tables that `viren-cli centerline` / `segment` check and the PATH.json reader uses, so a value
// one accepts the other accepts too.
#include <gtest/gtest.h>

#include <QDoubleSpinBox>

#include "PathPane.h"
#include "PathPresenter.h"
#include "PathViewModel.h"
#include "SegmentationPane.h"
#include "SegmentationPresenter.h"
#include "SegmentationViewModel.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Study.h"
#include "viren/path/CenterlineParameters.h"
#include "viren/seg/SegmentParameters.h"

using namespace viren;

namespace {

struct NoView : PathViewModel, SegmentationViewModel {
  Vec3 crosshair() const override { return {0, 0, 0}; }
  void setMarker(PathMarker) override {}
  void removeMarker(const QString&) override {}
  void labelsChanged() override {}
  void setThresholdPreview(bool, double, double) override {}
  void runJob(BackgroundJob* job) override { job->refuse("not in this test"); }
};

void expectLimits(QWidget& pane, const char* objectName, const NumericParameter& p) {
  auto* box = pane.findChild<QDoubleSpinBox*>(objectName);
  ASSERT_NE(box, nullptr) << objectName;
  EXPECT_EQ(box->minimum(), p.min) << objectName;
  EXPECT_EQ(box->maximum(), p.max) << objectName;
  EXPECT_EQ(box->value(), p.defaultValue) << objectName;
  EXPECT_EQ(box->decimals(), p.decimals) << objectName;
  EXPECT_EQ(box->singleStep(), p.step) << objectName;
  EXPECT_TRUE(box->toolTip().startsWith(QString::fromUtf8(p.help))) << objectName;
  // The table's limits are representable with the box's decimals (nothing rounded away).
  EXPECT_EQ(box->valueFromText(box->textFromValue(p.max)), p.max) << objectName;
}

}  // namespace

TEST(PaneParameters, CenterlinePaneUsesTheCenterlineTable) {
  Study study;
  ModuleContext modules;
  NoView view;
  PathPresenter presenter(study, modules, view);
  PathPane pane(presenter);
  expectLimits(pane, "PathPruneFactor", path::kPruneFactor);
  expectLimits(pane, "PathPruneMinMm", path::kPruneMinMm);
  expectLimits(pane, "PathStepMm", path::kStepMm);
  expectLimits(pane, "PathCloseMm", path::kCloseMm);
  // What the pane sets is what the presenter computes with.
  pane.findChild<QDoubleSpinBox*>("PathCloseMm")->setValue(path::kCloseMm.max);
  EXPECT_EQ(presenter.options().preparation.closeHandlesMm, path::kCloseMm.max);
}

TEST(PaneParameters, SegmentationPaneUsesTheSegmentTable) {
  Study study;
  NoView view;
  SegmentationPresenter presenter(study, view);
  SegmentationPane pane(presenter);
  expectLimits(pane, "SegmentLower", seg::kLower);
  expectLimits(pane, "SegmentUpper", seg::kUpper);
  expectLimits(pane, "SegmentMultiplier", seg::kMultiplier);
  expectLimits(pane, "SegmentMaxDistance", seg::kMaxDistanceMm);
}
