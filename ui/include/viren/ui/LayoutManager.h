#pragma once
/// \file LayoutManager.h
/// Owns the dock widgets of a main window: creates them for panes, offers layout presets, and
/// saves/restores the user's layout in QSettings.

#include <QMainWindow>
#include <QMap>
#include <QStringList>
#include <functional>

class QDockWidget;
class QMenu;

namespace viren {

class LayoutManager : public QObject {
  Q_OBJECT
 public:
  explicit LayoutManager(QMainWindow* window);

  /// Puts `widget` in a new dock (object name `id`) in `area`; returns the dock.
  QDockWidget* addPane(const QString& id, const QString& title, QWidget* widget,
                       Qt::DockWidgetArea area);
  QDockWidget* dock(const QString& id) const { return docks_.value(id, nullptr); }
  QStringList paneIds() const { return order_; }

  /// A preset arranges docks; it receives this manager.
  using Preset = std::function<void(LayoutManager&)>;
  void addPreset(const QString& name, Preset preset);
  QStringList presetNames() const { return presetOrder_; }
  /// Applies a preset by name; returns false if there is none.
  bool applyPreset(const QString& name);

  /// Hides every dock, then shows `ids` (the helpers presets use).
  void showOnly(const QStringList& ids);

  /// Saves window geometry and dock state under `key` in QSettings.
  void saveUserLayout(const QString& key = "layout/user") const;
  /// Restores what saveUserLayout stored; false when nothing valid was stored.
  bool restoreUserLayout(const QString& key = "layout/user");

  /// Adds "show/hide" entries for every pane and the presets to `viewMenu`.
  void populateViewMenu(QMenu* viewMenu);

  QMainWindow* window() const { return window_; }

 private:
  QMainWindow* window_;
  QMap<QString, QDockWidget*> docks_;
  QStringList order_;
  QMap<QString, Preset> presets_;
  QStringList presetOrder_;
};

}  // namespace viren
