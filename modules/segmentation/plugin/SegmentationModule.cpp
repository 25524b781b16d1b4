#include "SegmentationModule.h"

#include "LabelMapLoader.h"
#include "SegmentationPane.h"
#include "SegmentationPresenter.h"
#include "SegmentationTools.h"
#include "SliceViewerSegmentationModel.h"

namespace viren {

SegmentationModule::SegmentationModule() = default;
SegmentationModule::~SegmentationModule() = default;

void SegmentationModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeSegmentCommand());
}

void SegmentationModule::initializeUi(UiContext& ui, const std::string& name) {
  viewModel_ = std::make_unique<SliceViewerSegmentationModel>(ui);
  presenter_ = std::make_unique<SegmentationPresenter>(ui.study, *viewModel_);
  SegmentationPresenter* s = presenter_.get();
  ui.panes.add(name, std::make_unique<PaneFactory>(PaneFactory{
                         "viren.segmentation", tr("Segmentation"), Qt::RightDockWidgetArea,
                         [s](UiContext&, QWidget* parent) -> QWidget* {
                           return new SegmentationPane(*s, parent);
                         }}));
  ui.tools.add(name, std::make_unique<SeedTool>(*s));
  ui.tools.add(name, std::make_unique<BrushTool>(*s, false));
  ui.tools.add(name, std::make_unique<BrushTool>(*s, true));
  ui.tools.add(name, std::make_unique<ContourTool>(*s, false, false));
  ui.tools.add(name, std::make_unique<ContourTool>(*s, false, true));
  ui.tools.add(name, std::make_unique<ContourTool>(*s, true, false));
  ui.tools.add(name, std::make_unique<ContourTool>(*s, true, true));
  if (ui.itemLoaders) ui.itemLoaders->add(name, makeLabelMapLoader());
  if (ui.itemSavers) ui.itemSavers->add(name, makeLabelMapSaver());
}

void SegmentationModule::aboutToShutdown() {
  presenter_.reset();
  viewModel_.reset();
}

}  // namespace viren
