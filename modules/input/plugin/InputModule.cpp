#include "InputModule.h"

#include "InputService.h"
#include "InputUi.h"
#include "viren/core/CliCommand.h"

namespace viren {

InputModule::InputModule() = default;
InputModule::~InputModule() = default;

void InputModule::initialize(ModuleContext& context, const std::string& moduleName) {
  context.commands.add(moduleName, makeInputDevicesCommand());
  context.commands.add(moduleName, makeHidDecodeCommand());
}

// The devices are opened only in the workstation (a headless run never calls initializeUi).
// Each main window gets its own service (tests make several windows, one after another).
void InputModule::initializeUi(UiContext& ui, const std::string& name) {
  service_.reset();
  service_ = registerInputUi(ui, name);
}

// The devices are closed and their threads stopped before the plugin's code goes.
void InputModule::aboutToShutdown() { service_.reset(); }

}  // namespace viren
