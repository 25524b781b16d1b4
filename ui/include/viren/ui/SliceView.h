#pragma once
/// \file SliceView.h
/// One linked slice view (axial, coronal or sagittal). Mouse: wheel moves through slices,
/// left click/drag sets the shared crosshair, right-drag changes window (x) and level (y),
/// a right click without a drag opens the menu of SliceViewerModel::contextMenu() (when it has
/// entries) at that world point, middle-drag or Shift+left-drag pans, Ctrl+wheel zooms. Keys:
/// Up/Down and Page Up/Down move through slices, +/- zoom, Home resets zoom and pan (the
/// workstation also has them as application-wide shortcuts acting on the current view). With an
/// edit tool active, the first left click into a view without the keyboard focus only focuses it
/// (no stray seed or paint).
///
/// While the mouse is over the view, cursorMoved is emitted whenever what lies under it changes
/// (the mouse moved, or the slice, zoom, pan or volume changed by wheel, keys, another view or
/// code), so a readout of the value under the cursor never goes stale.

#include <QImage>
#include <QWidget>

#include "viren/ui/SliceRenderer.h"
#include "viren/ui/WindowLevel.h"

namespace viren {

class SliceViewerModel;

class SliceView : public QWidget {
  Q_OBJECT
 public:
  SliceView(SliceViewerModel& model, SliceOrientation o, QWidget* parent = nullptr);

  SliceOrientation orientation() const { return orientation_; }
  SliceViewerModel& model() const { return model_; }
  const SliceCamera& camera() const { return camera_; }
  void setCamera(const SliceCamera& c);
  void resetCamera();
  /// Current mapping between this widget's pixels and world mm.
  SliceFrame frame() const;
  /// Moves the crosshair by `steps` slices along this view's normal.
  void stepSlices(int steps);

  QSize sizeHint() const override { return {400, 400}; }
  QSize minimumSizeHint() const override { return {120, 120}; }

 signals:
  /// The mouse is over world position `world` (LPS mm); `inside` is false off the volume.
  /// Also emitted when the slice, camera or volume changes under a resting mouse.
  void cursorMoved(const viren::Vec3& world, bool inside);
  /// The mouse left the view (or the volume under it went away).
  void cursorLeft();

 protected:
  void paintEvent(QPaintEvent*) override;
  void resizeEvent(QResizeEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void keyPressEvent(QKeyEvent*) override;
  void leaveEvent(QEvent*) override;
  void focusInEvent(QFocusEvent*) override;

 private:
  void invalidate();
  /// Emits cursorMoved for the mouse's last position over the view (nothing when it is not over
  /// the view), cursorLeft when there is no volume any more.
  void reportCursor();
  enum class Drag { None, Crosshair, WindowLevel, Pan, Tool };
  SliceViewerModel& model_;
  SliceOrientation orientation_;
  SliceCamera camera_;
  QImage cache_;
  bool cacheValid_ = false;
  Drag drag_ = Drag::None;
  QPoint lastPos_;
  QPoint pressPos_;               ///< where the right button went down (a click opens the menu)
  WindowLevel pressWindowLevel_;  ///< window/level then (a click does not change it)
  double wheelRemainder_ = 0;
  bool hovering_ = false;        ///< the mouse is over the view (moved or wheeled there, not left)
  QPoint hoverPos_;              ///< its position, widget pixels
  bool focusedByPress_ = false;  ///< the focus came with the mouse press being delivered
};

}  // namespace viren
