#pragma once
#include <QObject>
#include <memory>

#include "viren/core/ModuleInterface.h"

namespace viren {

/// The rendering module: `viren-cli render` (the endoscopic view and overview panes come with
/// the rest of issue 5).
class RenderingModule : public QObject, public ModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "rendering.json")
  Q_INTERFACES(viren::ModuleInterface)
 public:
  void initialize(ModuleContext& context, const std::string& moduleName) override;
};

/// `viren-cli render IN --path PATH.json --at S_MM [--fov DEG] [--size WxH]
/// [--preset air|contrast] [--backward] -o FRAME.png`.
std::unique_ptr<CliCommand> makeRenderCommand();
/// `viren-cli flythrough IN --path PATH.json -o FLY.mp4 [--fps N] [--size WxH] [--fov DEG]
/// [--speed MM_PER_S] [--preset air|contrast] [--backward]`.
std::unique_ptr<CliCommand> makeFlyThroughCommand();

}  // namespace viren
