#include "MeasurementModule.h"

#include "AnalysisPresenter.h"
#include "AnalysisUi.h"
#include "MarkupsItems.h"
#include "viren/core/CliCommand.h"

namespace viren {

MeasurementModule::MeasurementModule() = default;
MeasurementModule::~MeasurementModule() = default;

void MeasurementModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeProfileCommand());
  c.commands.add(name, makeCprCommand());
  c.commands.add(name, makeMarkupsCommand());
}

void MeasurementModule::initializeUi(UiContext& ui, const std::string& name) {
  if (ui.itemLoaders) ui.itemLoaders->add(name, makeMarkupsLoader());
  if (ui.itemSavers) ui.itemSavers->add(name, makeMeasurementSaver());
  analysis_ = registerAnalysisPanes(ui, name);
}

void MeasurementModule::aboutToShutdown() { analysis_.reset(); }

}  // namespace viren
