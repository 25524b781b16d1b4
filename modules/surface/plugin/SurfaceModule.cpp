#include "SurfaceModule.h"

#include "SurfaceExporter.h"

namespace viren {

SurfaceModule::SurfaceModule() = default;
SurfaceModule::~SurfaceModule() = default;

void SurfaceModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeSurfaceCommand());
}

void SurfaceModule::initializeUi(UiContext& ui, const std::string& name) {
  exporter_ = std::make_unique<SurfaceExporter>(ui);
  SurfaceExporter* e = exporter_.get();
  ui.actions.add(name, std::make_unique<ActionEntry>(
                           ActionEntry{"Tools/Surface", tr("Export surface..."), QKeySequence(),
                                       [e](UiContext&) { e->openDialog(); }}));
}

void SurfaceModule::aboutToShutdown() { exporter_.reset(); }

}  // namespace viren
