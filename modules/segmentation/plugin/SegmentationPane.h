#pragma once
/// \file SegmentationPane.h
/// The segmentation editor pane: label, seeds, region growing (threshold or automatic range,
/// connectivity, leak guard), live threshold overlay, morphology, manual-edit tools,
/// interpolation, and saving/loading label maps. Long operations run as background jobs; every
/// result is one undoable edit.

#include <QWidget>
#include <functional>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;
class QSpinBox;

namespace viren {

class SegmentationSession;
class Volume;

class SegmentationPane : public QWidget {
  Q_OBJECT
 public:
  SegmentationPane(SegmentationSession& session, QWidget* parent = nullptr);

  /// Starts region growing with the pane's settings (what the Grow button does).
  void grow();

 private:
  void refresh();
  void updatePreview();
  /// Runs `op` on the current label's mask in a background job and commits the result.
  void runMaskJob(
      const QString& title,
      std::function<Volume(const Volume& image, const Volume& mask, class Progress&)> op);
  void saveLabelMap();
  void loadLabelMap();

  SegmentationSession& s_;
  QLabel* status_;
  QLineEdit* labelName_;
  QPushButton* colorButton_;
  QSpinBox* labelValue_;
  QSlider* opacity_;
  QLabel* seedCount_;
  QDoubleSpinBox *lower_, *upper_, *maxDistance_, *multiplier_, *brush_, *radius_, *islands_;
  QCheckBox *autoRange_, *preview_, *fillHoles_;
  QComboBox* connectivity_;
};

}  // namespace viren
