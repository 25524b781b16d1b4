#include "ReportModule.h"

#include "FindingsUi.h"
#include "viren/core/CliCommand.h"

namespace viren {

std::unique_ptr<CliCommand> makeSessionCommand();  // SessionCommand.cpp

ReportModule::ReportModule() = default;
ReportModule::~ReportModule() = default;

void ReportModule::initialize(ModuleContext& context, const std::string& moduleName) {
  context.commands.add(moduleName, makeSessionCommand());
}

// The GUI parts exist only in the workstation (a headless run never calls initializeUi).
void ReportModule::initializeUi(UiContext& ui, const std::string& name) {
  findings_ = std::make_unique<FindingsUi>(ui, name);
}

void ReportModule::aboutToShutdown() { findings_.reset(); }

}  // namespace viren
