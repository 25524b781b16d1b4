#include "EndoscopicView.h"

#include "viren/ui/PatientOverlay.h"
#include "viren/ui/SliceViewerModel.h"

#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <chrono>
#include <cmath>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkVolume.h>

#include "NavigationPresenter.h"
#include "WallMeasure.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {
// A coarse frame trades quality for latency while the user steers; the factors are the ones the
// architecture notes describe (ray step x4, half-resolution rays), not tuned per GPU.
constexpr double kCoarseStepFactor = 4.0;   ///< ray step while moving, in fine steps
constexpr double kCoarseImageSample = 2.0;  ///< rays every 2 pixels while moving
}  // namespace

EndoscopicView::EndoscopicView(NavigationPresenter& navigation, QWidget* parent)
    : QVTKOpenGLNativeWidget(parent), nav_(navigation) {
  setObjectName("EndoscopicView");
  // VTK's recommended OpenGL format; viren sets the same one as the default before it creates the
  // QApplication.
  setFormat(QVTKOpenGLNativeWidget::defaultFormat());
  setFocusPolicy(Qt::StrongFocus);
  // Its flight keys (arrows, Page Up/Down, Home) stay its own while it has the focus, before the
  // workstation's application-wide slice navigation shortcuts (app/workstation/Shortcuts.h).
  setProperty("viren.ownsNavigationKeys", true);
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  setRenderWindow(window_);
  volumeRenderer_ = vtkSmartPointer<vtkRenderer>::New();
  volumeRenderer_->SetBackground(0, 0, 0);
  surfaceRenderer_ = vtkSmartPointer<vtkRenderer>::New();
  surfaceRenderer_->SetBackground(0, 0, 0);
  // One camera object shared by both renderers: the surface mode and the side-by-side comparison
  // show exactly the same view without copying the camera on every frame.
  surfaceRenderer_->SetActiveCamera(volumeRenderer_->GetActiveCamera());
  window_->AddRenderer(volumeRenderer_);
  // No VTK interactor style: the keys and the mouse drive the endoscope, not VTK's camera.
  if (vtkRenderWindowInteractor* i = window_->GetInteractor()) i->SetInteractorStyle(nullptr);

  // The readout is a Qt label over the GL widget, so it shows the time of the frame under it
  // (a VTK text actor would show the previous frame's: it is part of the image it measures).
  timeLabel_ = new QLabel(this);
  timeLabel_->setObjectName("EndoFrameTimeLabel");
  timeLabel_->setStyleSheet(
      "QLabel { color: #ffff99; background: rgba(0, 0, 0, 120); padding: 2px 5px; }");
  timeLabel_->setAttribute(Qt::WA_TransparentForMouseEvents);
  timeLabel_->hide();
  // Whose images these are, in the top corners as in the slice views.
  for (QLabel** l : {&patientLabel_, &studyLabel_}) {
    *l = new QLabel(this);
    (*l)->setStyleSheet(
        "QLabel { color: #dddddd; background: rgba(0, 0, 0, 90); padding: 2px 4px; }");
    (*l)->setAttribute(Qt::WA_TransparentForMouseEvents);
    (*l)->hide();
  }
  patientLabel_->setObjectName("EndoPatientLabel");
  studyLabel_->setObjectName("EndoStudyLabel");
  studyLabel_->setAlignment(Qt::AlignRight | Qt::AlignTop);
  // The hint is a VTK text actor (not a Qt label): it takes the place of the scene and is drawn in
  // whichever renderer is visible (updateViewports).
  hint_ = vtkSmartPointer<vtkTextActor>::New();
  hint_->GetTextProperty()->SetFontSize(15);
  hint_->GetTextProperty()->SetColor(0.85, 0.85, 0.85);
  hint_->GetTextProperty()->SetJustificationToCentered();
  hint_->GetTextProperty()->SetVerticalJustificationToCentered();
  hint_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  hint_->GetPositionCoordinate()->SetValue(0.5, 0.5);
  volumeRenderer_->AddActor2D(hint_);
  createHud();

  setToolTip(
      tr("Endoscopic view: click to give it the keyboard. W/S or Up/Down forward and back, "
         "A/D or Left/Right turn, Q/E up and down, Shift+A/D sideways, Z/X roll, "
         "Page Up/Down along the path, Space autopilot, R reverse, Home look along the "
         "path, V stereo, H HUD (the keys can be rebound: Input settings); left drag turns, wheel "
         "moves; Ctrl+click two wall points to measure; Shift+click "
         "puts the crosshair on the wall."));

  // Every change that alters the image only schedules a render: several signals in one pass of the
  // event loop (a move changes the camera and the state) cost one frame.
  connect(&nav_, &NavigationPresenter::cameraChanged, this, &EndoscopicView::scheduleRender);
  connect(&nav_, &NavigationPresenter::pathChanged, this, &EndoscopicView::scheduleRender);
  connect(&nav_, &NavigationPresenter::preparingChanged, this, &EndoscopicView::scheduleRender);
  connect(&nav_, &NavigationPresenter::surfaceChanged, this, [this] {
    rebuildSurface();
    scheduleRender();
  });
  // The end of a move: the one full-quality frame of the adaptive refinement.
  connect(&nav_, &NavigationPresenter::movingChanged, this, [this](bool moving) {
    if (!moving && adaptive_ && lastCoarse_) scheduleRender();  // the full-quality frame
  });
  // And a check after every coarse frame, so the refinement never depends on the order in which
  // the rest signal and a pending render arrive.
  refineTimer_.setSingleShot(true);
  refineTimer_.setInterval(300);
  connect(&refineTimer_, &QTimer::timeout, this, [this] {
    if (!lastCoarse_) return;
    if (nav_.moving())
      refineTimer_.start();
    else
      scheduleRender();
  });
  // The active volume decides what is rendered; renderNow() notices the change and rebuilds.
  connect(&nav_.study(), &Study::activeVolumeChanged, this, &EndoscopicView::scheduleRender);
  measureActors_ = new MeasurementActors(nav_.study(), {volumeRenderer_, surfaceRenderer_}, this);
  connect(measureActors_, &MeasurementActors::changed, this, &EndoscopicView::scheduleRender);
  // Esc drops the first end of a wall ruler (before it means back to navigate).
  installEventFilter(measureActors_);
}

