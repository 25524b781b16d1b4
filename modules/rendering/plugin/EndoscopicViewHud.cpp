/// \file EndoscopicViewHud.cpp
/// The endoscopic view's navigation HUD: a Qt label over the GL widget (as the frame-time and
/// patient labels) with the camera's arc length along the path, the navigation mode, the
/// autopilot's speed and the next finding ahead in the travel direction (nextFindingAlongPath).
/// It follows the presenter's camera and state signals and the study's findings.
#include <QLabel>
#include <QStringList>

#include "EndoscopicView.h"
#include "NavigationPresenter.h"
#include "viren/core/Finding.h"
#include "viren/core/Study.h"

namespace viren {

void EndoscopicView::createHud() {
  hud_ = new QLabel(this);
  hud_->setObjectName("EndoHudLabel");
  hud_->setStyleSheet(
      "QLabel { color: #a0ffa0; background: rgba(0, 0, 0, 130); padding: 3px 6px; "
      "font-size: 13pt; }");
  hud_->setAttribute(Qt::WA_TransparentForMouseEvents);
  hud_->hide();
  for (auto signal : {&NavigationPresenter::cameraChanged, &NavigationPresenter::stateChanged,
                      &NavigationPresenter::pathChanged})
    connect(&nav_, signal, this, &EndoscopicView::updateHud);
  // A finding added, edited or removed changes which one is next.
  Study& study = nav_.study();
  connect(&study, &Study::itemAdded, this, &EndoscopicView::updateHud);
  connect(&study, &Study::itemRemoved, this, &EndoscopicView::updateHud);
  connect(&study, &Study::itemChanged, this, &EndoscopicView::updateHud);
  connect(&study, &Study::activeVolumeChanged, this, &EndoscopicView::updateHud);
}

bool EndoscopicView::hudVisible() const { return hudShown_ || fullScreen_; }

QString EndoscopicView::hudText() const { return hud_->text(); }

void EndoscopicView::setHudShown(bool on) {
  if (on == hudShown_) return;
  hudShown_ = on;
  updateHud();
  emit hudShownChanged(on);
}

void EndoscopicView::setFullScreenMode(bool on) {
  fullScreen_ = on;
  updateHud();
}

void EndoscopicView::updateHud() {
  if (!hudVisible()) {
    hud_->hide();
    return;
  }
  QStringList lines;
  if (!nav_.frames()) {
    lines << tr("No path to fly");
  } else {
    lines << tr("Arc length %1 of %2 mm")
                 .arg(nav_.pathPosition(), 0, 'f', 1)
                 .arg(nav_.frames()->length(), 0, 'f', 1);
    lines << tr("Mode: %1").arg(NavigationPresenter::modeName(nav_.mode()));
    lines << tr("Speed %1 mm/s, autopilot %2")
                 .arg(nav_.speed(), 0, 'f', 1)
                 .arg(nav_.autopilotRunning() ? tr("on") : tr("off"));
    const Study& study = nav_.study();
    const FindingAhead next = nextFindingAlongPath(study, study.activeVolume(), nav_.pathItem(),
                                                   nav_.pathPosition(), nav_.direction());
    if (next.finding)
      lines << tr("Finding %1 (%2) %3 mm ahead")
                   .arg(next.number)
                   .arg(QString::fromStdString(next.finding->data().category))
                   .arg(next.distanceMm, 0, 'f', 1);
    else
      lines << tr("No finding ahead");
  }
  hud_->setText(lines.join('\n'));
  hud_->adjustSize();
  // Below the patient corner (top left), which stays where the slice views have it.
  const int top = patientLabel_->isVisible() ? patientLabel_->y() + patientLabel_->height() + 6 : 6;
  hud_->move(6, top);
  hud_->show();
  hud_->raise();
}

}  // namespace viren
