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
#include <QToolBar>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "ShortcutsDialog.h"
#include "viren/ui/KeyBindings.h"
#include "viren/ui/SliceView.h"

namespace viren {

namespace {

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
    actions_ << a;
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

bool SliceNavigationKeys::isNavigationKey(int key, Qt::KeyboardModifiers modifiers) const {
  modifiers &= ~Qt::KeypadModifier;
  // With and without Shift: "+" is Shift+= on many layouts, and Qt's shortcut map tries both.
  const QKeySequence exact(key | static_cast<int>(modifiers));
  const QKeySequence unshifted(key | static_cast<int>(modifiers & ~Qt::ShiftModifier));
  for (const QAction* a : actions_)
    if (a->shortcuts().contains(exact) || a->shortcuts().contains(unshifted)) return true;
  return false;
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
    if (isNavigationKey(k->key(), k->modifiers()) && ownsNavigationKeys(watched)) k->accept();
    // Esc closes an open popup (a combo box's list, a menu) or a dialog that is not modal (a
    // message box beside the panes) before it means "back to navigate".
    if (k->key() == Qt::Key_Escape) {
      auto* w = qobject_cast<QWidget*>(watched);
      // So does the endoscopic view's full-screen window (its Esc leaves full screen).
      if (QApplication::activePopupWidget() ||
          (w && (qobject_cast<QDialog*>(w->window()) ||
                 w->window()->property("viren.keepsEscape").toBool())))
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

namespace {

/// Every action of `menu` (its submenus' too) that `skip` does not exclude, with its path.
void collectActions(const QMenu* menu, const QString& path, const QList<const QMenu*>& skip,
                    std::vector<std::pair<QAction*, QString>>& out) {
  if (skip.contains(menu)) return;
  for (QAction* a : menu->actions()) {
    if (a->menu()) {
      collectActions(a->menu(), path + "/" + plainMenuText(a->text()), skip, out);
      continue;
    }
    if (a->isSeparator() || plainMenuText(a->text()).isEmpty()) continue;
    out.emplace_back(a, path);
  }
}

}  // namespace

void registerMenuKeyBindings(KeyBindings& bindings, QMenuBar* bar, QToolBar* tools,
                             const QList<const QMenu*>& skip) {
  std::vector<std::pair<QAction*, QString>> found;
  for (QAction* a : bar->actions())
    if (a->menu()) collectActions(a->menu(), plainMenuText(a->text()), skip, found);
  if (tools)
    for (QAction* a : tools->actions())
      if (!a->isSeparator() && !a->menu() && !plainMenuText(a->text()).isEmpty())
        found.emplace_back(a, QObject::tr("Tool bar"));
  auto actions = std::make_shared<std::map<QString, QPointer<QAction>>>();
  std::set<const QAction*> seen;
  for (const auto& [a, path] : found) {
    if (!seen.insert(a).second) continue;  // a tool in the Tools menu and on the tool bar
    const QString base = a->objectName().isEmpty() ? "menu:" + path + "/" + plainMenuText(a->text())
                                                   : a->objectName();
    // Two entries of one menu with the same text (a module's and the window's): numbered.
    QString id = base;
    for (int n = 2; actions->count(id); ++n) id = base + QString("#%1").arg(n);
    const QString context =
        id.startsWith("nav:") ? KeyBindings::kSliceViews : KeyBindings::kApplication;
    QList<QKeySequence> defaults;
    for (const QKeySequence& k : a->shortcuts())
      if (!k.isEmpty()) defaults << k;
    bindings.add(
        {id, path.split('/').join(" > ") + " > " + plainMenuText(a->text()), context, defaults});
    (*actions)[id] = a;
  }
  QObject::connect(&bindings, &KeyBindings::changed, bar, [&bindings, actions](const QString& id) {
    auto it = actions->find(id);
    if (it == actions->end() || !it->second) return;
    it->second->setShortcuts(bindings.keys(id));
    it->second->setShortcutContext(Qt::ApplicationShortcut);
  });
}

}  // namespace viren
