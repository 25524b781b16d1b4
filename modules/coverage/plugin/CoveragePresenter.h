#pragma once
/// \file CoveragePresenter.h
/// The workstation's live wall coverage (issue 16), between the study and the Coverage pane:
/// - follows the path the endoscope flies (NavigationPosition) and that path's SurfaceItem
///   (PathData::surfaceId); when the surface appears, builds its WallMesh and VisibilityRenderer
///   in a background job of its own, then finds or adds the surface's CoverageItem (not an undo
///   step: a derived item, as the surface is); a surface removed takes its coverage items out of
///   the study, and an undo that brings the surface back brings them back;
/// - for each camera move (NavigationPosition::changed() and camera()) runs a visibility pass
///   (passSize x passSize pixels at the camera's field of view) on a worker thread of its own, at
///   most one in flight and only the latest pose queued, so the GUI thread and the flight never
///   wait; each result is merged into the item on the GUI thread (seen beats reviewed), and
///   observers hear Study::itemChanged at most four times a second;
/// - recomputes the unseen patches (and the best views of the first bestViewCount()) off the
///   GUI thread when the flight rests for restDelayMs() or on request; a patch selected puts the
///   camera on its best view (NavigationPosition::requestPose); marking reviewed, resetting and
///   the automatic fly-through's result are undoable study commands;
/// - saves and restores the coverage with the session (saveState / restoreState: the path id,
///   the triangle count, the bytes compressed and base64), applied once the path's surface is
///   prepared again with the same triangle count (else warning()).
/// QtCore/QtGui only: tests run it without a display. The study's aboutToClear() stops every
/// job and forgets everything.

#include <QJsonObject>
#include <QObject>
#include <QPointer>
#include <QString>
#include <QTimer>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "viren/core/BackgroundJob.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/Finding.h"
#include "viren/coverage/Coverage.h"

namespace viren::nav {
class PathFrames;
}

namespace viren {

class NavigationPosition;
class PathItem;
class Study;
class LiveVisibility;

/// One row of the Coverage pane's patch table.
struct PatchRow {
  coverage::Patch patch;
  bool reviewed = false;  ///< marked reviewed (no triangle of it left unseen and unreviewed)
};

class CoveragePresenter : public QObject {
  Q_OBJECT
  // For tests and scripting.
  Q_PROPERTY(double seenPercent READ seenPercent)
  Q_PROPERTY(int patchCount READ patchCount)
  Q_PROPERTY(bool live READ live WRITE setLive)
  Q_PROPERTY(bool ready READ ready)
  Q_PROPERTY(QString hint READ hint)
  Q_PROPERTY(int passesPending READ passesPending)
  Q_PROPERTY(int frames READ frames)
  Q_PROPERTY(double seenAreaMm2 READ seenAreaMm2)
  Q_PROPERTY(double reviewedAreaMm2 READ reviewedAreaMm2)
  Q_PROPERTY(bool patchesComputing READ patchesComputing)
  Q_PROPERTY(int selectedPatch READ selectedPatch)
 public:
  using RunJob = std::function<void(BackgroundJob*)>;
  /// `study` and `navigation` must outlive the presenter.
  CoveragePresenter(Study& study, NavigationPosition& navigation, RunJob runJob,
                    QObject* parent = nullptr);
  ~CoveragePresenter() override;

  // --- what it follows --------------------------------------------------------------------------
  ItemId pathItem() const { return pathId_; }
  ItemId surfaceItem() const { return surfaceId_; }
  /// The wall is built and the item exists: passes run, the numbers mean something.
  bool ready() const { return renderer_ && item_; }
  /// The wall of the surface is being built.
  bool preparing() const { return wallJob_ != nullptr; }
  /// Why there is no coverage, as a sentence that says what to do; empty when ready().
  QString hint() const;
  /// The coverage item (null until ready()).
  std::shared_ptr<CoverageItem> item() const { return item_; }
  std::shared_ptr<const coverage::VisibilityRenderer> renderer() const { return renderer_; }
  NavigationPosition& navigation() const { return navigation_; }

  // --- the numbers ------------------------------------------------------------------------------
  double wallAreaMm2() const;
  double seenAreaMm2() const { return seenMm2_; }
  double reviewedAreaMm2() const { return reviewedMm2_; }
  double seenPercent() const;
  /// Visibility passes merged since the item was created or reset.
  int frames() const { return item_ ? item_->frames() : 0; }

  // --- live coverage ----------------------------------------------------------------------------
  bool live() const { return live_; }
  /// Off: camera moves are ignored (the state stays); on again: the current pose is passed.
  void setLive(bool on);
  const CoverageItem::Criteria& criteria() const { return criteria_; }
  /// New criteria apply to the passes from now on (and are stored with the item).
  void setCriteria(const CoverageItem::Criteria& c);
  /// Passes queued or running (0 when idle): tests wait for it.
  int passesPending() const { return pending_; }
  /// Clears the coverage (one undo step).
  Q_INVOKABLE void reset();

