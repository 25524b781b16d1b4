#include "ReportModule.h"

#include "viren/core/CliCommand.h"

namespace viren {

ReportModule::ReportModule() = default;
ReportModule::~ReportModule() = default;

void ReportModule::initialize(ModuleContext&, const std::string&) {}

// The GUI parts exist only in the workstation (a headless run never calls initializeUi).
void ReportModule::initializeUi(UiContext&, const std::string&) {}

void ReportModule::aboutToShutdown() {}

}  // namespace viren
