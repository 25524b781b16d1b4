#include "CoverageModule.h"

#include "UnfoldPresenter.h"
#include "UnfoldUi.h"
#include "viren/core/CliCommand.h"

namespace viren {

CoverageModule::CoverageModule() = default;
CoverageModule::~CoverageModule() = default;

void CoverageModule::initialize(ModuleContext& context, const std::string& moduleName) {
  context.commands.add(moduleName, makeUnfoldCommand());

  context.commands.add(moduleName, makeCoverageCommand());
}

// The panes exist only in the workstation (a headless run never calls initializeUi).
void CoverageModule::initializeUi(UiContext& ui, const std::string& name) {
  unfold_ = registerUnfoldPanes(ui, name);
}

// The panes refer to the presenter, the presenter to the study: it goes while they exist.
void CoverageModule::aboutToShutdown() { unfold_.reset(); }

}  // namespace viren
