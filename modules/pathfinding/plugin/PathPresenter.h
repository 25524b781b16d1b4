#pragma once
/// \file PathPresenter.h
/// The Centerline pane's presenter, shared with the module's menu actions: the mask (a label map
/// of the active volume, one of its labels or all, or a uint8 volume on its grid), start and
/// target (world LPS mm), the options, the computation as a background job, and the last result
/// with the mask snapshot it was computed from. It knows the study and a PathViewModel (the
/// crosshair, the slice markers, the job slot), not QWidget or the slice viewer, so tests run it
/// without a display.
///
/// A result is published into the study as one undoable step (PublishCenterlineCommand): the
/// lumen it was computed in (LumenItem), that lumen's surface (SurfaceItem, also what the 3D view
/// shows) and the path (PathItem) referring to both; a new result replaces the one published
/// before for the same volume in the same step, so Undo brings the earlier path back. When the
/// study is closed (Study::aboutToClear) the presenter stops its job and forgets its points,
/// result and markers.

#include <QColor>
#include <QObject>
#include <QPointer>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

#include "viren/core/BackgroundJob.h"
#include "viren/core/MaskChoices.h"
#include "viren/core/StudyItem.h"
#include "viren/path/Centerline.h"
#include "viren/path/EndProposal.h"
#include "viren/surface/Surface.h"

namespace viren {

class ModuleContext;
class PathViewModel;
class Study;
class Volume;

/// One computed centerline with what it was computed from.
struct PathComputation {
  path::CenterlineResult result;
  std::shared_ptr<const Volume> mask;  ///< the 0/1 uint8 snapshot the job used
  /// The surface of result.lumen (world LPS mm), published as the SurfaceItem.
  surface::SurfaceResult surface;
  ItemId maskItem = 0;  ///< the study item the snapshot was taken from
  int maskLabel = 0;    ///< its label (0 = every nonzero voxel)
  /// surface::maskFingerprint of the snapshot (the export compares the mask as it is now).
  std::uint64_t maskFingerprint = 0;
  QString maskName;
  Vec3 start{0, 0, 0}, target{0, 0, 0};  ///< as requested (world LPS mm)
  double totalSeconds = 0;               ///< sum of result.seconds
};

/// The items a published result put into the study (0 = none).
struct PublishedCenterline {
  ItemId lumen = 0, surface = 0, path = 0;
};

/// Colour of a PathPresenter marker (by its id), shared by the slice markers and the 3D view.
QColor pathOverlayColor(const char* overlayId);

/// The surface options of the SurfaceItem a centerline publishes (extractSurface's defaults); the
/// surface export uses that item when its own settings are these.
surface::SurfaceOptions publishedSurfaceOptions();

class PathPresenter : public QObject {
  Q_OBJECT
 public:
  /// Ids of the markers the presenter sets.
  static constexpr const char* kSkeletonOverlay = "pathfinding.skeleton";
  static constexpr const char* kPathOverlay = "pathfinding.path";
  static constexpr const char* kStartOverlay = "pathfinding.start";
  static constexpr const char* kTargetOverlay = "pathfinding.target";
  /// The proposed ends (proposeEnds), until accepted or dismissed.
  static constexpr const char* kProposalOverlay = "pathfinding.proposal";

  PathPresenter(Study& study, ModuleContext& modules, PathViewModel& view);
  ~PathPresenter() override;

  Study& study() { return study_; }
  /// Every file saveSkeleton(file) creates or replaces.
  std::vector<std::string> skeletonOutputFiles(const std::string& file) const;

  /// A study item that can serve as the mask: a label map, or a uint8 volume.
  using MaskChoice = viren::MaskChoice;
  /// The active volume's label maps, then uint8 volumes on its grid (or the active volume itself
  /// when it is uint8), in study order: with several volumes open, only what belongs to the one
  /// shown.
  std::vector<MaskChoice> maskChoices() const;
  /// The chosen mask item; when none was chosen (or it is gone), the label map derived from the
  /// active volume, else the first choice; 0 when there is none.
  ItemId maskItem() const;
  void setMaskItem(ItemId id);
  /// Label value of a label map that is the object; 0 = every nonzero label.
  int maskLabel() const { return labelFor_ == maskItem() ? label_ : 0; }
  void setMaskLabel(int value);
  /// The chosen mask as a fresh 0/1 uint8 volume (label maps are copied, so later edits do not
  /// reach a running job). Throws viren::Error when there is no mask.
  std::shared_ptr<const Volume> maskSnapshot() const;

