#pragma once
/// \file MeasurementUi.h
/// The measurement module's workstation part, registered by one call so that the module's
/// initializeUi stays a list of such calls: the presenter of the study's measurements, the six
/// slice tools, the overlays that draw the measurements in every slice view and the
/// Measurements pane.

#include <memory>
#include <string>

namespace viren {

struct UiContext;
class MeasurementPresenter;
class MeasurementOverlays;

/// Owns what registerMeasurementUi creates beyond the registries' entries (which the tool and
/// pane registries own); the module keeps it until aboutToShutdown.
class MeasurementUi {
 public:
  explicit MeasurementUi(UiContext& ui);
  ~MeasurementUi();
  MeasurementPresenter& presenter() { return *presenter_; }

 private:
  std::unique_ptr<MeasurementPresenter> presenter_;
  std::unique_ptr<MeasurementOverlays> overlays_;
};

/// Creates the presenter and overlays and registers the tools and the "Measurements" pane
/// (id "viren.measurement.measurements") under the module `name`.
std::unique_ptr<MeasurementUi> registerMeasurementUi(UiContext& ui, const std::string& name);

}  // namespace viren
