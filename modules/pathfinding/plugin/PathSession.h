#pragma once
/// \file PathSession.h
/// State the Centerline pane and the module's menu actions share: the mask (a label map, one of
/// its labels or all, or a uint8 volume of the study), start and target (world LPS mm), the
/// options, and the last result with the mask snapshot it was computed from. Computing runs as
/// a background job (UiContext::runJob). The session draws start, target, skeleton and path over
/// the slice views as world overlays (SliceViewerModel::setWorldOverlay).

#include <QColor>
#include <QObject>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "logic/Centerline.h"
#include "viren/core/MaskChoices.h"
#include "viren/core/StudyItem.h"

namespace viren {

class Study;
class Volume;
struct UiContext;

/// One computed centerline with what it was computed from.
struct PathComputation {
  path::CenterlineResult result;
  std::shared_ptr<const Volume> mask;    ///< the 0/1 uint8 snapshot the job used
  vtkSmartPointer<vtkPolyData> surface;  ///< mask surface in grid index coordinates
  QString maskName;
  Vec3 start{0, 0, 0}, target{0, 0, 0};  ///< as requested (world LPS mm)
  double totalSeconds = 0;               ///< sum of result.seconds
};

/// Colour of a PathSession overlay (by its id), shared by the slice overlays and the 3D view.
QColor pathOverlayColor(const char* overlayId);

class PathSession : public QObject {
  Q_OBJECT
 public:
  /// Ids of the world overlays the session sets.
  static constexpr const char* kSkeletonOverlay = "pathfinding.skeleton";
  static constexpr const char* kPathOverlay = "pathfinding.path";
  static constexpr const char* kStartOverlay = "pathfinding.start";
  static constexpr const char* kTargetOverlay = "pathfinding.target";

  explicit PathSession(UiContext& ui);
  ~PathSession() override;

  UiContext& ui() { return ui_; }
  Study& study();
  /// Every file saveSkeleton(file) creates or replaces.
  std::vector<std::string> skeletonOutputFiles(const std::string& file) const;

  /// A study item that can serve as the mask: a label map, or a uint8 volume.
  using MaskChoice = viren::MaskChoice;
  /// Label maps first, then uint8 volumes, in study order.
  std::vector<MaskChoice> maskChoices() const;
  /// The chosen mask item; when none was chosen (or it is gone), the label map derived from the
  /// active volume, else the first choice; 0 when the study has none.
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
  /// Start at the first seed of the study's seed list (the active volume's, else any); target at
  /// the last seed when there are two or more. False when there are no seeds.
  bool takeSeeds();

  path::CenterlineOptions& options() { return options_; }

  /// Starts the computation in a background job. Problems found before starting (no mask, no
  /// start or target, a job running) and failures of the job arrive as failed(); a result as
  /// resultChanged().
  void compute();
  bool isComputing() const { return computing_; }

  /// The last successful computation (null before the first). It is also in the study as a
  /// PathItem ("Centerline of <mask>"), updated by each new result.
  const std::shared_ptr<const PathComputation>& result() const { return result_; }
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
  /// A computation was not started because other work is running (this one's, or another job
  /// in the main window's slot); `message` says why. Shown without a box, so the running
  /// work's Cancel button stays reachable.
  void notStarted(const QString& message);

 private:
  void updateOverlays();
  /// Puts the result into the study as a PathItem (the one published before is updated), so the
  /// endoscopic and overview panes can fly along it.
  void publishPath();

  UiContext& ui_;
  ItemId mask_ = 0;
  int label_ = 0;
  ItemId labelFor_ = 0;  ///< the mask item label_ was chosen for (another item: all labels)
  std::optional<Vec3> start_, target_;
  path::CenterlineOptions options_;
  std::shared_ptr<const PathComputation> result_;
  bool computing_ = false;
  bool showSkeleton_ = true, showPath_ = true;
  ItemId published_ = 0;  ///< the PathItem holding the last result
};

}  // namespace viren
