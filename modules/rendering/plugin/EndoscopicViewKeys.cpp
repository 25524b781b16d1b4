/// \file EndoscopicViewKeys.cpp
/// The endoscopic view's flight keys: the table of commands (flightKeys()), their registration as
/// KeyBindings commands with a Help row that follows the current keys, and the view's key
/// handling, which looks a key press up in the bindings (the table's defaults without them).
#include <QCoreApplication>
#include <QKeyEvent>
#include <QStringList>
#include <algorithm>
#include <cmath>

#include "EndoscopicView.h"
#include "NavigationPresenter.h"
#include "viren/ui/KeyBindings.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

// Key steps: 1 mm / 3 degrees per press, Shift five times as much; the step along the path is
// coarser (5 / 25 mm) because it is for skipping ahead, not steering.
namespace {
double moveMm(bool shift) { return shift ? 5.0 : 1.0; }
double turnRad(bool shift) { return (shift ? 15.0 : 3.0) * M_PI / 180; }
double alongMm(bool shift) { return shift ? 25.0 : 5.0; }
using V = EndoscopicView;
using N = NavigationPresenter;
}  // namespace

const std::vector<FlightKey>& flightKeys() {
  static const std::vector<FlightKey> keys = {
      {"endoscopic.forward",
       {Qt::Key_W, Qt::Key_Up},
       QT_TRANSLATE_NOOP("EndoscopicView", "Forward 1 mm (Shift: 5 mm)"),
       [](V&, N& s, bool shift) {
         s.moveLocal({0, 0, moveMm(shift)});
       }},
      {"endoscopic.back",
       {Qt::Key_S, Qt::Key_Down},
       QT_TRANSLATE_NOOP("EndoscopicView", "Back 1 mm (Shift: 5 mm)"),
       [](V&, N& s, bool shift) {
         s.moveLocal({0, 0, -moveMm(shift)});
       }},
      // A positive yaw turns left (Camera.h), so the left arrow passes a positive angle.
      {"endoscopic.turnLeft",
       {Qt::Key_Left},
       QT_TRANSLATE_NOOP("EndoscopicView", "Turn left 3 degrees (Shift: 15)"),
       [](V&, N& s, bool shift) { s.turn(turnRad(shift), 0); }},
      {"endoscopic.turnRight",
       {Qt::Key_Right},
       QT_TRANSLATE_NOOP("EndoscopicView", "Turn right 3 degrees (Shift: 15)"),
       [](V&, N& s, bool shift) { s.turn(-turnRad(shift), 0); }},
      // Shift+A/D moves sideways by 1 mm rather than turning: Shift is the sideways modifier for
      // these two keys, not the "five times" one.
      {"endoscopic.turnLeftOrSideways",
       {Qt::Key_A},
       QT_TRANSLATE_NOOP("EndoscopicView", "Turn left 3 degrees (Shift: 1 mm left)"),
       [](V&, N& s, bool shift) {
         shift ? s.moveLocal({-1, 0, 0}) : s.turn(turnRad(false), 0);
       }},
      {"endoscopic.turnRightOrSideways",
       {Qt::Key_D},
       QT_TRANSLATE_NOOP("EndoscopicView", "Turn right 3 degrees (Shift: 1 mm right)"),
       [](V&, N& s, bool shift) {
         shift ? s.moveLocal({1, 0, 0}) : s.turn(-turnRad(false), 0);
       }},
      // Q / E: up and down in camera axes (+y is the camera's up).
      {"endoscopic.up",
       {Qt::Key_Q},
       QT_TRANSLATE_NOOP("EndoscopicView", "Up 1 mm (Shift: 5 mm)"),
       [](V&, N& s, bool shift) {
         s.moveLocal({0, moveMm(shift), 0});
       }},
      {"endoscopic.down",
       {Qt::Key_E},
       QT_TRANSLATE_NOOP("EndoscopicView", "Down 1 mm (Shift: 5 mm)"),
       [](V&, N& s, bool shift) {
         s.moveLocal({0, -moveMm(shift), 0});
       }},
      {"endoscopic.rollLeft",
       {Qt::Key_Z},
       QT_TRANSLATE_NOOP("EndoscopicView", "Roll left 3 degrees (Shift: 15)"),
       [](V&, N& s, bool shift) { s.turn(0, 0, -turnRad(shift)); }},
      {"endoscopic.rollRight",
       {Qt::Key_X},
       QT_TRANSLATE_NOOP("EndoscopicView", "Roll right 3 degrees (Shift: 15)"),
       [](V&, N& s, bool shift) { s.turn(0, 0, turnRad(shift)); }},
      {"endoscopic.pathForward",
       {Qt::Key_PageUp},
       QT_TRANSLATE_NOOP("EndoscopicView", "5 mm ahead along the path (Shift: 25 mm)"),
       [](V&, N& s, bool shift) { s.stepAlongPath(alongMm(shift)); }},
      {"endoscopic.pathBack",
       {Qt::Key_PageDown},
       QT_TRANSLATE_NOOP("EndoscopicView", "5 mm back along the path (Shift: 25 mm)"),
       [](V&, N& s, bool shift) { s.stepAlongPath(-alongMm(shift)); }},
      {"endoscopic.autopilot",
       {Qt::Key_Space},
       QT_TRANSLATE_NOOP("EndoscopicView", "Start / stop the autopilot"),
       [](V&, N& s, bool) { s.toggleAutopilot(); }},
      {"endoscopic.reverse",
       {Qt::Key_R},
       QT_TRANSLATE_NOOP("EndoscopicView", "Reverse the flight direction"),
       [](V&, N& s, bool) { s.reverse(); }},
      {"endoscopic.lookAlongPath",
       {Qt::Key_Home},
       QT_TRANSLATE_NOOP("EndoscopicView", "Look along the path again"),
       [](V&, N& s, bool) { s.lookAlongPath(); }},
      {"endoscopic.markFinding",
       {Qt::Key_M},
       QT_TRANSLATE_NOOP("EndoscopicView", "Mark a finding at the wall point under the mouse"),
       [](V&, N& s, bool) { s.requestFindingMark(); }},
      {"endoscopic.stereo",
       {Qt::Key_V},
       QT_TRANSLATE_NOOP("EndoscopicView", "Next stereo mode (mono, anaglyph, side by side)"),
       [](V& v, N&, bool) { v.cycleStereo(); }},
      {"endoscopic.hud",
       {Qt::Key_H},
       QT_TRANSLATE_NOOP("EndoscopicView", "Show / hide the navigation HUD in the docked view"),
       [](V& v, N&, bool) { v.setHudShown(!v.hudShown()); }},
  };
  return keys;
}