EndoscopicView::~EndoscopicView() = default;

void EndoscopicView::setDisplay(Display d) {
  if (d == display_) return;
  display_ = d;
  updateViewports();
  scheduleRender();
}

void EndoscopicView::setPreset(render::LumenPreset p) {
  // Stored even without a volume, so a volume built later gets the preset the user chose.
  preset_ = p;
  if (volume_) volume_->setPreset(p);
  scheduleRender();
}

render::LumenPreset EndoscopicView::preset() const { return preset_; }

void EndoscopicView::setStereo(Stereo s) {
  if (s == stereo_) return;
  stereo_ = s;
  // VTK's anaglyph and split-viewport stereo both derive the eye separation from the camera's eye
  // angle and focal distance (set in renderNow), so no second camera is needed.
  if (s == Stereo::Off) {
    window_->StereoRenderOff();
  } else {
    if (s == Stereo::Anaglyph)
      window_->SetStereoTypeToAnaglyph();
    else
      window_->SetStereoTypeToSplitViewportHorizontal();
    window_->StereoRenderOn();
  }
  emit stereoChanged(static_cast<int>(s));
  scheduleRender();
}

// As with the preset, kept for the volume that a later rebuild creates.
void EndoscopicView::setSubvolumeSize(double edgeMm) {
  subEdge_ = std::max(0.0, edgeMm);
  if (volume_) volume_->setSubvolumeSize(subEdge_);
  scheduleRender();
}

void EndoscopicView::setAdaptive(bool on) {
  adaptive_ = on;
  scheduleRender();
}

void EndoscopicView::setFrameTimeShown(bool on) {
  showTime_ = on;
  timeLabel_->setVisible(on && !timeLabel_->text().isEmpty());
}

std::int64_t EndoscopicView::voxelsSent() const { return volume_ ? volume_->voxelsSent() : 0; }

QString EndoscopicView::frameTimeText() const { return timeLabel_->text(); }

QString EndoscopicView::hintText() const {
  return hint_->GetVisibility() && hint_->GetInput() ? QString::fromUtf8(hint_->GetInput())
                                                     : QString();
}

QObject* EndoscopicView::navigationObject() const { return &nav_; }

// A new EndoscopicVolume for another volume; the prop is removed first so the renderer never
// holds a prop whose mapper refers to a dropped image.
void EndoscopicView::rebuildVolume() {
  if (volume_) volumeRenderer_->RemoveVolume(volume_->prop());
  volume_.reset();
  volumeSource_ = nav_.volume();
  if (!volumeSource_) return;
  try {
    volume_ = std::make_unique<render::EndoscopicVolume>(*volumeSource_);
  } catch (const std::exception&) {
    // An empty volume cannot be rendered: the view then shows its hint instead of failing.
    volumeSource_.reset();
    return;
  }
  volume_->setPreset(preset_);
  volume_->setSubvolumeSize(subEdge_);
  volumeRenderer_->AddVolume(volume_->prop());
}

