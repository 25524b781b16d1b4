#pragma once
/// \file VideoExportDialog.h
/// The Export fly-through video dialog: the path (the active volume's paths with their lengths),
/// direction, speed, frame rate, frame size, field of view, lumen preset, the overlays (arc
/// length, finding markers) and the output file (Browse... with MP4 / AVI filters). The status
/// line says how many frames and seconds the video will be, or, in red, what is wrong; Export
/// stays open with that reason until it is fixed.

#include <QDialog>

#include "VideoExporter.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace viren {

class VideoExportDialog : public QDialog {
  Q_OBJECT
 public:
  VideoExportDialog(VideoExporter& exporter, QWidget* parent = nullptr);
  /// The settings as the dialog shows them.
  VideoExportSettings settings() const;
  void accept() override;

 private:
  void browse();
  /// The frame count and duration, or the problem in red.
  void refreshStatus();
  void setStatus(const QString& text, bool error);
  VideoExporter& exporter_;
  QComboBox *path_, *direction_, *preset_;
  QDoubleSpinBox *speed_, *fps_;
  QSpinBox *width_, *height_, *fov_;
  QCheckBox *arcLength_, *findings_;
  QLineEdit* file_;
  QLabel* status_;
};

}  // namespace viren
