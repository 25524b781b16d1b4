#include "MeasurementModule.h"

#include "AnalysisPresenter.h"
#include "AnalysisUi.h"
#include "MarkupsItems.h"
#include "MeasurementUi.h"
#include "viren/core/CliCommand.h"

namespace viren {

MeasurementModule::MeasurementModule() = default;
MeasurementModule::~MeasurementModule() = default;

void MeasurementModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeProfileCommand());
  c.commands.add(name, makeCprCommand());
  c.commands.add(name, makeMarkupsCommand());
}

// The GUI parts exist only in the workstation (a headless run never calls initializeUi).
void MeasurementModule::initializeUi(UiContext& ui, const std::string& name) {
  if (ui.itemLoaders) ui.itemLoaders->add(name, makeMarkupsLoader());
  if (ui.itemSavers) ui.itemSavers->add(name, makeMeasurementSaver());
  analysis_ = registerAnalysisPanes(ui, name);
  measurementUi_ = registerMeasurementUi(ui, name);
}

// The panes and tools refer to their presenters, the presenters to the study: they go first.
void MeasurementModule::aboutToShutdown() {
  measurementUi_.reset();
  analysis_.reset();
}

}  // namespace viren
