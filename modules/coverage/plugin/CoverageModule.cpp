#include "CoverageModule.h"

#include "viren/core/CliCommand.h"

namespace viren {

CoverageModule::CoverageModule() = default;
CoverageModule::~CoverageModule() = default;

void CoverageModule::initialize(ModuleContext& context, const std::string& moduleName) {
  context.commands.add(moduleName, makeCoverageCommand());
}

// The panes exist only in the workstation (a headless run never calls initializeUi).
void CoverageModule::initializeUi(UiContext& ui, const std::string& name) {
  (void)ui;
  (void)name;
}

void CoverageModule::aboutToShutdown() {}

}  // namespace viren
