#include "UnfoldPresenter.h"

#include <algorithm>
#include <cmath>

#include "viren/core/AnalysedPath.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"

namespace viren {

namespace {

Vec3 unit(const Vec3& v) {
  const double n = norm(v);
  return n > 0 ? scale(v, 1 / n) : Vec3{0, 0, 0};
}

/// `v` without its component along unit `f`, normalised (zero when parallel).
Vec3 orthogonalTo(const Vec3& v, const Vec3& f) {
  const Vec3 o = sub(v, scale(f, dot(v, f)));
  return norm(o) > 1e-6 ? unit(o) : Vec3{0, 0, 0};
}

}  // namespace

QImage unfoldQImage(const coverage::UnfoldImage& image) {
  if (image.width <= 0 || image.height <= 0) return {};
  return QImage(image.rgb.data(), image.width, image.height, 3 * image.width, QImage::Format_RGB888)
      .copy();
}

CameraPose poseLookingAt(const nav::PathFrames& path, double sMm, const Vec3& targetMm,
                         const Vec3& up, double fieldOfViewDeg) {
  const nav::PathFrame f = path.at(sMm);
  const Vec3 eye = nav::fromGlm(f.position), tangent = nav::fromGlm(f.tangent);
  Vec3 forward = unit(sub(targetMm, eye));
  if (norm(forward) == 0) forward = tangent;
  Vec3 u = orthogonalTo(up, forward);
  if (norm(u) == 0) u = orthogonalTo(tangent, forward);
  if (norm(u) == 0) u = orthogonalTo(nav::fromGlm(f.normal), forward);
  CameraPose pose;
  pose.positionMm = eye;
  pose.forward = forward;
  pose.up = u;
  pose.fieldOfViewDeg = fieldOfViewDeg;
  return pose;
}

UnfoldPresenter::UnfoldPresenter(Study& study, NavigationPosition& navigation, QObject* parent)
    : QObject(parent), study_(study), navigation_(navigation) {
  // Any item can be the path or the active volume: each change resolves again, which costs
  // nothing when both stay the same.
  connect(&study_, &Study::itemAdded, this, [this] { resolve(); });
  connect(&study_, &Study::itemRemoved, this, [this] { resolve(); });
  connect(&study_, &Study::itemChanged, this, [this] { resolve(); });
  connect(&study_, &Study::activeVolumeChanged, this, [this] { resolve(); });
  connect(&study_, &Study::aboutToClear, this, [this] { forget(); });
  connect(&navigation_, &NavigationPosition::changed, this, &UnfoldPresenter::onNavigationChanged);
  resolve();
}

UnfoldPresenter::~UnfoldPresenter() {
  for (BackgroundJob* job : {job_.data(), cubeJob_.data()})
    if (job) {
      job->cancel();
      job->wait();
    }
}

std::shared_ptr<const Volume> UnfoldPresenter::volume() const { return volume_; }

QString UnfoldPresenter::hint() const {
  if (!volume_) return tr("No volume: open a CT (File > Open).");
  if (!frames_)
    return tr(
        "No path yet: compute one in the Centerline pane, or open a PATH.json "
        "(Navigate > Open path).");
  return {};
}

void UnfoldPresenter::resolve() {
  const ItemId id = analysedPath(study_, navigation_);
  auto item = study_.itemAs<PathItem>(id);
  auto volumeItem = study_.itemAs<VolumeItem>(study_.activeVolume());
  std::shared_ptr<const Volume> volume = volumeItem ? volumeItem->volume() : nullptr;
  if (id == pathId_ && item == path_ && volume == volume_ &&
      (!item || item->data().pointsMm == pathContent_.pointsMm))
    return;
  ++generation_;
  if (job_) job_->cancel();
  if (cubeJob_) cubeJob_->cancel();
  pathId_ = id;
  path_ = item;
  volume_ = volume;
  pathContent_ = item ? item->data() : PathData{};
  frames_.reset();
  if (item) {
    try {
      frames_ = std::make_shared<nav::PathFrames>(item->data().pointsMm);
    } catch (const std::exception&) {
      // Fewer than two distinct points: nothing to unfold (the hint says no path).
      path_.reset();
      pathId_ = 0;
    }
  }
  unfolded_.reset();
  unfoldedImage_ = QImage();
  cube_.reset();
  cubeImage_ = QImage();
  unfoldStale_ = cubeStale_ = true;
  const double s = cameraArcLengthMm();
  cubeS_ = cubeShownS_ = s >= 0 ? s : 0;
  emit pathChanged();
  emit unfoldedChanged();
  emit cubeChanged();
  startUnfold();
  startCube();
}

void UnfoldPresenter::forget() {
  ++generation_;
  if (job_) job_->cancel();
  if (cubeJob_) cubeJob_->cancel();
  pathId_ = 0;
  path_.reset();
  volume_.reset();
  pathContent_ = {};
  frames_.reset();
  unfolded_.reset();
  unfoldedImage_ = QImage();
  cube_.reset();
  cubeImage_ = QImage();
  unfoldStale_ = cubeStale_ = true;
  emit pathChanged();
  emit unfoldedChanged();
  emit cubeChanged();
}

void UnfoldPresenter::setPreset(LumenPreset preset) {
  if (preset == options_.preset) return;
  options_.preset = preset;
  unfoldStale_ = cubeStale_ = true;
  startUnfold();
  startCube();
}

void UnfoldPresenter::setColumns(int columns) {
  columns = std::clamp(columns, 16, 4096);
  if (columns == columns_) return;
  columns_ = columns;
  unfoldStale_ = true;
  startUnfold();
}

void UnfoldPresenter::setRowMm(double mm) {
  mm = std::clamp(mm, 0.1, 10.0);
  if (mm == rowMm_) return;
  rowMm_ = mm;
  unfoldStale_ = true;
  startUnfold();
}

void UnfoldPresenter::setFaceSize(int pixels) {
  pixels = std::clamp(pixels, 16, 1024);
  if (pixels == faceSize_) return;
  faceSize_ = pixels;
  cubeStale_ = true;
  startCube();
}

void UnfoldPresenter::setUnfoldedShown(bool shown) {
  unfoldedShown_ = shown;
  if (shown) startUnfold();
}

void UnfoldPresenter::setCubeShown(bool shown) {
  cubeShown_ = shown;
  if (shown) startCube();
}

void UnfoldPresenter::cancel() {
  pending_ = false;
  if (job_) job_->cancel();
}

void UnfoldPresenter::compute() {
  unfoldStale_ = true;
  startUnfold();
}

void UnfoldPresenter::startUnfold() {
  if (!unfoldedShown_ || !unfoldStale_ || !frames_ || !volume_) return;
  if (job_) {
    // One job at a time: the running one stops and the new one starts when it has.
    pending_ = true;
    job_->cancel();
    return;
  }
  pending_ = false;
  const auto frames = frames_;
  const auto volume = volume_;
  const coverage::UnfoldOptions o = options_;
  const int width = columns_;
  const int height =
      std::clamp(static_cast<int>(std::lround(frames->length() / rowMm_)) + 1, 2, 32768);
  auto result = std::make_shared<coverage::UnfoldImage>();
  auto work = [result, frames, volume, o, width, height](Progress& p) {
    p.setMessage("unfolding the wall along the path");
    *result = coverage::unfoldCylindrical(*volume, *frames, width, height, o, p.range());
  };
  auto* job = new BackgroundJob(tr("Unfolding"), work, this);
  job_ = job;
  emit computingChanged(true);
  const unsigned generation = generation_;
  connect(job, &BackgroundJob::progressChanged, this, &UnfoldPresenter::progress);
  connect(job, &BackgroundJob::finished, this,
          [this, job, result, generation](bool ok, bool canceled, const QString& error) {
            job_ = nullptr;
            job->deleteLater();
            emit computingChanged(false);
            if (pending_) {
              startUnfold();
              return;
            }
            if (generation != generation_) return;
            if (ok) {
              unfolded_ = result;
              unfoldedImage_ = unfoldQImage(*result);
              unfoldStale_ = false;
              emit unfoldedChanged();
            } else if (!canceled) {
              unfoldStale_ = false;  // not again until something changes
              emit failed(tr("The unfolded view could not be computed: %1").arg(error));
            }
          });
  job->start();
}

void UnfoldPresenter::startCube() {
  // While one runs, the wanted position only changes: the finished job starts the next one
  // at the latest position (coalesced).
  if (!cubeShown_ || !cubeStale_ || !frames_ || !volume_ || cubeJob_) return;
  const auto frames = frames_;
  const auto volume = volume_;
  const coverage::UnfoldOptions o = options_;
  const int face = faceSize_;
  const double s = cubeS_;
  auto result = std::make_shared<coverage::UnfoldImage>();
  auto work = [result, frames, volume, o, face, s](Progress& p) {
    p.setMessage("unfolded cube");
    *result = coverage::unfoldCube(*volume, *frames, s, face, o, p.range());
  };
  auto* job = new BackgroundJob(tr("Unfolded cube"), work, this);
  cubeJob_ = job;
  cubeStale_ = false;
  emit cubeComputingChanged(true);
  const unsigned generation = generation_;
  connect(job, &BackgroundJob::finished, this,
          [this, job, result, generation, s](bool ok, bool canceled, const QString& error) {
            cubeJob_ = nullptr;
            job->deleteLater();
            if (generation == generation_) {
              if (ok) {
                cube_ = result;
                cubeImage_ = unfoldQImage(*result);
                cubeShownS_ = s;
                emit cubeChanged();
              } else if (!canceled) {
                emit failed(tr("The unfolded cube could not be computed: %1").arg(error));
              }
            }
            emit cubeComputingChanged(false);
            startCube();
          });
  job->start();
}

double UnfoldPresenter::cameraArcLengthMm() const {
  if (!frames_ || !navigation_.valid() || navigation_.pathId() != pathId_) return -1;
  return std::clamp(navigation_.arcLengthMm(), 0.0, frames_->length());
}

int UnfoldPresenter::cameraRow() const {
  const double s = cameraArcLengthMm();
  if (!unfolded_ || s < 0 || unfolded_->rowS.empty()) return -1;
  const auto& rows = unfolded_->rowS;
  const auto it = std::lower_bound(rows.begin(), rows.end(), s);
  auto r = static_cast<std::size_t>(it - rows.begin());
  if (r == rows.size() || (r > 0 && s - rows[r - 1] < rows[r] - s)) --r;
  return static_cast<int>(r);
}

void UnfoldPresenter::onNavigationChanged() {
  // The camera may fly another path now: the one unfolded follows it.
  if (navigation_.valid() && navigation_.pathId() != pathId_) resolve();
  const double s = cameraArcLengthMm();
  if (s < 0) return;
  emit cameraMoved();
  if (s != cubeS_) {
    cubeS_ = s;
    cubeStale_ = true;
    startCube();
  }
}

void UnfoldPresenter::request(double sMm, const CameraPose& pose) {
  navigation_.requestPose(pathId_, sMm, pose);
  // Without a navigation nothing moves: the cube still goes to the point asked for.
  if (sMm != cubeS_) {
    cubeS_ = sMm;
    cubeStale_ = true;
    startCube();
  }
}

bool UnfoldPresenter::lookAtUnfolded(int column, int row) {
  const auto img = unfolded_;
  if (!img || !frames_ || column < 0 || row < 0 || column >= img->width || row >= img->height ||
      !img->hasHit(column, row))
    return false;
  const double s = img->rowS[static_cast<std::size_t>(row)];
  // Up is back along the path, as the image's top is the path's start.
  const Vec3 up = scale(nav::fromGlm(frames_->at(s).tangent), -1);
  request(s, poseLookingAt(*frames_, s, img->hit(column, row), up,
                           navigation_.camera().fieldOfViewDeg));
  return true;
}

bool UnfoldPresenter::lookAtCube(int x, int y) {
  const auto img = cube_;
  if (!img || !frames_) return false;
  const nav::PathFrame frame = frames_->at(cubeShownS_);
  coverage::CubeFace face = coverage::CubeFace::Front;
  Vec3 dir{0, 0, 0};
  if (!coverage::cubeRay(frame, img->width / 4, x, y, face, dir)) return false;
  const Vec3 target =
      img->hasHit(x, y) ? img->hit(x, y) : add(nav::fromGlm(frame.position), scale(dir, 10.0));
  request(cubeShownS_,
          poseLookingAt(*frames_, cubeShownS_, target, coverage::cubeFaceAxes(frame, face).up,
                        navigation_.camera().fieldOfViewDeg));
  return true;
}

}  // namespace viren
