#include "RenderingModule.h"

#include <QCoreApplication>
#include <QDockWidget>
#include <QFileDialog>
#include <QMainWindow>
#include <QStringList>

#include "EndoscopicPane.h"
#include "EndoscopicView.h"
#include "FindingLink.h"
#include "InputLink.h"
#include "NavigationPresenter.h"
#include "NavigationSessionState.h"
#include "OverviewPane.h"
#include "UiNavigationHost.h"
#include "VideoExporter.h"
#include "viren/ui/LayoutManager.h"

namespace viren {

namespace {

/// Virtual endoscopy: the endoscopic view large on the left, the overview above the three linked
/// slice views in the middle, the tool panes tabbed on the right (the Centerline pane in front:
/// the path comes from there). Widths are shares of the window, so it fits 1366 as 1920 pixels.
void arrangeEndoscopy(LayoutManager& lm) {
  // The slice views are the core UI's panes (pane::k*); the layout only arranges them.
  const char* kSlices[3] = {pane::kAxial, pane::kCoronal, pane::kSagittal};
  QMainWindow* w = lm.window();
  QDockWidget *en = lm.dock("viren.rendering.endoscopic"),
              *ov = lm.dock("viren.rendering.overview"), *ax = lm.dock(kSlices[0]),
              *co = lm.dock(kSlices[1]), *sa = lm.dock(kSlices[2]);
  // The endoscopic view is docked first and the others are split off it, which fixes the left to
  // right order: endoscopic view, overview column, tools.
  w->addDockWidget(Qt::RightDockWidgetArea, en);
  // The tool column first, so that it spans the window's height beside the middle column.
  const QStringList tools = lm.toolPaneIds();
  QDockWidget* first = lm.tabColumn(tools, en);
  w->splitDockWidget(en, ov, Qt::Horizontal);
  w->splitDockWidget(ov, ax, Qt::Vertical);
  w->splitDockWidget(ax, co, Qt::Horizontal);
  w->splitDockWidget(co, sa, Qt::Horizontal);
  // Everything else is hidden: the preset shows only what an endoscopy session needs.
  lm.showOnly(QStringList{en->objectName(), ov->objectName(), kSlices[0], kSlices[1], kSlices[2]} +
              tools);
  // Integer percentages of the current window size: QMainWindow::resizeDocks takes pixels.
  const int W = w->width(), H = w->height();
  if (first) {
    w->resizeDocks({en, ov, first}, {W * 42 / 100, W * 38 / 100, W * 20 / 100}, Qt::Horizontal);
    // The Centerline pane in front of the tabbed tools: the path comes from there.
    if (QDockWidget* c = lm.dock("viren.pathfinding")) c->raise();
  } else {
    w->resizeDocks({en, ov}, {W * 54 / 100, W * 46 / 100}, Qt::Horizontal);
  }
  w->resizeDocks({ov, ax}, {H * 58 / 100, H * 42 / 100}, Qt::Vertical);
}

}  // namespace

RenderingModule::RenderingModule() = default;
RenderingModule::~RenderingModule() = default;

// The CLI commands need no UI: registered in initialize(), so viren-cli has them without Qt
// widgets.
void RenderingModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeRenderCommand());
  c.commands.add(name, makeFlyThroughCommand());
}

