#include "NavigationSession.h"

#include <QFileInfo>
#include <algorithm>
#include <cmath>

#include "logic/Surface.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/grid/BinaryMorphology.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

/// The lumen as the centerline saw it: the mask's object cropped to its box (with room for the
/// closing), enclosed cavities filled, handles closed by `closeMm`, filled again; 0/1 uint8.
Volume prepareLumen(const Volume& mask, bool fill, double closeMm, const Progress::Range& p) {
  const Vec3& sp = mask.geometry().spacing;
  const double minSpacing = std::min({sp[0], sp[1], sp[2]});
  const auto margin = static_cast<std::int64_t>(std::ceil(closeMm / minSpacing)) + 2;
  const std::optional<IndexBox> box = objectBox(mask, margin);
  if (!box) throw Error("the lumen mask has no object voxels");
  Volume out = cropObjectMask(mask, *box);
  p.throwIfCanceled();
  if (fill) out = grid::fillHoles(out, 6, p.sub(0, 0.3));
  if (closeMm > 0) {
    out = grid::close(out, closeMm, p.sub(0.3, 0.8));
    if (fill) out = grid::fillHoles(out, 6, p.sub(0.8, 1));
  }
  return out;
}

constexpr int kTickMs = 16;   ///< autopilot tick (the view renders as fast as it can)
constexpr int kRestMs = 250;  ///< no move for this long: the camera rests
}  // namespace

NavigationSession::NavigationSession(UiContext& ui) : ui_(ui) {
  timer_.setInterval(kTickMs);
  connect(&timer_, &QTimer::timeout, this, &NavigationSession::tick);
  restTimer_.setSingleShot(true);
  restTimer_.setInterval(kRestMs);
  connect(&restTimer_, &QTimer::timeout, this, [this] {
    if (timer_.isActive()) {  // the autopilot still runs
      restTimer_.start();
      return;
    }
    moving_ = false;
    emit movingChanged(false);
  });
  Study& st = ui_.study;
  connect(&st, &Study::itemAdded, this, [this](ItemId id) {
    if (ui_.study.itemAs<PathItem>(id) && !pathChosen_) {
      pathId_ = id;
      rebuildFromPath();
    } else if (ui_.study.itemAs<PathItem>(id)) {
      emit stateChanged();  // the list of paths changed
    }
  });
  // A label map that arrives after a path without a mask of its own becomes its lumen.
  connect(&st, &Study::itemAdded, this, [this](ItemId id) {
    if (!ui_.study.itemAs<LabelMapItem>(id) || !path_ || path_->data().lumenMask || mask_) return;
    mask_ = studyMask();
    if (mask_) startBackgroundWork();
    emit stateChanged();
  });
  connect(&st, &Study::itemChanged, this, [this](ItemId id) {
    if (id == pathId_) rebuildFromPath();
  });
  connect(&st, &Study::itemRemoved, this, [this](ItemId id) {
    if (id != pathId_) {
      emit stateChanged();
      return;
    }
    pathChosen_ = false;
    const auto paths = ui_.study.itemsOf<PathItem>();
    pathId_ = paths.empty() ? 0 : paths.back()->id();
    rebuildFromPath();
  });
}

NavigationSession::~NavigationSession() = default;

std::vector<NavigationSession::PathChoice> NavigationSession::pathChoices() const {
  std::vector<PathChoice> out;
  for (const auto& p : ui_.study.itemsOf<PathItem>())
    out.push_back({p->id(), QString::fromStdString(p->name())});
  return out;
}

void NavigationSession::setPathItem(ItemId id) {
  if (id != 0 && !ui_.study.itemAs<PathItem>(id)) return;
  pathChosen_ = id != 0;
  if (id == pathId_) return;
  pathId_ = id;
  rebuildFromPath();
}

