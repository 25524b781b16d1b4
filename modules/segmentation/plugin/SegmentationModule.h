#pragma once
#include <QObject>
#include <memory>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

/// The segmentation module: registers the `segment` command (the GUI panes come later).
class SegmentationSession;

/// The segmentation module: the `segment` command and, in the workstation, the segmentation
/// editor pane with its slice tools (seeds, brush, eraser, polygon and freehand contours).
class SegmentationModule : public QObject, public ModuleInterface, public UiModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "segmentation.json")
  Q_INTERFACES(viren::ModuleInterface viren::UiModuleInterface)
 public:
  SegmentationModule();
  ~SegmentationModule() override;
  void initialize(ModuleContext& context, const std::string& moduleName) override;
  void initializeUi(UiContext& context, const std::string& moduleName) override;
  void aboutToShutdown() override;

 private:
  std::unique_ptr<SegmentationSession> session_;
};

/// `viren-cli segment IN --seed X,Y,Z ... -o MASK`: region growing from world seeds.
std::unique_ptr<CliCommand> makeSegmentCommand();

}  // namespace viren
