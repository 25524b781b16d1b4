#pragma once
/// \file CprPane.h
/// The CPR pane: the curved planar reformation of the active volume along the path
/// (measure::curvedPlanarReformation), straightened or stretched, rotated about the path by an
/// angle, over a width across it, through the slice views' window/level. Rows run along the path
/// from its start (top) to its end; the path's column is drawn faintly and the position inspected
/// (the camera's) as a horizontal line. A click on the image inspects that row's point of the path
/// and moves the camera there. Large images are computed in the background, with progress and
/// cancel in the pane.

#include <QImage>
#include <QWidget>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace viren {

class AnalysisPresenter;
class SliceViewerModel;

class CprImageView : public QWidget {
 public:
  CprImageView(AnalysisPresenter& p, SliceViewerModel& viewer, QWidget* parent = nullptr);
  QSize sizeHint() const override { return {260, 480}; }
  void refresh();
  const QImage& image() const { return image_; }
  /// The image's row nearest to the position inspected (-1 without an image).
  int cameraRow() const;
  /// The centre of image pixel (column, row) in the widget (tests click it).
  QPoint widgetPoint(double column, int row) const;

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;

 private:
  /// Where the image is drawn (its aspect kept: square pixels).
  QRectF target() const;
  AnalysisPresenter& p_;
  SliceViewerModel& viewer_;
  QImage image_;
};

class CprPane : public QWidget {
  Q_OBJECT
  Q_PROPERTY(int imageRows READ imageRows)
  Q_PROPERTY(int imageColumns READ imageColumns)
  Q_PROPERTY(int cameraRow READ cameraRow)
  Q_PROPERTY(QImage image READ image)
 public:
  CprPane(AnalysisPresenter& p, SliceViewerModel& viewer, QWidget* parent = nullptr);
  int imageRows() const;
  int imageColumns() const;
  int cameraRow() const { return view_->cameraRow(); }
  QImage image() const { return view_->image(); }
  /// The path's column in `row` (fractional; -1 without an image), for tests.
  Q_INVOKABLE double pathColumn(int row) const;
  /// Where the path's pixel of `row` is in the image view (CprView) (tests click it).
  Q_INVOKABLE QPoint viewPointAtRow(int row) const;

 private:
  void applyOptions();
  void showState();
  AnalysisPresenter& p_;
  QLabel* hint_ = nullptr;
  QComboBox* mode_ = nullptr;
  QSpinBox* angle_ = nullptr;
  QDoubleSpinBox* width_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* cancel_ = nullptr;
  CprImageView* view_ = nullptr;
};

}  // namespace viren
