#pragma once
/// \file InputUi.h
/// The input plugin in the workstation: the InputService (devices, profile, the fixed-rate
/// drive) with its status messages in the main window's status bar, Edit > Input Settings...
/// (InputDialog), and the link between the profile's "keys" and the workstation's KeyBindings:
/// the profile's keys are applied when it becomes current (every command not named gets its
/// default), and a change of the bindings is written back to the profile (the commands whose
/// keys differ from their defaults; the entries for commands this workstation does not have,
/// e.g. of an absent plugin, are kept).

#include <QKeySequence>
#include <QList>
#include <QString>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "viren/input/Profile.h"

namespace viren {

class InputService;
class KeyBindings;
struct UiContext;

/// Command id -> keys, every command of `bindings` (KeyBindings::conflicts' argument).
using KeyMap = std::map<QString, QList<QKeySequence>>;

/// The bindings `profile` gives: every command its defaults unless the profile names it.
KeyMap bindingsOfProfile(const KeyBindings& bindings, const input::InputProfile& profile);
/// The profile's "keys" for `keys`: the commands whose keys differ from their defaults, plus the
/// entries of `previous` for ids `bindings` does not know.
std::map<std::string, std::vector<std::string>> profileKeysOf(
    const KeyBindings& bindings, const KeyMap& keys,
    const std::map<std::string, std::vector<std::string>>& previous);
/// Every command's keys now.
KeyMap currentBindings(const KeyBindings& bindings);

/// Creates the service on ui.viewer.navigation() (its settings read once the event loop runs,
/// when ui.useSettings is final), shows its messages in the status bar, registers Edit > Input
/// Settings... and links the profile's keys to ui.keyBindings (when not null).
std::unique_ptr<InputService> registerInputUi(UiContext& ui, const std::string& owner);

}  // namespace viren
