#include "MeasurementModule.h"

#include "viren/core/CliCommand.h"

namespace viren {

void MeasurementModule::initialize(ModuleContext& c, const std::string& name) {
  (void)c;
  (void)name;
}

}  // namespace viren
