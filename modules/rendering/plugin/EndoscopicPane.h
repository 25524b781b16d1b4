#pragma once
/// \file EndoscopicPane.h
/// The Endoscopic view pane: the EndoscopicView with the navigation controls (path, mode,
/// collision, autopilot play/pause, reverse, steps, speed, position along the path, keyframes)
/// and the view options (volume / surface / side by side, lumen preset, field of view 30..140
/// degrees, stereo, subvolume, adaptive refinement, frame-time readout, slice views following
/// the camera). Everything it does goes through the NavigationPresenter, so the overview and the
/// slice views follow. Problems are shown in a (non-blocking) message box.

#include <QPointer>
#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QMessageBox;
class QProgressBar;
class QPushButton;
class QSlider;
class QSpinBox;
class QVBoxLayout;

namespace viren {

class SliceViewerModel;

class EndoscopicView;
class NavigationPresenter;

class EndoscopicPane : public QWidget {
  Q_OBJECT
 public:
  EndoscopicPane(NavigationPresenter& navigation, QWidget* parent = nullptr);
  /// Where the view's corner overlay learns whether the display is anonymized.
  void setIdentitySource(const SliceViewerModel* viewer);
  EndoscopicView* view() const { return view_; }

 private:
  // The pane's rows, top to bottom (the view between the preparation row and the options).
  void addPathRows(QVBoxLayout* top);
  void addAutopilotRows(QVBoxLayout* top);
  void addPreparationRow(QVBoxLayout* top);
  void addViewOptions(QVBoxLayout* top);
  void addKeyframeRow(QVBoxLayout* top);
  void syncFromNavigation();
  void syncPosition();
  void showError(const QString& message);
  void openPath();

  NavigationPresenter& s_;
  EndoscopicView* view_ = nullptr;
  QComboBox* path_ = nullptr;
  QComboBox* mode_ = nullptr;
  QCheckBox* collision_ = nullptr;
  QPushButton* play_ = nullptr;
  QPushButton* reverse_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  QSlider* position_ = nullptr;
  QLabel* positionLabel_ = nullptr;
  QComboBox* display_ = nullptr;
  QComboBox* preset_ = nullptr;
  QSpinBox* fov_ = nullptr;
  QComboBox* stereo_ = nullptr;
  QDoubleSpinBox* subvolume_ = nullptr;
  QCheckBox* adaptive_ = nullptr;
  QCheckBox* frameTime_ = nullptr;
  QCheckBox* follow_ = nullptr;
  QLabel* keyLabel_ = nullptr;
  QPushButton* playKeys_ = nullptr;
  QWidget* prepRow_ = nullptr;
  QLabel* prepLabel_ = nullptr;
  QProgressBar* prepBar_ = nullptr;
  QPushButton* retryPrep_ = nullptr;
  QPointer<QMessageBox> errorBox_;
  bool syncing_ = false;
};

}  // namespace viren
