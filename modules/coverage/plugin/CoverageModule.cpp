#include "CoverageModule.h"

#include "CoveragePresenter.h"
#include "CoverageUi.h"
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
  coverage_ = registerCoverageUi(ui, name);
}

// The panes refer to the presenters, the presenters to the study: they go first.
void CoverageModule::aboutToShutdown() {
  coverage_.reset();
  unfold_.reset();
}

}  // namespace viren
