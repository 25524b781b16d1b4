#include "viren/ui/SliceView.h"

#include <QAction>
#include <QFocusEvent>
#include <QKeyEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <cmath>

#include "viren/core/Volume.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

SliceView::SliceView(SliceViewerModel& model, SliceOrientation o, QWidget* parent)
    : QWidget(parent), model_(model), orientation_(o) {
  setObjectName(orientationName(o) + "View");
  // Mouse moves without a button pressed drive the status bar's cursor readout.
  setMouseTracking(true);
  // Keyboard slice stepping goes to the view that was clicked (or tabbed to).
  setFocusPolicy(Qt::StrongFocus);
  // paintEvent covers every pixel, so Qt need not clear the background first.
  setAttribute(Qt::WA_OpaquePaintEvent);
  // A new volume has other bounds: zoom and pan start over. Everything else that changes the
  // picture only invalidates the cached slice image.
  connect(&model_, &SliceViewerModel::volumeChanged, this, [this] {
    camera_ = {};
    invalidate();
  });
  connect(&model_, &SliceViewerModel::crosshairChanged, this, &SliceView::invalidate);
  connect(&model_, &SliceViewerModel::windowLevelChanged, this, &SliceView::invalidate);
  connect(&model_, &SliceViewerModel::displayChanged, this, &SliceView::invalidate);
}

void SliceView::setCamera(const SliceCamera& c) {
  camera_ = c;
  // Limits keep the view usable: far enough out to find the volume, far enough in to see a
  // voxel, and a zoom of 0 would make pixelsPerMm zero.
  camera_.zoomFactor = std::clamp(camera_.zoomFactor, 0.05, 50.0);
  invalidate();
}

void SliceView::resetCamera() { setCamera({}); }

// Computed on demand from model, camera and widget size; cheap, so it is never stored.
SliceFrame SliceView::frame() const {
  return SliceRenderer::frame(model_, orientation_, camera_, size());
}

void SliceView::invalidate() {
  cacheValid_ = false;
  update();
  // Whatever changed the picture (slice, camera, volume) may have changed what is under the
  // mouse: the readout follows.
  reportCursor();
}

// Re-emits the readout for the last mouse position; `inside` uses the continuous index so
// the outer half-voxel border of the volume still counts as inside.
void SliceView::reportCursor() {
  if (!hovering_) return;
  if (!model_.volume()) {
    emit cursorLeft();
    return;
  }
  const Vec3 w = frame().screenToWorld(hoverPos_);
  emit cursorMoved(w, model_.volume()->geometry().containsContinuous(
                          model_.volume()->geometry().worldToIndex(w)));
}

void SliceView::resizeEvent(QResizeEvent*) { invalidate(); }

// Two layers: the resampled slice with its label overlays is cached as an image and redone
// only when invalidated (slice, window, volume, overlays, size); the vector overlays and the
// active tool's cursor are cheap and repainted on every update, so moving the mouse does not
// resample the volume.
void SliceView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  if (!model_.volume()) {
    p.fillRect(rect(), QColor(20, 20, 24));
    p.setPen(QColor(150, 150, 150));
    p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap,
               orientationName(orientation_) +
                   "\n\nNo study loaded.\nFile > Open, or drop a file or DICOM folder here.");
    return;
  }
  const SliceFrame f = frame();
  if (!cacheValid_ || cache_.size() != size()) {
    cache_ = SliceRenderer::renderSlice(*model_.volume(), f, model_.windowLevel(),
                                        model_.linearInterpolation());
    SliceRenderer::blendOverlays(cache_, *model_.volume(), f, model_.overlays());
    cacheValid_ = true;
  }
  p.drawImage(0, 0, cache_);
  SliceRenderer::drawOverlays(p, f, model_, orientation_);
  // The tool draws last, above the overlays (e.g. the paint brush outline).
  if (model_.activeTool()) model_.activeTool()->paint(*this, p);
  // A frame in the orientation's colour shows which view receives the keyboard.
  if (hasFocus()) {
    p.setPen(QPen(SliceRenderer::orientationColor(orientation_), 2));
    p.drawRect(rect().adjusted(1, 1, -1, -1));
  }
}

