#pragma once
/// \file RenderingModule.h
/// The rendering module (issue 5): `viren-cli render` and `flythrough`, and in the workstation
/// the Endoscopic view pane (perspective GPU ray casting or the lumen surface from inside, with
/// planned, guided and manual navigation) and the Overview pane (surface, skeleton, path and
/// the endoscope camera), sharing one NavigationPresenter, with the Navigate menu.

#include <QObject>
#include <QPointer>
#include <QWidget>
#include <memory>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class NavigationHost;
class NavigationPresenter;
class VideoExporter;

class RenderingModule : public QObject, public ModuleInterface, public UiModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "rendering.json")
  Q_INTERFACES(viren::ModuleInterface viren::UiModuleInterface)
 public:
  RenderingModule();
  ~RenderingModule() override;
  void initialize(ModuleContext& context, const std::string& moduleName) override;
  void initializeUi(UiContext& context, const std::string& moduleName) override;
  void aboutToShutdown() override;

 private:
  std::unique_ptr<NavigationHost> host_;
  std::unique_ptr<NavigationPresenter> navigation_;
  std::unique_ptr<VideoExporter> video_;  ///< File > Export fly-through video...
  QPointer<QWidget> endoscopicPane_;      ///< the EndoscopicPane, for the full-screen actions
};

/// `viren-cli render IN --path PATH.json --at S_MM [--fov DEG] [--size WxH]
/// [--preset air|contrast] [--backward] -o FRAME.png`.
std::unique_ptr<CliCommand> makeRenderCommand();
/// `viren-cli flythrough IN --path PATH.json -o FLY.mp4 [--fps N] [--size WxH] [--fov DEG]
/// [--speed MM_PER_S] [--preset air|contrast] [--backward]`.
std::unique_ptr<CliCommand> makeFlyThroughCommand();

}  // namespace viren