// The presenter owns the mesh (a study item); only the mapper and actor are the view's.
void EndoscopicView::rebuildSurface() {
  if (surfaceActor_) surfaceRenderer_->RemoveActor(surfaceActor_);
  surfaceActor_ = nullptr;
  vtkSmartPointer<vtkPolyData> mesh = nav_.surface();
  if (!mesh) return;
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(mesh);
  mapper->ScalarVisibilityOff();
  surfaceActor_ = vtkSmartPointer<vtkActor>::New();
  surfaceActor_->SetMapper(mapper);
  vtkProperty* p = surfaceActor_->GetProperty();
  p->SetColor(0.90, 0.62, 0.55);  // the air preset's wall colour
  p->SetAmbient(0.2);
  p->SetDiffuse(0.75);
  p->SetSpecular(0.25);
  p->SetSpecularPower(20);
  surfaceRenderer_->AddActor(surfaceActor_);
}

void EndoscopicView::updateViewports() {
  // Surface display keeps the volume renderer in the window, only not drawn (DrawOff): the shared
  // camera and the volume prop stay set up, so switching back needs no rebuild.
  const bool hasSurface = window_->HasRenderer(surfaceRenderer_);
  switch (display_) {
    case Display::Volume:
      if (hasSurface) window_->RemoveRenderer(surfaceRenderer_);
      volumeRenderer_->SetViewport(0, 0, 1, 1);
      volumeRenderer_->DrawOn();
      break;
    case Display::Surface:
      if (!hasSurface) window_->AddRenderer(surfaceRenderer_);
      surfaceRenderer_->SetViewport(0, 0, 1, 1);
      volumeRenderer_->SetViewport(0, 0, 1, 1);
      volumeRenderer_->DrawOff();
      break;
    case Display::SideBySide:
      if (!hasSurface) window_->AddRenderer(surfaceRenderer_);
      volumeRenderer_->SetViewport(0, 0, 0.5, 1);
      surfaceRenderer_->SetViewport(0.5, 0, 1, 1);
      volumeRenderer_->DrawOn();
      break;
  }
  // The readouts stay in the renderer that is drawn.
  vtkRenderer* text = display_ == Display::Surface ? surfaceRenderer_.Get() : volumeRenderer_.Get();
  for (vtkRenderer* r : {volumeRenderer_.Get(), surfaceRenderer_.Get()}) r->RemoveActor2D(hint_);
  text->AddActor2D(hint_);
}

void EndoscopicView::scheduleRender() {
  // Coalesced: a zero-time single shot runs after the current batch of events, and a pending one
  // absorbs every further request. A hidden view (another layout) does not render at all.
  if (renderPending_) return;
  renderPending_ = true;
  QTimer::singleShot(0, this, [this] {
    renderPending_ = false;
    if (isVisible()) renderNow();
  });
}

void EndoscopicView::renderNow() {
  // The identity corner and the volume prop follow the active volume lazily, at render time,
  // instead of on every activeVolumeChanged.
  if (nav_.volume() != volumeSource_) updateIdentity();  // another volume: another patient
  if (nav_.volume() != volumeSource_) rebuildVolume();
  const bool hasPath = nav_.frames() != nullptr;
  const char* hint = nullptr;
  if (!hasPath)
    hint =
        "No path yet: compute a centerline (Centerline pane)\nor open a PATH.json (Navigate menu)";
  else if (display_ != Display::Surface && !volume_)
    hint = "No volume to render: open a study";
  else if (display_ != Display::Volume && !surfaceActor_)
    hint = nav_.preparing()    ? "Building the lumen surface..."
           : nav_.canPrepare() ? "The lumen surface is not prepared\n(Prepare navigation)"
                               : "No lumen mask for the surface mode";
  hint_->SetInput(hint ? hint : "");
  hint_->SetVisibility(hint != nullptr);
  // Without a path the camera is meaningless (at the origin): the scene is hidden behind the hint.
  if (volume_) volume_->prop()->SetVisibility(hasPath);
  if (surfaceActor_) surfaceActor_->SetVisibility(hasPath);

  // Coarse only while the presenter says the camera moves; the rest timer then asks for the fine
  // frame. With adaptive refinement off every frame is fine.
  const bool coarse = adaptive_ && nav_.moving();
  if (volume_) {
    volume_->setSampleDistance(coarse ? kCoarseStepFactor * volume_->fineSampleDistance() : 0);
    volume_->mapper()->SetImageSampleDistance(coarse ? kCoarseImageSample : 1.0);
    if (hasPath) volume_->followCamera(nav_.camera().position);
  }
  // In device pixels: on a high-DPI screen the GL framebuffer is that large, and the aspect ratio
  // passed to the overview's frustum must be that of the image really drawn.
  const int w = std::max(1, static_cast<int>(width() * devicePixelRatioF()));
  const int h = std::max(1, static_cast<int>(height() * devicePixelRatioF()));
  nav_.setAspect(display_ == Display::SideBySide ? 0.5 * w / h : static_cast<double>(w) / h);
  vtkCamera* cam = volumeRenderer_->GetActiveCamera();
  render::placeCamera(cam, nav_.camera(), nav_.fieldOfView());
  cam->SetEyeAngle(3.0);  // with the focal point 20 mm ahead: about 1 mm between the eyes

  // WaitForCompletion makes the time include the GPU's work (glFinish), not only the submission of
  // the draw calls; the label shows the time of the frame it sits on.
  const auto t0 = std::chrono::steady_clock::now();
  window_->Render();
  window_->WaitForCompletion();
  lastSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  lastCoarse_ = coarse;
  if (coarse) refineTimer_.start();
  ++frames_;
  if (hasPath) {
    QString t = QString("%1 %2 ms (%3 fps)")
                    .arg(coarse ? "moving, coarse" : "full quality")
                    .arg(lastSeconds_ * 1000, 0, 'f', 1)
                    .arg(1.0 / std::max(lastSeconds_, 1e-6), 0, 'f', 1);
    if (volume_ && subEdge_ > 0)
      t += QString("  subvolume %1 Mvoxels").arg(volume_->voxelsSent() / 1e6, 0, 'f', 1);
    timeLabel_->setText(t);
    timeLabel_->adjustSize();
    timeLabel_->move(6, height() - timeLabel_->height() - 6);
    timeLabel_->setVisible(showTime_);
  } else {
    timeLabel_->clear();
    timeLabel_->hide();
  }
  emit frameRendered(lastSeconds_, coarse);
}

