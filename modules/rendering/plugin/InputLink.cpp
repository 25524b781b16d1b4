#include "InputLink.h"

#include <QMainWindow>
#include <QObject>
#include <QPointer>
#include <QStatusBar>
#include <cmath>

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
/// when it was marked from one, else its path point looking along the path. Returns why not
/// ("" when it flew there).
QString flyToFinding(NavigationPresenter& s, bool next) {
  const int direction = next ? s.direction() : -s.direction();
  const auto find = [&](double from) {
    return nextFindingAlongPath(s.study(), s.study().activeVolume(), s.pathItem(), from, direction);
  };
  FindingAhead f = find(s.pathPosition());
  // A finding marked from the camera keeps a pose a few mm before its wall point: standing
  // there (flown to it before), "next" means the one after it, not the same one again.
  for (int guard = 0; f.finding && guard < 1000; ++guard) {
    const FindingData& d = f.finding->data();
    if (!d.hasCamera || d.cameraArcLengthMm < 0 ||
        std::abs(d.cameraArcLengthMm - s.pathPosition()) > 0.5)
      break;
    f = find(d.arcLengthMm);
  }
  if (!f.finding)
    return next ? QObject::tr("There is no finding ahead on this path.")
                : QObject::tr("There is no finding behind on this path.");
  const FindingData& d = f.finding->data();
  if (d.hasCamera) {
    try {
      const nav::Camera pose = nav::Camera::looking(
          nav::toGlm(d.camera.positionMm), nav::toGlm(d.camera.forward), nav::toGlm(d.camera.up));
      s.setCameraPose(pose);
      if (glm::length(s.camera().position - pose.position) < 1e-3) return {};
    } catch (const std::exception&) {
      // A degenerate stored pose.
    }
    // A pose the mode refused: the finding's path point instead.
  }
  s.jumpToPath(d.arcLengthMm);
  return {};
}

/// Planned -> guided on path -> guided soft -> manual -> planned, skipping the modes that need
/// the collision field while it is not there yet (being prepared). Returns why no other mode
/// can start ("" when the mode changed).
QString nextMode(NavigationPresenter& s) {
  using M = NavigationPresenter::Mode;
  const M order[] = {M::Planned, M::GuidedOnPath, M::GuidedSoft, M::Manual};
  int i = 0;
  while (i < 4 && order[i] != s.mode()) ++i;
  for (int k = 1; k < 4; ++k) {
    const M m = order[(i + k) % 4];
    const bool needsField =
        m == M::GuidedOnPath || m == M::GuidedSoft || (m == M::Manual && s.collision());
    if (needsField && !s.prepared()) continue;
    s.setMode(m);
    return {};
  }
  return QObject::tr(
      "The other navigation modes need the lumen's collision field, which is not "
      "there yet.");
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
  // A device's refusals go to the status bar, not to the pane's message box: a button pressed
  // by mistake, or a device held against the wall (at most once a second), must not stop the
  // reading with a dialog.
  QPointer<QMainWindow> window = qobject_cast<QMainWindow*>(ui.mainWindow);
  auto tell = [window](const QString& why) {
    if (window && !why.isEmpty()) window->statusBar()->showMessage(why, 3000);
  };
  QObject::connect(position, &NavigationPosition::actionRequested, s, [s, position, tell](int a) {
    const auto action = static_cast<NavigationAction>(a);
    if (action == NavigationAction::None) return;
    if (!s->frames()) {
      tell(QObject::tr("%1: there is no path to fly; compute a centerline or open a PATH.json.")
               .arg(QString::fromStdString(navigationActionTitle(action))));
      return;
    }
    // What the commands refuse (a mode that cannot start, a pose that breaks the clearance)
    // comes as driveRefused: the status bar.
    s->asDevice([&] {
      switch (action) {
        case NavigationAction::ToggleAutopilot:
          s->toggleAutopilot();
          break;
        case NavigationAction::Reverse:
          s->reverse();
          break;
        case NavigationAction::MarkFinding:
          if (!position->requestFindingAtView())
            tell(
                QObject::tr("There is no wall at the centre of the endoscopic view to mark a "
                            "finding on."));
          break;
        case NavigationAction::ResetView:
          s->lookAlongPath();
          break;
        case NavigationAction::NextFinding:
          tell(flyToFinding(*s, true));
          break;
        case NavigationAction::PreviousFinding:
          tell(flyToFinding(*s, false));
          break;
        case NavigationAction::ToggleMode:
          tell(nextMode(*s));
          break;
        case NavigationAction::None:
          break;
      }
    });
  });
  QObject::connect(s, &NavigationPresenter::driveRefused, s, tell);
  auto publishState = [s, position] {
    position->publishState(NavigationPresenter::modeName(s->mode()).toStdString(), s->speed());
  };
  QObject::connect(s, &NavigationPresenter::stateChanged, position, publishState);
  publishState();
}

}  // namespace viren