void NavigationSession::openPathFile(const QString& file) {
  try {
    PathData d = readPathJson(file.toStdString());
    auto item = std::make_shared<PathItem>(std::move(d));
    item->setName(QFileInfo(file).fileName().toStdString());
    Provenance prov;
    prov.operation = "read PATH.json";
    prov.parameters = file.toStdString();
    item->setProvenance(prov);
    pathChosen_ = true;
    pathId_ = 0;
    const ItemId id = ui_.study.addItemUndoable(item, "Open path");
    pathId_ = id;
    rebuildFromPath();
  } catch (const std::exception& e) {
    emit failed(QString::fromUtf8(e.what()));
  }
}

std::shared_ptr<const Volume> NavigationSession::volume() const {
  if (auto v = ui_.study.itemAs<VolumeItem>(ui_.study.activeVolume())) return v->volume();
  return nullptr;
}

std::shared_ptr<const Volume> NavigationSession::studyMask() const {
  // A snapshot: the label map may be edited while the background job reads it.
  for (const auto& lm : ui_.study.itemsOf<LabelMapItem>())
    if (lm->volume()) return std::make_shared<const Volume>(lm->volume()->clone());
  return nullptr;
}

double NavigationSession::radiusAtCamera() const {
  if (clearance_) return clearance_->at(camera_.position);
  if (!path_ || path_->data().radiusMm.empty() || !frames_) return 0;
  // The path's own radii, at the nearest point (frames drop duplicate points, so look up by s).
  const auto& pts = path_->data().pointsMm;
  double s = 0, best = 1e300;
  std::size_t bi = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i)
      s += std::sqrt((pts[i][0] - pts[i - 1][0]) * (pts[i][0] - pts[i - 1][0]) +
                     (pts[i][1] - pts[i - 1][1]) * (pts[i][1] - pts[i - 1][1]) +
                     (pts[i][2] - pts[i - 1][2]) * (pts[i][2] - pts[i - 1][2]));
    if (std::abs(s - s_) < best) {
      best = std::abs(s - s_);
      bi = i;
    }
  }
  return path_->data().radiusMm[bi];
}

namespace {
QVector3D qt(const nav::dvec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}
}  // namespace

QVector3D NavigationSession::cameraPosition() const { return qt(camera_.position); }
QVector3D NavigationSession::cameraForward() const { return qt(camera_.forward()); }
QVector3D NavigationSession::cameraUp() const { return qt(camera_.up()); }

void NavigationSession::rebuildFromPath() {
  stopAutopilot();
  ++generation_;
  if (prepJob_) {  // an older path's preparation: canceled, its result dropped
    prepJob_->cancel();
    prepJob_ = nullptr;
    emit preparingChanged(false);
  }
  keys_.clear();  // poses of another path
  guided_.reset();
  manual_.reset();
  clearance_.reset();
  surface_ = nullptr;
  surfaceArea_ = surfaceVolume_ = 0;
  frames_.reset();
  mask_.reset();
  path_ = ui_.study.itemAs<PathItem>(pathId_);
  mode_ = Mode::Planned;
  viewOffset_ = nav::dquat(1, 0, 0, 0);
  s_ = 0;
  direction_ = 1;
  if (path_) {
    try {
      frames_ = std::make_shared<nav::PathFrames>(path_->data().pointsMm);
    } catch (const std::exception& e) {
      emit failed(tr("The path cannot be flown: %1").arg(QString::fromUtf8(e.what())));
      path_.reset();
    }
  }
  if (path_) {
    mask_ = path_->data().lumenMask ? path_->data().lumenMask : studyMask();
    camera_ = frames_->cameraAt(0, 1);  // the slices follow once the user moves it
  }
  emit pathChanged();
  emit surfaceChanged();
  emit clearanceChanged();
  emit cameraChanged();
  emit stateChanged();
  if (mask_) startBackgroundWork();
}

