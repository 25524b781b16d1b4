#pragma once
/// \file KeyBindings.h
/// Every key the workstation answers to, as a command the user can rebind: the menu actions
/// (File, Edit, View, the window/level presets, the layouts, the modules' actions), the slice
/// navigation keys and the endoscopic view's flight keys. Whoever owns a command registers it
/// with its default keys and applies whatever keys it is given later (changed()); the Input
/// settings dialog edits them, finds conflicts and keeps them in the input profile (JSON).
///
/// Where a key works is its command's context:
/// - kApplication: a menu action's shortcut, application-wide (Qt::ApplicationShortcut);
/// - kSliceViews: the slice navigation keys, application-wide except while a widget that uses
///   them itself has the focus;
/// - kEndoscopicView: the flight keys, while the endoscopic view has the focus.
/// Two commands conflict when they share a key and their contexts overlap: the same context, or
/// either one kApplication (an application-wide shortcut takes the key from every view; a flight
/// key K also stands for Shift+K there, its larger or sideways step, unless Shift+K is bound). The
/// slice navigation keys and the flight keys may share keys (Up, Page Up, Home): the focused
/// endoscopic view keeps them.
///
/// One instance per workstation (UiContext::keyBindings), on the GUI thread.

#include <QKeySequence>
#include <QList>
#include <QObject>
#include <QString>
#include <QStringList>
#include <map>
#include <vector>

namespace viren {

struct KeyCommand {
  QString id;       ///< stable ("nav:next", "endoscopic.forward", "menu:File/Open...")
  QString name;     ///< what it does, as the user reads it
  QString context;  ///< KeyBindings::kApplication, kSliceViews or kEndoscopicView
  QList<QKeySequence> defaults;
};

class KeyBindings : public QObject {
  Q_OBJECT
 public:
  static constexpr const char* kApplication = "Application";
  static constexpr const char* kSliceViews = "Slice views";
  static constexpr const char* kEndoscopicView = "Endoscopic view";

  explicit KeyBindings(QObject* parent = nullptr) : QObject(parent) {}

  /// Registers a command with its defaults as its keys. A second registration of an id replaces
  /// the name, context and defaults and keeps keys the user set.
  void add(const KeyCommand& command);
  /// The registered commands, in registration order.
  const std::vector<KeyCommand>& commands() const { return commands_; }
  const KeyCommand* command(const QString& id) const;

  /// The keys of `id` now (empty for an unknown id or a command the user left without keys).
  QList<QKeySequence> keys(const QString& id) const;
  /// Sets the keys of `id` (emits changed(id) when they differ); unknown ids are ignored.
  void setKeys(const QString& id, const QList<QKeySequence>& keys);
  /// The command of `context` bound to `key` (a kApplication command also matches), empty when
  /// none.
  QString commandFor(const QKeySequence& key, const QString& context) const;

  struct Conflict {
    QKeySequence key;
    QString first, second;  ///< command ids, in registration order
  };
  /// The conflicts among `bindings` (command id -> keys; commands it does not name keep their
  /// current keys).
  std::vector<Conflict> conflicts(const std::map<QString, QList<QKeySequence>>& bindings) const;
  /// The conflicts of the current keys.
  std::vector<Conflict> conflicts() const { return conflicts({}); }

  /// Every command's keys (QKeySequence::PortableText), for the input profile's "keys".
  std::map<QString, QStringList> toMap() const;
  /// Sets the keys of the commands `map` names (unknown ids and unreadable keys are ignored and
  /// listed in the result, for a message); commands it does not name keep their keys.
  QStringList fromMap(const std::map<QString, QStringList>& map);
  /// Every command back to its defaults.
  void resetToDefaults();

 signals:
  void changed(const QString& id);

 private:
  std::vector<KeyCommand> commands_;
  std::map<QString, QList<QKeySequence>> keys_;
};

}  // namespace viren
