#pragma once
/// \file CoveragePane.h
/// The Coverage pane (id "viren.coverage.coverage"): the seen percentage and areas (mm2) of the
/// wall of the path flown, "Live coverage" on/off, Reset, when a triangle counts as seen (facing
/// the camera within an angle, nearer than a distance), the unseen patches largest first (area,
/// the arc length of the view that shows each best, reviewed) with Fly there, Mark reviewed and
/// Next unreviewed, Find patches now and the automatic fly-through. Without a path or surface the
/// pane says what is missing instead. Everything goes through the CoveragePresenter.
/// The automatic fly-through's options dialog (FlightOptionsDialog) is here too: the pane's
/// button and the Navigate menu's action open it.

#include <QDialog>
#include <QWidget>

#include "viren/coverage/Coverage.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace viren {

class CoveragePresenter;

/// The automatic fly-through's options: directions, field of view, step, frame size.
class FlightOptionsDialog : public QDialog {
  Q_OBJECT
 public:
  explicit FlightOptionsDialog(const coverage::FlightOptions& initial, QWidget* parent = nullptr);
  coverage::FlightOptions options() const;

 private:
  QComboBox* directions_ = nullptr;
  QDoubleSpinBox* fov_ = nullptr;
  QDoubleSpinBox* step_ = nullptr;
  QSpinBox* size_ = nullptr;
};

/// Opens the dialog and starts the fly-through with its options (nothing when canceled).
void askAndRunFlight(CoveragePresenter& presenter, QWidget* parent);

class CoveragePane : public QWidget {
  Q_OBJECT
  /// The presenter, for tests and scripting (its properties and invokable methods).
  Q_PROPERTY(QObject* presenter READ presenterObject)
 public:
  /// `presenter` must outlive the pane.
  explicit CoveragePane(CoveragePresenter& presenter, QWidget* parent = nullptr);
  ~CoveragePane() override;

  // For tests: the widgets.
  QLabel* summary() const { return summary_; }
  QLabel* hintLabel() const { return hint_; }
  QTableWidget* table() const { return table_; }
  QCheckBox* liveBox() const { return live_; }
  QObject* presenterObject() const;

 private:
  void updateState();
  void updateSummary();
  void fillTable();
  void updateButtons();
  int currentRow() const;

  CoveragePresenter& p_;
  QLabel* hint_ = nullptr;
  QWidget* body_ = nullptr;
  QLabel* summary_ = nullptr;
  QCheckBox* live_ = nullptr;
  QPushButton* reset_ = nullptr;
  QPushButton* flight_ = nullptr;
  QDoubleSpinBox* angle_ = nullptr;
  QDoubleSpinBox* distance_ = nullptr;
  QPushButton* find_ = nullptr;
  QLabel* patchInfo_ = nullptr;
  /// The smallest patch listed (mm2): a flight leaves hundreds of slivers of a few mm2 that no
  /// reader visits one by one; the patches are largest first, so the table is their head.
  QDoubleSpinBox* minArea_ = nullptr;
  int listedCount() const;
  QTableWidget* table_ = nullptr;
  QPushButton* flyThere_ = nullptr;
  QPushButton* review_ = nullptr;
  QPushButton* next_ = nullptr;
  QLabel* message_ = nullptr;
  bool filling_ = false;
};

}  // namespace viren
