#include "ReportModule.h"

#include "FindingsUi.h"
#include "ReportExport.h"

#include "viren/core/CliCommand.h"

namespace viren {

std::unique_ptr<CliCommand> makeSessionCommand();  // SessionCommand.cpp

ReportModule::ReportModule() = default;
ReportModule::~ReportModule() = default;

void ReportModule::initialize(ModuleContext& context, const std::string& moduleName) {
  context.commands.add(moduleName, makeSessionCommand());
  context.commands.add(moduleName, makeReportCommand());
}

// The GUI parts exist only in the workstation (a headless run never calls initializeUi).
void ReportModule::initializeUi(UiContext& ui, const std::string& name) {
  findings_ = std::make_unique<FindingsUi>(ui, name);
  // File > Export report...: the exporter lives until aboutToShutdown (the action holds a raw
  // pointer to it).
  reportExporter_ = std::make_unique<ReportExporter>(ui);
  ReportExporter* exporter = reportExporter_.get();
  ui.actions.add(name, std::make_unique<ActionEntry>(
                           ActionEntry{"File", tr("Export report..."), QKeySequence(),
                                       [exporter](UiContext&) { exporter->openDialog(); }}));
}

// The panes and the exporter refer to the study: they go first.
void ReportModule::aboutToShutdown() {
  reportExporter_.reset();
  findings_.reset();
}

}  // namespace viren
