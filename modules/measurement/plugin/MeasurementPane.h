#pragma once
/// \file MeasurementPane.h
/// The Measurements pane: the study's measurements as a table (name, kind, value, unit,
/// location, distance along the path, colour, visibility, lock), with rename (edit the name
/// cell), delete, copy as text, CSV export, Slicer markups import and export, the length along
/// the path between two selected measurements, and the segment statistics of the active label
/// map (computed as a background job). Selecting a row moves the crosshair to the measurement.
/// Every edit goes through the undo stack (MeasurementPresenter); errors show in a message box.

#include <QString>
#include <QStringList>
#include <QWidget>
#include <vector>

#include "viren/core/StudyItem.h"
#include "viren/measure/SegmentStatistics.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace viren {

class MeasurementPresenter;
struct UiContext;

class MeasurementPane : public QWidget {
  Q_OBJECT
 public:
  MeasurementPane(UiContext& ui, MeasurementPresenter& presenter, QWidget* parent = nullptr);

  /// Table columns.
  enum Column { Name, Kind, Value, Unit, Location, PathDistance, Colour, Visible, Locked, Count };

  // The file actions without their dialogs (the buttons ask for the file, then call these;
  // tests call them directly). Each returns "" or the error it also showed in a message box
  // when `showErrors`.
  // Invokable: tests reach the pane of the plugin through its meta-object.
  Q_INVOKABLE QString exportCsv(const QString& path, bool showErrors = true);
  Q_INVOKABLE QString importMarkups(const QString& path, bool showErrors = true);
  Q_INVOKABLE QString exportMarkups(const QString& path, bool showErrors = true);
  /// The text "Copy as text" puts on the clipboard (the CSV table of MeasurementTable.h).
  QString tableText() const;
  /// A Curve along the study's path between the path positions of the two selected
  /// measurements (its value: the length along the path between them), added as one undo step.
  QString addPathLengthBetweenSelected(bool showErrors = true);
  /// Starts the segment statistics of the active label map; results fill the lower table.
  void computeSegmentStatistics();
  const std::vector<measure::SegmentStatistics>& segmentStatistics() const { return stats_; }

 signals:
  /// The segment statistics job ended (ok false: failed, canceled or refused).
  void segmentStatisticsFinished(bool ok);

 private:
  void refresh();
  void deleteSelected();
  void showStatistics();
  QString fail(const QString& title, const QString& error, bool show);
  std::vector<ItemId> selectedIds() const;
  UiContext& ui_;
  MeasurementPresenter& presenter_;
  QTableWidget* table_ = nullptr;
  QTableWidget* statsTable_ = nullptr;
  QPushButton* statsButton_ = nullptr;
  QLabel* statsCaption_ = nullptr;
  bool refreshing_ = false;
  std::vector<measure::SegmentStatistics> stats_;
  QStringList importedFiles_;  ///< markups files read: an export never replaces one unasked
};

}  // namespace viren
