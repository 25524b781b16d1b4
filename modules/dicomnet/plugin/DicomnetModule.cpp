#include "DicomnetModule.h"

#include "DicomBrowserUi.h"

#include "viren/core/CliCommand.h"

namespace viren {

DicomnetModule::DicomnetModule() = default;
DicomnetModule::~DicomnetModule() = default;

void DicomnetModule::initialize(ModuleContext& context, const std::string& moduleName) {
  context.commands.add(moduleName, makeDbCommand());
  context.commands.add(moduleName, makePacsCommand());
}

// The browser pane, the PACS nodes dialog, the drop import and File > Send to PACS exist only in
// the workstation (a headless run never calls initializeUi).
void DicomnetModule::initializeUi(UiContext& ui, const std::string& name) {
  browser_ = std::make_unique<DicomBrowserUi>(ui, name);
}

// The pane's background work refers to the study and the window: it goes first.
void DicomnetModule::aboutToShutdown() { browser_.reset(); }

}  // namespace viren
