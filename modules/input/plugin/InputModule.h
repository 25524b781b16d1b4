#pragma once
/// \file InputModule.h
/// The input module (issue 17): 6-DOF controllers over hidapi driving the navigation, the
/// Input settings (axes, buttons, key bindings, profiles), `viren-cli input-devices` and
/// `hid-decode`.

#include <QObject>
#include <memory>
#include <string>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class CliCommand;
class InputService;

class InputModule : public QObject, public ModuleInterface, public UiModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "input.json")
  Q_INTERFACES(viren::ModuleInterface viren::UiModuleInterface)
 public:
  InputModule();
  ~InputModule() override;
  void initialize(ModuleContext& context, const std::string& moduleName) override;
  void initializeUi(UiContext& context, const std::string& moduleName) override;
  void aboutToShutdown() override;

 private:
  std::unique_ptr<InputService> service_;
};

/// `viren-cli input-devices` (InputDevicesCommand.cpp).
std::unique_ptr<CliCommand> makeInputDevicesCommand();
/// `viren-cli hid-decode` (HidDecodeCommand.cpp).
std::unique_ptr<CliCommand> makeHidDecodeCommand();

}  // namespace viren