  const std::optional<Vec3>& start() const { return start_; }
  const std::optional<Vec3>& target() const { return target_; }
  void setStart(std::optional<Vec3> world);
  void setTarget(std::optional<Vec3> world);
  /// Start at the slice views' crosshair.
  void setStartAtCrosshair();
  void setTargetAtCrosshair();
  /// Start at the first seed of the active volume's seed list; target at the last seed when
  /// there are two or more. False when it has no seeds.
  bool takeSeeds();

  /// Start or target at a point picked on the lumen's surface in a 3D view (world LPS mm): the
  /// object voxel the point lies in or touches (path::snapToObject on the last result's lumen,
  /// else on the mask), at its centre, so the end lies inside the lumen and not on its wall.
  /// False (and failed()) when the point is not at the object.
  bool setEndAtSurfacePoint(bool start, const Vec3& world);

  /// Proposes start and target in a background job: the mask's skeleton (computeSkeleton with
  /// the pane's options) and its two end points farthest apart along it
  /// (path::farthestEndPoints). The proposal arrives as endsProposed(); shown as markers until
  /// acceptProposedEnds() or dismissProposedEnds().
  void proposeEnds();
  bool isProposing() const { return proposing_; }
  const std::optional<path::ProposedEnds>& proposedEnds() const { return proposal_; }
  /// Start and target become the proposal's (one click); the proposal goes.
  void acceptProposedEnds();
  void dismissProposedEnds();

  path::CenterlineOptions& options() { return options_; }

  /// Starts the computation in a background job. Problems found before starting (no mask, no
  /// start or target, a job running) and failures of the job arrive as failed(); a result as
  /// resultChanged() after it was published.
  void compute();
  bool isComputing() const { return computing_; }

  /// The last successful computation (null before the first).
  const std::shared_ptr<const PathComputation>& result() const { return result_; }
  /// The study items of the last result, while they are in the study (all 0 after its undo).
  PublishedCenterline published() const;
  void clearResult();

  bool showSkeleton() const { return showSkeleton_; }
  bool showPath() const { return showPath_; }
  void setShowSkeleton(bool on);
  void setShowPath(bool on);

  /// Writes the last result's PATH.json (the `viren-cli centerline` format). Throws viren::Error.
  void savePath(const std::string& file) const;
  /// Writes the last result's skeleton as a 0/1 uint8 volume in the mask's grid. Throws.
  void saveSkeleton(const std::string& file) const;

 signals:
  /// The study's candidate masks, the choice, start or target changed.
  void inputsChanged();
  void computingChanged(bool computing);
  void resultChanged();
  /// A computation could not start or failed (not when canceled); `message` says why.
  void failed(const QString& message);
  /// The last computation was canceled by the user.
  void canceled();
  /// proposeEnds() found ends (proposedEnds()), or the proposal was accepted or dismissed.
  void proposalChanged();
  /// A computation was not started because other work is running (this one's, or another job
  /// in the main window's slot); `message` says why. Shown without a box, so the running
  /// work's Cancel button stays reachable.
  void notStarted(const QString& message);

 private:
  void updateOverlays();
  /// Puts the result into the study (lumen, surface, path) as one undoable step that replaces
  /// what the last result of the same volume published.
  void publish();
  /// Study::aboutToClear: stop the job, forget points, result and markers.
  void forgetStudy();

  Study& study_;
  ModuleContext& modules_;
  PathViewModel& view_;
  ItemId mask_ = 0;
  int label_ = 0;
  ItemId labelFor_ = 0;  ///< the mask item label_ was chosen for (another item: all labels)
  std::optional<Vec3> start_, target_;
  path::CenterlineOptions options_;
  std::shared_ptr<const PathComputation> result_;
  bool computing_ = false;
  bool showSkeleton_ = true, showPath_ = true;
  /// What each result put into the study, newest last (one per computation still published).
  std::vector<PublishedCenterline> publishedSets_;
  QPointer<BackgroundJob> job_;         ///< the running computation (null when none)
  QPointer<BackgroundJob> proposeJob_;  ///< the running end proposal (null when none)
  bool proposing_ = false;
  std::optional<path::ProposedEnds> proposal_;
  /// Counts study closes: a job started before the last one finishes into nothing.
  int generation_ = 0;
  /// The path markers drawn now (one per path item of the active volume), so the ones of paths
  /// that went away are removed.
  std::vector<QString> pathMarkers_;
};

}  // namespace viren
