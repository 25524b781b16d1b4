#include "viren/ui/LayoutManager.h"

#include <QAction>
#include <QDockWidget>
#include <QMenu>
#include <QSettings>

namespace viren {

namespace {
constexpr int kLayoutVersion = 1;  // bump when pane ids change so old layouts are not applied
}

LayoutManager::LayoutManager(QMainWindow* window) : QObject(window), window_(window) {
  window_->setDockNestingEnabled(true);
}

QDockWidget* LayoutManager::addPane(const QString& id, const QString& title, QWidget* widget,
                                    Qt::DockWidgetArea area) {
  auto* d = new QDockWidget(title, window_);
  d->setObjectName(id);
  d->setWidget(widget);
  d->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                 QDockWidget::DockWidgetClosable);
  window_->addDockWidget(area, d);
  docks_[id] = d;
  order_ << id;
  return d;
}

void LayoutManager::addPreset(const QString& name, Preset preset) {
  if (!presets_.contains(name)) presetOrder_ << name;
  presets_[name] = std::move(preset);
}

bool LayoutManager::applyPreset(const QString& name) {
  auto it = presets_.find(name);
  if (it == presets_.end()) return false;
  for (QDockWidget* d : docks_) d->setFloating(false);
  (*it)(*this);
  return true;
}

void LayoutManager::showOnly(const QStringList& ids) {
  for (auto it = docks_.begin(); it != docks_.end(); ++it)
    it.value()->setVisible(ids.contains(it.key()));
}

void LayoutManager::saveUserLayout(const QString& key) const {
  QSettings s;
  s.setValue(key + "/version", kLayoutVersion);
  s.setValue(key + "/geometry", window_->saveGeometry());
  s.setValue(key + "/state", window_->saveState(kLayoutVersion));
}

bool LayoutManager::restoreUserLayout(const QString& key) {
  QSettings s;
  if (s.value(key + "/version").toInt() != kLayoutVersion) return false;
  const QByteArray geometry = s.value(key + "/geometry").toByteArray();
  const QByteArray state = s.value(key + "/state").toByteArray();
  if (state.isEmpty()) return false;
  if (!geometry.isEmpty()) window_->restoreGeometry(geometry);
  return window_->restoreState(state, kLayoutVersion);
}

void LayoutManager::populateViewMenu(QMenu* viewMenu) {
  QMenu* panes = viewMenu->addMenu(tr("&Panes"));
  for (const QString& id : order_) panes->addAction(docks_[id]->toggleViewAction());
  QMenu* layouts = viewMenu->addMenu(tr("&Layout"));
  int n = 1;
  for (const QString& name : presetOrder_) {
    QAction* a = layouts->addAction(name, this, [this, name] { applyPreset(name); });
    a->setObjectName("layout:" + name);
    if (n <= 9) a->setShortcut(QKeySequence(QString("Ctrl+%1").arg(n++)));
  }
}

}  // namespace viren
