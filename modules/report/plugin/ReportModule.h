#pragma once
/// \file ReportModule.h
/// The report module: findings, sessions and reports.

#include <QObject>
#include <memory>
#include <string>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class FindingsUi;
class ReportExporter;

class ReportModule : public QObject, public ModuleInterface, public UiModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "report.json")
  Q_INTERFACES(viren::ModuleInterface viren::UiModuleInterface)
 public:
  ReportModule();
  ~ReportModule() override;
  void initialize(ModuleContext& context, const std::string& moduleName) override;
  void initializeUi(UiContext& context, const std::string& moduleName) override;
  void aboutToShutdown() override;

 private:
  std::unique_ptr<FindingsUi> findings_;  ///< FindingsUi.h
  std::unique_ptr<ReportExporter> reportExporter_;
};

}  // namespace viren
