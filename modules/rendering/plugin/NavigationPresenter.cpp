/// \file NavigationPresenter.cpp
/// The Qt side of the navigation: study signals, the preparation job (collision field, and the
/// lumen and surface items a path lacks), the tick timer, and the controller's changes as
/// signals.
#include "NavigationPresenter.h"

#include <QFileInfo>
#include <algorithm>
#include <cmath>

#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/path/Centerline.h"
#include "viren/path/CenterlineParameters.h"
#include "viren/surface/Surface.h"

namespace viren {

namespace {
constexpr int kTickMs = 16;   ///< autopilot tick (the view renders as fast as it can)
constexpr int kRestMs = 250;  ///< no move for this long: the camera rests

// Single precision is what QVector3D holds; the loss (about 1e-7 relative) is irrelevant for the
// properties it serves (tests, scripting), the camera itself stays in double.
QVector3D qt(const nav::dvec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}
}  // namespace

/// What the preparation job made (what the path already had stays null).
struct NavigationPresenter::Prepared {
  std::shared_ptr<const Volume> lumen;  ///< prepared here from the mask
  std::shared_ptr<const nav::Clearance> clearance;
  surface::SurfaceResult surface;  ///< extracted here (mesh null when the path had one)
  LumenParameters parameters;
};

NavigationPresenter::NavigationPresenter(NavigationHost& host) : host_(host) {
  // Both timers live in the GUI thread and are members, so they stop with the presenter; the tick
  // timer only runs while the controller wants ticks (syncTimer).
  timer_.setInterval(kTickMs);
  connect(&timer_, &QTimer::timeout, this, &NavigationPresenter::tick);
  restTimer_.setSingleShot(true);
  restTimer_.setInterval(kRestMs);
  // The rest timer is restarted by every move; when it finally fires the camera has rested for
  // kRestMs and the endoscopic view may render its full-quality frame.
  connect(&restTimer_, &QTimer::timeout, this, [this] {
    if (timer_.isActive()) {  // the autopilot still runs
      restTimer_.start();
      return;
    }
    moving_ = false;
    emit movingChanged(false);
  });
  // The controller knows no Qt: its plain callbacks are turned into the presenter's signals here.
  // A state change may start or stop the autopilot, hence syncTimer() before the signal.
  nav::NavigationController::Listener l;
  l.cameraChanged = [this] { onCameraChanged(); };
  l.stateChanged = [this] {
    syncTimer();
    emit stateChanged();
  };
  l.failed = [this](const std::string& m) {
    if (driving_)
      emit driveRefused(QString::fromStdString(m));
    else
      emit failed(QString::fromStdString(m));
  };
  controller_.setListener(std::move(l));
  connectStudy();
}

NavigationPresenter::~NavigationPresenter() = default;

// The presenter follows the study rather than being told by the panes: a path published by the
// Centerline pane, an undo, or a script all arrive through the same signals.
void NavigationPresenter::connectStudy() {
  Study& st = study();
  connect(&st, &Study::itemAdded, this, [this](ItemId id) {
    Study& s = study();
    if (s.itemAs<PathItem>(id)) {
      // Until the user picks a path explicitly, the newest path of the active volume is flown.
      if (!pathChosen_ && flies(id)) {
        pathId_ = id;
        rebuildFromPath();
      } else {
        emit stateChanged();  // the list of paths changed
      }
    } else if (s.itemAs<LabelMapItem>(id) && path_ && !lumen_ && !mask_) {
      // A label map that arrives after a path without a lumen becomes its mask.
      mask_ = maskForLumen(maskId_);
      if (mask_) startBackgroundWork();
      emit stateChanged();
    }
  });
  // publishing_ marks the presenter's own update of the path's item ids (adopt()), which must not
  // restart the preparation it just finished.
  connect(&st, &Study::itemChanged, this, [this](ItemId id) {
    if (id == pathId_ && !publishing_) rebuildFromPath();
  });
  connect(&st, &Study::itemRemoved, this, [this](ItemId id) {
    if (id != pathId_) {
      emit stateChanged();
      return;
    }
    // The path flown went away (delete or undo): fall back to the newest remaining one, or to none.
    pathChosen_ = false;
    pathId_ = newestPath();
    rebuildFromPath();
  });
  connect(&st, &Study::activeVolumeChanged, this, [this](ItemId) {
    // Another volume: fly its newest path unless the user's choice still belongs to it.
    if (!pathChosen_ || !flies(pathId_)) {
      const ItemId id = newestPath();
      if (id != pathId_) {
        pathChosen_ = false;
        pathId_ = id;
        rebuildFromPath();
        return;
      }
    }
    emit stateChanged();
  });
  // Closing the study destroys its items; the presenter must let go of them (and stop the job that
  // reads them) before that, not after.
  connect(&st, &Study::aboutToClear, this, &NavigationPresenter::forget);
}

bool NavigationPresenter::flies(ItemId id) const {
  const Study& st = host_.study();
  if (!st.itemAs<PathItem>(id)) return false;
  // A path of no known volume (added by a script or a test) is flown through whatever is shown.
  return st.sourceVolumeOf(id) == 0 || st.belongsToActiveVolume(id);
}

ItemId NavigationPresenter::newestPath() const {
  // itemsOf returns study order (oldest first), so the newest is searched from the back.
  const auto paths = host_.study().itemsOf<PathItem>();
  for (auto it = paths.rbegin(); it != paths.rend(); ++it)
    if (flies((*it)->id())) return (*it)->id();
  return 0;
}

std::vector<NavigationPresenter::PathChoice> NavigationPresenter::pathChoices() const {
  std::vector<PathChoice> out;
  for (const auto& p : host_.study().itemsOf<PathItem>())
    if (flies(p->id())) out.push_back({p->id(), QString::fromStdString(p->name())});
  return out;
}

void NavigationPresenter::setPathItem(ItemId id) {
  // An id that is not a path is ignored; 0 means "no path chosen": back to following the newest.
  if (id != 0 && !study().itemAs<PathItem>(id)) return;
  pathChosen_ = id != 0;
  if (id == pathId_) return;
  pathId_ = id;
  rebuildFromPath();
}

void NavigationPresenter::openPathFile(const QString& file) {
  try {
    // The pathfinding module's reader: the parameter ranges the CLI writes are the ones it accepts.
    PathData d = path::readPathJson(file.toStdString());
    auto item = std::make_shared<PathItem>(std::move(d));
    item->setName(QFileInfo(file).fileName().toStdString());
    Provenance prov;
    // Flown through the volume shown now: it belongs to the active volume.
    if (study().activeVolume() != 0) prov.sources = {study().activeVolume()};
    prov.operation = "read PATH.json";
    prov.parameters = file.toStdString();
    item->setProvenance(prov);
    pathChosen_ = true;
    // pathId_ is 0 while the item is added so that the itemAdded handler (which sees pathChosen_)
    // only refreshes the path list instead of rebuilding a second time.
    pathId_ = 0;
    const ItemId id = study().addItemUndoable(item, "Open path");
    pathId_ = id;
    rebuildFromPath();
  } catch (const std::exception& e) {
    emit failed(QString::fromUtf8(e.what()));
  }
}

std::shared_ptr<const Volume> NavigationPresenter::volume() const {
  const Study& st = host_.study();
  if (auto v = st.itemAs<VolumeItem>(st.activeVolume())) return v->volume();
  return nullptr;
}

vtkSmartPointer<vtkPolyData> NavigationPresenter::surface() const {
  // The SurfaceItem owns the mesh; the smart pointer shares it with the VTK pipeline of the views.
  return surface_ ? vtkSmartPointer<vtkPolyData>(surface_->mesh()) : nullptr;
}

std::shared_ptr<const Volume> NavigationPresenter::maskForLumen(ItemId& id) const {
  const Study& st = host_.study();
  id = 0;
  // Snapshots: the label map may be edited while the background job reads it.
  if (path_ && !path_->provenance().sources.empty()) {
    const ItemId src = path_->provenance().sources.front();
    if (auto lm = st.itemAs<LabelMapItem>(src); lm && lm->volume()) {
      id = src;
      return std::make_shared<const Volume>(lm->volume()->clone());
    }
    if (auto v = st.itemAs<VolumeItem>(src);
        v && v->volume() && v->volume()->scalarType() == ScalarType::UInt8) {
      id = src;  // a mask volume (the Centerline pane takes those too)
      return std::make_shared<const Volume>(v->volume()->clone());
    }
  }
  // Otherwise the first label map of the active volume (or of no volume) in study order.
  for (const auto& lm : st.itemsOf<LabelMapItem>()) {
    if (!lm->volume()) continue;
    if (st.sourceVolumeOf(lm->id()) != 0 && !st.belongsToActiveVolume(lm->id())) continue;
    id = lm->id();
    return std::make_shared<const Volume>(lm->volume()->clone());
  }
  return nullptr;
}

double NavigationPresenter::radiusAtCamera() const {
  // With the field, the distance to the wall at the camera itself, which is what a free camera off
  // the centreline has around it; the path's radii describe only its points.
  if (clearance()) return clearance()->at(camera().position);
  if (!path_ || !frames()) return 0;
  // Radii pair with the points one for one (readPathJson drops a list that does not match).
  if (path_->data().radiusMm.size() != path_->data().pointsMm.size()) return 0;
  // The path's own radii, at the nearest point (frames drop duplicate points, so look up by s).
  const auto& pts = path_->data().pointsMm;
  const double at = pathPosition();
  // Arc length accumulated over the raw points, duplicates included, so bi indexes the raw point
  // and its radius (PathFrames' s skips duplicates but measures the same distances).
  double s = 0, best = 1e300;
  std::size_t bi = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i)
      s += std::sqrt((pts[i][0] - pts[i - 1][0]) * (pts[i][0] - pts[i - 1][0]) +
                     (pts[i][1] - pts[i - 1][1]) * (pts[i][1] - pts[i - 1][1]) +
                     (pts[i][2] - pts[i - 1][2]) * (pts[i][2] - pts[i - 1][2]));
    if (std::abs(s - at) < best) {
      best = std::abs(s - at);
      bi = i;
    }
  }
  return path_->data().radiusMm[bi];
}

