#include "PathfindingModule.h"

#include "PathLoader.h"
#include "PathPane.h"
#include "PathPresenter.h"
#include "SliceViewerPathModel.h"

namespace viren {

PathfindingModule::PathfindingModule() = default;
PathfindingModule::~PathfindingModule() = default;

void PathfindingModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeCenterlineCommand());
  c.commands.add(name, makeSkeletonCommand());
}

void PathfindingModule::initializeUi(UiContext& ui, const std::string& name) {
  viewModel_ = std::make_unique<SliceViewerPathModel>(ui);
  presenter_ = std::make_unique<PathPresenter>(ui.study, ui.modules, *viewModel_);
  PathPresenter* s = presenter_.get();
  ui.panes.add(
      name,
      std::make_unique<PaneFactory>(PaneFactory{
          "viren.pathfinding", tr("Centerline"), Qt::RightDockWidgetArea,
          [s](UiContext&, QWidget* parent) -> QWidget* { return new PathPane(*s, parent); }}));
  ui.actions.add(name, std::make_unique<ActionEntry>(ActionEntry{
                           "Tools/Centerline", tr("Set start at crosshair"), QKeySequence(),
                           [s](UiContext&) { s->setStartAtCrosshair(); }}));
  ui.actions.add(name, std::make_unique<ActionEntry>(ActionEntry{
                           "Tools/Centerline", tr("Set target at crosshair"), QKeySequence(),
                           [s](UiContext&) { s->setTargetAtCrosshair(); }}));
  ui.actions.add(name, std::make_unique<ActionEntry>(
                           ActionEntry{"Tools/Centerline", tr("Compute centerline"), QKeySequence(),
                                       [s](UiContext&) { s->compute(); }}));
  if (ui.itemLoaders) ui.itemLoaders->add(name, makePathLoader());
  if (ui.itemSavers) ui.itemSavers->add(name, makePathSaver());
}

void PathfindingModule::aboutToShutdown() {
  presenter_.reset();
  viewModel_.reset();
}

}  // namespace viren
