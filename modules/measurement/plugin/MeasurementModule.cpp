#include "MeasurementModule.h"

#include "viren/core/CliCommand.h"

namespace viren {

void MeasurementModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeProfileCommand());
  c.commands.add(name, makeCprCommand());
  c.commands.add(name, makeMarkupsCommand());
}

}  // namespace viren