QVector3D NavigationPresenter::cameraPosition() const { return qt(camera().position); }
QVector3D NavigationPresenter::cameraForward() const { return qt(camera().forward()); }
QVector3D NavigationPresenter::cameraUp() const { return qt(camera().up()); }

void NavigationPresenter::dropPreparation() {
  // The generation counter is bumped whether or not a job runs: a job that already finished but
  // whose queued finished() signal has not been delivered is dropped as well.
  ++generation_;
  if (prepJob_) {  // an older path's preparation: canceled, its result dropped
    prepJob_->cancel();
    prepJob_ = nullptr;
    emit preparingChanged(false);
  }
}

void NavigationPresenter::resolveDerivedItems() {
  const Study& st = host_.study();
  // An id that no longer resolves (the item was deleted) or an item without data counts as missing,
  // so it is prepared again.
  lumen_ = path_ ? st.itemAs<LumenItem>(path_->data().lumenId) : nullptr;
  surface_ = path_ ? st.itemAs<SurfaceItem>(path_->data().surfaceId) : nullptr;
  if (lumen_ && !lumen_->lumen()) lumen_.reset();
  if (surface_ && !surface_->mesh()) surface_.reset();
}

void NavigationPresenter::rebuildFromPath() {
  dropPreparation();
  lumen_.reset();
  surface_.reset();
  mask_.reset();
  maskId_ = 0;
  path_ = study().itemAs<PathItem>(pathId_);
  // PathFrames throws for a path with fewer than two distinct points; such a path is shown as
  // unflyable instead of breaking the rebuild.
  std::shared_ptr<const nav::PathFrames> frames;
  if (path_) {
    try {
      frames = std::make_shared<nav::PathFrames>(path_->data().pointsMm);
    } catch (const std::exception& e) {
      emit failed(tr("The path cannot be flown: %1").arg(QString::fromUtf8(e.what())));
      path_.reset();
    }
  }
  controller_.setPath(frames);  // the camera at the start; the slices follow once it moves
  syncTimer();
  if (path_) {
    resolveDerivedItems();
    if (!lumen_) mask_ = maskForLumen(maskId_);
  }
  // Every view refreshes after a rebuild, whatever changed: the signals are cheap, and a partial
  // set would leave a view showing the old path's surface or field.
  emit pathChanged();
  emit surfaceChanged();
  emit clearanceChanged();
  emit cameraChanged();
  emit stateChanged();
  if (canPrepare()) startBackgroundWork();
}

