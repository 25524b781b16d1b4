#include "AnalysisUi.h"

#include <QDockWidget>
#include <QMainWindow>

#include "AnalysisPresenter.h"
#include "CprPane.h"
#include "CrossSectionPane.h"
#include "ProfilePane.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

std::unique_ptr<AnalysisPresenter> registerAnalysisPanes(UiContext& ui, const std::string& owner) {
  auto presenter = std::make_unique<AnalysisPresenter>(ui.study, ui.viewer.navigation(), ui.runJob);
  AnalysisPresenter* p = presenter.get();
  auto pane = [&](const char* id, const QString& title,
                  std::function<QWidget*(UiContext&, QWidget*)> create) {
    ui.panes.add(owner,
                 std::make_unique<PaneFactory>(PaneFactory{id, title, Qt::RightDockWidgetArea,
                                                           std::move(create), PaneRole::View}));
  };
  pane(kProfilePaneId, QObject::tr("Lumen profile"),
       [p](UiContext&, QWidget* parent) -> QWidget* { return new ProfilePane(*p, parent); });
  pane(kCrossSectionPaneId, QObject::tr("Cross-section"),
       [p](UiContext& c, QWidget* parent) -> QWidget* {
         return new CrossSectionPane(*p, c.viewer, parent);
       });
  pane(kCprPaneId, QObject::tr("CPR"), [p](UiContext& c, QWidget* parent) -> QWidget* {
    return new CprPane(*p, c.viewer, parent);
  });
  ui.actions.add(owner, std::make_unique<ActionEntry>(
                            ActionEntry{"Tools/Measure", QObject::tr("Compute lumen profile"),
                                        QKeySequence(), [p](UiContext&) { p->computeProfile(); }}));
  if (ui.layoutPresets)
    ui.layoutPresets->add(owner,
                          std::make_unique<LayoutPresetEntry>(LayoutPresetEntry{
                              "Vessel analysis",
                              {kProfilePaneId, kCrossSectionPaneId, kCprPaneId, pane::kAxial},
                              arrangeVesselAnalysis}));
  return presenter;
}

void arrangeVesselAnalysis(LayoutManager& lm) {
  QMainWindow* w = lm.window();
  QDockWidget *cpr = lm.dock(kCprPaneId), *profile = lm.dock(kProfilePaneId),
              *section = lm.dock(kCrossSectionPaneId), *axial = lm.dock(pane::kAxial);
  const QStringList tools = lm.toolPaneIds();
  const QStringList shown = QStringList{cpr->objectName(), profile->objectName(),
                                        section->objectName(), axial->objectName()} +
                            tools;
  // What this layout does not show is hidden first: views of the previous layout still shown
  // in the right area (the coronal and sagittal views of the DICOM Browser layout) would share
  // its height with the CPR while it is docked below them, and grow the window.
  for (const QString& id : lm.paneIds())
    if (!shown.contains(id)) lm.dock(id)->hide();
  // Docked left to right: the CPR, the middle column, the tools (as the Endoscopy preset does).
  w->addDockWidget(Qt::RightDockWidgetArea, cpr);
  QDockWidget* first = lm.tabColumn(tools, cpr);
  w->splitDockWidget(cpr, profile, Qt::Horizontal);
  w->splitDockWidget(profile, section, Qt::Vertical);
  w->splitDockWidget(section, axial, Qt::Horizontal);
  lm.showOnly(shown);
  // Shares of the current window (resizeDocks takes pixels), so it fits 1366 as 1920 pixels.
  const int W = w->width(), H = w->height();
  if (first)
    w->resizeDocks({cpr, profile, first}, {W * 22 / 100, W * 58 / 100, W * 20 / 100},
                   Qt::Horizontal);
  else
    w->resizeDocks({cpr, profile}, {W * 28 / 100, W * 72 / 100}, Qt::Horizontal);
  w->resizeDocks({profile, section}, {H * 50 / 100, H * 50 / 100}, Qt::Vertical);
}

}  // namespace viren
