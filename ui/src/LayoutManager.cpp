#include "viren/ui/LayoutManager.h"

#include <QAction>
#include <QDataStream>
#include <QDockWidget>
#include <QMenu>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <algorithm>

namespace viren {

namespace {
constexpr int kLayoutVersion = 1;  // bump when pane ids change so old layouts are not applied
}

LayoutManager::LayoutManager(QMainWindow* window) : QObject(window), window_(window) {
  // Nesting lets docks be split within one dock area (three views side by side over another
  // row), which the presets rely on; without it each area holds one row or column only.
  window_->setDockNestingEnabled(true);
}

QDockWidget* LayoutManager::addPane(const QString& id, const QString& title, QWidget* widget,
                                    Qt::DockWidgetArea area, bool tool) {
  // Every pane is a dock, the views included; the main window has no central widget, so any
  // pane can take any place.
  auto* d = new QDockWidget(title, window_);
  // The object name is what saveState/restoreState use to find the dock again, so pane ids
  // must be stable between versions (see kLayoutVersion).
  d->setObjectName(id);
  if (tool) {
    // Without the scroll area a dock's minimum height is its controls' (the Centerline pane's
    // are 700 px and more), and a column of such docks beside the views pushed the window past
    // the screen with the status bar below it.
    auto* scroll = new QScrollArea(d);
    scroll->setObjectName(id + ".scroll");
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
    scroll->setWidget(widget);
    d->setWidget(scroll);
    tools_ << id;
  } else {
    d->setWidget(widget);
  }
  d->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                 QDockWidget::DockWidgetClosable);
  window_->addDockWidget(area, d);
  docks_[id] = d;
  order_ << id;
  return d;
}

void LayoutManager::addPreset(const QString& name, Preset preset) {
  // Re-adding a preset replaces it but keeps its place (and shortcut) in the menu.
  if (!presets_.contains(name)) presetOrder_ << name;
  presets_[name] = std::move(preset);
}

bool LayoutManager::applyPreset(const QString& name) {
  auto it = presets_.find(name);
  if (it == presets_.end()) return false;
  // A preset arranges docked panes; a floating one would stay where the user left it.
  for (QDockWidget* d : docks_) d->setFloating(false);
  (*it)(*this);
  fitToScreen();
  return true;
}

// The first existing pane is split off beside `beside`, the rest are tabbed onto it; the
// first tab is raised so the column does not open on whichever tab was added last.
QDockWidget* LayoutManager::tabColumn(const QStringList& ids, QDockWidget* beside) {
  QDockWidget* first = nullptr;
  for (const QString& id : ids) {
    QDockWidget* d = dock(id);
    if (!d) continue;
    if (!first) {
      window_->splitDockWidget(beside, d, Qt::Horizontal);
      first = d;
    } else {
      window_->tabifyDockWidget(first, d);
    }
  }
  if (first) first->raise();
  return first;
}

// Shrinks and moves the window so it lies within the screen's available area (without the
// task bar); a maximised or full-screen window is the window manager's business.
void LayoutManager::fitToScreen() {
  QScreen* screen = window_->screen();
  if (!screen || window_->isMaximized() || window_->isFullScreen()) return;
  const QRect avail = screen->availableGeometry();
  // The frame a window manager adds (title bar, borders) counts against the screen too.
  const QSize frameExtra = window_->frameGeometry().size() - window_->geometry().size();
  const QSize room = avail.size() - frameExtra.expandedTo(QSize(0, 0));
  if (window_->width() > room.width() || window_->height() > room.height())
    window_->resize(window_->size().boundedTo(room));
  QRect frame = window_->frameGeometry();
  if (!avail.contains(frame)) {
    frame.moveLeft(std::clamp(frame.left(), avail.left(),
                              std::max(avail.left(), avail.right() - frame.width())));
    frame.moveTop(std::clamp(frame.top(), avail.top(),
                             std::max(avail.top(), avail.bottom() - frame.height())));
    window_->move(frame.topLeft());
  }
}

// Hidden docks keep their place, so View > Panes can bring one back where it was.
void LayoutManager::showOnly(const QStringList& ids) {
  for (auto it = docks_.begin(); it != docks_.end(); ++it)
    it.value()->setVisible(ids.contains(it.key()));
}

void LayoutManager::saveUserLayout(const QString& key) const {
  QSettings s;
  s.setValue(key + "/version", kLayoutVersion);
  s.setValue(key + "/geometry", window_->saveGeometry());
  // The version is also passed to Qt, which refuses a state saved with another version.
  s.setValue(key + "/state", window_->saveState(kLayoutVersion));
}

// False (and the preset already applied stays) when there is no saved layout or it is of
// another layout version.
bool LayoutManager::restoreUserLayout(const QString& key) {
  QSettings s;
  if (s.value(key + "/version").toInt() != kLayoutVersion) return false;
  const QByteArray geometry = s.value(key + "/geometry").toByteArray();
  const QByteArray state = s.value(key + "/state").toByteArray();
  return restore(geometry, state);
}

bool LayoutManager::restore(const QByteArray& geometry, const QByteArray& state) {
  if (state.isEmpty()) return false;
  if (!geometry.isEmpty()) window_->restoreGeometry(geometry);
  const bool ok = window_->restoreState(state, kLayoutVersion);
  fitToScreen();  // saved on a larger screen
  return ok;
}

// The same three values as saveUserLayout, in a QDataStream instead of three settings keys.
QByteArray LayoutManager::layoutState() const {
  QByteArray blob;
  QDataStream out(&blob, QIODevice::WriteOnly);
  out << qint32(kLayoutVersion) << window_->saveGeometry() << window_->saveState(kLayoutVersion);
  return blob;
}

bool LayoutManager::restoreLayoutState(const QByteArray& blob) {
  QDataStream in(blob);
  qint32 version = 0;
  QByteArray geometry, state;
  in >> version >> geometry >> state;
  if (in.status() != QDataStream::Ok || version != kLayoutVersion) return false;
  return restore(geometry, state);
}

void LayoutManager::populateViewMenu(QMenu* viewMenu) {
  QMenu* panes = viewMenu->addMenu(tr("&Panes"));
  for (const QString& id : order_) panes->addAction(docks_[id]->toggleViewAction());
  QMenu* layouts = viewMenu->addMenu(tr("&Layout"));
  int n = 1;
  for (const QString& name : presetOrder_) {
    QAction* a = layouts->addAction(name, this, [this, name] { applyPreset(name); });
    a->setObjectName("layout:" + name);
    // Ctrl+1 .. Ctrl+9 for the first nine presets, in the order they were added.
    if (n <= 9) a->setShortcut(QKeySequence(QString("Ctrl+%1").arg(n++)));
  }
}

}  // namespace viren