const FlightKey* flightKey(const QString& id) {
  for (const FlightKey& k : flightKeys())
    if (id == k.id) return &k;
  return nullptr;
}

namespace {

QList<QKeySequence> defaultsOf(const FlightKey& k) {
  QList<QKeySequence> out;
  for (int key : k.keys) out << QKeySequence(key);
  return out;
}

QString helpKeys(const QList<QKeySequence>& keys) {
  QStringList texts;
  for (const QKeySequence& k : keys) texts << k.toString(QKeySequence::NativeText);
  return texts.join(", ");
}

}  // namespace

void registerFlightKeys(KeyBindings* bindings, KeyHelpRegistry* help, const std::string& module,
                        QObject* context) {
  for (const FlightKey& k : flightKeys()) {
    const QString text = QCoreApplication::translate("EndoscopicView", k.help);
    const QList<QKeySequence> defaults = defaultsOf(k);
    if (bindings) bindings->add({k.id, text, KeyBindings::kEndoscopicView, defaults});
    if (!help) continue;
    const QList<QKeySequence> now = bindings ? bindings->keys(k.id) : defaults;
    auto entry = std::make_unique<KeyHelpEntry>(KeyHelpEntry{
        helpKeys(now), text,
        QCoreApplication::translate("EndoscopicView", "Endoscopic view (with the focus)")});
    KeyHelpEntry* row = entry.get();
    help->add(module, std::move(entry));
    // The help row says the keys the command has now (the registry owns the row; `context` goes
    // before the module's rows are removed).
    if (bindings && context)
      QObject::connect(bindings, &KeyBindings::changed, context,
                       [bindings, row, id = QString(k.id)](const QString& changed) {
                         if (changed == id) row->keys = helpKeys(bindings->keys(id));
                       });
  }
}

QString EndoscopicView::flightCommandFor(int key, Qt::KeyboardModifiers modifiers,
                                         bool* shift) const {
  // The keypad's arrows and Page Up/Down are the same keys as the others.
  modifiers &= ~Qt::KeypadModifier;
  const bool shifted = modifiers & Qt::ShiftModifier;
  if (shift) *shift = false;
  if (!bindings_) {
    // No bindings (a test's view): the defaults, with any modifier.
    for (const FlightKey& k : flightKeys())
      if (std::find(k.keys.begin(), k.keys.end(), key) != k.keys.end()) {
        if (shift) *shift = shifted;
        return k.id;
      }
    return {};
  }
  const auto lookUp = [&](Qt::KeyboardModifiers m) -> QString {
    const QString id = bindings_->commandFor(QKeySequence(key | static_cast<int>(m)),
                                             KeyBindings::kEndoscopicView);
    return flightKey(id) ? id : QString();  // an application-wide command is not the view's
  };
  QString id = lookUp(modifiers);
  if (id.isEmpty() && shifted) {
    id = lookUp(modifiers & ~Qt::ShiftModifier);
    if (!id.isEmpty() && shift) *shift = true;
  }
  return id;
}

void EndoscopicView::keyPressEvent(QKeyEvent* e) {
  bool shift = false;
  if (const FlightKey* k = flightKey(flightCommandFor(e->key(), e->modifiers(), &shift))) {
    k->act(*this, nav_, shift);
    e->accept();
    return;
  }
  // Unhandled keys go to the base class so that shortcuts of the main window still work.
  QVTKOpenGLNativeWidget::keyPressEvent(e);
}

void EndoscopicView::cycleStereo() {
  setStereo(static_cast<Stereo>((static_cast<int>(stereo_) + 1) % 3));
}

}  // namespace viren
