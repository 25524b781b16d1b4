#include "EnhancementModule.h"

#include "EnhancementPane.h"

namespace viren {

void EnhancementModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeEnhanceCommand());
}

// The pane is created by the factory when the main window builds its docks; the window owns
// it through `parent`.
void EnhancementModule::initializeUi(UiContext& ui, const std::string& name) {
  ui.panes.add(name, std::make_unique<PaneFactory>(
                         PaneFactory{"viren.enhancement", tr("Enhance"), Qt::RightDockWidgetArea,
                                     [](UiContext& c, QWidget* parent) -> QWidget* {
                                       return new EnhancementPane(c, parent);
                                     }}));
}

}  // namespace viren