void EndoscopicView::setIdentitySource(const SliceViewerModel* viewer) {
  identity_ = viewer;
  if (viewer)
    connect(viewer, &SliceViewerModel::displayChanged, this, &EndoscopicView::updateIdentity);
  updateIdentity();
}

void EndoscopicView::updateIdentity() {
  const std::shared_ptr<const Volume> v = nav_.volume();
  const CornerText t =
      v ? patientCornerText(v->metadata(), identity_ && identity_->anonymized()) : CornerText{};
  patientLabel_->setText(t.topLeft.join('\n'));
  studyLabel_->setText(t.topRight.join('\n'));
  patientLabel_->setVisible(!t.topLeft.isEmpty());
  studyLabel_->setVisible(!t.topRight.isEmpty());
  placeIdentity();
}

void EndoscopicView::placeIdentity() {
  patientLabel_->adjustSize();
  studyLabel_->adjustSize();
  patientLabel_->move(6, 6);
  studyLabel_->move(width() - studyLabel_->width() - 6, 6);
  updateHud();  // below the patient corner
}

void EndoscopicView::resizeEvent(QResizeEvent* e) {
  QVTKOpenGLNativeWidget::resizeEvent(e);
  timeLabel_->move(6, height() - timeLabel_->height() - 6);
  placeIdentity();
  scheduleRender();
}

void EndoscopicView::mousePressEvent(QMouseEvent* e) {
  // Clicking gives the view the keyboard, so the navigation keys work right after a click.
  setFocus(Qt::MouseFocusReason);
  if (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ControlModifier)) {
    measureClick(e->pos());
  } else if (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier)) {
    // The crosshair on the wall point: the slices show it, a path end can be set there.
    if (const std::optional<Vec3> p = pickWall(e->pos())) nav_.setCrosshairAt(*p);
  } else if (e->button() == Qt::LeftButton) {
    dragging_ = true;
    dragFrom_ = e->pos();
  }
  e->accept();
}

void EndoscopicView::mouseMoveEvent(QMouseEvent* e) {
  if (!dragging_) return;
  const QPoint d = e->pos() - dragFrom_;
  dragFrom_ = e->pos();
  // Radians per pixel so that the image follows the mouse (vertical field over the height).
  const double radPerPixel = nav_.fieldOfView() * M_PI / 180 / std::max(1, height());
  nav_.turn(d.x() * radPerPixel, d.y() * radPerPixel);
  e->accept();
}

void EndoscopicView::mouseReleaseEvent(QMouseEvent* e) {
  dragging_ = false;
  e->accept();
}

void EndoscopicView::wheelEvent(QWheelEvent* e) {
  // One wheel notch is 120 units of angleDelta; each notch moves 2 mm along the view.
  const double steps = e->angleDelta().y() / 120.0;
  nav_.moveLocal({0, 0, 2.0 * steps});
  e->accept();
}

}  // namespace viren
