// PathPresenter's end points from outside the crosshair: a point picked on the surface in 3D and
// the ends proposed from the skeleton (path::farthestEndPoints) in a background job.
#include <memory>

#include "PathPresenter.h"
#include "PathViewModel.h"
#include "viren/core/Volume.h"

namespace viren {

bool PathPresenter::setEndAtSurfacePoint(bool start, const Vec3& world) {
  // The lumen the surface was made of (cavities filled): the mesh lies on its boundary, so the
  // picked point is at most half a voxel from one of its voxels.
  std::shared_ptr<const Volume> lumen = result_ ? result_->result.lumen : nullptr;
  try {
    if (!lumen) lumen = maskSnapshot();
    const std::int64_t v = path::snapToObject(lumen->dataAs<std::uint8_t>(), lumen->geometry(),
                                              world, start ? "start point" : "target point");
    const auto& d = lumen->geometry().dimensions;
    const Vec3 index{double(v % d[0]), double((v / d[0]) % d[1]), double(v / (d[0] * d[1]))};
    const Vec3 inside = lumen->geometry().indexToWorld(index);
    if (start)
      setStart(inside);
    else
      setTarget(inside);
    return true;
  } catch (const std::exception& e) {
    emit failed(QString::fromUtf8(e.what()));
    return false;
  }
}

void PathPresenter::proposeEnds() {
  if (proposing_) return;  // one proposal at a time; the pane's button is off meanwhile
  std::shared_ptr<const Volume> mask;
  try {
    mask = maskSnapshot();
  } catch (const std::exception& e) {
    emit failed(QString::fromUtf8(e.what()));
    return;
  }
  // The worker gets copies (options) and the shared snapshot, never the presenter or the study.
  const path::CenterlineOptions options = options_;
  auto found = std::make_shared<std::optional<path::ProposedEnds>>();
  auto* bg = new BackgroundJob(tr("Propose path ends"), [mask, options, found](Progress& p) {
    const path::SkeletonGraph graph = path::computeSkeleton(*mask, options, p.range(0, 0.98));
    p.throwIfCanceled();
    p.setMessage("farthest end points");
    *found = path::farthestEndPoints(graph);
    p.setFraction(1.0);
  });
  proposing_ = true;
  proposeJob_ = bg;
  const int generation = generation_;
  emit proposalChanged();
  connect(bg, &BackgroundJob::finished, this,
          [this, bg, found, generation](bool ok, bool wasCanceled, const QString& error) {
            if (generation != generation_) return;  // the study was closed meanwhile
            proposing_ = false;
            proposeJob_ = nullptr;
            if (bg->wasRefused()) {
              emit notStarted(error);
            } else if (ok && *found) {
              proposal_ = *found;
              updateOverlays();
            } else if (ok) {
              emit failed(
                  tr("The object's skeleton has no two end points to propose (a closed "
                     "ring or a single blob): set start and target by hand."));
            } else if (wasCanceled) {
              emit canceled();
            } else {
              emit failed(error);
            }
            emit proposalChanged();
          });
  view_.runJob(bg);
}

void PathPresenter::acceptProposedEnds() {
  if (!proposal_) return;
  const path::ProposedEnds p = *proposal_;
  proposal_.reset();
  setStart(p.startMm);
  setTarget(p.targetMm);  // both update the markers, the proposal's among them
  emit proposalChanged();
}

void PathPresenter::dismissProposedEnds() {
  if (!proposal_) return;
  proposal_.reset();
  updateOverlays();
  emit proposalChanged();
}

}  // namespace viren
