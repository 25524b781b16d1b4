#pragma once
/// \file MeasurementModule.h
/// The measurement module: quantitative analysis along the optimal path (`viren-cli profile`:
/// cross-sections and stenoses; `viren-cli cpr`: curved planar reformation), the measurements'
/// exchange with 3D Slicer (`viren-cli markups`, the markups item loader and saver) and, in the
/// workstation, the Lumen profile, Cross-section and CPR panes (AnalysisPresenter.h) and the
/// "Vessel analysis" layout, the measurement tools of the slice views and the Measurements pane
/// (MeasurementUi.h).

#include <QObject>
#include <memory>
#include <string>

#include "viren/core/ModuleInterface.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class AnalysisPresenter;
class MeasurementUi;

class MeasurementModule : public QObject, public ModuleInterface, public UiModuleInterface {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID VIREN_MODULE_IID FILE "measurement.json")
  Q_INTERFACES(viren::ModuleInterface viren::UiModuleInterface)
 public:
  MeasurementModule();
  ~MeasurementModule() override;
  void initialize(ModuleContext& context, const std::string& moduleName) override;
  /// The markups item loader (`viren --markups FILE`), the measurements' saver, the analysis
  /// panes, and the measurement tools with the Measurements pane (registerMeasurementUi).
  void initializeUi(UiContext& context, const std::string& moduleName) override;
  void aboutToShutdown() override;

 private:
  /// One presenter for the three panes (they show the same path, position and results).
  std::unique_ptr<AnalysisPresenter> analysis_;
  std::unique_ptr<MeasurementUi> measurementUi_;  ///< tools, overlays, Measurements pane
};

/// `viren-cli profile MASK --path PATH.json [--step-mm S] [--label N] [--min-stenosis PCT]
/// -o OUT.json|.csv`.
std::unique_ptr<CliCommand> makeProfileCommand();
/// `viren-cli cpr VOLUME --path PATH.json [--mode straightened|stretched] [--angle DEG]
/// [--width-mm W] [--spacing-mm S] -o OUT.nrrd|.png [--window W --level L]`.
std::unique_ptr<CliCommand> makeCprCommand();
/// `viren-cli markups IN.mrk.json -o OUT.csv|OUT.mrk.json`: the measurements of a Slicer markups
/// file as a CSV table with their values, or re-exported as markups JSON (LPS).
std::unique_ptr<CliCommand> makeMarkupsCommand();

}  // namespace viren
