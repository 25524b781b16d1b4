#include "SegmentationTools.h"

#include <QMouseEvent>
#include <QPainter>
#include <cmath>

#include "SegmentationPresenter.h"
#include "viren/core/Study.h"
#include "viren/seg/Contour.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"

namespace viren {

// The grid axis most nearly along the view's normal: brush and contour edits work on one slice of
// the grid, and on an oblique scan the view's plane is only close to a grid plane. The absolute
// value makes a flipped axis direction count the same.
int gridAxisOfView(const SliceView& view, const ImageGeometry& g) {
  const Vec3 n = view.frame().normal;
  int best = 0;
  double bestDot = -1;
  for (int c = 0; c < 3; ++c) {
    const Vec3 d = g.axisDirection(c);
    const double a = std::abs(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
    if (a > bestDot) {
      bestDot = a;
      best = c;
    }
  }
  return best;
}

namespace {
// The logic library's change records in the study's undo format (linear index, before, after).
std::vector<LabelChange> toLabelChanges(const std::vector<seg::ChangedVoxel>& in) {
  std::vector<LabelChange> out;
  out.reserve(in.size());
  for (const auto& c : in) out.push_back({c.index, c.before, c.after});
  return out;
}
}  // namespace

// --- seeds -----------------------------------------------------------------------------------

bool SeedTool::mousePress(SliceView& view, QMouseEvent* e) {
  auto vol = s_.activeVolume();
  if (!vol) return false;
  const SliceFrame f = view.frame();
  const Vec3 w = f.screenToWorld(e->pos());
  auto seeds = s_.seeds(false);
  std::vector<Vec3> pts = seeds ? seeds->points() : std::vector<Vec3>{};
  // The nearest seed drawn on this slice within 8 pixels.
  int hit = -1;
  double best = 8;
  // A seed counts as on this slice when it is within half a slice step of the plane (world mm along
  // the normal), the same slab the slice view draws it in; the 8 pixels are on screen, so picking
  // feels the same at any zoom.
  const double halfStep = 0.5 * SliceRenderer::sliceStep(*vol->volume(), view.orientation());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double dn = std::abs(pts[i][0] * f.normal[0] + pts[i][1] * f.normal[1] +
                               pts[i][2] * f.normal[2] - f.slice);
    const double d = QLineF(f.worldToScreen(pts[i]), e->pos()).length();
    if (dn <= halfStep && d < best) {
      best = d;
      hit = static_cast<int>(i);
    }
  }
  // Shift+click deletes the seed under the cursor; a plain click on a seed starts dragging it.
  if (e->modifiers() & Qt::ShiftModifier) {
    if (hit >= 0) {
      pts.erase(pts.begin() + hit);
      s_.setSeedPoints(pts, "Delete seed");
    }
    return true;
  }
  if (hit >= 0) {
    // The list before the drag, for the one undoable step that mouseRelease records.
    dragging_ = hit;
    before_ = pts;
    return true;
  }
  // A seed outside the grid could never start a region (RegionGrower refuses it), so it is not
  // placed at all.
  if (!vol->volume()->geometry().containsContinuous(vol->volume()->geometry().worldToIndex(w)))
    return true;  // outside the volume: no seed
  pts.push_back(w);
  s_.setSeedPoints(pts, "Place seed");
  return true;
}

bool SeedTool::mouseMove(SliceView& view, QMouseEvent* e) {
  auto seeds = s_.seeds(false);
  if (dragging_ < 0 || !seeds || dragging_ >= int(seeds->points().size())) return false;
  // Move live, commit one undoable edit on release.
  // Edits the item directly (no undo step per mouse move); notifyItemChanged redraws the markers.
  seeds->points()[dragging_] = view.frame().screenToWorld(e->pos());
  s_.study().notifyItemChanged(seeds->id());
  return true;
}

bool SeedTool::mouseRelease(SliceView&, QMouseEvent*) {
  auto seeds = s_.seeds(false);
  if (dragging_ >= 0 && seeds) {
    std::vector<Vec3> after = seeds->points();
    // Put the list back as it was before the drag, then record the move as one undoable edit from
    // there: undo returns the seed to where the drag began.
    seeds->points() = before_;
    s_.setSeedPoints(after, "Move seed");
  }
  dragging_ = -1;
  return true;
}

// --- brush -----------------------------------------------------------------------------------

// paintBrush writes into the label map at once so the stroke is visible while it is drawn; the
// changes are collected and committed as one undo step on release. The brush radius is in world
// mm, painted in the grid slice nearest the view.
void BrushTool::dab(SliceView& view, const QPointF& pos) {
  auto lm = s_.labelMap(true);
  if (!lm) return;
  const Vec3 w = view.frame().screenToWorld(pos);
  std::vector<seg::ChangedVoxel> changes;
  seg::paintBrush(*lm->volume(), w, s_.brushRadiusMm(),
                  gridAxisOfView(view, lm->volume()->geometry()), erase_ ? 0 : s_.currentLabel(),
                  &changes);
  for (const auto& c : toLabelChanges(changes)) changes_.push_back(c);
  view.model().labelsChanged();
}

bool BrushTool::mousePress(SliceView& view, QMouseEvent* e) {
  if (!s_.activeVolume()) return false;
  active_ = true;
  // One stroke (press, moves, release) is one undoable edit.
  changes_.clear();
  dab(view, e->pos());
  last_ = e->pos();
  return true;
}

bool BrushTool::mouseMove(SliceView& view, QMouseEvent* e) {
  if (!active_) return false;
  // Dab along the stroke at steps of a third of the radius so fast strokes stay continuous.
  // Mouse moves arrive far apart on a fast stroke; interpolating dabs between them avoids gaps.
  const double stepPx = std::max(1.0, s_.brushRadiusMm() * view.frame().pixelsPerMm / 3);
  const QPointF d = e->pos() - last_;
  const int n = std::max(1, static_cast<int>(std::hypot(d.x(), d.y()) / stepPx));
  for (int i = 1; i <= n; ++i) dab(view, last_ + d * (double(i) / n));
  last_ = e->pos();
  return true;
}

bool BrushTool::mouseRelease(SliceView&, QMouseEvent*) {
  if (!active_) return false;
  active_ = false;
  // Voxels touched twice in one stroke: keep the first "before" and the last "after".
  std::vector<LabelChange> merged;
  std::unordered_map<std::int64_t, std::size_t> at;
  for (const LabelChange& c : changes_) {
    auto it = at.find(c.index);
    if (it == at.end()) {
      at[c.index] = merged.size();
      merged.push_back(c);
    } else {
      merged[it->second].after = c.after;
    }
  }
  changes_.clear();
  // The voxels already hold the "after" values; pushing the command re-applies them (no change)
  // and gives undo the "before" values.
  s_.commitChanges(std::move(merged), erase_ ? "Erase" : "Paint");
  return true;
}

void BrushTool::paint(SliceView& view, QPainter& p) {
  // The outline follows the cursor even without a button pressed, sized in world mm like the
  // brush itself; it is not drawn when the cursor is outside the view.
  const QPoint pos = view.mapFromGlobal(QCursor::pos());
  if (!view.rect().contains(pos)) return;
  const double r = s_.brushRadiusMm() * view.frame().pixelsPerMm;
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setPen(QPen(erase_ ? QColor(255, 255, 255) : QColor(255, 200, 60), 1, Qt::DashLine));
  p.setBrush(Qt::NoBrush);
  p.drawEllipse(QPointF(pos), r, r);
}

// --- contours --------------------------------------------------------------------------------

// Four tools share this class (freehand or polygon, fill or erase); the id tells them apart in
// the tool registry and the menus.
QString ContourTool::id() const {
  return QString("segmentation.%1.%2")
      .arg(freehand_ ? "freehand" : "polygon", erase_ ? "erase" : "fill");
}

QString ContourTool::name() const {
  return QString("%1 (%2)").arg(
      freehand_ ? QObject::tr("Freehand contour") : QObject::tr("Polygon contour"),
      erase_ ? QObject::tr("erase") : QObject::tr("fill"));
}

QString ContourTool::statusTip() const {
  return freehand_
             ? QObject::tr("Press, draw the outline, release to close")
             : QObject::tr("Click the vertices; click the first vertex or Ctrl+click to close");
}

bool ContourTool::mousePress(SliceView& view, QMouseEvent* e) {
  if (!s_.activeVolume()) return false;
  // A contour belongs to one view: a click in another view starts a new one. view_ is only
  // compared, never dereferenced, so a view closed meanwhile does no harm.
  if (view_ != &view) {
    points_.clear();
    view_ = &view;
  }
  const Vec3 w = view.frame().screenToWorld(e->pos());
  if (freehand_) {
    points_ = {w};
    return true;
  }
  // Closing the polygon: a click within 8 pixels of the first vertex, or Ctrl+click anywhere.
  if (points_.size() >= 3 &&
      (QLineF(view.frame().worldToScreen(points_.front()), e->pos()).length() < 8 ||
       (e->modifiers() & Qt::ControlModifier))) {
    close(view);
    return true;
  }
  points_.push_back(w);
  view.update();
  return true;
}

bool ContourTool::mouseMove(SliceView& view, QMouseEvent* e) {
  if (!freehand_ || points_.isEmpty() || view_ != &view) return false;
  const Vec3 w = view.frame().screenToWorld(e->pos());
  // A vertex only every 2 pixels keeps a freehand outline from collecting thousands of points.
  if (QLineF(view.frame().worldToScreen(points_.back()), e->pos()).length() >= 2)
    points_.push_back(w);
  view.update();
  return true;
}

bool ContourTool::mouseRelease(SliceView& view, QMouseEvent*) {
  if (freehand_ && points_.size() >= 3) close(view);
  return true;
}

void ContourTool::close(SliceView& view) {
  auto lm = s_.labelMap(true);
  if (!lm || points_.size() < 3) {
    points_.clear();
    return;
  }
  const ImageGeometry& g = lm->volume()->geometry();
  const int axis = gridAxisOfView(view, g);
  // The outline goes into continuous voxel indices of the two in-plane axes; the slice is the
  // average index along the normal axis, since the points of an oblique view are not all on one
  // grid slice.
  const int a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2;  // the two in-plane grid axes
  std::vector<std::array<double, 2>> poly;
  double slice = 0;
  for (const Vec3& w : points_) {
    const Vec3 idx = g.worldToIndex(w);
    poly.push_back({idx[a], idx[b]});
    slice += idx[axis];
  }
  const int sliceIndex = static_cast<int>(std::lround(slice / points_.size()));
  std::vector<seg::ChangedVoxel> changes;
  // A contour outside the grid fills nothing; commitChanges then records no edit.
  if (sliceIndex >= 0 && sliceIndex < g.dimensions[axis])
    seg::fillPolygon(*lm->volume(), axis, sliceIndex, poly, erase_ ? 0 : s_.currentLabel(),
                     &changes);
  points_.clear();
  s_.commitChanges(toLabelChanges(changes), erase_ ? "Erase contour" : "Fill contour");
  view.update();
}

void ContourTool::paint(SliceView& view, QPainter& p) {
  if (view_ != &view || points_.isEmpty()) return;
  QPolygonF poly;
  for (const Vec3& w : points_) poly << view.frame().worldToScreen(w);
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setPen(QPen(erase_ ? QColor(255, 255, 255) : QColor(255, 200, 60), 1.5));
  p.setBrush(Qt::NoBrush);
  p.drawPolyline(poly);
  for (const QPointF& q : poly) p.drawRect(QRectF(q - QPointF(2, 2), QSizeF(4, 4)));
}

}  // namespace viren
