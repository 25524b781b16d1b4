#pragma once
/// \file Shortcuts.h
/// The workstation's keyboard shortcuts work application-wide: in every dock, floating or not, and
/// without a click into a slice view first (that click used to be needed, and with an edit tool on
/// it placed a stray seed). The slice navigation keys (Up/Down, Page Up/Down, +/-, Home) are
/// actions of the window in View > Slice Navigation that act on the current slice view: the focused
/// one, else the one under the mouse, else the last one focused or hovered, else the axial view. A
/// widget that uses those keys itself (a spin box, a combo box, a text field, a list, a slider, or
/// a widget with the property "viren.ownsNavigationKeys", like the endoscopic view's flight keys)
/// keeps them while it has the focus; an open popup or a dialog keeps Esc (the application-wide
/// "back to navigate", ToolBar.h).

#include <QList>
#include <QObject>
#include <QPointer>

class QAction;
class QMainWindow;
class QMenu;
class QMenuBar;
class QToolBar;

namespace viren {

class KeyBindings;
class SliceView;

class SliceNavigationKeys : public QObject {
  Q_OBJECT
 public:
  /// Adds the navigation actions to `viewMenu` (a "Slice Navigation" submenu) for `views`
  /// (axial, coronal, sagittal; pointers into the window, which outlives this object).
  SliceNavigationKeys(QMainWindow& window, QMenu* viewMenu, SliceView* const (&views)[3]);

  /// The view the navigation keys act on now (null without slice views).
  SliceView* currentView() const;
  /// Whether `key` with `modifiers` is one of the navigation actions' keys now (they may be
  /// rebound: KeyBindings).
  bool isNavigationKey(int key, Qt::KeyboardModifiers modifiers) const;

 protected:
  /// Lets a focused widget that uses a navigation key keep it (ShortcutOverride accepted).
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  SliceView* const (&views_)[3];
  QPointer<SliceView> last_;  ///< the slice view focused or hovered last
  QList<QAction*> actions_;   ///< the navigation actions (the window owns them)
};

/// Gives every action of `bar`'s menus that has a shortcut the Qt::ApplicationShortcut context
/// (window/level presets F1-F5, layouts Ctrl+1..9, File, Edit, the modules' actions); modal
/// dialogs still keep their keys.
void makeShortcutsApplicationWide(QMenuBar* bar);

/// Registers every action of `bar`'s menus (with and without a shortcut; not those of the menus
/// in `skip`, whose actions come and go, like Open Recent) and of `tools` as KeyBindings
/// commands, their current shortcuts as the defaults: the id is the action's objectName when
/// set, else "menu:" + the menu path + "/" + the text without '&' ("menu:Navigate/Reverse
/// direction"); the slice navigation actions ("nav:...") have the context kSliceViews, the
/// others kApplication. A change of a command's keys is applied to its action
/// (QAction::setShortcuts, application-wide). Call it once the menus are complete.
void registerMenuKeyBindings(KeyBindings& bindings, QMenuBar* bar, QToolBar* tools,
                             const QList<const QMenu*>& skip);

}  // namespace viren
