#include "NavigationSessionState.h"

#include <QJsonArray>
#include <QJsonObject>
#include <cmath>
#include <memory>

#include "NavigationPresenter.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

QJsonArray toJson(const nav::dvec3& v) { return {v.x, v.y, v.z}; }
QJsonObject toJson(const nav::Camera& c) {
  const nav::dquat& q = c.orientation;
  return {{"position", toJson(c.position)}, {"orientation", QJsonArray{q.w, q.x, q.y, q.z}}};
}

/// False for anything that is not a camera of finite numbers and a unit-length quaternion.
bool fromJson(const QJsonValue& value, nav::Camera& c) {
  const QJsonArray p = value.toObject().value("position").toArray();
  const QJsonArray q = value.toObject().value("orientation").toArray();
  if (p.size() != 3 || q.size() != 4) return false;
  for (const auto& a : {p, q})
    for (const QJsonValue& x : a)
      if (!x.isDouble() || !std::isfinite(x.toDouble())) return false;
  nav::dquat o(q[0].toDouble(), q[1].toDouble(), q[2].toDouble(), q[3].toDouble());
  const double n = glm::length(o);
  if (!(n > 0.5 && n < 2)) return false;
  c.position = {p[0].toDouble(), p[1].toDouble(), p[2].toDouble()};
  c.orientation = o / n;
  return true;
}

}  // namespace

void registerNavigationState(UiContext& ui, const std::string& moduleName,
                             NavigationPresenter& presenter) {
  if (!ui.sessionState) return;
  NavigationPresenter* s = &presenter;
  auto save = [s]() -> QJsonObject {
    QJsonObject o{{"fieldOfView", s->fieldOfView()}, {"speed", s->speed()}};
    if (!s->frames()) return o;  // no path flown: only the view's settings
    QJsonArray keys;
    for (const nav::Keyframe& k : s->keyframes()) keys.append(toJson(k.camera));
    o["path"] = static_cast<qint64>(s->pathItem());
    o["arcLength"] = s->pathPosition();
    o["direction"] = s->direction();
    o["mode"] = s->modeIndex();
    o["camera"] = toJson(s->camera());
    o["keyframes"] = keys;
    return o;
  };
  auto restore = [s](const QJsonObject& o, const std::map<ItemId, ItemId>& idMap) {
    if (o.contains("fieldOfView")) s->setFieldOfView(o.value("fieldOfView").toDouble(100));
    if (o.contains("speed")) s->setSpeed(o.value("speed").toDouble(s->speed()));
    const auto it = idMap.find(static_cast<ItemId>(o.value("path").toDouble(0)));
    nav::Camera camera;
    if (it == idMap.end() || !fromJson(o.value("camera"), camera)) return;
    s->setPathItem(it->second);
    if (s->pathItem() != it->second || !s->frames()) return;  // not a path that can be flown
    std::vector<nav::Keyframe> keys;
    for (const QJsonValue& k : o.value("keyframes").toArray())
      if (nav::Camera c; fromJson(k, c)) keys.push_back({0.0, c});
    const int mode = o.value("mode").toInt(0);
    const auto m = static_cast<NavigationPresenter::Mode>(
        mode >= 0 && mode <= static_cast<int>(nav::NavigationMode::Manual) ? mode : 0);
    const int direction = o.value("direction").toInt(1);
    if (s->restoreFlight(camera, direction, m, keys)) return;
    // A guided mode needs the collision field, which the navigation prepares from the path's
    // mask in its own job: the mode (and the pose, again) once it is there, if the same path is
    // still flown and the camera has not moved meanwhile.
    const ItemId path = it->second;
    auto connection = std::make_shared<QMetaObject::Connection>();
    *connection = QObject::connect(
        s, &NavigationPresenter::clearanceChanged, s, [s, path, camera, direction, m, connection] {
          QObject::disconnect(*connection);
          const nav::Camera now = s->camera();
          const bool moved = glm::length(now.position - camera.position) > 1e-6;
          if (s->pathItem() == path && s->prepared() && !moved)
            s->restoreFlight(
                camera, direction, m,
                std::vector<nav::Keyframe>(s->keyframes().begin(), s->keyframes().end()));
        });
  };
  ui.sessionState->add(moduleName, std::make_unique<SessionStateEntry>(
                                       SessionStateEntry{"navigation", save, restore}));
}

}  // namespace viren
