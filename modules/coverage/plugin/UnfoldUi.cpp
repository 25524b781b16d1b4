#include "UnfoldUi.h"

#include <QDockWidget>
#include <QMainWindow>

#include "UnfoldPane.h"
#include "UnfoldPresenter.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {
// The rendering plugin's panes (plugins do not include each other: their ids are the contract).
constexpr const char* kEndoscopicId = "viren.rendering.endoscopic";
constexpr const char* kOverviewId = "viren.rendering.overview";
}  // namespace

std::unique_ptr<UnfoldPresenter> registerUnfoldPanes(UiContext& ui, const std::string& owner) {
  auto presenter = std::make_unique<UnfoldPresenter>(ui.study, ui.viewer.navigation());
  UnfoldPresenter* p = presenter.get();
  ui.panes.add(
      owner,
      std::make_unique<PaneFactory>(PaneFactory{
          kUnfoldedPaneId, QObject::tr("Unfolded"), Qt::RightDockWidgetArea,
          [p](UiContext&, QWidget* parent) -> QWidget* { return new UnfoldedPane(*p, parent); },
          PaneRole::View}));
  ui.panes.add(
      owner,
      std::make_unique<PaneFactory>(PaneFactory{
          kUnfoldCubePaneId, QObject::tr("Unfolded cube"), Qt::RightDockWidgetArea,
          [p](UiContext&, QWidget* parent) -> QWidget* { return new UnfoldCubePane(*p, parent); },
          PaneRole::View}));
  if (ui.layoutPresets)
    ui.layoutPresets->add(owner,
                          std::make_unique<LayoutPresetEntry>(LayoutPresetEntry{
                              "Unfolded",
                              {kUnfoldedPaneId, kUnfoldCubePaneId, kEndoscopicId, kOverviewId},
                              arrangeUnfolded}));
  return presenter;
}

void arrangeUnfolded(LayoutManager& lm) {
  QMainWindow* w = lm.window();
  QDockWidget *unfolded = lm.dock(kUnfoldedPaneId), *cube = lm.dock(kUnfoldCubePaneId),
              *endo = lm.dock(kEndoscopicId), *overview = lm.dock(kOverviewId);
  const QStringList tools = lm.toolPaneIds();
  const QStringList shown = QStringList{unfolded->objectName(), cube->objectName(),
                                        endo->objectName(), overview->objectName()} +
                            tools;
  // What this layout does not show is hidden first (as the Vessel analysis preset does), so
  // views of the previous layout do not share the height of the docks below.
  for (const QString& id : lm.paneIds())
    if (!shown.contains(id)) lm.dock(id)->hide();
  w->addDockWidget(Qt::RightDockWidgetArea, unfolded);
  QDockWidget* first = lm.tabColumn(tools, unfolded);
  w->splitDockWidget(unfolded, endo, Qt::Horizontal);
  w->splitDockWidget(endo, cube, Qt::Vertical);
  w->splitDockWidget(endo, overview, Qt::Horizontal);
  lm.showOnly(shown);
  const int W = w->width(), H = w->height();
  if (first)
    w->resizeDocks({unfolded, endo, overview, first},
                   {W * 26 / 100, W * 30 / 100, W * 26 / 100, W * 18 / 100}, Qt::Horizontal);
  else
    w->resizeDocks({unfolded, endo, overview}, {W * 32 / 100, W * 36 / 100, W * 32 / 100},
                   Qt::Horizontal);
  w->resizeDocks({endo, cube}, {H * 55 / 100, H * 45 / 100}, Qt::Vertical);
}

}  // namespace viren
