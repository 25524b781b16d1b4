#include "SessionState.h"

#include <QJsonArray>
#include <cmath>
#include <memory>

#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"

namespace viren {

namespace {

ItemId idOf(const QJsonValue& v) { return static_cast<ItemId>(v.toDouble(0)); }

/// The study id the session's `fileId` became (0: not in the session).
ItemId mapped(const std::map<ItemId, ItemId>& idMap, ItemId fileId) {
  const auto it = idMap.find(fileId);
  return it == idMap.end() ? 0 : it->second;
}

bool finite(const QJsonValue& v) { return v.isDouble() && std::isfinite(v.toDouble()); }

}  // namespace

void registerWorkstationState(SessionStateRegistry& registry, LayoutManager& layouts,
                              SliceViewerModel& viewer, Study& study) {
  LayoutManager* lm = &layouts;
  registry.add(
      "workstation",
      std::make_unique<SessionStateEntry>(SessionStateEntry{
          "layout",
          [lm] {
            return QJsonObject{{"state", QString::fromLatin1(lm->layoutState().toBase64())}};
          },
          [lm](const QJsonObject& o, const std::map<ItemId, ItemId>&) {
            // A blob of another layout version is ignored: the preset shown stays.
            lm->restoreLayoutState(QByteArray::fromBase64(o.value("state").toString().toLatin1()));
          }}));
  SliceViewerModel* vm = &viewer;
  Study* st = &study;
  auto save = [vm, st] {
    QJsonArray volumes;
    for (const auto& v : st->itemsOf<VolumeItem>())
      if (auto wl = vm->windowLevelOf(v->volume().get()))
        volumes.append(QJsonObject{
            {"item", static_cast<double>(v->id())}, {"window", wl->window}, {"level", wl->level}});
    const Vec3& c = vm->crosshair();
    return QJsonObject{{"windowLevel", volumes},
                       {"crosshair", QJsonArray{c[0], c[1], c[2]}},
                       {"activeVolume", static_cast<double>(st->activeVolume())},
                       {"linearInterpolation", vm->linearInterpolation()}};
  };
  auto restore = [vm, st](const QJsonObject& o, const std::map<ItemId, ItemId>& idMap) {
    for (const QJsonValue& e : o.value("windowLevel").toArray()) {
      const QJsonObject w = e.toObject();
      auto item = st->itemAs<VolumeItem>(mapped(idMap, idOf(w.value("item"))));
      if (item && finite(w.value("window")) && finite(w.value("level")))
        vm->setWindowLevelOf(item->volume(),
                             {w.value("window").toDouble(), w.value("level").toDouble()});
    }
    // The volume shown (addToStudy sets it too; a session that names another is obeyed), then
    // the crosshair, which showing a volume would reset.
    if (const ItemId active = mapped(idMap, idOf(o.value("activeVolume")));
        active && st->itemAs<VolumeItem>(active))
      st->setActiveVolume(active);
    if (o.contains("linearInterpolation"))
      vm->setLinearInterpolation(o.value("linearInterpolation").toBool(true));
    const QJsonArray c = o.value("crosshair").toArray();
    if (c.size() == 3 && finite(c[0]) && finite(c[1]) && finite(c[2]))
      vm->setCrosshair({c[0].toDouble(), c[1].toDouble(), c[2].toDouble()});
  };
  registry.add("workstation",
               std::make_unique<SessionStateEntry>(SessionStateEntry{"viewer", save, restore}));
}

QJsonObject gatherSessionState(const SessionStateRegistry& registry) {
  QJsonObject ui;
  for (const SessionStateEntry* e : registry.all())
    if (e->save) ui[e->key] = e->save();
  return ui;
}

QStringList restoreSessionState(const SessionStateRegistry& registry, const QJsonObject& ui,
                                const std::map<ItemId, ItemId>& idMap) {
  QStringList problems;
  for (const SessionStateEntry* e : registry.all()) {
    if (!e->restore || !ui.value(e->key).isObject()) continue;
    try {
      e->restore(ui.value(e->key).toObject(), idMap);
    } catch (const std::exception& ex) {
      problems << QString("%1: %2").arg(e->key, QString::fromUtf8(ex.what()));
    }
  }
  return problems;
}

}  // namespace viren