void NavigationSession::startBackgroundWork() {
  if (!mask_ || clearance_) return;
  struct Out {
    std::shared_ptr<nav::Clearance> clearance;
    surface::SurfaceResult surface;
  };
  auto out = std::make_shared<Out>();
  auto mask = mask_;
  const unsigned gen = generation_;
  const bool fill = path_->data().fillCavities;
  const double closeMm = path_->data().closeMm;
  auto* job = new BackgroundJob(
      tr("Navigation: collision field and surface"), [out, mask, fill, closeMm](Progress& p) {
        // Enclosed cavities of a segmented lumen (noise, mucus) and handles the centerline closed
        // are not walls: the path passes through them, so may the camera, and the surface has none.
        p.setMessage("preparing the lumen as the path's");
        const Volume filled = prepareLumen(*mask, fill, closeMm, p.range(0, 0.2));
        p.throwIfCanceled();
        p.setBusy("distance field of the lumen");  // no fraction: a busy bar with the message
        out->clearance = std::make_shared<nav::MaskClearance>(filled);
        p.setFraction(0.4);
        p.throwIfCanceled();
        p.setMessage("lumen surface");
        out->surface = surface::extractSurface(filled, surface::SurfaceOptions{}, p.range(0.4, 1));
      });
  connect(job, &BackgroundJob::progressChanged, this, [this, job](double f, const QString& m) {
    if (job == prepJob_) emit preparationProgress(f, m);
  });
  connect(job, &BackgroundJob::finished, this,
          [this, out, gen, job](bool ok, bool canceled, const QString& error) {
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
            clearance_ = out->clearance;
            surface_ = out->surface.mesh;
            surfaceArea_ = out->surface.areaMm2;
            surfaceVolume_ = out->surface.volumeMl;
            emit clearanceChanged();
            emit surfaceChanged();
            emit stateChanged();
          });
  // Its own job, not the main window's: the user may start other work meanwhile; the pane shows
  // its progress with a cancel button.
  job->setParent(this);
  prepJob_ = job;
  job->start();
  emit preparingChanged(true);
}

bool NavigationSession::preparationBusy() const {
  return prepJob_ && prepJob_->progress().isBusy();
}

void NavigationSession::cancelPreparation() {
  if (prepJob_) prepJob_->cancel();
}

void NavigationSession::prepare() {
  if (!prepJob_ && mask_ && !clearance_) startBackgroundWork();
}

void NavigationSession::setFieldOfView(double degrees) {
  degrees = std::clamp(degrees, 30.0, 140.0);
  if (degrees == fov_) return;
  fov_ = degrees;
  emit stateChanged();
  emit cameraChanged();
}

void NavigationSession::setAspect(double a) {
  if (!(a > 0) || std::abs(a - aspect_) < 1e-9) return;
  aspect_ = a;
  emit cameraChanged();
}

QString NavigationSession::fieldMissingMessage(const QString& what) const {
  if (preparing()) return tr("The collision field is still being computed; try again in a moment.");
  if (mask_)
    return tr(
        "The navigation is not prepared (it was canceled or failed): press \"Prepare "
        "navigation\" in the Endoscopic view pane.");
  return tr("%1 needs the lumen mask (a label map of the organ) to keep the camera inside; the "
            "study has none.")
      .arg(what);
}

