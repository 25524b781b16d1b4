#include "InputModule.h"

#include "viren/core/CliCommand.h"

namespace viren {

InputModule::InputModule() = default;
InputModule::~InputModule() = default;

void InputModule::initialize(ModuleContext& context, const std::string& moduleName) {
  context.commands.add(moduleName, makeInputDevicesCommand());
  context.commands.add(moduleName, makeHidDecodeCommand());
}

// The devices are opened only in the workstation (a headless run never calls initializeUi).
void InputModule::initializeUi(UiContext& /*ui*/, const std::string& /*name*/) {}

void InputModule::aboutToShutdown() {}

}  // namespace viren