// Moves the crosshair along this view's normal by whole slice steps, so a view aligned with
// the volume's axes stays on voxel centres (where it started) instead of between slices.
void SliceView::stepSlices(int steps) {
  if (!model_.volume() || steps == 0) return;
  const SliceFrame f = frame();
  const double step = SliceRenderer::sliceStep(*model_.volume(), orientation_);
  Vec3 c = model_.crosshair();
  for (int a = 0; a < 3; ++a) c[a] += steps * step * f.normal[a];
  model_.setCrosshair(c);
}

void SliceView::wheelEvent(QWheelEvent* e) {
  hovering_ = true;  // the wheel turns over this view: the readout is about this position
  hoverPos_ = e->position().toPoint();
  // 120 units are one notch of a standard wheel; touchpads send smaller deltas, so the
  // fractional part is carried over to the next event instead of being lost.
  const double notches = e->angleDelta().y() / 120.0 + wheelRemainder_;
  const int whole = static_cast<int>(notches);
  wheelRemainder_ = notches - whole;
  if (e->modifiers() & Qt::ControlModifier) {
    // Zoom is continuous (fractions of a notch count), about 15 % per notch.
    camera_.zoomFactor = std::clamp(camera_.zoomFactor * std::pow(1.15, notches), 0.05, 50.0);
    wheelRemainder_ = 0;
    invalidate();
  } else {
    stepSlices(whole);
  }
  e->accept();
}

void SliceView::mousePressEvent(QMouseEvent* e) {
  lastPos_ = e->pos();
  hovering_ = true;
  hoverPos_ = e->pos();
  // Qt gives the focus on a press before delivering it, so focusInEvent has marked a press that
  // focused the view (a click into a window's view that already had the focus counts as an edit).
  const bool hadFocus = !focusedByPress_;
  focusedByPress_ = false;
  setFocus(Qt::MouseFocusReason);
  // With an edit tool on, the left click that gives the view the keyboard focus only focuses it:
  // it used to place a stray seed (or paint) where the user only meant to pick the view. The
  // focus frame shows that the view took the click; the next click edits. Navigation has nothing
  // to undo, so there the first click moves the crosshair as always.
  if (!hadFocus && e->button() == Qt::LeftButton && !(e->modifiers() & Qt::ShiftModifier) &&
      model_.activeTool()) {
    drag_ = Drag::None;
    update();
    return;
  }
  // The active tool (paint, seed, ...) gets the left button first; if it declines the press,
  // the left button moves the crosshair as usual. Shift+left always pans.
  if (e->button() == Qt::LeftButton && !(e->modifiers() & Qt::ShiftModifier) &&
      model_.activeTool() && model_.activeTool()->mousePress(*this, e)) {
    drag_ = Drag::Tool;
    return;
  }
  if (e->button() == Qt::LeftButton && !(e->modifiers() & Qt::ShiftModifier)) {
    drag_ = Drag::Crosshair;
    if (model_.volume()) model_.setCrosshair(frame().screenToWorld(e->pos()));
  } else if (e->button() == Qt::RightButton) {
    drag_ = Drag::WindowLevel;
    pressPos_ = e->pos();
    pressWindowLevel_ = model_.windowLevel();
  } else if (e->button() == Qt::MiddleButton || e->button() == Qt::LeftButton) {
    drag_ = Drag::Pan;
  }
}

void SliceView::mouseMoveEvent(QMouseEvent* e) {
  hovering_ = true;
  hoverPos_ = e->pos();
  const QPoint d = e->pos() - lastPos_;
  lastPos_ = e->pos();
  if (model_.activeTool()) update();  // tools draw cursors that follow the mouse
  switch (drag_) {
    case Drag::Tool:
      if (model_.activeTool()) model_.activeTool()->mouseMove(*this, e);
      break;
    case Drag::Crosshair:
      if (model_.volume()) model_.setCrosshair(frame().screenToWorld(e->pos()));
      break;
    case Drag::WindowLevel: {
      WindowLevel wl = model_.windowLevel();
      const double k = std::max(1.0, wl.window / 200.0);  // faster for wide windows
      wl.window = std::max(1.0, wl.window + d.x() * k);
      wl.level -= d.y() * k;
      model_.setWindowLevel(wl);
      break;
    }
    // Pixels to mm at the current zoom, so the image follows the mouse exactly.
    case Drag::Pan: {
      const double ppm = frame().pixelsPerMm;
      camera_.panU -= d.x() / ppm;
      camera_.panV -= d.y() / ppm;
      invalidate();
      break;
    }
    case Drag::None:
      break;
  }
  if (model_.volume()) reportCursor();
}

