#pragma once
/// \file SessionState.h
/// The workstation's own parts of a session's "ui" state (UiContext::sessionState):
/// - "layout": the window's geometry and dock state (LayoutManager::layoutState, base64);
/// - "viewer": window/level per volume (by item id), the crosshair, the volume shown, the
///   interpolation.
/// gatherSessionState / restoreSessionState run every registered entry (the plugins' too).

#include <QJsonObject>
#include <map>

#include "viren/ui/UiModuleInterface.h"

namespace viren {

class LayoutManager;
class SliceViewerModel;
class Study;

void registerWorkstationState(SessionStateRegistry& registry, LayoutManager& layouts,
                              SliceViewerModel& viewer, Study& study);

/// One object with every entry's state under its key (the manifest's "ui").
QJsonObject gatherSessionState(const SessionStateRegistry& registry);
/// Gives each entry its object from `ui` (entries without one are left alone); an entry that
/// throws is skipped and its reason returned, one text per entry.
QStringList restoreSessionState(const SessionStateRegistry& registry, const QJsonObject& ui,
                                const std::map<ItemId, ItemId>& idMap);

}  // namespace viren
