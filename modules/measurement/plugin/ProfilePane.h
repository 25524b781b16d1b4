#pragma once
/// \file ProfilePane.h
/// The Lumen profile pane: the cross-section area (mm2, right axis) and the equivalent, minimum
/// and maximum Feret diameters (mm, left axis) against arc length along the path (QtCharts),
/// a vertical marker at the position inspected (the endoscope camera's, which it follows as the
/// camera flies), the stenoses marked on the curve and listed with their grading, and the step
/// and threshold controls. A click on the plot, or "Fly there" on a stenosis, moves the camera.

#include <QVariantList>
#include <QWidget>
#include <optional>

class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace QtCharts {
class QChart;
class QLineSeries;
class QScatterSeries;
class QValueAxis;
}  // namespace QtCharts

namespace viren {

class AnalysisPresenter;
class ProfileChartView;

class ProfilePane : public QWidget {
  Q_OBJECT
  // What the plot shows, for tests (read from the chart's series, not from the presenter).
  Q_PROPERTY(double markerS READ markerS)
  Q_PROPERTY(QVariantList arcLengths READ arcLengths)
  Q_PROPERTY(QVariantList equivalentDiameters READ equivalentDiameters)
  Q_PROPERTY(QVariantList areas READ areas)
  Q_PROPERTY(int stenosisRows READ stenosisRows)
  Q_PROPERTY(QObject* analysis READ analysis)
 public:
  ProfilePane(AnalysisPresenter& presenter, QWidget* parent = nullptr);

  double markerS() const;
  QVariantList arcLengths() const;
  QVariantList equivalentDiameters() const;
  QVariantList areas() const;
  int stenosisRows() const;
  QObject* analysis() const;
  /// Where arc length `sMm` lies on the plot, in the chart view's viewport coordinates (tests
  /// click it).
  Q_INVOKABLE QPoint plotPointAt(double sMm) const;

 private:
  void rebuildCurves();
  void rebuildStenoses();
  void updateMarker();
  void updateState();
  void flyToSelectedStenosis();

  AnalysisPresenter& p_;
  QLabel* hint_ = nullptr;
  QDoubleSpinBox* step_ = nullptr;
  QDoubleSpinBox* minStenosis_ = nullptr;
  QPushButton* compute_ = nullptr;
  QProgressBar* progress_ = nullptr;
  ProfileChartView* view_ = nullptr;
  QtCharts::QChart* chart_ = nullptr;
  QtCharts::QLineSeries *area_ = nullptr, *equivalent_ = nullptr, *minFeret_ = nullptr,
                        *maxFeret_ = nullptr, *marker_ = nullptr;
  QtCharts::QScatterSeries* stenoses_ = nullptr;
  QtCharts::QValueAxis *axisS_ = nullptr, *axisD_ = nullptr, *axisA_ = nullptr;
  QTableWidget* table_ = nullptr;
  QPushButton* flyThere_ = nullptr;
  /// The user's healthy references: A at the camera, then B at the camera grades the narrowest
  /// point between them; Automatic goes back to the automatic references.
  QPushButton *refA_ = nullptr, *refB_ = nullptr, *refAuto_ = nullptr;
  QPushButton* toMeasurements_ = nullptr;  ///< the stenoses into the Measurements pane
  std::optional<double> pendingA_;
};

}  // namespace viren
