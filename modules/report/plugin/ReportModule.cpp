#include "ReportModule.h"

#include "viren/core/CliCommand.h"

namespace viren {

std::unique_ptr<CliCommand> makeSessionCommand();  // SessionCommand.cpp

ReportModule::ReportModule() = default;
ReportModule::~ReportModule() = default;

void ReportModule::initialize(ModuleContext& context, const std::string& moduleName) {
  context.commands.add(moduleName, makeSessionCommand());
}

// The GUI parts exist only in the workstation (a headless run never calls initializeUi).
void ReportModule::initializeUi(UiContext&, const std::string&) {}

void ReportModule::aboutToShutdown() {}

}  // namespace viren
