#pragma once
/// \file UnfoldPane.h
/// The Unfolded pane (the cylindrical unfolding of the whole path: rows along the path from its
/// start at the top, columns around it; a marker at the camera's arc length that follows the
/// navigation; zoom and scroll along the path; a click puts the camera on the path at that row
/// looking at the wall point clicked) and the Unfolded cube pane (the six 90 degree views at the
/// camera's position as a cross; a click on a face turns the camera to look there). Both around
/// one UnfoldPresenter; the unfolding is computed in the background with progress and cancel in
/// the Unfolded pane, the cube off the GUI thread as the camera moves.

#include <QImage>
#include <QWidget>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QScrollBar;

namespace viren {

class UnfoldPresenter;

/// The unfolded image, as wide as the view, `zoom` times as tall as square pixels, scrolled
/// along the path.
class UnfoldedView : public QWidget {
  Q_OBJECT
 public:
  explicit UnfoldedView(UnfoldPresenter& p, QWidget* parent = nullptr);
  QSize sizeHint() const override { return {360, 480}; }
  double zoom() const { return zoom_; }
  void setZoom(double zoom);
  /// The first row shown (fractional) and how many rows fit.
  double topRow() const { return top_; }
  void setTopRow(double row);
  double visibleRows() const;
  /// Scrolls so that `row` is in view (the camera's marker), when it is not.
  void reveal(int row);
  /// The centre of image pixel (column, row) in the widget (tests click it).
  QPoint widgetPoint(int column, int row) const;

 signals:
  void scrolled();

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void resizeEvent(QResizeEvent*) override;

 private:
  double pixelWidth() const;
  double pixelHeight() const { return pixelWidth() * zoom_; }
  UnfoldPresenter& p_;
  double zoom_ = 1, top_ = 0;
};

class UnfoldedPane : public QWidget {
  Q_OBJECT
  Q_PROPERTY(int imageRows READ imageRows)
  Q_PROPERTY(int imageColumns READ imageColumns)
  Q_PROPERTY(int cameraRow READ cameraRow)
  Q_PROPERTY(QImage image READ image)
  Q_PROPERTY(bool computing READ computing)
 public:
  UnfoldedPane(UnfoldPresenter& p, QWidget* parent = nullptr);
  QImage image() const;
  bool computing() const;
  int imageRows() const;
  int imageColumns() const;
  int cameraRow() const;
  /// Where pixel (column, row) is in the view (UnfoldedView), for tests.
  Q_INVOKABLE QPoint viewPoint(int column, int row) const;

 protected:
  void showEvent(QShowEvent*) override;
  void hideEvent(QHideEvent*) override;

 private:
  void showState();
  void updateScrollBar();
  UnfoldPresenter& p_;
  QLabel* hint_ = nullptr;
  QComboBox* preset_ = nullptr;
  QDoubleSpinBox* zoom_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QPushButton* compute_ = nullptr;
  UnfoldedView* view_ = nullptr;
  QScrollBar* scroll_ = nullptr;
};

/// The cube's cross, fitted to the view (square pixels), the faces named.
class CubeView : public QWidget {
 public:
  explicit CubeView(UnfoldPresenter& p, QWidget* parent = nullptr);
  QSize sizeHint() const override { return {400, 300}; }
  /// The centre of image pixel (x, y) in the widget (tests click it).
  QPoint widgetPoint(int x, int y) const;

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;

 private:
  QRectF target() const;
  UnfoldPresenter& p_;
};

class UnfoldCubePane : public QWidget {
  Q_OBJECT
  Q_PROPERTY(double position READ position)
  Q_PROPERTY(QImage image READ image)
  Q_PROPERTY(bool computing READ computing)
 public:
  UnfoldCubePane(UnfoldPresenter& p, QWidget* parent = nullptr);
  QImage image() const;
  bool computing() const;
  double position() const;
  /// Where pixel (x, y) of the cube's image is in the view (CubeView), for tests.
  Q_INVOKABLE QPoint viewPoint(int x, int y) const;

 protected:
  void showEvent(QShowEvent*) override;
  void hideEvent(QHideEvent*) override;

 private:
  void showState();
  UnfoldPresenter& p_;
  QLabel* hint_ = nullptr;
  QLabel* where_ = nullptr;
  CubeView* view_ = nullptr;
};

}  // namespace viren