void NavigationPresenter::forget() {
  dropPreparation();
  pathChosen_ = false;
  pathId_ = 0;
  path_.reset();
  lumen_.reset();
  surface_.reset();
  mask_.reset();
  maskId_ = 0;
  controller_.setPath(nullptr);
  syncTimer();
  restTimer_.stop();
  if (moving_) {
    moving_ = false;
    emit movingChanged(false);
  }
  emit pathChanged();
  emit surfaceChanged();
  emit clearanceChanged();
  emit cameraChanged();
  emit stateChanged();
}

void NavigationPresenter::startBackgroundWork() {
  // Nothing to do when the field is already there, or when there is neither a lumen nor a mask.
  if (!path_ || clearance() || !canPrepare()) return;
  // Shared state between the worker thread and the GUI thread: the worker writes *out, the GUI
  // thread reads it only in the finished handler, after the worker is done.
  auto out = std::make_shared<Prepared>();
  out->parameters = {path_->data().fillCavities, path_->data().closeMm};
  // The worker lambda captures shared pointers to immutable volumes only, never `this` or the
  // study, which may change while the worker runs.
  std::shared_ptr<const Volume> lumen = lumen_ ? lumen_->lumen() : nullptr;
  auto mask = mask_;
  const bool needSurface = !surface_;
  const unsigned gen = generation_;
  auto* job = new BackgroundJob(
      tr("Navigation: collision field and surface"), [out, lumen, mask, needSurface](Progress& p) {
        std::shared_ptr<const Volume> l = lumen;
        if (!l) {
          // Enclosed cavities of a segmented lumen (noise, mucus) and handles the centerline
          // closed are not walls: the path passes through them, so may the camera, and the
          // surface has none. The one preparation, as the centerline's.
          p.setMessage("preparing the lumen as the path's");
          path::MaskPreparation prep;
          prep.fillCavities = out->parameters.fillCavities;
          prep.closeHandlesMm = out->parameters.closeMm;
          out->lumen =
              std::make_shared<const Volume>(path::prepareLumen(*mask, prep, p.range(0, 0.2)));
          l = out->lumen;
        }
        p.throwIfCanceled();
        p.setBusy("distance field of the lumen");  // no fraction: a busy bar with the message
        // The exact EDT of the whole lumen box: the slow step, which reports no fraction.
        out->clearance = std::make_shared<nav::MaskClearance>(*l);
        p.setFraction(0.4);
        p.throwIfCanceled();
        if (needSurface) {
          p.setMessage("lumen surface");
          out->surface = surface::extractSurface(*l, surface::SurfaceOptions{}, p.range(0.4, 1));
        }
      });
  // Progress of a job that was dropped for another path must not show in the pane.
  connect(job, &BackgroundJob::progressChanged, this, [this, job](double f, const QString& m) {
    if (job == prepJob_) emit preparationProgress(f, m);
  });
  connect(job, &BackgroundJob::finished, this,
          [this, out, gen, job](bool ok, bool canceled, const QString& error) {
            // deleteLater, not delete: the job is emitting this signal right now.
            job->deleteLater();
            if (job == prepJob_) {
              prepJob_ = nullptr;
              emit preparingChanged(false);
            }
            if (gen != generation_) return;
            if (!ok) {
              if (!canceled) emit failed(tr("Navigation could not be prepared: %1").arg(error));
              return;
            }
            adopt(*out);
          });
  // Its own job, not the main window's: the user may start other work meanwhile; the pane shows
  // its progress with a cancel button.
  job->setParent(this);
  prepJob_ = job;
  job->start();
  emit preparingChanged(true);
}

