#pragma once
/// \file CoverageModule.h
/// The coverage module: which part of the wall the reader has seen, the unseen patches, and the
/// unfolded views (issue 16).

#include <QObject>
#include <memory>
#include <string>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class CliCommand;
class UnfoldPresenter;

class CoveragePresenter;

class CoverageModule : public QObject, public ModuleInterface, public UiModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "coverage.json")
  Q_INTERFACES(viren::ModuleInterface viren::UiModuleInterface)
 public:
  CoverageModule();
  ~CoverageModule() override;
  void initialize(ModuleContext& context, const std::string& moduleName) override;
  void initializeUi(UiContext& context, const std::string& moduleName) override;
  void aboutToShutdown() override;

 private:
  /// The Unfolded and Unfolded cube panes' presenter (UnfoldUi.h).
  std::unique_ptr<UnfoldPresenter> unfold_;

  std::unique_ptr<CoveragePresenter> coverage_;  ///< the live coverage (initializeUi)
};

/// `viren-cli unfold` (UnfoldCommand.cpp): the unfolded views as a PNG.
std::unique_ptr<CliCommand> makeUnfoldCommand();

/// `viren-cli coverage` (CoverageCommand.cpp).
std::unique_ptr<CliCommand> makeCoverageCommand();

}  // namespace viren
