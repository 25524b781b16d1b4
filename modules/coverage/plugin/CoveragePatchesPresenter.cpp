/// \file CoveragePatchesPresenter.cpp
/// CoveragePresenter's patches and their views, the undo steps (reset, reviewed, the automatic
/// fly-through's result), the fly-through job and the session state.
#include <QByteArray>
#include <QJsonObject>
#include <cmath>

#include "CoveragePresenter.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/nav/PathFrames.h"

namespace viren {

namespace {

/// One undo step of the coverage: the states (and what was flown) before and after.
class CoverageStatesCommand : public UndoCommand {
 public:
  struct State {
    std::vector<std::uint8_t> states;
    std::string flown;
    int frames = 0;
  };
  CoverageStatesCommand(Study& study, std::shared_ptr<CoverageItem> item, std::string text,
                        State after)
      : study_(study), item_(std::move(item)), text_(std::move(text)), after_(std::move(after)) {
    before_ = {item_->states(), item_->flown(), item_->frames()};
  }
  std::string text() const override { return text_; }
  void redo() override { apply(after_); }
  void undo() override { apply(before_); }

 private:
  void apply(const State& s) {
    item_->setStates(s.states);
    item_->setFlown(s.flown);
    item_->setFrames(s.frames);
    // The item may have left the study meanwhile (its surface replaced): nobody to tell then.
    if (study_.item(item_->id()) == item_) study_.notifyItemChanged(item_->id());
  }
  Study& study_;
  std::shared_ptr<CoverageItem> item_;
  std::string text_;
  State before_, after_;
};

/// The unseen triangles for the patches: reviewed ones count as unseen (they are listed, marked).
std::vector<std::uint8_t> seenOnly(const std::vector<std::uint8_t>& states) {
  std::vector<std::uint8_t> seen(states.size());
  for (std::size_t i = 0; i < states.size(); ++i)
    seen[i] = states[i] == CoverageItem::kSeen ? 1 : 0;
  return seen;
}

/// Whether the patch is reviewed: none of its triangles is left unseen and not reviewed (some
/// may have been seen since the patches were listed), and at least one is marked reviewed.
bool allReviewed(const coverage::Patch& p, const std::vector<std::uint8_t>& states) {
  bool any = false;
  for (const std::int32_t t : p.triangles) {
    const std::uint8_t s = states[static_cast<std::size_t>(t)];
    if (s == CoverageItem::kUnseen) return false;
    any = any || s == CoverageItem::kReviewed;
  }
  return any;
}

QJsonObject criteriaJson(const CoverageItem::Criteria& c) {
  return {
      {"maxAngleDeg", c.maxAngleDeg}, {"maxDistanceMm", c.maxDistanceMm}, {"passSize", c.passSize}};
}

}  // namespace

void CoveragePresenter::recount() {
  seenMm2_ = reviewedMm2_ = 0;
  std::uint64_t key = 1469598103934665603ull;  // FNV-1a over the seen triangles' ids
  if (item_ && renderer_) {
    const auto& states = item_->states();
    const auto& area = renderer_->wall().areaMm2;
    for (std::size_t i = 0; i < states.size() && i < area.size(); ++i) {
      if (states[i] == CoverageItem::kSeen) {
        seenMm2_ += area[i];
        key = (key ^ i) * 1099511628211ull;
      } else if (states[i] == CoverageItem::kReviewed) {
        reviewedMm2_ += area[i];
      }
    }
  }
  seenKey_ = key;
  if (item_) item_->setAreas(wallAreaMm2(), seenMm2_, reviewedMm2_);
  if (seenKey_ != patchesKey_) {
    patchesDirty_ = true;
    restTimer_.start();
  }
  // Reviewed marks change no patch, only its flag.
  bool changed = false;
  if (item_)
    for (PatchRow& row : patches_) {
      const bool r = allReviewed(row.patch, item_->states());
      changed = changed || r != row.reviewed;
      row.reviewed = r;
    }
  if (changed) emit patchesChanged();
}

void CoveragePresenter::computePatches() {
  if (!ready()) {
    emit failed(hint());
    return;
  }
  startPatches();
}

void CoveragePresenter::startPatches() {
  if (!ready()) return;
  if (patchJob_) {
    patchesAgain_ = true;  // the newer coverage once the running one has stopped
    patchJob_->cancel();
    return;
  }
  patchesAgain_ = false;
  const std::vector<std::uint8_t> states = item_->states();
  const std::uint64_t key = seenKey_;
  auto renderer = renderer_;
  auto frames = frames_;
  coverage::BestViewOptions options;
  const double fov = navigation_.camera().fieldOfViewDeg;
  options.fieldOfViewDeg = fov > 0 && fov < 180 ? fov : 90;
  options.criteria = {criteria_.maxAngleDeg, criteria_.maxDistanceMm};
  const int count = bestViews_;
  auto rows = std::make_shared<std::vector<PatchRow>>();
  auto* job = new BackgroundJob(
      tr("Unseen patches"),
      [states, renderer, frames, options, count, rows](Progress& p) {
        p.setMessage("unseen patches");
        std::vector<coverage::Patch> patches =
            coverage::unseenPatches(renderer->wall(), seenOnly(states));
        p.throwIfCanceled();
        if (frames && !patches.empty())
          coverage::findBestViews(*renderer, *frames, patches, options, p.range(0.1, 1), count);
        for (coverage::Patch& patch : patches) {
          const bool reviewed = allReviewed(patch, states);
          rows->push_back({std::move(patch), reviewed});
        }
      },
      this);
  patchJob_ = job;
  emit patchesComputingChanged(true);
  const unsigned generation = generation_;
  connect(job, &BackgroundJob::finished, this,
          [this, job, rows, key, generation](bool ok, bool canceled, const QString& error) {
            if (patchJob_ == job) patchJob_ = nullptr;
            job->deleteLater();
            emit patchesComputingChanged(false);
            if (generation != generation_) return;
            if (patchesAgain_) {
              startPatches();
              return;
            }
            if (!ok) {
              if (!canceled) emit failed(tr("The unseen patches failed: %1").arg(error));
              return;
            }
            patches_ = std::move(*rows);
            patchesKey_ = key;
            patchesDirty_ = key != seenKey_;
            selected_ = -1;
            recount();  // reviewed flags of marks made meanwhile
            emit patchesChanged();
            emit selectionChanged(-1);
          });
  job->start();
}

void CoveragePresenter::selectPatch(int index) {
  if (index < -1 || index >= patchCount()) return;
  selected_ = index;
  emit selectionChanged(index);
  if (index < 0) return;
  const coverage::Patch& p = patches_[static_cast<std::size_t>(index)].patch;
  if (p.hasView && pathId_ != 0) navigation_.requestPose(pathId_, p.viewArcMm, p.view);
}

void CoveragePresenter::markReviewed(int index) {
  if (!item_ || index < 0 || index >= patchCount()) return;
  std::vector<std::uint8_t> after = item_->states();
  bool any = false;
  for (const std::int32_t t : patches_[static_cast<std::size_t>(index)].patch.triangles) {
    std::uint8_t& s = after[static_cast<std::size_t>(t)];
    if (s == CoverageItem::kUnseen) {
      s = CoverageItem::kReviewed;
      any = true;
    }
  }
  if (any) pushStates(tr("Mark patch reviewed"), std::move(after), item_->flown(), frames());
}

int CoveragePresenter::selectNextUnreviewed() {
  const int n = patchCount();
  for (int k = 1; k <= n; ++k) {
    const int i = (selected_ + k + n) % n;
    if (!patches_[static_cast<std::size_t>(i)].reviewed) {
      selectPatch(i);
      return i;
    }
  }
  return -1;
}

void CoveragePresenter::reset() {
  if (!item_) return;
  pushStates(tr("Reset coverage"), std::vector<std::uint8_t>(item_->triangleCount(), 0), {}, 0);
}

void CoveragePresenter::pushStates(const QString& text, std::vector<std::uint8_t> after,
                                   const std::string& flown, int frames) {
  notifyTimer_.stop();  // the command tells the observers itself
  study_.undoStack().push(std::make_unique<CoverageStatesCommand>(
      study_, item_, text.toStdString(),
      CoverageStatesCommand::State{std::move(after), flown, frames}));
}

bool CoveragePresenter::runFlight(const coverage::FlightOptions& options) {
  if (!ready() || !frames_) {
    emit failed(ready() ? tr("The path cannot be flown.") : hint());
    return false;
  }
  if (flightJob_) {
    emit failed(tr("The automatic fly-through is running already."));
    return false;
  }
  auto result = std::make_shared<coverage::CoverageResult>();
  auto renderer = renderer_;
  const std::vector<Vec3> points = pathPoints_;
  auto* job = new BackgroundJob(
      tr("Automatic fly-through coverage"), [renderer, points, options, result](Progress& p) {
        p.setMessage("rendering the fly-through");
        *result = coverage::simulateFlight(*renderer, points, options, p.range());
      });
  flightJob_ = job;
  emit flightRunningChanged(true);
  const unsigned generation = generation_;
  const std::string flown = QString("automatic fly-through %1, %2 degrees, step %3 mm")
                                .arg(QString::fromStdString(directionsName(options.directions)))
                                .arg(options.fieldOfViewDeg)
                                .arg(options.stepMm)
                                .toStdString();
  connect(job, &BackgroundJob::finished, this,
          [this, job, result, generation, flown](bool ok, bool canceled, const QString& error) {
            if (flightJob_ == job) flightJob_ = nullptr;
            if (job->parent() == this) job->deleteLater();
            emit flightRunningChanged(false);
            if (generation != generation_ || !item_) return;
            if (!ok) {
              if (job->wasRefused()) {
                emit failed(tr("The automatic fly-through was not started: %1").arg(error));
              } else if (!canceled) {
                emit failed(tr("The automatic fly-through failed: %1").arg(error));
              }
              return;
            }
            if (result->seen.size() != item_->triangleCount()) return;
            // The fly-through's view replaces the coverage; reviewed marks stay where it saw
            // nothing.
            std::vector<std::uint8_t> after = result->seen;
            const auto& before = item_->states();
            for (std::size_t i = 0; i < after.size(); ++i)
              after[i] = after[i] ? CoverageItem::kSeen
                                  : (before[i] == CoverageItem::kReviewed ? CoverageItem::kReviewed
                                                                          : CoverageItem::kUnseen);
            pushStates(tr("Automatic fly-through coverage"), after, flown, result->frames);
            // Its patches come with their views: no computation again.
            patches_.clear();
            for (coverage::Patch& p : result->patches) {
              const bool reviewed = allReviewed(p, after);
              patches_.push_back({std::move(p), reviewed});
            }
            patchesKey_ = seenKey_;
            patchesDirty_ = false;
            selected_ = -1;
            emit patchesChanged();
            emit selectionChanged(-1);
          });
  if (runJob_) {
    runJob_(job);
  } else {
    job->setParent(this);
    job->start();
  }
  return true;
}

QJsonObject CoveragePresenter::saveState() const {
  if (!item_ || pathId_ == 0) return {};
  const auto& s = item_->states();
  const QByteArray raw(reinterpret_cast<const char*>(s.data()), static_cast<int>(s.size()));
  return {{"path", static_cast<double>(pathId_)},
          {"triangles", static_cast<double>(s.size())},
          {"states", QString::fromLatin1(qCompress(raw, 9).toBase64())},
          {"criteria", criteriaJson(item_->criteria())},
          {"flown", QString::fromStdString(item_->flown())},
          {"frames", item_->frames()}};
}

void CoveragePresenter::restoreState(const QJsonObject& o, const std::map<ItemId, ItemId>& idMap) {
  const auto it = idMap.find(static_cast<ItemId>(o.value("path").toDouble(0)));
  const double n = o.value("triangles").toDouble(-1);
  if (it == idMap.end() || !(n >= 1) || n != std::floor(n)) return;  // nothing we understand
  const QByteArray raw =
      qUncompress(QByteArray::fromBase64(o.value("states").toString().toLatin1()));
  if (raw.size() != static_cast<int>(n)) {
    emit warning(tr("The session's coverage is damaged and was not restored."));
    return;
  }
  PendingRestore r;
  r.path = it->second;
  r.triangles = static_cast<std::size_t>(n);
  r.states.assign(raw.begin(), raw.end());
  for (std::uint8_t& b : r.states)
    if (b > CoverageItem::kReviewed) b = CoverageItem::kUnseen;
  const QJsonObject c = o.value("criteria").toObject();
  r.criteria.maxAngleDeg = c.value("maxAngleDeg").toDouble(r.criteria.maxAngleDeg);
  r.criteria.maxDistanceMm = c.value("maxDistanceMm").toDouble(r.criteria.maxDistanceMm);
  r.criteria.passSize = c.value("passSize").toInt(r.criteria.passSize);
  r.flown = o.value("flown").toString().toStdString();
  r.frames = o.value("frames").toInt(0);
  restore_ = std::move(r);
  applyPendingRestore();
}

void CoveragePresenter::applyPendingRestore() {
  if (!restore_ || !ready() || restore_->path != pathId_) return;
  PendingRestore r = std::move(*restore_);
  restore_.reset();
  if (r.triangles != item_->triangleCount()) {
    emit warning(tr("The session's coverage was not restored: the path's surface has %1 "
                    "triangles now, the coverage was of %2.")
                     .arg(item_->triangleCount())
                     .arg(r.triangles));
    return;
  }
  item_->setStates(std::move(r.states));
  item_->setFlown(r.flown);
  item_->setFrames(r.frames);
  item_->setCriteria(r.criteria);
  setCriteria(r.criteria);
  notifyTimer_.stop();
  study_.notifyItemChanged(item_->id());
}

}  // namespace viren
