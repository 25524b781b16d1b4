#include "viren/ui/KeyBindings.h"

#include <algorithm>

namespace viren {

namespace {

/// Whether keys of these two contexts can reach the same key press.
bool overlap(const QString& a, const QString& b) {
  return a == b || a == KeyBindings::kApplication || b == KeyBindings::kApplication;
}

}  // namespace

void KeyBindings::add(const KeyCommand& command) {
  auto it = std::find_if(commands_.begin(), commands_.end(),
                         [&](const KeyCommand& c) { return c.id == command.id; });
  if (it != commands_.end()) {
    *it = command;
    return;
  }
  commands_.push_back(command);
  keys_[command.id] = command.defaults;
}

const KeyCommand* KeyBindings::command(const QString& id) const {
  for (const KeyCommand& c : commands_)
    if (c.id == id) return &c;
  return nullptr;
}

QList<QKeySequence> KeyBindings::keys(const QString& id) const {
  auto it = keys_.find(id);
  return it == keys_.end() ? QList<QKeySequence>{} : it->second;
}

void KeyBindings::setKeys(const QString& id, const QList<QKeySequence>& keys) {
  auto it = keys_.find(id);
  if (it == keys_.end()) return;
  QList<QKeySequence> cleaned;
  for (const QKeySequence& k : keys)
    if (!k.isEmpty() && !cleaned.contains(k)) cleaned.push_back(k);
  if (it->second == cleaned) return;
  it->second = cleaned;
  emit changed(id);
}

QString KeyBindings::commandFor(const QKeySequence& key, const QString& context) const {
  if (key.isEmpty()) return {};
  // The view's own command first, then an application-wide one.
  for (const bool own : {true, false})
    for (const KeyCommand& c : commands_) {
      if (own ? c.context != context : c.context != kApplication) continue;
      if (keys_.at(c.id).contains(key)) return c.id;
    }
  return {};
}

std::vector<KeyBindings::Conflict> KeyBindings::conflicts(
    const std::map<QString, QList<QKeySequence>>& bindings) const {
  auto keysOf = [&](const QString& id) {
    auto b = bindings.find(id);
    return b != bindings.end() ? b->second : keys(id);
  };
  // The endoscopic view's flight keys also answer with Shift (the larger or sideways step)
  // where Shift+key is not bound: an application-wide Shift+key would take that step away.
  const auto withShift = [](QList<QKeySequence> keys) {
    const int n = keys.size();
    for (int k = 0; k < n; ++k)
      if (keys[k].count() == 1 && !(keys[k][0] & Qt::ShiftModifier))
        keys << QKeySequence(static_cast<int>(keys[k][0] | Qt::ShiftModifier));
    return keys;
  };
  const auto asSeenBy = [&](const KeyCommand& c, const KeyCommand& other) {
    QList<QKeySequence> keys = keysOf(c.id);
    return c.context == kEndoscopicView && other.context == kApplication ? withShift(keys) : keys;
  };
  std::vector<Conflict> out;
  for (size_t i = 0; i < commands_.size(); ++i) {
    for (size_t j = i + 1; j < commands_.size(); ++j) {
      if (!overlap(commands_[i].context, commands_[j].context)) continue;
      const QList<QKeySequence> ki = asSeenBy(commands_[i], commands_[j]);
      const QList<QKeySequence> kj = asSeenBy(commands_[j], commands_[i]);
      for (const QKeySequence& k : ki)
        if (!k.isEmpty() && kj.contains(k)) out.push_back({k, commands_[i].id, commands_[j].id});
    }
  }
  return out;
}

std::map<QString, QStringList> KeyBindings::toMap() const {
  std::map<QString, QStringList> out;
  for (const KeyCommand& c : commands_) {
    QStringList texts;
    for (const QKeySequence& k : keys_.at(c.id)) texts << k.toString(QKeySequence::PortableText);
    out[c.id] = texts;
  }
  return out;
}

QStringList KeyBindings::fromMap(const std::map<QString, QStringList>& map) {
  QStringList ignored;
  for (const auto& [id, texts] : map) {
    if (!command(id)) {
      ignored << id;
      continue;
    }
    QList<QKeySequence> keys;
    for (const QString& t : texts) {
      const QKeySequence k = QKeySequence::fromString(t, QKeySequence::PortableText);
      if (k.isEmpty() && !t.trimmed().isEmpty()) {
        ignored << id + ": " + t;
        continue;
      }
      keys << k;
    }
    setKeys(id, keys);
  }
  return ignored;
}

void KeyBindings::resetToDefaults() {
  for (const KeyCommand& c : commands_) setKeys(c.id, c.defaults);
}

}  // namespace viren
