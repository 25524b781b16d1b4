#include "InputLink.h"

#include <QMainWindow>
#include <QObject>
#include <QPointer>
#include <QStatusBar>

#include "NavigationPresenter.h"
#include "viren/core/Finding.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/Study.h"
#include "viren/nav/Camera.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

/// The next or previous finding along the path (NextFinding / PreviousFinding): its own camera
/// when it was marked from one, else its path point looking along the path.
void flyToFinding(NavigationPresenter& s, bool next) {
  if (!s.frames()) {
    emit s.failed(QObject::tr("Findings are flown to along a path: open or compute one first."));
    return;
  }
  const int direction = next ? s.direction() : -s.direction();
  const FindingAhead f = nextFindingAlongPath(s.study(), s.study().activeVolume(), s.pathItem(),
                                              s.pathPosition(), direction);
  if (!f.finding) {
    emit s.failed(next ? QObject::tr("There is no finding ahead on this path.")
                       : QObject::tr("There is no finding behind on this path."));
    return;
  }
  const FindingData& d = f.finding->data();
  if (d.hasCamera) {
    try {
      s.setCameraPose(nav::Camera::looking(nav::toGlm(d.camera.positionMm),
                                           nav::toGlm(d.camera.forward), nav::toGlm(d.camera.up)));
      return;
    } catch (const std::exception&) {
      // A degenerate stored pose: the finding's path point instead.
    }
  }
  s.jumpToPath(d.arcLengthMm);
}

/// Planned -> guided on path -> guided soft -> manual -> planned; a mode that cannot start yet
/// (the collision field is being computed) is refused with the presenter's message.
void nextMode(NavigationPresenter& s) {
  using M = NavigationPresenter::Mode;
  const M order[] = {M::Planned, M::GuidedOnPath, M::GuidedSoft, M::Manual};
  int i = 0;
  while (i < 4 && order[i] != s.mode()) ++i;
  s.setMode(order[(i + 1) % 4]);
}

}  // namespace

void registerInputLink(UiContext& ui, NavigationPresenter& navigation) {
  NavigationPresenter* s = &navigation;
  NavigationPosition* position = &ui.viewer.navigation();
  QObject::connect(
      position, &NavigationPosition::motionRequested, s, [s](const NavigationMotion& m) {
        if (!s->frames()) return;
        s->drive(nav::toGlm(m.translationMmPerS), nav::toGlm(m.rotationRadPerS), m.seconds);
      });
  QObject::connect(position, &NavigationPosition::actionRequested, s, [s, position](int a) {
    switch (static_cast<NavigationAction>(a)) {
      case NavigationAction::ToggleAutopilot:
        s->toggleAutopilot();
        break;
      case NavigationAction::Reverse:
        s->reverse();
        break;
      case NavigationAction::MarkFinding:
        if (!position->requestFindingAtView())
          emit s->failed(QObject::tr(
              "A finding is marked on the wall at the centre of the endoscopic view, while "
              "flying a path."));
        break;
      case NavigationAction::ResetView:
        s->lookAlongPath();
        break;
      case NavigationAction::NextFinding:
        flyToFinding(*s, true);
        break;
      case NavigationAction::PreviousFinding:
        flyToFinding(*s, false);
        break;
      case NavigationAction::ToggleMode:
        nextMode(*s);
        break;
      case NavigationAction::None:
        break;
    }
  });
  // A device held against the wall is told so in the status bar (at most once a second), not
  // in a message box each time.
  QPointer<QMainWindow> window = qobject_cast<QMainWindow*>(ui.mainWindow);
  QObject::connect(s, &NavigationPresenter::driveRefused, s, [window](const QString& why) {
    if (window) window->statusBar()->showMessage(why, 3000);
  });
  auto publishState = [s, position] {
    position->publishState(NavigationPresenter::modeName(s->mode()).toStdString(), s->speed());
  };
  QObject::connect(s, &NavigationPresenter::stateChanged, position, publishState);
  publishState();
}

}  // namespace viren