QString NavigationSession::modeName(Mode m) {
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

void NavigationSession::setMode(Mode m) {
  if (!frames_) {
    emit failed(
        tr("There is no path to navigate along: compute a centerline or open a PATH.json."));
    emit stateChanged();
    return;
  }
  const bool needsField =
      m == Mode::GuidedOnPath || m == Mode::GuidedSoft || (m == Mode::Manual && collision_);
  if (needsField && !clearance_) {
    emit failed(fieldMissingMessage(modeName(m)));
    emit stateChanged();
    return;
  }
  try {
    rebuildNavigators(m);
  } catch (const std::exception& e) {
    emit failed(QString::fromUtf8(e.what()));
    emit stateChanged();
    return;
  }
  mode_ = m;
  emit stateChanged();
}

void NavigationSession::rebuildNavigators(Mode m) {
  const nav::Camera from = camera_;
  const double s = frames_->nearestS(from.position);
  std::unique_ptr<nav::GuidedNavigator> guided;
  std::unique_ptr<nav::ManualNavigator> manual;
  nav::Camera now;
  switch (m) {
    case Mode::Planned: {
      const nav::Camera frame = frames_->cameraAt(s, direction_);
      viewOffset_ = glm::normalize(glm::inverse(frame.orientation) * from.orientation);
      s_ = s;
      now = frame;
      now.orientation = glm::normalize(frame.orientation * viewOffset_);
      break;
    }
    case Mode::GuidedOnPath:
    case Mode::GuidedSoft: {
      nav::GuidedNavigator::Options o;
      o.mode = m == Mode::GuidedOnPath ? nav::GuidedNavigator::Mode::OnPath
                                       : nav::GuidedNavigator::Mode::Soft;
      o.minClearanceMm = minClearance_;
      guided = std::make_unique<nav::GuidedNavigator>(frames_, clearance_, o);
      guided->jumpTo(s);
      guided->setOrientation(from.orientation);
      now = guided->camera();
      break;
    }
    case Mode::Manual: {
      nav::Camera start = from;
      if (collision_ && clearance_->at(start.position) < minClearance_) {
        // Off the lumen (keyframes, a loaded pose): start from the nearest path point.
        start.position = frames_->at(s).position;
        if (clearance_->at(start.position) < minClearance_)
          start.position = pathPointKeepingClearance(s);
      }
      manual = std::make_unique<nav::ManualNavigator>(start, clearance_, minClearance_, collision_);
      now = manual->camera();
      break;
    }
  }
  guided_ = std::move(guided);
  manual_ = std::move(manual);
  setCamera(now, m == Mode::Planned ? s_ : guided_ ? guided_->pathPosition() : -1);
}

void NavigationSession::setCollision(bool on) {
  if (on == collision_) return;
  if (on && !clearance_) {
    emit failed(fieldMissingMessage(tr("Collision")));
    emit stateChanged();
    return;
  }
  interruptKeyframes();
  const bool before = collision_;
  collision_ = on;
  if (mode_ == Mode::Manual && frames_) {
    try {
      rebuildNavigators(Mode::Manual);
    } catch (const std::exception& e) {
      collision_ = before;  // the navigator kept the old setting
      emit failed(QString::fromUtf8(e.what()));
    }
  }
  emit stateChanged();
}

void NavigationSession::setSpeed(double v) {
  v = std::clamp(v, 0.5, 200.0);
  if (v == speed_) return;
  speed_ = v;
  emit stateChanged();
}

void NavigationSession::setFollowSlices(bool on) {
  if (on == followSlices_) return;
  followSlices_ = on;
  if (on && frames_)
    ui_.viewer.setCrosshair({camera_.position.x, camera_.position.y, camera_.position.z});
  emit stateChanged();
}

void NavigationSession::interruptKeyframes() {
  if (playingKeys_) stopAutopilot();
}

nav::dvec3 NavigationSession::pathPointKeepingClearance(double s) const {
  nav::GuidedNavigator::Options o;
  o.minClearanceMm = minClearance_;
  nav::GuidedNavigator g(frames_, clearance_, o);  // throws when no path point keeps it
  g.jumpTo(s);
  return g.camera().position;
}

void NavigationSession::placeManual(const nav::Camera& c) {
  try {
    manual_ = std::make_unique<nav::ManualNavigator>(c, clearance_, minClearance_,
                                                     collision_ && clearance_);
  } catch (const std::exception& e) {
    emit failed(QString::fromUtf8(e.what()));
    return;  // the camera stays where it was
  }
  setCamera(manual_->camera());
}

nav::Camera NavigationSession::plannedCamera() const {
  nav::Camera c = frames_->cameraAt(s_, direction_);
  c.orientation = glm::normalize(c.orientation * viewOffset_);
  return c;
}

void NavigationSession::setCamera(const nav::Camera& c, double s) {
  camera_ = c;
  if (frames_) s_ = s >= 0 ? s : frames_->nearestS(c.position);
  markMoved();
  if (followSlices_) ui_.viewer.setCrosshair({c.position.x, c.position.y, c.position.z});
  emit cameraChanged();
}

void NavigationSession::markMoved() {
  restTimer_.start();
  if (!moving_) {
    moving_ = true;
    emit movingChanged(true);
  }
}

void NavigationSession::toggleAutopilot() {
  if (timer_.isActive()) {
    stopAutopilot();
    return;
  }
  if (!frames_) {
    emit failed(tr("There is no path to fly along: compute a centerline or open a PATH.json."));
    return;
  }
  // At the end it would run into: start again from the other end's direction.
  if (mode_ != Mode::Manual &&
      ((direction_ > 0 && s_ >= frames_->length() - 1e-6) || (direction_ < 0 && s_ <= 1e-6)))
    reverse();
  playingKeys_ = false;
  clock_.start();
  timer_.start();
  markMoved();
  emit stateChanged();
}

void NavigationSession::stopAutopilot() {
  if (!timer_.isActive()) return;
  timer_.stop();
  const bool keys = playingKeys_;
  playingKeys_ = false;
  if (keys && frames_) {
    try {
      rebuildNavigators(mode_);  // the mode takes over from the last key pose
    } catch (const std::exception& e) {
      mode_ = Mode::Planned;
      rebuildNavigators(mode_);
      emit failed(tr("After the keyframes the camera went back to planned navigation: %1")
                      .arg(QString::fromUtf8(e.what())));
    }
  }
  emit stateChanged();
}

void NavigationSession::tick() {
  const double dt = std::min(0.5, clock_.restart() / 1000.0);  // a long stall does not jump
  if (playingKeys_) {
    if (keys_.size() < 2) {
      stopAutopilot();
      return;
    }
    keyTime_ += dt;
    nav::Camera c = nav::interpolateKeyframes(keys_, keyTime_);
    // Where the mode keeps the camera in the lumen, so does the playback: the spline between
    // two poses may cut a bend.
    const bool keepInside =
        clearance_ && (mode_ == Mode::GuidedOnPath || mode_ == Mode::GuidedSoft ||
                       (mode_ == Mode::Manual && collision_));
    if (keepInside && clearance_->at(camera_.position) >= minClearance_)
      c.position = nav::constrainMove(*clearance_, camera_.position, c.position, minClearance_);
    setCamera(c);
    if (keyTime_ >= keys_.back().time) stopAutopilot();
    return;
  }
  const double d = speed_ * dt;
  const nav::dvec3 before = camera_.position;
  const double sBefore = s_;
  if (mode_ == Mode::Manual) {
    manual_->move({0, 0, d});
    setCamera(manual_->camera());
    if (glm::length(camera_.position - before) < 1e-3 * d) stopAutopilot();  // blocked by a wall
    return;
  }
  stepAlongPath(d);
  const bool atEnd = direction_ > 0 ? s_ >= frames_->length() - 1e-6 : s_ <= 1e-6;
  if (atEnd ||
      (std::abs(s_ - sBefore) < 1e-4 * d && glm::length(camera_.position - before) < 1e-4 * d))
    stopAutopilot();
}

void NavigationSession::reverse() {
  interruptKeyframes();
  direction_ = -direction_;
  if (frames_) {
    const nav::dquat half = glm::angleAxis(M_PI, nav::dvec3(0, 1, 0));  // about the camera's up
    switch (mode_) {
      case Mode::Planned: {
        setCamera(plannedCamera(), s_);
        break;
      }
      case Mode::GuidedOnPath:
      case Mode::GuidedSoft:
        guided_->setOrientation(camera_.orientation * half);
        setCamera(guided_->camera(), guided_->pathPosition());
        break;
      case Mode::Manual:
        manual_->turn(M_PI, 0, 0);
        setCamera(manual_->camera());
        break;
    }
  }
  emit stateChanged();
}

void NavigationSession::stepAlongPath(double mm) {
  if (!frames_) return;
  if (playingKeys_) interruptKeyframes();
  switch (mode_) {
    case Mode::Planned: {
      s_ = std::clamp(s_ + direction_ * mm, 0.0, frames_->length());
      setCamera(plannedCamera(), s_);
      break;
    }
    case Mode::GuidedOnPath:
    case Mode::GuidedSoft:
      guided_->alongPath(direction_ * mm);
      setCamera(guided_->camera(), guided_->pathPosition());
      break;
    case Mode::Manual: {
      const double s = std::clamp(s_ + direction_ * mm, 0.0, frames_->length());
      nav::Camera c = camera_;
      const nav::dvec3 to = frames_->at(s).position;
      c.position = collision_ && clearance_
                       ? nav::constrainMove(*clearance_, camera_.position, to, minClearance_)
                       : to;
      placeManual(c);
      break;
    }
  }
}

void NavigationSession::moveLocal(const nav::dvec3& mm) {
  interruptKeyframes();
  if (!frames_) return;
  switch (mode_) {
    case Mode::Planned: {
      // On the path: only the part along the path's direction counts.
      const nav::dvec3 world =
          mm.x * camera_.right() + mm.y * camera_.up() + mm.z * camera_.forward();
      stepAlongPath(glm::dot(world, frames_->at(s_).tangent) * direction_);
      break;
    }
    case Mode::GuidedOnPath:
    case Mode::GuidedSoft:
      guided_->move(mm);
      setCamera(guided_->camera(), guided_->pathPosition());
      break;
    case Mode::Manual:
      manual_->move(mm);
      setCamera(manual_->camera());
      break;
  }
}

void NavigationSession::turn(double yaw, double pitch, double roll) {
  interruptKeyframes();
  if (!frames_) return;
  switch (mode_) {
    case Mode::Planned: {
      nav::Camera c = camera_;
      c.yaw(yaw);
      c.pitch(pitch);
      c.roll(roll);
      const nav::Camera frame = frames_->cameraAt(s_, direction_);
      viewOffset_ = glm::normalize(glm::inverse(frame.orientation) * c.orientation);
      setCamera(c, s_);
      break;
    }
    case Mode::GuidedOnPath:
    case Mode::GuidedSoft:
      guided_->turn(yaw, pitch, roll);
      setCamera(guided_->camera(), guided_->pathPosition());
      break;
    case Mode::Manual:
      manual_->turn(yaw, pitch, roll);
      setCamera(manual_->camera());
      break;
  }
}

void NavigationSession::jumpToPath(double s) {
  interruptKeyframes();
  if (!frames_) return;
  s = std::clamp(s, 0.0, frames_->length());
  switch (mode_) {
    case Mode::Planned:
      s_ = s;
      viewOffset_ = nav::dquat(1, 0, 0, 0);
      setCamera(frames_->cameraAt(s, direction_), s);
      break;
    case Mode::GuidedOnPath:
    case Mode::GuidedSoft:
      guided_->jumpTo(s);
      guided_->setOrientation(frames_->cameraAt(guided_->pathPosition(), direction_).orientation);
      setCamera(guided_->camera(), guided_->pathPosition());
      break;
    case Mode::Manual: {
      nav::Camera c = frames_->cameraAt(s, direction_);
      if (collision_ && clearance_ && clearance_->at(c.position) < minClearance_) {
        try {
          c.position = pathPointKeepingClearance(s);
        } catch (const std::exception& e) {
          emit failed(QString::fromUtf8(e.what()));
          return;
        }
      }
      placeManual(c);
      break;
    }
  }
}

void NavigationSession::jumpToNearest(const Vec3& world) {
  if (!frames_) return;
  jumpToPath(frames_->nearestS({world[0], world[1], world[2]}));
}

void NavigationSession::lookAlongPath() { jumpToPath(s_); }

void NavigationSession::storeKeyframe() {
  if (!frames_) return;
  const double t = keys_.empty() ? 0.0 : keys_.back().time + 1.0;
  keys_.push_back({t, camera_});
  emit stateChanged();
}

void NavigationSession::clearKeyframes() {
  interruptKeyframes();
  keys_.clear();
  emit stateChanged();
}

bool NavigationSession::playKeyframes(double secondsPerKey) {
  if (keys_.size() < 2 || !(secondsPerKey > 0)) return false;
  stopAutopilot();
  for (std::size_t i = 0; i < keys_.size(); ++i)
    keys_[i].time = static_cast<double>(i) * secondsPerKey;
  keyTime_ = 0;
  playingKeys_ = true;
  clock_.start();
  timer_.start();
  setCamera(keys_.front().camera);
  emit stateChanged();
  return true;
}

}  // namespace viren
