#include "InputModule.h"

#include "viren/core/CliCommand.h"

namespace viren {

InputModule::InputModule() = default;
InputModule::~InputModule() = default;

void InputModule::initialize(ModuleContext& /*context*/, const std::string& /*moduleName*/) {}

// The devices are opened only in the workstation (a headless run never calls initializeUi).
void InputModule::initializeUi(UiContext& /*ui*/, const std::string& /*name*/) {}

void InputModule::aboutToShutdown() {}

}  // namespace viren
