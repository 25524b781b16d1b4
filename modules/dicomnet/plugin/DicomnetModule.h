#pragma once
/// \file DicomnetModule.h
/// The dicomnet module: the local study database and PACS nodes.

#include <QObject>
#include <memory>
#include <string>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class CliCommand;
class DicomBrowserUi;

std::unique_ptr<CliCommand> makeDbCommand();    // DbCommand.cpp
std::unique_ptr<CliCommand> makePacsCommand();  // PacsCommand.cpp

class DicomnetModule : public QObject, public ModuleInterface, public UiModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "dicomnet.json")
  Q_INTERFACES(viren::ModuleInterface viren::UiModuleInterface)
 public:
  DicomnetModule();
  ~DicomnetModule() override;
  void initialize(ModuleContext& context, const std::string& moduleName) override;
  void initializeUi(UiContext& context, const std::string& moduleName) override;
  void aboutToShutdown() override;

 private:
  std::unique_ptr<DicomBrowserUi> browser_;  ///< DicomBrowserUi.h
};

}  // namespace viren