void RenderingModule::initializeUi(UiContext& ui, const std::string& name) {
  // One presenter for the whole workstation, owned by the module: both panes share it, so the
  // overview, the endoscopic view and the slice crosshair show the same camera.
  host_ = std::make_unique<UiNavigationHost>(ui);
  navigation_ = std::make_unique<NavigationPresenter>(*host_);
  // The pane factories capture the raw pointer: the module owns the presenter and only lets go of
  // it in aboutToShutdown().
  NavigationPresenter* s = navigation_.get();
  // The camera's place along the path, for the panes of other plugins (NavigationPosition.h):
  // published whenever the camera or the path changes, and moves asked for there obeyed.
  NavigationPosition* position = &ui.viewer.navigation();
  auto publish = [s, position] {
    const nav::dvec3& p = s->camera().position;
    if (s->frames()) {
      // The pose first: readers take it on changed() (a finding keeps it).
      position->publishCamera(cameraPoseOf(*s));
      position->publish(s->pathItem(), s->pathPosition(), {p.x, p.y, p.z});
    } else {
      position->clear();
    }
  };
  QObject::connect(s, &NavigationPresenter::cameraChanged, position, publish);
  QObject::connect(s, &NavigationPresenter::pathChanged, position, publish);
  QObject::connect(position, &NavigationPosition::moveRequested, s,
                   [s](qulonglong path, double sMm) {
                     // Another path of the active volume is flown first (the presenter refuses
                     // one it does not fly).
                     if (path != 0 && path != s->pathItem()) s->setPathItem(path);
                     if (path == s->pathItem() && s->frames()) s->jumpToPath(sMm);
                   });
  // Findings: M and the view's centre pick, the camera pose restored, key images (FindingLink.h).
  registerFindingLink(ui, name, *s);
  // Input devices: their motion and button actions applied, the mode published (InputLink.h).
  registerInputLink(ui, *s);
  QPointer<QWidget>* endoscopic = &endoscopicPane_;
  ui.panes.add(name,
               std::make_unique<PaneFactory>(PaneFactory{
                   "viren.rendering.endoscopic", tr("Endoscopic view"), Qt::RightDockWidgetArea,
                   [s, endoscopic](UiContext& c, QWidget* parent) -> QWidget* {
                     auto* pane = new EndoscopicPane(*s, parent);
                     pane->setIdentitySource(&c.viewer);
                     pane->view()->setKeyBindings(c.keyBindings);
                     *endoscopic = pane;
                     return pane;
                   },
                   PaneRole::View}));
  ui.panes.add(
      name,
      std::make_unique<PaneFactory>(PaneFactory{
          "viren.rendering.overview", tr("Overview"), Qt::RightDockWidgetArea,
          [s](UiContext&, QWidget* parent) -> QWidget* { return new OverviewPane(*s, parent); },
          PaneRole::View}));
  // The flight keys as rebindable commands, and their rows in Help > Keyboard Shortcuts, from
  // the table the view's key handling uses.
  registerFlightKeys(ui.keyBindings, ui.keyHelp, name, s);
  // View > Endoscopic view full screen (F11) and ... on screen... (EndoscopicFullScreen.cpp).
  registerFullScreenActions(
      ui, name, [endoscopic] { return qobject_cast<EndoscopicPane*>(endoscopic->data()); });
  // The Navigate menu's entries, without default shortcuts: the keys belong to the endoscopic view
  // while it has the focus.
  auto action = [&](const QString& text, std::function<void(UiContext&)> f) {
    ui.actions.add(name, std::make_unique<ActionEntry>(
                             ActionEntry{"Navigate", text, QKeySequence(), std::move(f)}));
  };
  action(tr("Open path..."), [s](UiContext& c) {
    const QString file = QFileDialog::getOpenFileName(c.mainWindow, tr("Open path"), QString(),
                                                      tr("Paths (*.json);;All files (*)"));
    if (!file.isEmpty()) s->openPathFile(file);
  });
  action(tr("Start or stop the autopilot"), [s](UiContext&) { s->toggleAutopilot(); });
  action(tr("Reverse direction"), [s](UiContext&) { s->reverse(); });
  action(tr("Look along the path"), [s](UiContext&) { s->lookAlongPath(); });
  action(tr("Store camera pose"), [s](UiContext&) { s->storeKeyframe(); });
  action(tr("Play keyframes"), [s](UiContext&) { s->playKeyframes(); });
  // File > Export fly-through video..., enabled while the active volume has a path.
  video_ = std::make_unique<VideoExporter>(
      ui, [s] { return s->pathItem(); }, [s] { return s->fieldOfView(); });
  VideoExporter* video = video_.get();
  ActionEntry exportVideo{"File", tr("Export fly-through video..."), QKeySequence(),
                          [video](UiContext&) { video->openDialog(); }};
  exportVideo.enabled = [video](UiContext&) { return video->canExport(); };
  ui.actions.add(name, std::make_unique<ActionEntry>(std::move(exportVideo)));
  registerNavigationState(ui, name, *s);  // the flight a session keeps
  if (ui.layoutPresets)
    ui.layoutPresets->add(name, std::make_unique<LayoutPresetEntry>(LayoutPresetEntry{
                                    "Endoscopy",
                                    {"viren.rendering.endoscopic", "viren.rendering.overview",
                                     pane::kAxial, pane::kCoronal, pane::kSagittal},
                                    arrangeEndoscopy}));
}

void RenderingModule::aboutToShutdown() {
  // The exporter refers to the UiContext (study, main window): it goes while they exist.
  video_.reset();
  // The presenter refers to the host, so it goes first.
  navigation_.reset();
  host_.reset();
}

}  // namespace viren
