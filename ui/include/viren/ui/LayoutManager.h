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

  /// Puts `widget` in a new dock (object name `id`) in `area`; returns the dock. A tool pane's
  /// controls sit in a scroll area, so that the dock, and with it the window, can be lower than
  /// all its controls: every preset then fits a 1366 x 768 screen.
  QDockWidget* addPane(const QString& id, const QString& title, QWidget* widget,
                       Qt::DockWidgetArea area, bool tool = false);
  QDockWidget* dock(const QString& id) const { return docks_.value(id, nullptr); }
  QStringList paneIds() const { return order_; }
  /// The tool panes, in the order they were added.
  QStringList toolPaneIds() const { return tools_; }
  /// Tabs the docks `ids` together in one column split off beside `beside` (to its right);
  /// returns the first of them (null when `ids` is empty). The presets' tool column.
  QDockWidget* tabColumn(const QStringList& ids, QDockWidget* beside);
  /// Shrinks the window to the screen's available area when a preset or a restored layout made
  /// it larger (the docks' minimum sizes add up), and moves it back onto the screen.
  void fitToScreen();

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

  /// The window's geometry and dock state as one blob (what a session keeps), and back; false
  /// (nothing changed) for a blob that is not one or of another layout version.
  QByteArray layoutState() const;
  bool restoreLayoutState(const QByteArray& blob);

  /// Adds "show/hide" entries for every pane and the presets to `viewMenu`.
  void populateViewMenu(QMenu* viewMenu);

  QMainWindow* window() const { return window_; }

 private:
  bool restore(const QByteArray& geometry, const QByteArray& state);

  QMainWindow* window_;
  QMap<QString, QDockWidget*> docks_;
  QStringList order_;
  QStringList tools_;
  QMap<QString, Preset> presets_;
  QStringList presetOrder_;
};

}  // namespace viren
