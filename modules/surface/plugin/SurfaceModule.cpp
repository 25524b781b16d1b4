#include "SurfaceModule.h"

#include "SurfaceExporter.h"

namespace viren {

SurfaceModule::SurfaceModule() = default;
SurfaceModule::~SurfaceModule() = default;

// The CLI command needs no GUI; the exporter and its menu action are added only in
// initializeUi, which a headless run never calls.
void SurfaceModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeSurfaceCommand());
}

void SurfaceModule::initializeUi(UiContext& ui, const std::string& name) {
  exporter_ = std::make_unique<SurfaceExporter>(ui);
  // The action captures a raw pointer to the exporter, which the module owns until
  // aboutToShutdown.
  SurfaceExporter* e = exporter_.get();
  ui.actions.add(name, std::make_unique<ActionEntry>(
                           ActionEntry{"Tools/Surface", tr("Export surface..."), QKeySequence(),
                                       [e](UiContext&) { e->openDialog(); }}));
}

// The exporter refers to the UiContext (study, main window): it goes first, while they exist.
void SurfaceModule::aboutToShutdown() { exporter_.reset(); }

}  // namespace viren
