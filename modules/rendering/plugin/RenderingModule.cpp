#include "RenderingModule.h"

namespace viren {

void RenderingModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeRenderCommand());
  c.commands.add(name, makeFlyThroughCommand());
}

}  // namespace viren
