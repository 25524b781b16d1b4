#include "Shortcuts.h"

#include <QAbstractItemView>
#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QCursor>
#include <QDialog>
#include <QKeyEvent>
#include <QLineEdit>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QTextEdit>
#include <functional>

#include "viren/ui/SliceView.h"

namespace viren {

namespace {

bool isNavigationKey(int key) {
  switch (key) {
    case Qt::Key_Up:
    case Qt::Key_Down:
    case Qt::Key_PageUp:
    case Qt::Key_PageDown:
    case Qt::Key_Plus:
    case Qt::Key_Equal:
    case Qt::Key_Minus:
    case Qt::Key_Home:
      return true;
    default:
      return false;
  }
}

/// Widgets whose own use of the navigation keys comes before the slice views' (a spin box steps
/// its value with Up, a text field moves to its start with Home).
bool ownsNavigationKeys(const QObject* o) {
  return qobject_cast<const QAbstractSpinBox*>(o) || qobject_cast<const QComboBox*>(o) ||
         qobject_cast<const QLineEdit*>(o) || qobject_cast<const QTextEdit*>(o) ||
         qobject_cast<const QPlainTextEdit*>(o) || qobject_cast<const QAbstractItemView*>(o) ||
         qobject_cast<const QAbstractSlider*>(o) ||
         o->property("viren.ownsNavigationKeys").toBool();
}

void applicationWide(QMenu* menu) {
  for (QAction* a : menu->actions()) {
    if (a->menu()) applicationWide(a->menu());
    if (!a->shortcut().isEmpty()) a->setShortcutContext(Qt::ApplicationShortcut);
  }
}

}  // namespace

SliceNavigationKeys::SliceNavigationKeys(QMainWindow& window, QMenu* viewMenu,
                                         SliceView* const (&views)[3])
    : QObject(&window), views_(views) {
  QMenu* menu = viewMenu->addMenu(tr("Slice &Navigation"));
  auto add = [&](const QString& name, const QString& text, QList<QKeySequence> keys,
                 std::function<void(SliceView&)> act) {
    QAction* a = menu->addAction(text);
    a->setObjectName("nav:" + name);
    a->setShortcuts(keys);
    a->setShortcutContext(Qt::ApplicationShortcut);
    connect(a, &QAction::triggered, this, [this, act] {
      if (SliceView* v = currentView()) act(*v);
    });
  };
  add("next", tr("Next slice"), {Qt::Key_Up}, [](SliceView& v) { v.stepSlices(1); });
  add("previous", tr("Previous slice"), {Qt::Key_Down}, [](SliceView& v) { v.stepSlices(-1); });
  add("next10", tr("10 slices forward"), {Qt::Key_PageUp}, [](SliceView& v) { v.stepSlices(10); });
  add("previous10", tr("10 slices back"), {Qt::Key_PageDown},
      [](SliceView& v) { v.stepSlices(-10); });
  // The same factor as the view's own +/- keys and the view's zoom limits (setCamera clamps).
  add("zoomIn", tr("Zoom in"), {Qt::Key_Plus, Qt::Key_Equal}, [](SliceView& v) {
    const SliceCamera c = v.camera();
    v.setCamera({c.zoomFactor * 1.25, c.panU, c.panV});
  });
  add("zoomOut", tr("Zoom out"), {Qt::Key_Minus}, [](SliceView& v) {
    const SliceCamera c = v.camera();
    v.setCamera({c.zoomFactor / 1.25, c.panU, c.panV});
  });
  add("reset", tr("Reset zoom and pan of the view"), {Qt::Key_Home},
      [](SliceView& v) { v.resetCamera(); });
  qApp->installEventFilter(this);
  // The last slice view focused: where the keys go when neither focus nor mouse says otherwise.
  connect(qApp, &QApplication::focusChanged, this, [this](QWidget*, QWidget* now) {
    if (auto* v = qobject_cast<SliceView*>(now)) last_ = v;
  });
}

SliceView* SliceNavigationKeys::currentView() const {
  if (auto* v = qobject_cast<SliceView*>(QApplication::focusWidget())) return v;
  for (SliceView* v : views_)
    if (v && v->isVisible() && v->rect().contains(v->mapFromGlobal(QCursor::pos()))) return v;
  if (last_ && last_->isVisible()) return last_;
  for (SliceView* v : views_)
    if (v && v->isVisible()) return v;
  return views_[0];
}

bool SliceNavigationKeys::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::ShortcutOverride) {
    auto* k = static_cast<QKeyEvent*>(event);
    // Accepting the override sends the key to the focused widget instead of the shortcut.
    if (isNavigationKey(k->key()) && ownsNavigationKeys(watched)) k->accept();
    // Esc closes an open popup (a combo box's list, a menu) or a dialog that is not modal (a
    // message box beside the panes) before it means "back to navigate".
    if (k->key() == Qt::Key_Escape) {
      auto* w = qobject_cast<QWidget*>(watched);
      if (QApplication::activePopupWidget() || (w && qobject_cast<QDialog*>(w->window())))
        k->accept();
    }
  } else if (event->type() == QEvent::Enter) {
    if (auto* v = qobject_cast<SliceView*>(watched)) last_ = v;
  }
  return QObject::eventFilter(watched, event);
}

void makeShortcutsApplicationWide(QMenuBar* bar) {
  for (QAction* a : bar->actions())
    if (a->menu()) applicationWide(a->menu());
}

}  // namespace viren
