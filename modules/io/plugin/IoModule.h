#pragma once
#include <QObject>

#include "viren/core/ModuleInterface.h"

namespace viren {

/// The I/O module: registers the volume readers and writers and the `info` and `convert`
/// commands.
class IoModule : public QObject, public ModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "io.json")
  Q_INTERFACES(viren::ModuleInterface)
 public:
  void initialize(ModuleContext& context, const std::string& moduleName) override;
};

}  // namespace viren
