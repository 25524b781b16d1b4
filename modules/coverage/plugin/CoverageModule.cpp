#include "CoverageModule.h"

#include "CoveragePresenter.h"
#include "CoverageUi.h"
#include "viren/core/CliCommand.h"

namespace viren {

CoverageModule::CoverageModule() = default;
CoverageModule::~CoverageModule() = default;

void CoverageModule::initialize(ModuleContext& context, const std::string& moduleName) {
  context.commands.add(moduleName, makeCoverageCommand());
}

// The panes exist only in the workstation (a headless run never calls initializeUi).
void CoverageModule::initializeUi(UiContext& ui, const std::string& name) {
  coverage_ = registerCoverageUi(ui, name);
}

// The pane refers to the presenter, the presenter to the study: it goes first.
void CoverageModule::aboutToShutdown() { coverage_.reset(); }

}  // namespace viren
