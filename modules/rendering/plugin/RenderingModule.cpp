#include "RenderingModule.h"

#include <QFileDialog>

#include "EndoscopicPane.h"
#include "NavigationSession.h"
#include "OverviewPane.h"

namespace viren {

RenderingModule::RenderingModule() = default;
RenderingModule::~RenderingModule() = default;

void RenderingModule::initialize(ModuleContext& c, const std::string& name) {
  c.commands.add(name, makeRenderCommand());
  c.commands.add(name, makeFlyThroughCommand());
}

void RenderingModule::initializeUi(UiContext& ui, const std::string& name) {
  session_ = std::make_unique<NavigationSession>(ui);
  NavigationSession* s = session_.get();
  ui.panes.add(name, std::make_unique<PaneFactory>(PaneFactory{
                         "viren.rendering.endoscopic", tr("Endoscopic view"),
                         Qt::RightDockWidgetArea, [s](UiContext&, QWidget* parent) -> QWidget* {
                           return new EndoscopicPane(*s, parent);
                         }}));
  ui.panes.add(
      name,
      std::make_unique<PaneFactory>(PaneFactory{
          "viren.rendering.overview", tr("Overview"), Qt::RightDockWidgetArea,
          [s](UiContext&, QWidget* parent) -> QWidget* { return new OverviewPane(*s, parent); }}));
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
}

void RenderingModule::aboutToShutdown() { session_.reset(); }

}  // namespace viren
