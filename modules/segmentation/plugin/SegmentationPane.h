#pragma once
/// \file SegmentationPane.h
/// The segmentation editor pane: label, seeds, region growing (a threshold range from a preset
/// per task or custom, or the automatic range, which shows the range it used; connectivity, leak
/// guard), live threshold overlay, morphology, manual-edit tools, interpolation, and saving/loading
/// label maps. Long operations run as background jobs of the SegmentationPresenter; every result is
/// one undoable edit. The label's volume reads "mask N ml" (its voxels), one decimal as in every
/// pane, so it is not mistaken for the lumen the centerline prepared (cavities filled) or what a
/// mesh encloses.

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;
class QSpinBox;

namespace viren {

class SegmentationPresenter;
struct NumericParameter;

class SegmentationPane : public QWidget {
  Q_OBJECT
 public:
  SegmentationPane(SegmentationPresenter& presenter, QWidget* parent = nullptr);

  /// Starts region growing with the pane's settings (what the Grow button does).
  void grow();
  /// Selects the threshold preset `id` (SegmentPresets.h): sets Lower and Upper.
  void selectPreset(const QString& id);

 private:
  QWidget* buildLabelBox();
  QWidget* buildGrowBox();
  QWidget* buildCleanUpBox();
  QWidget* buildEditBox();
  void connectLabelEditing();
  void connectOperations();
  void refresh();
  void updatePreview();
  /// The preset combo follows the range: its preset, or Custom.
  void syncPreset();
  void saveLabelMap();
  void loadLabelMap();
  /// Reads `path` in the background; asks before reading a data file outside its folder.
  void loadLabelMapFrom(const QString& path, bool allowExternalData);
  /// Adds or updates the current label's entry (name, colour) in the label map's table.
  void updateLabelEntry(const QString& name, const QColor* color);

  SegmentationPresenter& s_;
  QLabel* status_;
  QLineEdit* labelName_;
  QPushButton* colorButton_;
  QSpinBox* labelValue_;
  QSlider* opacity_;
  QLabel* seedCount_;
  QDoubleSpinBox *lower_, *upper_, *maxDistance_, *multiplier_, *brush_, *radius_, *islands_;
  QCheckBox *autoRange_, *preview_, *fillHoles_;
  QComboBox *connectivity_, *preset_;
  QLabel* autoRangeUsed_;  ///< the range the last automatic growing used
  QPushButton *clearSeeds_, *growButton_, *thresholdButton_;
  QPushButton *fill_, *open_, *close_, *largest_, *islandsButton_, *interpolate_;
  QPushButton *save_, *load_;
};

}  // namespace viren
