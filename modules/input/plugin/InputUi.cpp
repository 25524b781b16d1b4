#include "InputUi.h"

#include <QMainWindow>
#include <QPointer>
#include <QStatusBar>
#include <QTimer>
#include <memory>

#include "InputDialog.h"
#include "InputService.h"
#include "viren/ui/KeyBindings.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

KeyMap bindingsOfProfile(const KeyBindings& bindings, const input::InputProfile& profile) {
  KeyMap out;
  for (const KeyCommand& c : bindings.commands()) {
    auto it = profile.keys.find(c.id.toStdString());
    if (it == profile.keys.end()) {
      out[c.id] = c.defaults;
      continue;
    }
    QList<QKeySequence> keys;
    for (const std::string& t : it->second) {
      const QKeySequence k =
          QKeySequence::fromString(QString::fromStdString(t), QKeySequence::PortableText);
      if (!k.isEmpty() && !keys.contains(k)) keys << k;
    }
    out[c.id] = keys;
  }
  return out;
}

std::map<std::string, std::vector<std::string>> profileKeysOf(
    const KeyBindings& bindings, const KeyMap& keys,
    const std::map<std::string, std::vector<std::string>>& previous) {
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& [id, texts] : previous)
    if (!bindings.command(QString::fromStdString(id))) out[id] = texts;
  for (const KeyCommand& c : bindings.commands()) {
    auto it = keys.find(c.id);
    const QList<QKeySequence> k = it == keys.end() ? bindings.keys(c.id) : it->second;
    if (k == c.defaults) continue;
    std::vector<std::string> texts;
    for (const QKeySequence& s : k)
      texts.push_back(s.toString(QKeySequence::PortableText).toStdString());
    out[c.id.toStdString()] = texts;
  }
  return out;
}

KeyMap currentBindings(const KeyBindings& bindings) {
  KeyMap out;
  for (const KeyCommand& c : bindings.commands()) out[c.id] = bindings.keys(c.id);
  return out;
}

namespace {

/// The profile's keys onto the bindings and back (see the header).
void linkKeys(InputService& service, KeyBindings& bindings) {
  auto applying = std::make_shared<bool>(false);
  auto apply = [&service, &bindings, applying] {
    *applying = true;
    for (const auto& [id, keys] : bindingsOfProfile(bindings, service.profile()))
      bindings.setKeys(id, keys);
    *applying = false;
  };
  QObject::connect(&service, &InputService::profileChanged, &bindings, apply);
  QObject::connect(&bindings, &KeyBindings::changed, &service, [&service, &bindings, applying] {
    if (*applying) return;
    service.setProfileKeys(
        profileKeysOf(bindings, currentBindings(bindings), service.profile().keys));
  });
  apply();
}

}  // namespace

std::unique_ptr<InputService> registerInputUi(UiContext& ui, const std::string& owner) {
  auto service = std::make_unique<InputService>(ui.viewer.navigation());
  InputService* s = service.get();
  QObject* context = ui.mainWindow ? static_cast<QObject*>(ui.mainWindow) : s;
  if (auto* window = qobject_cast<QMainWindow*>(ui.mainWindow))
    QObject::connect(s, &InputService::statusMessage, window,
                     [window](const QString& m) { window->statusBar()->showMessage(m, 5000); });
  // ui.useSettings is final once the window's options are set, before the event loop runs; the
  // main window's own key commands are registered by then too.
  KeyBindings* bindings = ui.keyBindings;
  bool* useSettings = &ui.useSettings;
  // Guarded: the module replaces the service when another main window is made, and this
  // window's action and the pending start must not reach the old one then.
  QPointer<InputService> guarded(s);
  QTimer::singleShot(0, context, [guarded, bindings, useSettings] {
    if (!guarded) return;
    guarded->setUseSettings(*useSettings);
    if (bindings) linkKeys(*guarded, *bindings);
  });
  ui.actions.add(
      owner, std::make_unique<ActionEntry>(ActionEntry{
                 "Edit", QObject::tr("Input Settings..."), QKeySequence(), [guarded](UiContext& c) {
                   if (!guarded) return;
                   InputDialog d(*guarded, c.keyBindings, c.mainWindow);
                   d.exec();
                 }}));
  return service;
}

}  // namespace viren
