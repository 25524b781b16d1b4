#include "MeasurementTools.h"

#include <QCursor>
#include <QKeyEvent>
#include <QLineF>
#include <QMouseEvent>
#include <QPainter>
#include <QPolygonF>

#include "MeasurementPresenter.h"
#include "viren/core/Volume.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"

namespace viren {

namespace {
/// Pixels within which a press counts as on a point (the same at any zoom).
constexpr double kPickPixels = 8;
/// A press and release farther apart than this place a ruler's two ends in one drag.
constexpr double kDragPixels = 5;

bool isOpenEnded(MeasurementKind k) {
  return k == MeasurementKind::Curve || k == MeasurementKind::ClosedContour;
}
}  // namespace

MeasurementTool::MeasurementTool(MeasurementPresenter& presenter, MeasurementKind kind,
                                 QObject* parent)
    : QObject(parent), presenter_(presenter), kind_(kind) {}

QString MeasurementTool::id() const {
  return QString::fromStdString("measurement." + measurementKindName(kind_));
}

// The Tools menu lists these beside the segmentation's tools: a point says what it measures.
QString MeasurementTool::name() const {
  return kind_ == MeasurementKind::Point ? tr("Measure point")
                                         : MeasurementPresenter::kindTitle(kind_);
}

QString MeasurementTool::statusTip() const {
  const QString common = tr("; drag a handle to move it; Esc cancels; Delete removes the selected");
  switch (kind_) {
    case MeasurementKind::Point:
      return tr("Click: place a point") + common;
    case MeasurementKind::Ruler:
      return tr("Click both ends (or drag from one to the other)") + common;
    case MeasurementKind::Angle:
      return tr("Click the first end, the vertex and the second end") + common;
    case MeasurementKind::Curve:
      return tr("Click the points; click the last one again or press Return to end") + common;
    case MeasurementKind::ClosedContour:
      return tr("Click the vertices; click the first one or press Return to close") + common;
    case MeasurementKind::Ellipse:
      return tr("Click the centre, the end of one axis, then the other axis") + common;
  }
  return {};
}

std::pair<ItemId, std::size_t> MeasurementTool::handleAt(const MeasurementPresenter& presenter,
                                                         const SliceView& view, const QPointF& pos,
                                                         double pixels) {
  if (!view.model().volume()) return {0, 0};
  const SliceFrame f = view.frame();
  // The slab the view draws at full opacity: only handles shown there can be picked.
  const double halfStep =
      0.5 * SliceRenderer::sliceStep(*view.model().volume(), view.orientation());
  std::pair<ItemId, std::size_t> best{0, 0};
  double bestDistance = pixels;
  for (const DrawnMeasurement& d : presenter.drawn()) {
    if (d.id == 0 || d.data.locked) continue;
    for (std::size_t i = 0; i < d.data.pointsMm.size(); ++i) {
      const Vec3& w = d.data.pointsMm[i];
      if (std::abs(dot(w, f.normal) - f.slice) > halfStep) continue;
      const double px = QLineF(f.worldToScreen(w), pos).length();
      // The selected measurement wins a tie, so overlapping handles stay reachable.
      if (px < bestDistance || (px == bestDistance && d.selected)) {
        bestDistance = px;
        best = {d.id, i};
      }
    }
  }
  return best;
}

bool MeasurementTool::mousePress(SliceView& view, QMouseEvent* e) {
  if (!view.model().volume()) return false;
  // Keys go to the view that was used: the filter sees them before the view's own handling.
  view.installEventFilter(this);
  pressPos_ = e->pos();
  pressStartedPlacement_ = false;
  const SliceFrame f = view.frame();
  const Vec3 w = f.screenToWorld(e->pos());
  if (presenter_.placing()) {
    const auto& pts = presenter_.placement().pointsMm;
    const auto near = [&](const Vec3& p) {
      return QLineF(f.worldToScreen(p), e->pos()).length() <= kPickPixels;
    };
    // An open-ended placement ends on its first (contour) or last (curve, double click) point.
    if (isOpenEnded(kind_) && pts.size() >= minimumPoints(kind_) &&
        ((kind_ == MeasurementKind::ClosedContour && near(pts.front())) ||
         (kind_ == MeasurementKind::Curve && near(pts.back())))) {
      presenter_.finishPlacement();
      return true;
    }
    presenter_.addPlacementPoint(w);
    return true;
  }
  const auto [id, handle] = handleAt(presenter_, view, e->pos(), kPickPixels);
  if (id != 0 && presenter_.beginDrag(id, handle)) return true;
  presenter_.startPlacement(kind_, w);
  pressStartedPlacement_ = true;
  return true;
}

bool MeasurementTool::mouseMove(SliceView& view, QMouseEvent* e) {
  if (presenter_.dragging()) {
    presenter_.dragTo(view.frame().screenToWorld(e->pos()));
    return true;
  }
  view.update();  // the rubber band follows the mouse
  return presenter_.placing();
}

bool MeasurementTool::mouseRelease(SliceView& view, QMouseEvent* e) {
  if (presenter_.dragging()) {
    presenter_.dragTo(view.frame().screenToWorld(e->pos()));
    presenter_.endDrag();
    return true;
  }
  // A ruler dragged out from the press: the release is its second end.
  if (pressStartedPlacement_ && presenter_.placing() && kind_ == MeasurementKind::Ruler &&
      QLineF(pressPos_, e->pos()).length() > kDragPixels)
    presenter_.addPlacementPoint(view.frame().screenToWorld(e->pos()));
  pressStartedPlacement_ = false;
  return true;
}

// The placement's points and the segment to the cursor, in the view under the mouse; the
// value of the measurement as it would be with the cursor's point beside it.
void MeasurementTool::paint(SliceView& view, QPainter& p) {
  if (!presenter_.placing() || !view.model().volume()) return;
  const SliceFrame f = view.frame();
  MeasurementData d = presenter_.placement();
  const QPoint cursor = view.mapFromGlobal(QCursor::pos());
  const bool cursorInside = view.rect().contains(cursor);
  if (cursorInside) d.pointsMm.push_back(f.screenToWorld(cursor));
  const QColor c(d.color[0], d.color[1], d.color[2]);
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setPen(QPen(c, 1.5, Qt::DashLine));
  QPolygonF poly;
  if (d.kind == MeasurementKind::Ellipse && d.pointsMm.size() == 3) {
    const EllipseGeometry g = ellipseGeometry(d.pointsMm);
    if (g.valid)
      for (const Vec3& w : ellipsePolygon(g, 64)) poly << f.worldToScreen(w);
    if (!poly.isEmpty()) poly << poly.front();
  } else {
    for (const Vec3& w : d.pointsMm) poly << f.worldToScreen(w);
    if (d.kind == MeasurementKind::ClosedContour && poly.size() > 2) poly << poly.front();
  }
  p.drawPolyline(poly);
  p.setPen(Qt::NoPen);
  p.setBrush(c);
  for (const Vec3& w : presenter_.placement().pointsMm) p.drawEllipse(f.worldToScreen(w), 3, 3);
  const QString label = presenter_.valueLabel(d);
  if (cursorInside && !label.isEmpty()) {
    p.setPen(c);
    p.drawText(QPointF(cursor) + QPointF(10, -8), label);
  }
  p.restore();
}

bool MeasurementTool::eventFilter(QObject* watched, QEvent* event) {
  const bool override = event->type() == QEvent::ShortcutOverride;
  if (event->type() != QEvent::KeyPress && !override) return QObject::eventFilter(watched, event);
  auto* view = qobject_cast<SliceView*>(watched);
  // Only while one of the measurement tools is this view's tool.
  if (!view || view->model().activeTool() != this) return false;
  const int key = static_cast<QKeyEvent*>(event)->key();
  // Esc is also the workstation's "back to navigate" shortcut: while a placement or a drag is
  // under way the first Esc is this tool's (the override sends it here as a key press), the
  // next one goes back to navigation.
  if (override) {
    if (key == Qt::Key_Escape && (presenter_.placing() || presenter_.dragging())) {
      event->accept();
      return true;
    }
    return false;
  }
  if (key == Qt::Key_Escape && (presenter_.placing() || presenter_.dragging())) {
    presenter_.cancelDrag();
    presenter_.cancelPlacement();
    view->update();
    return true;
  }
  if ((key == Qt::Key_Return || key == Qt::Key_Enter) && presenter_.placing()) {
    presenter_.finishPlacement();
    return true;
  }
  if ((key == Qt::Key_Delete || key == Qt::Key_Backspace) && !presenter_.placing() &&
      presenter_.selected() != 0) {
    try {
      presenter_.remove(presenter_.selected());
    } catch (const std::exception&) {
      return true;  // locked: the pane says why when deleting from there
    }
    return true;
  }
  return false;
}

}  // namespace viren
