#pragma once
/// \file UnfoldPresenter.h
/// What the Unfolded and Unfolded cube panes share, between the study and the widgets: the
/// volume unfolded (the study's active volume), the path (AnalysedPath.h: the one the endoscope
/// flies, else the newest of the active volume), the cylindrical unfolding of the whole path
/// (coverage::unfoldCylindrical, a background job of the presenter's own, progress and cancel in
/// the Unfolded pane), the unfolded cube at the camera's arc length (coverage::unfoldCube, off the
/// GUI thread, coalesced: while one runs the camera's latest position waits, and only that one is
/// computed next), and the camera a click asks for (NavigationPosition::requestPose).
///
/// Work is done only while a pane shows it (setUnfoldedShown / setCubeShown), so a fly-through
/// without the panes costs nothing. It knows the study and the navigation position, not QWidget:
/// tests run it without a display. The study's aboutToClear() stops its jobs; results of a job
/// for a path that changed meanwhile are dropped (a generation count).

#include <QImage>
#include <QObject>
#include <QPointer>
#include <QString>
#include <memory>

#include "viren/core/BackgroundJob.h"
#include "viren/core/Finding.h"
#include "viren/core/LumenPreset.h"
#include "viren/core/PathItem.h"
#include "viren/coverage/Unfold.h"
#include "viren/nav/PathFrames.h"

namespace viren {

class NavigationPosition;
class Study;
class Volume;

/// The unfolded image as a QImage (RGB888, a deep copy).
QImage unfoldQImage(const coverage::UnfoldImage& image);

/// A camera on the path at arc length `sMm` looking at `targetMm` (world LPS mm), with `up` made
/// orthogonal to the view (the path's tangent when `up` is parallel to it).
CameraPose poseLookingAt(const nav::PathFrames& path, double sMm, const Vec3& targetMm,
                         const Vec3& up, double fieldOfViewDeg);

class UnfoldPresenter : public QObject {
  Q_OBJECT
  // For tests and scripting.
  Q_PROPERTY(qulonglong pathItem READ pathItem)
  Q_PROPERTY(bool computing READ computing)
  Q_PROPERTY(bool cubeComputing READ cubeComputing)
  Q_PROPERTY(double cubePosition READ cubePositionMm)
  Q_PROPERTY(QString hint READ hint)
 public:
  /// `study` and `navigation` must outlive the presenter.
  UnfoldPresenter(Study& study, NavigationPosition& navigation, QObject* parent = nullptr);
  ~UnfoldPresenter() override;

  ItemId pathItem() const { return pathId_; }
  std::shared_ptr<const nav::PathFrames> frames() const { return frames_; }
  double pathLengthMm() const { return frames_ ? frames_->length() : 0.0; }
  std::shared_ptr<const Volume> volume() const;
  NavigationPosition& navigation() const { return navigation_; }
  /// Why there is nothing to show, as a sentence that says what to do; empty otherwise.
  QString hint() const;

  // --- settings (a change computes again) -------------------------------------------------------
  LumenPreset preset() const { return options_.preset; }
  void setPreset(LumenPreset preset);
  /// Columns around the path (the cylindrical image's width).
  int columns() const { return columns_; }
  void setColumns(int columns);
  /// Path length per row, mm (the cylindrical image's height is length / rowMm + 1).
  double rowMm() const { return rowMm_; }
  void setRowMm(double mm);
  /// Pixels per cube face.
  int faceSize() const { return faceSize_; }
  void setFaceSize(int pixels);

  // --- the cylindrical unfolding ----------------------------------------------------------------
  /// The panes say whether they are on screen: nothing is computed for a hidden one.
  void setUnfoldedShown(bool shown);
  void setCubeShown(bool shown);
  /// Null before the first image, without a path or volume, and after a failure.
  std::shared_ptr<const coverage::UnfoldImage> unfolded() const { return unfolded_; }
  const QImage& unfoldedImage() const { return unfoldedImage_; }
  bool computing() const { return job_ != nullptr; }
  /// Computes the unfolding again (after a cancel or a failure).
  void compute();
  void cancel();
  /// The camera's arc length on this path (-1 when the camera flies no path or another).
  double cameraArcLengthMm() const;
  /// The unfolded image's row nearest to the camera (-1 without one).
  int cameraRow() const;
  /// Asks the camera to stand on the path at the row's arc length and look at the wall point
  /// of pixel (column, row); false (nothing asked) where the pixel shows no wall.
  bool lookAtUnfolded(int column, int row);

  // --- the unfolded cube ------------------------------------------------------------------------
  std::shared_ptr<const coverage::UnfoldImage> cube() const { return cube_; }
  const QImage& cubeImage() const { return cubeImage_; }
  /// The arc length the shown cube was computed at.
  double cubePositionMm() const { return cubeShownS_; }
  bool cubeComputing() const { return cubeJob_ != nullptr; }
  /// Asks the camera to stand at the cube's point and look where pixel (x, y) of the cube looks
  /// (at its wall point, else along its ray); false outside the six faces.
  bool lookAtCube(int x, int y);

 signals:
  void pathChanged();
  void unfoldedChanged();
  void computingChanged(bool computing);
  void progress(double fraction, const QString& message);
  void cubeChanged();
  void cubeComputingChanged(bool computing);
  /// The camera moved along the path (the Unfolded pane's marker).
  void cameraMoved();
  void failed(const QString& message);

 private:
  void resolve();
  void forget();
  void startUnfold();
  void startCube();
  void onNavigationChanged();
  void request(double sMm, const CameraPose& pose);

  Study& study_;
  NavigationPosition& navigation_;
  ItemId pathId_ = 0;
  std::shared_ptr<const PathItem> path_;
  PathData pathContent_;
  std::shared_ptr<const Volume> volume_;
  std::shared_ptr<const nav::PathFrames> frames_;
  coverage::UnfoldOptions options_;
  int columns_ = 360, faceSize_ = 128;
  double rowMm_ = 0.5;
  bool unfoldedShown_ = false, cubeShown_ = false;
  bool unfoldStale_ = true, cubeStale_ = true;
  std::shared_ptr<const coverage::UnfoldImage> unfolded_;
  QImage unfoldedImage_;
  QPointer<BackgroundJob> job_;
  bool pending_ = false;
  std::shared_ptr<const coverage::UnfoldImage> cube_;
  QImage cubeImage_;
  QPointer<BackgroundJob> cubeJob_;
  double cubeS_ = 0;       ///< the position wanted
  double cubeShownS_ = 0;  ///< the position of cube_
  unsigned generation_ = 0;
};

}  // namespace viren
