#pragma once
/// \file SegmentationTools.h
/// Slice-view tools of the segmentation module: seeds (click to place, drag to move, Shift+click
/// to delete), brush/eraser with a radius in mm, and polygon/freehand contours that fill or erase
/// on the slice they are drawn on.

#include <QPointF>
#include <QVector>

#include "viren/core/LabelMap.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

class SegmentationPresenter;

class SeedTool : public SliceTool {
 public:
  explicit SeedTool(SegmentationPresenter& s) : s_(s) {}
  QString id() const override { return "segmentation.seed"; }
  QString name() const override { return QObject::tr("Seeds"); }
  QString statusTip() const override {
    return QObject::tr("Click: place a seed; drag: move it; Shift+click: delete it");
  }
  bool mousePress(SliceView& view, QMouseEvent* e) override;
  bool mouseMove(SliceView& view, QMouseEvent* e) override;
  bool mouseRelease(SliceView& view, QMouseEvent* e) override;

 private:
  SegmentationPresenter& s_;
  int dragging_ = -1;
  std::vector<Vec3> before_;
};

class BrushTool : public SliceTool {
 public:
  BrushTool(SegmentationPresenter& s, bool erase) : s_(s), erase_(erase) {}
  QString id() const override { return erase_ ? "segmentation.eraser" : "segmentation.brush"; }
  QString name() const override {
    return erase_ ? QObject::tr("Eraser") : QObject::tr("Paint brush");
  }
  QString statusTip() const override {
    return QObject::tr("Drag to paint on the slice; the radius is in mm (Segmentation pane)");
  }
  bool mousePress(SliceView& view, QMouseEvent* e) override;
  bool mouseMove(SliceView& view, QMouseEvent* e) override;
  bool mouseRelease(SliceView& view, QMouseEvent* e) override;
  void paint(SliceView& view, QPainter& p) override;

 private:
  void dab(SliceView& view, const QPointF& pos);
  SegmentationPresenter& s_;
  bool erase_;
  bool active_ = false;
  QPointF last_{-1, -1};
  std::vector<LabelChange> changes_;
};

class ContourTool : public SliceTool {
 public:
  /// `freehand`: press-drag-release draws the outline; else click vertices and click the first
  /// vertex again (or press with Ctrl) to close. `erase` clears the inside instead of filling.
  ContourTool(SegmentationPresenter& s, bool freehand, bool erase)
      : s_(s), freehand_(freehand), erase_(erase) {}
  QString id() const override;
  QString name() const override;
  QString statusTip() const override;
  bool mousePress(SliceView& view, QMouseEvent* e) override;
  bool mouseMove(SliceView& view, QMouseEvent* e) override;
  bool mouseRelease(SliceView& view, QMouseEvent* e) override;
  void paint(SliceView& view, QPainter& p) override;

 private:
  void close(SliceView& view);
  SegmentationPresenter& s_;
  bool freehand_, erase_;
  QVector<Vec3> points_;  ///< world mm on the slice
  SliceView* view_ = nullptr;
};

/// Grid axis (0 = i, 1 = j, 2 = k) closest to a slice view's normal.
int gridAxisOfView(const SliceView& view, const ImageGeometry& g);

}  // namespace viren