// Only a drag the tool accepted ends in the tool, so it never sees a release without a press.
void SliceView::mouseReleaseEvent(QMouseEvent* e) {
  if (drag_ == Drag::Tool && model_.activeTool()) model_.activeTool()->mouseRelease(*this, e);
  // A right click that hardly moved is a click, not a window/level drag: the context menu.
  const bool menu = drag_ == Drag::WindowLevel && e->button() == Qt::RightButton &&
                    (e->pos() - pressPos_).manhattanLength() <= 3 &&
                    model_.contextMenu().size() > 0 && model_.volume();
  drag_ = Drag::None;
  if (!menu) return;
  model_.setWindowLevel(pressWindowLevel_);
  const Vec3 world = frame().screenToWorld(e->pos());
  QMenu m(this);
  m.setObjectName("SliceContextMenu");
  for (SliceMenuEntry* entry : model_.contextMenu().all())
    m.addAction(entry->text, this, [entry, world] { entry->trigger(world); });
  m.exec(mapToGlobal(e->pos()));
}

void SliceView::focusInEvent(QFocusEvent* e) {
  focusedByPress_ = e->reason() == Qt::MouseFocusReason;
  QWidget::focusInEvent(e);
}

// The readout is cleared, not frozen, when the mouse leaves.
void SliceView::leaveEvent(QEvent*) {
  hovering_ = false;
  emit cursorLeft();
}

void SliceView::keyPressEvent(QKeyEvent* e) {
  int key = e->key();
  // In the workstation these keys are its rebindable application-wide actions (View > Slice
  // Navigation, "nav:*", KeyBindings). A key that reaches the view (its window is not the active
  // one, so no shortcut fired) does here what the action it is bound to now does, and a default
  // key bound elsewhere does nothing.
  if (property("viren.keysFromBindings").toBool()) {
    // With and without Shift: "+" is Shift+= on many layouts (Qt's shortcut map tries both).
    const Qt::KeyboardModifiers m = e->modifiers() & ~Qt::KeypadModifier;
    const QKeySequence keys[2] = {
        QKeySequence(e->key() | static_cast<int>(m)),
        QKeySequence(e->key() | static_cast<int>(m & ~Qt::ShiftModifier))};
    // The actions' object names and the default key of each (Shortcuts.cpp).
    static const std::pair<const char*, int> actions[] = {
        {"nav:next", Qt::Key_Up},       {"nav:previous", Qt::Key_Down},
        {"nav:next10", Qt::Key_PageUp}, {"nav:previous10", Qt::Key_PageDown},
        {"nav:zoomIn", Qt::Key_Plus},   {"nav:zoomOut", Qt::Key_Minus},
        {"nav:reset", Qt::Key_Home}};
    key = 0;
    for (QAction* a : window()->findChildren<QAction*>())
      for (const auto& [name, meaning] : actions)
        if (a->objectName() == name &&
            (a->shortcuts().contains(keys[0]) || a->shortcuts().contains(keys[1])))
          key = meaning;
  }
  switch (key) {
    case Qt::Key_Up:
      stepSlices(1);
      break;
    case Qt::Key_Down:
      stepSlices(-1);
      break;
    case Qt::Key_PageUp:
      stepSlices(10);
      break;
    case Qt::Key_PageDown:
      stepSlices(-10);
      break;
    case Qt::Key_Plus:
    // '=' shares the key with '+' on US layouts: zoom in without Shift.
    case Qt::Key_Equal:
      setCamera({camera_.zoomFactor * 1.25, camera_.panU, camera_.panV});
      break;
    case Qt::Key_Minus:
      setCamera({camera_.zoomFactor / 1.25, camera_.panU, camera_.panV});
      break;
    case Qt::Key_Home:
      resetCamera();
      break;
    default:
      QWidget::keyPressEvent(e);
      return;
  }
  e->accept();
}

}  // namespace viren