// Runs in the GUI thread (the finished handler). Each item is published undoably with its
// provenance, so the study's history shows label map -> lumen -> surface.
void NavigationPresenter::adopt(const Prepared& out) {
  controller_.setClearance(out.clearance);
  Study& st = study();
  auto pathItem = st.itemAs<PathItem>(pathId_);
  PathData d = pathItem ? pathItem->data() : PathData{};
  const std::string base = path_ ? path_->name() : std::string("path");
  if (out.lumen) {
    auto item = std::make_shared<LumenItem>(out.lumen, out.parameters);
    item->setName("Lumen of " + base);
    Provenance prov;
    if (maskId_) prov.sources = {maskId_};
    prov.operation = "prepare lumen";
    prov.parameters = QString("fill_cavities %1 close_mm %2")
                          .arg(out.parameters.fillCavities ? "true" : "false")
                          .arg(out.parameters.closeMm)
                          .toStdString();
    item->setProvenance(prov);
    d.lumenId = st.addItemUndoable(item, "Prepare lumen");
    lumen_ = item;
    mask_.reset();  // the lumen replaces it
  }
  if (out.surface.mesh) {
    auto item =
        std::make_shared<SurfaceItem>(out.surface.mesh, out.surface.areaMm2, out.surface.volumeMl);
    item->setName("Surface of " + base);
    Provenance prov;
    if (lumen_ && lumen_->id()) prov.sources = {lumen_->id()};
    prov.operation = "extract surface";
    const surface::SurfaceOptions o;
    // "0.5": the surface module contours the mask halfway between background and object.
    prov.parameters = QString("flying edges 0.5, windowed sinc %1 iterations pass band %2")
                          .arg(o.smoothingIterations)
                          .arg(o.passBand)
                          .toStdString();
    item->setProvenance(prov);
    d.surfaceId = st.addItemUndoable(item, "Extract surface");
    surface_ = item;
  }
  if (pathItem &&
      (d.lumenId != pathItem->data().lumenId || d.surfaceId != pathItem->data().surfaceId)) {
    // The path names its lumen and surface now; not a new path for the presenter itself.
    pathItem->setData(std::move(d));
    publishing_ = true;
    st.notifyItemChanged(pathId_);
    publishing_ = false;
  }
  emit clearanceChanged();
  emit surfaceChanged();
  emit stateChanged();
}

