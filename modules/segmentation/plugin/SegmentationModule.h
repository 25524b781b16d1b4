#pragma once
#include <QObject>
#include <memory>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class SegmentationPresenter;
class SliceViewerSegmentationModel;

/// The segmentation module: the `segment` command and, in the workstation, the segmentation
/// editor pane with its slice tools (seeds, brush, eraser, polygon and freehand contours) and
/// the label map item loader (`viren --labelmap FILE`).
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
  std::unique_ptr<SliceViewerSegmentationModel> viewModel_;
  std::unique_ptr<SegmentationPresenter> presenter_;
};

/// `viren-cli segment IN --seed X,Y,Z ... -o MASK`: region growing from world seeds.
std::unique_ptr<CliCommand> makeSegmentCommand();

}  // namespace viren
