#pragma once
/// \file EndoscopicPane.h
/// The Endoscopic view pane: the EndoscopicView with the navigation controls (path, mode,
/// collision, autopilot play/pause, reverse, steps, speed, position along the path, keyframes)
/// and the view options (volume / surface / side by side, lumen preset, field of view 30..140
/// degrees, stereo, subvolume, adaptive refinement, frame-time readout, slice views following
/// the camera). Everything it does goes through the NavigationPresenter, so the overview and the
/// slice views follow. Problems are shown in a (non-blocking) message box.
///
/// Full screen (EndoscopicFullScreen.cpp): the view leaves the pane for a frameless window
/// covering a screen, with the navigation HUD; F11 (View > Endoscopic view full screen) or Esc
/// puts it back where it was in the pane, so the docks never change.

#include <QPointer>
#include <QWidget>
#include <functional>
#include <string>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QMessageBox;
class QProgressBar;
class QPushButton;
class QScreen;
class QSlider;
class QSpinBox;
class QVBoxLayout;

namespace viren {

class SliceViewerModel;
struct UiContext;

class EndoscopicView;
class NavigationPresenter;

class EndoscopicPane : public QWidget {
  Q_OBJECT
 public:
  EndoscopicPane(NavigationPresenter& navigation, QWidget* parent = nullptr);
  /// Where the view's corner overlay learns whether the display is anonymized.
  void setIdentitySource(const SliceViewerModel* viewer);
  EndoscopicView* view() const { return view_; }

  /// Shows the view full screen on `screen` (null: the screen the pane's window is on); on
  /// another screen while full screen, it moves there.
  void enterFullScreen(QScreen* screen);
  /// The view back in the pane, where it was (nothing when not full screen).
  void leaveFullScreen();
  bool isViewFullScreen() const { return fullScreen_ != nullptr; }
  /// The full-screen window while it is shown (object name "EndoscopicFullScreen"), else null.
  QWidget* fullScreenWindow() const { return fullScreen_; }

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
  QCheckBox* hud_ = nullptr;
  QPointer<QWidget> fullScreen_;  ///< the full-screen window (it owns the view meanwhile)
  int viewIndex_ = -1;            ///< the view's place in the pane's layout
  bool syncing_ = false;
};

/// View > "Endoscopic view full screen" (F11: on the main window's screen; again: back) and
/// "Endoscopic view full screen on screen..." (a list of QGuiApplication::screens() to pick
/// from), as ActionEntry items of module `name` (so the main window makes them rebindable).
/// `pane` finds the pane (null before it exists: the actions then say so).
void registerFullScreenActions(UiContext& ui, const std::string& name,
                               std::function<EndoscopicPane*()> pane);

}  // namespace viren
