#include "CoverageUi.h"

#include <QMainWindow>
#include <QStatusBar>

#include "CoveragePane.h"
#include "CoveragePresenter.h"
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
          PaneRole::Tool}));
  ui.actions.add(owner,
                 std::make_unique<ActionEntry>(ActionEntry{
                     "Navigate", QObject::tr("Automatic fly-through coverage..."), QKeySequence(),
                     [p](UiContext& c) { askAndRunFlight(*p, c.mainWindow); },
                     [p](UiContext&) { return p->ready() && !p->flightRunning(); }}));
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

}  // namespace viren
