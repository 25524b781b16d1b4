#pragma once
/// \file PathfindingModule.h
/// The pathfinding module (issue 4, "optimal path"): the `centerline` and `skeleton` commands
/// and, in the workstation, the Centerline pane (start/target, options, background computation,
/// skeleton and path over the slices, 3D view) with its menu actions, and the PATH.json item
/// loader (`viren --path FILE`).

#include <QObject>
#include <memory>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class PathPresenter;
class SliceViewerPathModel;

class PathfindingModule : public QObject, public ModuleInterface, public UiModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "pathfinding.json")
  Q_INTERFACES(viren::ModuleInterface viren::UiModuleInterface)
 public:
  PathfindingModule();
  ~PathfindingModule() override;
  void initialize(ModuleContext& context, const std::string& moduleName) override;
  void initializeUi(UiContext& context, const std::string& moduleName) override;
  void aboutToShutdown() override;

 private:
  std::unique_ptr<SliceViewerPathModel> viewModel_;
  std::unique_ptr<PathPresenter> presenter_;
};

/// `viren-cli centerline MASK --start X,Y,Z --end X,Y,Z [...] -o PATH.json`.
std::unique_ptr<CliCommand> makeCenterlineCommand();
/// `viren-cli skeleton MASK [--variant ...] [--no-prune] -o SKEL.nrrd`.
std::unique_ptr<CliCommand> makeSkeletonCommand();

}  // namespace viren
