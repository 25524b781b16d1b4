#pragma once
#include <QObject>
#include <memory>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

/// The enhancement module: registers the `enhance` command (the GUI pane comes later).
/// The enhancement module: the `enhance` command and, in the workstation, the Enhance pane.
class EnhancementModule : public QObject, public ModuleInterface, public UiModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "enhancement.json")
  Q_INTERFACES(viren::ModuleInterface viren::UiModuleInterface)
 public:
  void initialize(ModuleContext& context, const std::string& moduleName) override;
  void initializeUi(UiContext& context, const std::string& moduleName) override;
};

/// `viren-cli enhance IN --filter NAME[:PARAM=VALUE,...] [--filter ...] -o OUT` and
/// `viren-cli enhance --list`.
std::unique_ptr<CliCommand> makeEnhanceCommand();

}  // namespace viren
