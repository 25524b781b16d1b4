#pragma once
/// \file OverviewPane.h
/// The Overview pane (id "viren.rendering.overview"): the OverviewView (the organ's surface,
/// skeleton, path and the endoscope's frustum) over a compact control row: surface opacity
/// (0-100 %), check boxes for the surface, skeleton, path and camera, and "Reset view" (in
/// two lines when the pane is narrow); below it a line with the surface's area (mm²) and enclosed
/// volume (ml) and the camera's position along the path, and beside it "Coverage" (the surface
/// coloured seen / unseen / reviewed from the study's coverage of the wall; off by default).
/// Without a path the view's place shows a one-line hint on how to get one.

#include <QWidget>

class QBoxLayout;
class QCheckBox;
class QLabel;
class QPushButton;
class QSlider;
class QStackedWidget;

namespace viren {

class NavigationPresenter;
class OverviewView;

class OverviewPane : public QWidget {
  Q_OBJECT
 public:
  /// The text shown instead of the view while the navigation has no path.
  static QString noPathHint();

  /// `navigation` must outlive the pane.
  OverviewPane(NavigationPresenter& navigation, QWidget* parent = nullptr);
  ~OverviewPane() override;

  OverviewView* view() const { return view_; }

 protected:
  /// Stacks the control row's two halves when the pane is too narrow for one row.
  void resizeEvent(QResizeEvent* e) override;

 private:
  /// The hint or the view, and the controls' enabled state, from the navigation's path.
  void updateState();
  /// The area / volume / path position line.
  void updateInfo();

  NavigationPresenter& nav_;
  QStackedWidget* stack_ = nullptr;
  QLabel* hint_ = nullptr;
  OverviewView* view_ = nullptr;
  QSlider* opacity_ = nullptr;
  QLabel* opacityValue_ = nullptr;
  QCheckBox* showSurface_ = nullptr;
  QCheckBox* showSkeleton_ = nullptr;
  QCheckBox* showPath_ = nullptr;
  QCheckBox* showCamera_ = nullptr;
  QCheckBox* showCoverage_ = nullptr;
  QPushButton* reset_ = nullptr;
  QLabel* info_ = nullptr;
  QWidget* opacityGroup_ = nullptr;  ///< "Opacity", the slider and its value
  QWidget* toggleGroup_ = nullptr;   ///< the check boxes and Reset view
  QWidget* controlsBox_ = nullptr;   ///< holds controls_
  QBoxLayout* controls_ = nullptr;   ///< the two groups side by side, or stacked
};

}  // namespace viren
