#include "CoverageUi.h"

#include <QDockWidget>
#include <QMainWindow>
#include <QStatusBar>

#include "CoveragePane.h"
#include "CoveragePresenter.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

std::unique_ptr<CoveragePresenter> registerCoverageUi(UiContext& ui, const std::string& owner) {
  auto presenter = std::make_unique<CoveragePresenter>(ui.study, ui.viewer.navigation(), ui.runJob);
  CoveragePresenter* p = presenter.get();
  ui.panes.add(
      owner,
      std::make_unique<PaneFactory>(PaneFactory{
          kCoveragePaneId, QObject::tr("Coverage"), Qt::RightDockWidgetArea,
          [p](UiContext&, QWidget* parent) -> QWidget* { return new CoveragePane(*p, parent); },
          PaneRole::View}));
  ui.actions.add(owner,
                 std::make_unique<ActionEntry>(ActionEntry{
                     "Navigate", QObject::tr("Automatic fly-through coverage..."), QKeySequence(),
                     [p](UiContext& c) { askAndRunFlight(*p, c.mainWindow); },
                     [p](UiContext&) { return p->ready() && !p->flightRunning(); }}));
  if (ui.layoutPresets)
    ui.layoutPresets->add(
        owner,
        std::make_unique<LayoutPresetEntry>(LayoutPresetEntry{
            "Coverage", {kEndoscopicPaneId, kOverviewPaneId, kCoveragePaneId}, arrangeCoverage}));
  if (ui.sessionState)
    ui.sessionState->add(owner,
                         std::make_unique<SessionStateEntry>(SessionStateEntry{
                             "coverage", [p] { return p->saveState(); },
                             [p](const QJsonObject& o, const std::map<ItemId, ItemId>& idMap) {
                               p->restoreState(o, idMap);
                             }}));
  // A session's coverage that no longer fits its surface is said where the workstation says
  // such things; without a main window (tests) the pane's message line shows it.
  if (auto* window = qobject_cast<QMainWindow*>(ui.mainWindow))
    QObject::connect(p, &CoveragePresenter::warning, window,
                     [window](const QString& m) { window->statusBar()->showMessage(m, 15000); });
  return presenter;
}

void arrangeCoverage(LayoutManager& lm) {
  QMainWindow* w = lm.window();
  QDockWidget *en = lm.dock(kEndoscopicPaneId), *ov = lm.dock(kOverviewPaneId),
              *cov = lm.dock(kCoveragePaneId);
  // Left to right: the endoscopic view, the overview, the coverage pane: three columns (the pane
  // stacked under the overview made the window taller than a 1366 x 768 screen with decorations,
  // and tabbed with the tools it opened behind them). The tools stay in the View menu.
  w->addDockWidget(Qt::RightDockWidgetArea, en);
  w->splitDockWidget(en, ov, Qt::Horizontal);
  w->splitDockWidget(ov, cov, Qt::Horizontal);
  lm.showOnly(QStringList{en->objectName(), ov->objectName(), cov->objectName()});
  const int W = w->width();
  w->resizeDocks({en, ov, cov}, {W * 40 / 100, W * 32 / 100, W * 28 / 100}, Qt::Horizontal);
}

}  // namespace viren
