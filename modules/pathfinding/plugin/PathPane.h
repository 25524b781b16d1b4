#pragma once
/// \file PathPane.h
/// The Centerline pane: the mask (label map and label, or a uint8 volume), start and target
/// (typed as "x, y, z" world LPS mm, taken from the crosshair or from the seed list, picked on the
/// surface in the 3D view, or proposed from the skeleton and accepted with one click), method,
/// thinning variant, pruning (factor x lumen radius, minimum length in mm), output step (mm),
/// mask preparation (fill cavities, close handles of radius mm), Compute (a background job; the
/// main window's status bar shows its progress and Cancel), the results (length, points,
/// skeleton voxels, end points, junctions, seconds), display toggles for the skeleton and the
/// path, saving PATH.json and the skeleton, and the 3D view. Errors (start outside the object,
/// target not reachable) show in a message box and in the pane's status line. The volumes it shows
/// say what they measure: the lumen the path lies in (LumenItem::volumeMl, cavities filled) and
/// what its mesh encloses (SurfaceItem::enclosedVolumeMl), in ml with one decimal as every pane.

#include <QWidget>
#include <memory>
#include <optional>

#include "viren/core/ImageGeometry.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QMessageBox;
class QPushButton;
class QTabWidget;

namespace viren {

class PathPresenter;
class PathView3D;
struct PathComputation;

class PathPane : public QWidget {
  Q_OBJECT
 public:
  PathPane(PathPresenter& presenter, QWidget* parent = nullptr);

 private:
  /// The Setup tab: mask, end points, method and options.
  QWidget* buildSetupTab();
  QWidget* buildObjectBox();
  QWidget* buildMethodBox();
  /// The result tab: the numbers, display toggles, save buttons and the 3D view.
  QWidget* buildResultTab();
  /// Presenter signals to the pane, widgets to the presenter.
  void connectPresenter();
  void connectWidgets();
  void refreshInputs();
  void refreshLabels();
  void showResult();
  /// The published lumen's and mesh's volumes.
  void showVolumes();
  void syncOptions();
  void updateStatus();
  void showError(const QString& message);
  /// The proposed ends (label, Accept and Dismiss), or nothing.
  void showProposal();
  void savePath();
  void saveSkeleton();
  /// Parses "x, y, z" (commas and/or spaces); nullopt when it is not three numbers.
  static std::optional<Vec3> parsePoint(const QString& text);
  static QString formatPoint(const std::optional<Vec3>& p);

  PathPresenter& s_;
  QLabel* status_;
  QTabWidget* tabs_;
  QComboBox *mask_, *label_, *method_, *variant_;
  QLineEdit *start_, *target_;
  QPushButton *setStart_, *setTarget_, *fromSeeds_, *swap_, *resetView_;
  QCheckBox *prune_, *fillCavities_, *showSkeleton_, *showPath_;
  QDoubleSpinBox *pruneFactor_, *pruneMin_, *step_, *closeMm_;
  QPushButton *compute_, *savePath_, *saveSkeleton_;
  QPushButton *propose_, *acceptProposal_, *dismissProposal_, *pickStart3d_, *pickTarget3d_;
  QLabel* proposal_;
  QLabel *length_, *points_, *skeletonVoxels_, *endPoints_, *junctions_, *seconds_;
  QLabel *lumenVolume_, *meshVolume_;
  PathView3D* view3d_;
  std::shared_ptr<const PathComputation> shown_;  ///< the result the pane last showed
  std::optional<Vec3> shownStart_, shownTarget_;  ///< the spheres the 3D view shows
  QMessageBox* errorBox_ = nullptr;
  QString lastError_;
};

}  // namespace viren
