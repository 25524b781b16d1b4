#pragma once
/// \file SurfaceDialog.h
/// The Export surface dialog: the mask (a label map with one label or all, or a uint8 volume),
/// resolution reduction, smoothing iterations and pass band, decimation (percent of the
/// triangles removed) and the output file (Browse... with STL / OBJ / PLY / VTP filters). OK
/// checks the file name and folder and stays open with the reason in its status line when they
/// are wrong.

#include <QDialog>

#include "SurfaceExporter.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace viren {

class SurfaceDialog : public QDialog {
  Q_OBJECT
 public:
  SurfaceDialog(SurfaceExporter& exporter, QWidget* parent = nullptr);

  /// The settings as the dialog shows them.
  SurfaceExportSettings settings() const;

  void accept() override;

 private:
  void refreshLabels(int label);
  void browse();
  void setStatus(const QString& text, bool error);

  SurfaceExporter& exporter_;
  QComboBox *mask_, *label_;
  QSpinBox *reduction_, *smoothing_;
  QDoubleSpinBox *passBand_, *decimation_;
  QLineEdit* file_;
  QLabel* status_;
};

}  // namespace viren
