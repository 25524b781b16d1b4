#pragma once
/// \file MeasurementTools.h
/// The slice-view tools of the measurement module, one per kind (point, ruler, angle, open
/// curve, contour ROI, ellipse ROI), all on one MeasurementPresenter. Click to place points (a
/// ruler also by dragging from one end to the other); a curve ends with a click on its last
/// point, a double click or Return, a contour with a click on its first point or Return; an
/// ellipse takes its centre, the end of one semi-axis and a point giving the other. A press on a
/// handle of any visible, unlocked measurement drawn on the slice drags it instead, whichever
/// measurement tool is active. Esc cancels the placement (or the drag), Delete removes the
/// selected measurement. The stored measurements are drawn by every view through world
/// overlays (MeasurementOverlays); a tool paints only the placement's rubber band.

#include <QObject>
#include <QPointF>

#include "viren/core/Measurement.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class MeasurementPresenter;

class MeasurementTool : public QObject, public SliceTool {
  Q_OBJECT
 public:
  MeasurementTool(MeasurementPresenter& presenter, MeasurementKind kind, QObject* parent = nullptr);
  QString id() const override;
  QString name() const override;
  QString statusTip() const override;
  bool mousePress(SliceView& view, QMouseEvent* e) override;
  bool mouseMove(SliceView& view, QMouseEvent* e) override;
  bool mouseRelease(SliceView& view, QMouseEvent* e) override;
  void paint(SliceView& view, QPainter& p) override;
  MeasurementKind kind() const { return kind_; }

  /// Handle of a visible, unlocked measurement within `pixels` of `pos` on the slice `view`
  /// shows (in its slab): (id, point index), or id 0.
  static std::pair<ItemId, std::size_t> handleAt(const MeasurementPresenter& presenter,
                                                 const SliceView& view, const QPointF& pos,
                                                 double pixels = 8);

 protected:
  /// Esc, Delete and Return for the view the tool was used in.
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  MeasurementPresenter& presenter_;
  MeasurementKind kind_;
  QPointF pressPos_;
  bool pressStartedPlacement_ = false;
};

}  // namespace viren
