#include "AnalysisPresenter.h"

#include <algorithm>
#include <cmath>

#include "viren/core/AnalysedPath.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/Measurement.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/Study.h"
#include "viren/core/StudyCommands.h"
#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"
#include "viren/measure/Sampling.h"

namespace viren {

namespace {

bool samePath(const PathData& a, const PathData& b) {
  return a.pointsMm == b.pointsMm && a.lumenId == b.lumenId;
}

}  // namespace

AnalysisPresenter::AnalysisPresenter(Study& study, NavigationPosition& navigation, RunJob runJob,
                                     QObject* parent)
    : QObject(parent), study_(study), navigation_(navigation), runJob_(std::move(runJob)) {
  // Any item can be the path, its lumen or the active volume: each change resolves again, which
  // costs nothing when the path and its lumen stay the same.
  connect(&study_, &Study::itemAdded, this, [this] { resolve(); });
  connect(&study_, &Study::itemRemoved, this, [this] { resolve(); });
  connect(&study_, &Study::itemChanged, this, [this] { resolve(); });
  connect(&study_, &Study::activeVolumeChanged, this, [this] {
    const unsigned before = generation_;
    resolve();
    if (generation_ == before) {
      // The same path (or none) on another volume: the hints, the plane image and the CPR show
      // the new one.
      emit pathChanged();
      updateSection();
      startCpr();
    }
  });
  connect(&study_, &Study::aboutToClear, this, [this] { forget(); });
  connect(&navigation_, &NavigationPosition::changed, this,
          &AnalysisPresenter::onNavigationChanged);
  resolve();
}

AnalysisPresenter::~AnalysisPresenter() {
  // A job still running reports to nobody: its finished handler is disconnected with us, and the
  // main window ends the one it owns. Our own jobs are ours to stop.
  if (profileJob_) {
    profileJob_->cancel();
    if (profileJob_->parent() == this) profileJob_->wait();
  }
  if (cprJob_) {
    cprJob_->cancel();
    cprJob_->wait();
  }
}

std::shared_ptr<const Volume> AnalysisPresenter::volume() const {
  auto item = study_.itemAs<VolumeItem>(study_.activeVolume());
  return item ? item->volume() : nullptr;
}

QString AnalysisPresenter::hint() const {
  if (!volume()) return tr("No volume: open a CT (File > Open).");
  if (!path_)
    return tr(
        "No path yet: compute one in the Centerline pane, or open a PATH.json "
        "(Navigate > Open path).");
  if (!lumen_)
    return tr(
        "The path has no lumen yet: it is prepared when the endoscopic view flies the "
        "path, or compute the path in the Centerline pane.");
  return {};
}

ItemId AnalysisPresenter::choosePath() const { return analysedPath(study_, navigation_); }

void AnalysisPresenter::resolve() {
  const ItemId id = choosePath();
  auto item = study_.itemAs<PathItem>(id);
  std::shared_ptr<const LumenItem> lumen;
  if (item && item->data().lumenId != 0) lumen = study_.itemAs<LumenItem>(item->data().lumenId);
  if (id == pathId_ && item == path_ && lumen == lumen_ &&
      (!item || samePath(item->data(), pathContent_)))
    return;
  ++generation_;
  if (profileJob_) profileJob_->cancel();
  if (cprJob_) cprJob_->cancel();
  pathId_ = id;
  path_ = item;
  lumen_ = lumen;
  pathContent_ = item ? item->data() : PathData{};
  frames_.reset();
  if (item) {
    try {
      frames_ = std::make_shared<nav::PathFrames>(item->data().pointsMm);
    } catch (const std::exception&) {
      // Fewer than two distinct points: nothing to analyse (the hint says no path).
      path_.reset();
      pathId_ = 0;
    }
  }
  profile_.reset();
  cpr_.reset();
  positionMm_ = navigation_.valid() && navigation_.pathId() == pathId_
                    ? std::clamp(navigation_.arcLengthMm(), 0.0, pathLengthMm())
                    : 0.0;
  emit pathChanged();
  emit profileChanged();
  emit cprChanged();
  emit positionChanged(positionMm_);
  updateSection();
  if (path_ && lumen_) startProfile(false);
  if (path_) startCpr();
}

void AnalysisPresenter::forget() {
  ++generation_;
  if (profileJob_) profileJob_->cancel();
  if (cprJob_) cprJob_->cancel();
  pathId_ = 0;
  path_.reset();
  lumen_.reset();
  pathContent_ = {};
  frames_.reset();
  profile_.reset();
  section_.reset();
  cpr_.reset();
  positionMm_ = 0;
  emit pathChanged();
  emit profileChanged();
  emit sectionChanged();
  emit cprChanged();
}

void AnalysisPresenter::setStepMm(double mm) {
  if (!(mm > 0) || mm == options_.stepMm) return;
  options_.stepMm = mm;
  if (path_ && lumen_) startProfile(false);
}

void AnalysisPresenter::setMinStenosisPercent(double percent) {
  if (!(percent > 0 && percent < 100) || percent == options_.stenosis.minStenosisPercent) return;
  options_.stenosis.minStenosisPercent = percent;
  if (profile_) {
    profile_->stenoses = measure::findStenoses(profile_->samples, options_.stenosis);
    emit stenosesChanged();
  }
}

void AnalysisPresenter::setReferencePoints(std::optional<std::pair<double, double>> s) {
  if (s) {
    if (s->first > s->second) std::swap(s->first, s->second);
    if (!(s->second > s->first)) return;
    options_.stenosis.referenceS = *s;
  } else {
    // first > second means "no user references" (Profile.h).
    options_.stenosis.referenceS = {1, 0};
  }
  if (profile_) {
    profile_->stenoses = measure::findStenoses(profile_->samples, options_.stenosis);
    emit stenosesChanged();
  }
}

std::optional<std::pair<double, double>> AnalysisPresenter::referencePoints() const {
  const auto& r = options_.stenosis.referenceS;
  if (r.first > r.second) return std::nullopt;
  return r;
}

std::size_t AnalysisPresenter::addStenosesToStudy() {
  if (!profile_ || profile_->stenoses.empty()) return 0;
  auto add = std::make_unique<CompoundCommand>("Add stenoses to the measurements");
  for (const measure::Stenosis& st : profile_->stenoses) {
    MeasurementData m;
    m.kind = MeasurementKind::Point;
    m.pointsMm = {st.pointMm};
    m.color = {230, 40, 40};
    m.description = QString(
                        "s = %1 mm; min diameter %2 mm; reference %3 mm; diameter stenosis "
                        "%4 %; area stenosis %5 %")
                        .arg(st.sMm, 0, 'f', 1)
                        .arg(st.minDiameterMm, 0, 'f', 1)
                        .arg(st.referenceDiameterMm, 0, 'f', 1)
                        .arg(st.diameterStenosisPercent, 0, 'f', 0)
                        .arg(st.areaStenosisPercent, 0, 'f', 0)
                        .toStdString();
    auto item = std::make_shared<MeasurementItem>(m);
    item->setName(QString("Stenosis %1 % at %2 mm")
                      .arg(st.diameterStenosisPercent, 0, 'f', 0)
                      .arg(st.sMm, 0, 'f', 1)
                      .toStdString());
    item->setProvenance({{path_->id()}, "stenosis grading", m.description});
    add->append(makeAddItemCommand(study_, item, "Add stenoses to the measurements"));
  }
  study_.undoStack().push(std::move(add));
  return profile_->stenoses.size();
}

void AnalysisPresenter::computeProfile() { startProfile(true); }

void AnalysisPresenter::startProfile(bool inStatusBar) {
  if (!path_ || !lumen_) {
    emit failed(hint());
    return;
  }
  if (profileJob_) profileJob_->cancel();
  // The worker gets copies and shared snapshots only: it never touches the study.
  auto result = std::make_shared<measure::LumenProfile>();
  const std::shared_ptr<const Volume> mask = lumen_->lumen();
  const std::vector<Vec3> points = path_->data().pointsMm;
  const measure::ProfileOptions options = options_;
  auto* job = new BackgroundJob(
      tr("Lumen profile"),
      [result, mask, points, options](Progress& p) {
        p.setMessage("cross-sections along the path");
        *result = measure::computeProfile(*mask, points, options, p.range());
      },
      inStatusBar ? nullptr : this);
  profileJob_ = job;
  emit computingChanged(true);
  const unsigned generation = generation_;
  connect(job, &BackgroundJob::progressChanged, this, &AnalysisPresenter::profileProgress);
  connect(job, &BackgroundJob::finished, this,
          [this, job, result, generation](bool ok, bool canceled, const QString& error) {
            if (profileJob_ == job) profileJob_ = nullptr;
            if (job->parent() == this) job->deleteLater();  // ours; else the main window's
            emit computingChanged(computing());
            if (generation != generation_) return;  // another path meanwhile
            if (ok) {
              profile_ = result;
              emit profileChanged();
            } else if (job->wasRefused()) {
              emit failed(tr("The lumen profile was not started: %1").arg(error));
            } else if (!canceled) {
              emit failed(tr("The lumen profile could not be computed: %1").arg(error));
            }
          });
  if (inStatusBar)
    runJob_(job);
  else
    job->start();
}

void AnalysisPresenter::cancelProfile() {
  if (profileJob_) profileJob_->cancel();
}

void AnalysisPresenter::setPosition(double sMm) {
  if (!frames_) return;
  positionMm_ = std::clamp(sMm, 0.0, pathLengthMm());
  emit positionChanged(positionMm_);
  updateSection();
  // The camera follows when a navigation obeys; its published position comes back through
  // onNavigationChanged() (the same s).
  navigation_.requestMove(pathId_, positionMm_);
}

void AnalysisPresenter::onNavigationChanged() {
  // The camera may fly another path now: the one analysed follows it.
  if (navigation_.valid() && navigation_.pathId() != pathId_) resolve();
  if (!frames_ || !navigation_.valid() || navigation_.pathId() != pathId_) return;
  const double s = std::clamp(navigation_.arcLengthMm(), 0.0, pathLengthMm());
  if (s == positionMm_ && section_) return;
  positionMm_ = s;
  emit positionChanged(positionMm_);
  updateSection();
}

void AnalysisPresenter::updateSection() {
  section_.reset();
  if (frames_ && lumen_) {
    const nav::PathFrame f = frames_->at(positionMm_);
    const measure::LinearSampler sampler(*lumen_->lumen(), 0);
    section_ = std::make_shared<measure::CrossSection>(measure::measureCrossSection(
        sampler, nav::fromGlm(f.position), nav::fromGlm(f.tangent), nav::fromGlm(f.normal)));
  }
  emit sectionChanged();
}

PlaneImage AnalysisPresenter::sectionImage(double halfWidthMm, int pixels) const {
  PlaneImage img;
  const std::shared_ptr<const Volume> v = volume();
  if (!frames_ || !v || pixels < 2 || !(halfWidthMm > 0)) return img;
  // The plane of the section (its u and v axes), else the path frame's.
  Vec3 origin, u, w;
  if (section_) {
    origin = section_->pointMm;
    u = section_->uAxis;
    w = section_->vAxis;
  } else {
    const nav::PathFrame f = frames_->at(positionMm_);
    origin = nav::fromGlm(f.position);
    u = nav::fromGlm(f.normal);
    w = cross(nav::fromGlm(f.tangent), u);
  }
  img.size = pixels;
  img.halfWidthMm = halfWidthMm;
  img.pixelMm = 2 * halfWidthMm / (pixels - 1);
  img.values.resize(static_cast<std::size_t>(pixels) * pixels);
  // Beyond the volume: its lowest value (air for a CT), as the CPR does.
  const measure::LinearSampler sampler(*v, v->range().first);
  const Vec3 i0 = sampler.index(origin), du = sampler.indexOffset(scale(u, img.pixelMm)),
             dv = sampler.indexOffset(scale(w, img.pixelMm));
  const double c = (pixels - 1) / 2.0;
  for (int y = 0; y < pixels; ++y)
    for (int x = 0; x < pixels; ++x) {
      const Vec3 idx = add(i0, add(scale(du, x - c), scale(dv, y - c)));
      img.values[static_cast<std::size_t>(y) * pixels + x] =
          static_cast<float>(sampler.atIndex(idx));
    }
  return img;
}

void AnalysisPresenter::setCprOptions(const measure::CprOptions& o) {
  if (o.mode == cprOptions_.mode && o.angleDeg == cprOptions_.angleDeg &&
      o.widthMm == cprOptions_.widthMm && o.spacingMm == cprOptions_.spacingMm)
    return;
  cprOptions_ = o;
  startCpr();
}

void AnalysisPresenter::cancelCpr() {
  cprPending_ = false;
  if (cprJob_) cprJob_->cancel();
}

void AnalysisPresenter::startCpr() {
  const std::shared_ptr<const Volume> v = volume();
  if (!path_ || !v) {
    cpr_.reset();
    emit cprChanged();
    return;
  }
  if (cprJob_) {
    // One job at a time: the running one stops and the new options start when it has.
    cprPending_ = true;
    cprJob_->cancel();
    return;
  }
  cprPending_ = false;
  const std::vector<Vec3> points = path_->data().pointsMm;
  const measure::CprOptions o = cprOptions_;
  const auto& sp = v->geometry().spacing;
  const double pixel = o.spacingMm > 0 ? o.spacingMm : std::min({sp[0], sp[1], sp[2]});
  const double pixels = (pathLengthMm() / pixel + 1) * (o.widthMm / pixel + 1);
  auto result = std::make_shared<measure::CprImage>();
  auto work = [result, v, points, o](Progress& p) {
    p.setMessage("reformatting along the path");
    *result = measure::curvedPlanarReformation(*v, points, o, p.range());
  };
  if (pixels <= kCprSynchronousPixels) {
    // Small: a few milliseconds, on the GUI thread.
    try {
      Progress p;
      work(p);
      cpr_ = result;
    } catch (const std::exception& e) {
      cpr_.reset();
      emit failed(tr("The CPR could not be computed: %1").arg(QString::fromUtf8(e.what())));
    }
    emit cprChanged();
    return;
  }
  // Large: a job of the pane's own (its progress and cancel in the CPR pane), so it does not
  // take the main window's one job slot from the profile.
  auto* job = new BackgroundJob(tr("CPR"), work, this);
  cprJob_ = job;
  emit cprComputingChanged(true);
  const unsigned generation = generation_;
  connect(job, &BackgroundJob::progressChanged, this, &AnalysisPresenter::cprProgress);
  connect(job, &BackgroundJob::finished, this,
          [this, job, result, generation](bool ok, bool canceled, const QString& error) {
            cprJob_ = nullptr;
            job->deleteLater();
            emit cprComputingChanged(false);
            if (cprPending_) {
              startCpr();
              return;
            }
            if (generation != generation_) return;
            if (ok) {
              cpr_ = result;
              emit cprChanged();
            } else if (!canceled) {
              emit failed(tr("The CPR could not be computed: %1").arg(error));
            }
          });
  job->start();
}

}  // namespace viren
