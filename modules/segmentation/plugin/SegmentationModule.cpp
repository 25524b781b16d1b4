#include "SegmentationModule.h"

#include "SegmentationPane.h"
#include "SegmentationSession.h"
#include "SegmentationTools.h"

namespace viren {

SegmentationModule::SegmentationModule() = default;
SegmentationModule::~SegmentationModule() = default;

void SegmentationModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeSegmentCommand());
}

void SegmentationModule::initializeUi(UiContext& ui, const std::string& name) {
  session_ = std::make_unique<SegmentationSession>(ui);
  SegmentationSession* s = session_.get();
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
}

void SegmentationModule::aboutToShutdown() { session_.reset(); }

}  // namespace viren
