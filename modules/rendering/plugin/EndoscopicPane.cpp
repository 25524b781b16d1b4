#include "EndoscopicPane.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>

#include "EndoscopicView.h"
#include "NavigationPresenter.h"
#include "viren/ui/FormWidgets.h"
#include "viren/ui/JobProgressBar.h"

namespace viren {

// The position slider counts tenths of a millimetre: QSlider is integer-valued, and 0.1 mm is
// finer than any step a user can drag.
namespace {
constexpr int kSliderStepsPerMm = 10;
}

EndoscopicPane::EndoscopicPane(NavigationPresenter& navigation, QWidget* parent)
    : QWidget(parent), s_(navigation) {
  setObjectName("EndoscopicPane");
  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(4, 4, 4, 4);
  top->setSpacing(4);

  addPathRows(top);
  addAutopilotRows(top);
  addPreparationRow(top);
  view_ = new EndoscopicView(s_, this);
  top->addWidget(view_, 1);

  addViewOptions(top);
  addKeyframeRow(top);

  // The pane holds no navigation state of its own: every control is refreshed from the presenter
  // on its signals, so changes made by keys, the overview or a script show here too.
  connect(&s_, &NavigationPresenter::stateChanged, this, &EndoscopicPane::syncFromNavigation);
  connect(&s_, &NavigationPresenter::pathChanged, this, &EndoscopicPane::syncFromNavigation);
  connect(&s_, &NavigationPresenter::clearanceChanged, this, &EndoscopicPane::syncFromNavigation);
  connect(&s_, &NavigationPresenter::cameraChanged, this, &EndoscopicPane::syncPosition);
  connect(&s_, &NavigationPresenter::failed, this, &EndoscopicPane::showError);
  syncFromNavigation();
}

/// The path chooser, Open... and the navigation mode with collision.
void EndoscopicPane::addPathRows(QVBoxLayout* top) {
  // Path and navigation mode.
  auto* row1 = new QHBoxLayout;
  path_ = new QComboBox;
  path_->setObjectName("EndoPath");
  path_->setToolTip(tr("The path to fly along (computed centerlines and opened PATH.json files)"));
  auto* open = new QPushButton(tr("Open..."));
  open->setObjectName("EndoOpenPath");
  open->setToolTip(tr("Open a PATH.json written by viren-cli centerline"));
  mode_ = new QComboBox;
  mode_->setObjectName("EndoMode");
  // The combo's item data is the NavigationMode's integer value (Planned = 0 .. Manual = 3).
  for (int m = 0; m < 4; ++m)
    mode_->addItem(NavigationPresenter::modeName(static_cast<NavigationPresenter::Mode>(m)), m);
  mode_->setToolTip(
      tr("Planned: on the path, autopilot. Guided: on the path, or pulled to it "
         "while the walls push (the camera never leaves the lumen). Manual: free "
         "flight, collision optional."));
  collision_ = new QCheckBox(tr("Collision"));
  collision_->setObjectName("EndoCollision");
  collision_->setToolTip(tr("Manual flight: stop at the wall instead of passing through it"));
  row1->addWidget(new QLabel(tr("Path")));
  row1->addWidget(path_, 1);
  row1->addWidget(open);
  top->addLayout(row1);
  auto* rowMode = new QHBoxLayout;
  rowMode->addWidget(mode_, 1);
  rowMode->addWidget(collision_);
  top->addLayout(rowMode);

  // activated, not currentIndexChanged: only a user's choice reaches the presenter, never the
  // combo's own repopulation in syncFromNavigation().
  connect(path_, QOverload<int>::of(&QComboBox::activated), this,
          [this](int i) { s_.setPathItem(path_->itemData(i).toULongLong()); });
  connect(open, &QPushButton::clicked, this, &EndoscopicPane::openPath);
  connect(mode_, QOverload<int>::of(&QComboBox::activated), this, [this](int i) {
    s_.setMode(static_cast<NavigationPresenter::Mode>(mode_->itemData(i).toInt()));
    // Back to the view so the navigation keys work at once after choosing a mode.
    view_->setFocus();
  });
  // syncing_ keeps the pane's own refresh from echoing a value back as a command.
  connect(collision_, &QCheckBox::toggled, this, [this](bool on) {
    if (!syncing_) s_.setCollision(on);
  });
}

/// Steps, play / pause, reverse, speed and the position along the path.
void EndoscopicPane::addAutopilotRows(QVBoxLayout* top) {
  // Autopilot and position.
  auto* row2 = new QHBoxLayout;
  auto* back = new QPushButton(tr("<<"));
  back->setObjectName("EndoStepBack");
  back->setToolTip(tr("Back along the path by 5 mm (Page Down)"));
  play_ = new QPushButton(tr("Play"));
  play_->setObjectName("EndoPlay");
  play_->setToolTip(tr("Start or stop the autopilot (Space)"));
  auto* fwd = new QPushButton(tr(">>"));
  fwd->setObjectName("EndoStepForward");
  fwd->setToolTip(tr("On along the path by 5 mm (Page Up)"));
  reverse_ = new QPushButton(tr("Reverse"));
  reverse_->setObjectName("EndoReverse");
  reverse_->setToolTip(tr("Reverse the direction along the path (R)"));
  // The same limits as NavigationController::kMinSpeed / kMaxSpeed.
  speed_ = doubleSpinBox(0.5, 200, s_.speed(), 1, tr(" mm/s"), 1);
  speed_->setObjectName("EndoSpeed");
  speed_->setToolTip(tr("Autopilot speed"));
  position_ = new QSlider(Qt::Horizontal);
  position_->setObjectName("EndoPosition");
  position_->setToolTip(tr("Position along the path"));
  positionLabel_ = new QLabel;
  positionLabel_->setObjectName("EndoPositionLabel");
  positionLabel_->setMinimumWidth(120);
  for (QWidget* w :
       {static_cast<QWidget*>(back), static_cast<QWidget*>(play_), static_cast<QWidget*>(fwd),
        static_cast<QWidget*>(reverse_), static_cast<QWidget*>(speed_)})
    row2->addWidget(w);
  top->addLayout(row2);
  auto* rowPos = new QHBoxLayout;
  rowPos->addWidget(position_, 1);
  rowPos->addWidget(positionLabel_);
  top->addLayout(rowPos);

  connect(play_, &QPushButton::clicked, this, [this] {
    s_.toggleAutopilot();
    view_->setFocus();
  });
  // 5 mm, the view's Page Up / Page Down step without Shift, so the buttons and keys agree.
  connect(back, &QPushButton::clicked, this, [this] { s_.stepAlongPath(-5); });
  connect(fwd, &QPushButton::clicked, this, [this] { s_.stepAlongPath(5); });
  connect(reverse_, &QPushButton::clicked, this, [this] { s_.reverse(); });
  connect(speed_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, [this](double v) {
    if (!syncing_) s_.setSpeed(v);
  });
  // sliderMoved (a drag), not valueChanged: syncPosition() setting the value as the camera moves
  // must not turn into a jump back to where the slider was.
  connect(position_, &QSlider::sliderMoved, this,
          [this](int v) { s_.jumpToPath(static_cast<double>(v) / kSliderStepsPerMm); });
}

/// The navigation's preparation (collision field, surface) with its progress and cancel.
void EndoscopicPane::addPreparationRow(QVBoxLayout* top) {
  // The navigation's preparation (collision field, surface) with its progress and cancel.
  prepRow_ = new QWidget;
  auto* prep = new QHBoxLayout(prepRow_);
  prep->setContentsMargins(0, 0, 0, 0);
  prepLabel_ = new QLabel(tr("Preparing navigation"));
  prepBar_ = new QProgressBar;
  prepBar_->setObjectName("EndoPrepProgress");
  styleJobProgressBar(prepBar_);
  auto* cancelPrep = new QPushButton(tr("Cancel"));
  cancelPrep->setObjectName("EndoPrepCancel");
  retryPrep_ = new QPushButton(tr("Prepare navigation"));
  retryPrep_->setObjectName("EndoPrepRetry");
  retryPrep_->setToolTip(tr("Compute the collision field and the lumen surface again"));
  prep->addWidget(prepLabel_);
  prep->addWidget(prepBar_, 1);
  prep->addWidget(cancelPrep);
  prep->addWidget(retryPrep_);
  top->addWidget(prepRow_);
  connect(cancelPrep, &QPushButton::clicked, this, [this] { s_.cancelPreparation(); });
  connect(retryPrep_, &QPushButton::clicked, this, [this] { s_.prepare(); });
  // The row's visibility depends on the preparation state, so a start or an end refreshes it all.
  connect(&s_, &NavigationPresenter::preparingChanged, this, &EndoscopicPane::syncFromNavigation);
  connect(&s_, &NavigationPresenter::preparationProgress, this, [this](double f, const QString& m) {
    showJobFraction(prepBar_, f, s_.preparationBusy());  // busy: a stage without a fraction
    prepLabel_->setText(m.isEmpty() ? tr("Preparing navigation") : m);
  });
}

/// Display, preset, field of view, stereo, subvolume, refinement, frame time, slices follow.
void EndoscopicPane::addViewOptions(QVBoxLayout* top) {
  // View options.
  auto* opts = new QGridLayout;
  display_ = new QComboBox;
  display_->setObjectName("EndoDisplay");
  display_->addItems({tr("Volume rendering"), tr("Surface rendering"), tr("Volume | surface")});
  display_->setMinimumContentsLength(10);
  display_->setToolTip(tr("Direct volume rendering, the segmented surface, or both side by side"));
  preset_ = new QComboBox;
  preset_->setObjectName("EndoPreset");
  preset_->addItems({tr("Air-filled lumen"), tr("Contrast-filled lumen")});
  preset_->setToolTip(
      tr("Transfer function: air-filled lumen (colon, airway: air transparent) or "
         "contrast-filled lumen (aorta: bright blood transparent)"));
  fov_ = new QSpinBox;
  fov_->setObjectName("EndoFov");
  fov_->setRange(30, 140);
  fov_->setValue(static_cast<int>(s_.fieldOfView()));
  fov_->setSuffix(tr(" deg"));
  fov_->setToolTip(tr("Vertical field of view"));
  stereo_ = new QComboBox;
  stereo_->setObjectName("EndoStereo");
  stereo_->addItems({tr("Mono"), tr("Stereo: anaglyph"), tr("Stereo: side by side")});
  subvolume_ = doubleSpinBox(0, 1000, 0, 20, tr(" mm"));
  subvolume_->setObjectName("EndoSubvolume");
  subvolume_->setSpecialValueText(tr("whole volume"));
  subvolume_->setToolTip(
      tr("Send only a cube of this edge around the camera to the GPU (0: the "
         "whole volume); it follows the camera"));
  adaptive_ = new QCheckBox(tr("Coarse while moving"));
  adaptive_->setObjectName("EndoAdaptive");
  adaptive_->setChecked(true);
  adaptive_->setToolTip(
      tr("Adaptive refinement: coarse rays while the camera moves, full "
         "quality once it rests"));
  frameTime_ = new QCheckBox(tr("Frame time"));
  frameTime_->setObjectName("EndoFrameTime");
  frameTime_->setChecked(true);
  follow_ = new QCheckBox(tr("Slices follow"));
  follow_->setObjectName("EndoFollow");
  follow_->setChecked(s_.followSlices());
  follow_->setToolTip(tr("The slice views' crosshair follows the camera"));
  opts->addWidget(display_, 0, 0, 1, 2);
  opts->addWidget(preset_, 0, 2, 1, 2);
  opts->addWidget(new QLabel(tr("FOV")), 1, 0, Qt::AlignRight);
  opts->addWidget(fov_, 1, 1);
  opts->addWidget(stereo_, 1, 2, 1, 2);
  opts->addWidget(new QLabel(tr("Subvolume")), 2, 0, Qt::AlignRight);
  opts->addWidget(subvolume_, 2, 1);
  opts->addWidget(adaptive_, 2, 2, 1, 2);
  hud_ = new QCheckBox(tr("HUD"));
  hud_->setObjectName("EndoHud");
  hud_->setToolTip(
      tr("The navigation HUD over the view (arc length, mode, speed, next finding; always on "
         "in full screen, F11); key H"));
  opts->addWidget(hud_, 3, 0);
  opts->addWidget(frameTime_, 3, 1);
  opts->addWidget(follow_, 3, 2, 1, 2);
  opts->setColumnStretch(1, 1);
  opts->setColumnStretch(3, 1);
  top->addLayout(opts);

  // The combo indices follow the order of EndoscopicView::Display and Stereo, cast directly.
  connect(display_, QOverload<int>::of(&QComboBox::activated), this,
          [this](int i) { view_->setDisplay(static_cast<EndoscopicView::Display>(i)); });
  connect(preset_, QOverload<int>::of(&QComboBox::activated), this, [this](int i) {
    view_->setPreset(i == 0 ? render::LumenPreset::Air : render::LumenPreset::Contrast);
  });
  connect(fov_, QOverload<int>::of(&QSpinBox::valueChanged), this, [this](int v) {
    if (!syncing_) s_.setFieldOfView(v);
  });
  connect(stereo_, QOverload<int>::of(&QComboBox::activated), this,
          [this](int i) { view_->setStereo(static_cast<EndoscopicView::Stereo>(i)); });
  // The view's own keys (V, H) change these too.
  connect(view_, &EndoscopicView::stereoChanged, stereo_, &QComboBox::setCurrentIndex);
  connect(hud_, &QCheckBox::toggled, view_, &EndoscopicView::setHudShown);
  connect(view_, &EndoscopicView::hudShownChanged, hud_, &QCheckBox::setChecked);
  connect(subvolume_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
          [this](double v) { view_->setSubvolumeSize(v); });
  // These two options are the view's alone (no other pane shares them), so they bypass the
  // presenter.
  connect(adaptive_, &QCheckBox::toggled, view_, &EndoscopicView::setAdaptive);
  connect(frameTime_, &QCheckBox::toggled, view_, &EndoscopicView::setFrameTimeShown);
  connect(follow_, &QCheckBox::toggled, this, [this](bool on) { s_.setFollowSlices(on); });
}

/// Store pose, play and clear the keyframes.
void EndoscopicPane::addKeyframeRow(QVBoxLayout* top) {
  // Keyframes.
  auto* row4 = new QHBoxLayout;
  auto* store = new QPushButton(tr("Store pose"));
  store->setObjectName("EndoStoreKey");
  store->setToolTip(tr("Store the camera pose as a keyframe"));
  playKeys_ = new QPushButton(tr("Play"));
  playKeys_->setObjectName("EndoPlayKeys");
  playKeys_->setToolTip(tr("Fly smoothly through the stored poses (2 s from one to the next)"));
  auto* clear = new QPushButton(tr("Clear"));
  clear->setObjectName("EndoClearKeys");
  keyLabel_ = new QLabel;
  keyLabel_->setObjectName("EndoKeyLabel");
  row4->addWidget(new QLabel(tr("Keyframes")));
  row4->addWidget(store);
  row4->addWidget(playKeys_);
  row4->addWidget(clear);
  row4->addWidget(keyLabel_, 1);
  top->addLayout(row4);

  connect(store, &QPushButton::clicked, this, [this] { s_.storeKeyframe(); });
  connect(playKeys_, &QPushButton::clicked, this, [this] {
    // One button toggles: a running playback is stopped like the autopilot (the mode takes over
    // from the pose reached).
    if (s_.playingKeyframes())
      s_.stopAutopilot();
    else if (!s_.playKeyframes())
      showError(tr("Store at least two poses first (Store pose)."));
  });
  connect(clear, &QPushButton::clicked, this, [this] { s_.clearKeyframes(); });
}

void EndoscopicPane::syncFromNavigation() {
  syncing_ = true;
  // Rebuilt every time: the path list changes with the active volume and the study's items, and a
  // few entries cost nothing. The repopulation emits no activated().
  path_->clear();
  for (const auto& c : s_.pathChoices())
    path_->addItem(c.name, QVariant::fromValue<qulonglong>(c.id));
  if (path_->count() == 0) path_->addItem(tr("(no path)"), QVariant::fromValue<qulonglong>(0));
  const int pi = path_->findData(QVariant::fromValue<qulonglong>(s_.pathItem()));
  path_->setCurrentIndex(pi < 0 ? 0 : pi);
  mode_->setCurrentIndex(mode_->findData(static_cast<int>(s_.mode())));
  const bool field = s_.clearance() != nullptr;
  collision_->setChecked(s_.collision());
  // Collision may be switched off without a field; switching it on without one is refused by the
  // presenter with a message, and this refresh then unchecks the box again.
  collision_->setEnabled(s_.frames() != nullptr);  // off works without a field; on asks for it
  const bool has = s_.frames() != nullptr;
  for (QWidget* w : std::initializer_list<QWidget*>{mode_, play_, reverse_, position_, speed_})
    w->setEnabled(has);
  play_->setText(s_.autopilotRunning() ? tr("Pause") : tr("Play"));
  speed_->setValue(s_.speed());
  fov_->setValue(static_cast<int>(std::lround(s_.fieldOfView())));
  follow_->setChecked(s_.followSlices());
  // The slider's range follows the path's length, in tenths of a millimetre.
  if (has)
    position_->setRange(0,
                        static_cast<int>(std::lround(s_.frames()->length() * kSliderStepsPerMm)));
  keyLabel_->setText(tr("%n stored", "", static_cast<int>(s_.keyframes().size())));
  playKeys_->setText(s_.playingKeyframes() ? tr("Stop") : tr("Play"));
  QString tip =
      tr("Planned: on the path, autopilot. Guided: on the path, or pulled to it while "
         "the walls push (the camera never leaves the lumen). Manual: free flight.");
  if (has && !field)
    tip += s_.preparing()    ? tr("\nThe collision field is being computed.")
           : s_.canPrepare() ? tr("\nThe navigation is not prepared.")
                             : tr("\nGuided modes need a lumen mask (label map); there is none.");
  mode_->setToolTip(tip);
  // The preparation row: progress while it runs, the retry button when it was canceled or failed.
  const bool unprepared = has && s_.canPrepare() && !field;
  prepRow_->setVisible(s_.preparing() || unprepared);
  prepBar_->setVisible(s_.preparing());
  prepRow_->findChild<QPushButton*>("EndoPrepCancel")->setVisible(s_.preparing());
  retryPrep_->setVisible(!s_.preparing() && unprepared);
  if (!s_.preparing() && unprepared)
    prepLabel_->setText(tr("Navigation not prepared (guided modes need it)"));
  syncing_ = false;
  syncPosition();
}

void EndoscopicPane::syncPosition() {
  if (!s_.frames()) {
    positionLabel_->setText(tr("no path"));
    return;
  }
  // Not while the user drags: the camera follows the slider then, not the other way round.
  if (!position_->isSliderDown())
    position_->setValue(static_cast<int>(std::lround(s_.pathPosition() * kSliderStepsPerMm)));
  // The wall distance is the clearance at the camera once the field exists, else the path's own
  // radius at its nearest point; 0 means unknown and is left out.
  const double r = s_.radiusAtCamera();
  positionLabel_->setText(
      tr("%1 / %2 mm%3%4")
          .arg(s_.pathPosition(), 0, 'f', 1)
          .arg(s_.frames()->length(), 0, 'f', 1)
          .arg(s_.direction() > 0 ? QString::fromUtf8(" \u2192") : QString::fromUtf8(" \u2190"))
          .arg(r > 0 ? tr(", wall %1 mm").arg(r, 0, 'f', 1) : QString()));
  // Only on a change: syncPosition runs on every camera move, and setText relayouts the button.
  if (play_->text() != (s_.autopilotRunning() ? tr("Pause") : tr("Play")))
    play_->setText(s_.autopilotRunning() ? tr("Pause") : tr("Play"));
}

void EndoscopicPane::openPath() {
  const QString file = QFileDialog::getOpenFileName(this, tr("Open path"), QString(),
                                                    tr("Paths (*.json);;All files (*)"));
  if (!file.isEmpty()) s_.openPathFile(file);
}

void EndoscopicPane::showError(const QString& message) {
  // One box at a time: a new message replaces the previous one rather than stacking up dialogs.
  if (errorBox_) errorBox_->deleteLater();
  // Over the full-screen window while the view is there (the pane is hidden behind it then).
  QWidget* parent = fullScreen_ ? fullScreen_.data() : static_cast<QWidget*>(this);
  errorBox_ = new QMessageBox(QMessageBox::Warning, tr("Endoscopic view"), message, QMessageBox::Ok,
                              parent);
  errorBox_->setObjectName("EndoErrorBox");
  errorBox_->setAttribute(Qt::WA_DeleteOnClose);
  errorBox_->open();  // not exec(): the autopilot and jobs carry on
}

void EndoscopicPane::setIdentitySource(const SliceViewerModel* viewer) {
  view_->setIdentitySource(viewer);
}

}  // namespace viren
