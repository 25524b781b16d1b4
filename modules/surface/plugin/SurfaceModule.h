#pragma once
/// \file SurfaceModule.h
/// The surface module: `viren-cli surface` (a mask file to a mesh file) and, in the workstation,
/// Tools > Surface > Export surface... (a dialog; the extraction runs as a background job and the
/// result, or the error, shows in a message box).

#include <QObject>
#include <memory>
#include <string>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class SurfaceExporter;

class SurfaceModule : public QObject, public ModuleInterface, public UiModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "surface.json")
  Q_INTERFACES(viren::ModuleInterface viren::UiModuleInterface)
 public:
  SurfaceModule();
  ~SurfaceModule() override;
  void initialize(ModuleContext& context, const std::string& moduleName) override;
  void initializeUi(UiContext& context, const std::string& moduleName) override;
  void aboutToShutdown() override;

 private:
  std::unique_ptr<SurfaceExporter> exporter_;
};

/// `viren-cli surface MASK [--label N] [--reduction N] [--smooth ITER] [--pass-band F]
/// [--decimate F] -o MESH.stl|.obj|.ply|.vtp`.
std::unique_ptr<CliCommand> makeSurfaceCommand();

/// Throws viren::Error unless `path` names a mesh format writeSurface writes (.stl, .obj, .ply,
/// .vtp, any case) in a folder that exists; checked before any work starts.
void requireMeshOutput(const std::string& path);

}  // namespace viren