bool NavigationPresenter::preparationBusy() const {
  return prepJob_ && prepJob_->progress().isBusy();
}

void NavigationPresenter::cancelPreparation() {
  if (prepJob_) prepJob_->cancel();
}

void NavigationPresenter::prepare() {
  // Only when nothing runs and nothing is prepared: a second press must not start a second job.
  if (!prepJob_ && canPrepare() && !clearance()) startBackgroundWork();
}

void NavigationPresenter::setFieldOfView(double degrees) {
  // The same range EndoscopicRenderer accepts; clamping keeps the spin box and the view in step.
  degrees = std::clamp(degrees, 30.0, 140.0);
  if (degrees == fov_) return;
  fov_ = degrees;
  emit stateChanged();
  emit cameraChanged();
}

void NavigationPresenter::setAspect(double a) {
  // Ignores non-positive ratios (a widget of zero height during layout) and repeats.
  if (!(a > 0) || std::abs(a - aspect_) < 1e-9) return;
  aspect_ = a;
  emit cameraChanged();
}

QString NavigationPresenter::fieldMissingMessage(const QString& what) const {
  if (preparing()) return tr("The collision field is still being computed; try again in a moment.");
  if (canPrepare())
    return tr(
        "The navigation is not prepared (it was canceled or failed): press \"Prepare "
        "navigation\" in the Endoscopic view pane.");
  return tr("%1 needs the lumen mask (a label map of the organ) to keep the camera inside; the "
            "study has none.")
      .arg(what);
}

QString NavigationPresenter::modeName(Mode m) {
  switch (m) {
    case Mode::Planned:
      return tr("Planned (autopilot)");
    case Mode::GuidedOnPath:
      return tr("Guided: on the path");
    case Mode::GuidedSoft:
      return tr("Guided: soft");
    case Mode::Manual:
      return tr("Manual (free flight)");
  }
  return {};
}

void NavigationPresenter::setMode(Mode m) {
  // The controller refuses as well; the message here says why the field is missing.
  if (frames() && controller_.needsClearance(m) && !clearance()) {
    emit failed(fieldMissingMessage(modeName(m)));
    emit stateChanged();
    return;
  }
  controller_.setMode(m);
}

void NavigationPresenter::setCollision(bool on) {
  if (on && !collision() && !clearance()) {
    emit failed(fieldMissingMessage(tr("Collision")));
    emit stateChanged();
    return;
  }
  controller_.setCollision(on);
}

// Switching it on moves the crosshair at once instead of waiting for the next camera move.
void NavigationPresenter::setFollowSlices(bool on) {
  if (on == followSlices_) return;
  followSlices_ = on;
  if (on && frames())
    host_.setCrosshair({camera().position.x, camera().position.y, camera().position.z});
  emit stateChanged();
}

void NavigationPresenter::onCameraChanged() {
  markMoved();
  const nav::dvec3& p = camera().position;
  if (followSlices_) host_.setCrosshair({p.x, p.y, p.z});
  emit cameraChanged();
}

void NavigationPresenter::markMoved() {
  restTimer_.start();
  if (!moving_) {
    moving_ = true;
    emit movingChanged(true);
  }
}

void NavigationPresenter::syncTimer() {
  // The clock is restarted when the timer starts, so the first tick does not count the idle time
  // since the last playback.
  if (controller_.ticking() && !timer_.isActive()) {
    clock_.start();
    timer_.start();
    markMoved();
  } else if (!controller_.ticking() && timer_.isActive()) {
    timer_.stop();
  }
}

void NavigationPresenter::tick() {
  // Elapsed wall time, not the nominal 16 ms: a QTimer fires late under load, and the autopilot's
  // speed must stay in mm per real second.
  controller_.tick(clock_.restart() / 1000.0);  // the controller caps a stall's step
  syncTimer();
}

}  // namespace viren