  // --- the unseen patches -----------------------------------------------------------------------
  const std::vector<PatchRow>& patches() const { return patches_; }
  int patchCount() const { return static_cast<int>(patches_.size()); }
  bool patchesComputing() const { return patchJob_ != nullptr; }
  /// Whether the patches are older than the coverage (recomputed when the flight rests).
  bool patchesStale() const { return patchesDirty_; }
  /// Recomputes the patches and their views now (a running computation is restarted).
  Q_INVOKABLE void computePatches();
  int bestViewCount() const { return bestViews_; }
  void setBestViewCount(int n) { bestViews_ = n; }
  int restDelayMs() const { return restTimer_.interval(); }
  void setRestDelayMs(int ms) { restTimer_.setInterval(ms); }
  /// Selects patch `index` (-1: none) and, when it has a view, asks the camera to go there.
  Q_INVOKABLE void selectPatch(int index);
  int selectedPatch() const { return selected_; }
  /// Marks the unseen triangles of patch `index` reviewed (one undo step).
  Q_INVOKABLE void markReviewed(int index);
  /// Selects the first unreviewed patch after the selected one (wrapping) and flies there;
  /// returns its index, -1 when every patch is reviewed.
  Q_INVOKABLE int selectNextUnreviewed();

  // --- the automatic fly-through ----------------------------------------------------------------
  /// simulateFlight along the path as a job through RunJob (progress and cancel in the status
  /// bar); its result replaces the coverage (one undo step). False (and failed()) without a wall.
  bool runFlight(const coverage::FlightOptions& options);
  bool flightRunning() const { return flightJob_ != nullptr; }

  // --- the session ------------------------------------------------------------------------------
  /// {} without a coverage; else path, triangles, states (qCompress + base64), criteria, flown.
  QJsonObject saveState() const;
  /// Applies `state` (its path id mapped through `idMap`) once the path's wall is ready; a
  /// different triangle count is refused with warning().
  void restoreState(const QJsonObject& state, const std::map<ItemId, ItemId>& idMap);

 signals:
  /// The path, the surface, ready() or preparing() changed.
  void stateChanged();
  /// The numbers changed (throttled with the item's notifications).
  void coverageChanged();
  void patchesChanged();
  void patchesComputingChanged(bool computing);
  void selectionChanged(int index);
  void flightRunningChanged(bool running);
  /// Something the user should know that is not an error (a session's coverage not restored).
  void warning(const QString& message);
  void failed(const QString& message);

 private:
  void resolve();
  void forget();
  void startWall();
  void adoptWall(std::shared_ptr<const coverage::VisibilityRenderer> renderer);
  void onNavigationChanged();
  void submitPass();
  void onPassDone(unsigned generation, const std::vector<std::int32_t>& ids);
  void scheduleNotify();
  void notifyNow();
  void onItemChanged(ItemId id);
  void recount();
  void startPatches();
  void applyPendingRestore();
  /// Pushes the states `after` (and what was flown) as one undo step named `text`.
  void pushStates(const QString& text, std::vector<std::uint8_t> after, const std::string& flown,
                  int frames);

  Study& study_;
  NavigationPosition& navigation_;
  RunJob runJob_;
  ItemId pathId_ = 0;
  ItemId surfaceId_ = 0;
  std::shared_ptr<const SurfaceItem> surface_;
  std::shared_ptr<const nav::PathFrames> frames_;
  std::vector<Vec3> pathPoints_;  ///< what frames_ was built from
  std::shared_ptr<const coverage::VisibilityRenderer> renderer_;
  std::shared_ptr<CoverageItem> item_;
  std::unique_ptr<LiveVisibility> worker_;
  QPointer<BackgroundJob> wallJob_, patchJob_, flightJob_;
  bool live_ = true;
  CoverageItem::Criteria criteria_;
  int pending_ = 0;
  double seenMm2_ = 0, reviewedMm2_ = 0;
  std::vector<PatchRow> patches_;
  std::uint64_t seenKey_ = 0;     ///< a hash of which triangles are seen (recount)
  std::uint64_t patchesKey_ = 0;  ///< seenKey_ when the patches were computed
  bool patchesDirty_ = false;
  bool patchesAgain_ = false;  ///< computePatches while a computation ran
  int bestViews_ = 20;
  int selected_ = -1;
  QTimer notifyTimer_;  ///< the throttle of Study::itemChanged
  QTimer restTimer_;    ///< the flight rests: patches again
  unsigned generation_ = 0;
  struct PendingRestore {
    ItemId path = 0;
    std::size_t triangles = 0;
    std::vector<std::uint8_t> states;
    CoverageItem::Criteria criteria;
    std::string flown;
    int frames = 0;
  };
  std::optional<PendingRestore> restore_;
  /// Coverage items taken out of the study with their surface, by the surface's id.
  std::map<ItemId, std::vector<std::shared_ptr<CoverageItem>>> orphans_;
  bool clearing_ = false;  ///< Study::clear is removing the items
};

}  // namespace viren
