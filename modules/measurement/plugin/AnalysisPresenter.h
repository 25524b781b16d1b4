#pragma once
/// \file AnalysisPresenter.h
/// What the Lumen profile, Cross-section and CPR panes share, between the study and the widgets:
/// the path analysed (a PathItem of the active volume: the one the endoscope flies, else the
/// newest), the lumen it was computed in (the LumenItem the path names; this module prepares no
/// lumen of its own), the lumen profile computed from them (measure::computeProfile, a
/// background job: through the workstation's job slot with progress and cancel in the status bar
/// when the user asks for it, a job of its own with progress and cancel in the pane when a new
/// path starts it), the position inspected along the path (the camera's, NavigationPosition.h, or
/// one the user picked), the cross-section there and the curved planar reformation of the active
/// volume (its own background job when the image is large, progress and cancel in the CPR pane).
///
/// It knows the study and the navigation position, not QWidget: tests run it without a display.
/// The study's aboutToClear() stops its jobs and forgets everything; results of a job for a path
/// that changed meanwhile are dropped (a generation count).

#include <QObject>
#include <QPointer>
#include <QString>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "viren/core/BackgroundJob.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/PathItem.h"
#include "viren/measure/Cpr.h"
#include "viren/measure/Profile.h"
#include "viren/nav/PathFrames.h"

namespace viren {

class NavigationPosition;
class Study;
class Volume;

/// The intensity volume sampled in a cross-section's plane: `size` x `size` pixels of `pixelMm`,
/// centred on the section's point, x along its u axis, y along its v axis (row-major, row 0 at
/// v = -halfWidth).
struct PlaneImage {
  int size = 0;
  double pixelMm = 0;
  double halfWidthMm = 0;
  std::vector<float> values;
  float at(int x, int y) const { return values[static_cast<std::size_t>(y) * size + x]; }
};

class AnalysisPresenter : public QObject {
  Q_OBJECT
  // For tests and scripting (the plugin's classes are not linked into other binaries).
  Q_PROPERTY(double position READ positionMm)
  Q_PROPERTY(double pathLength READ pathLengthMm)
  Q_PROPERTY(qulonglong pathItem READ pathItem)
  Q_PROPERTY(int sampleCount READ sampleCount)
  Q_PROPERTY(bool computing READ computing)
  Q_PROPERTY(QString hint READ hint)
 public:
  /// Starts a job and takes ownership (UiContext::runJob); it may refuse it.
  using RunJob = std::function<void(BackgroundJob*)>;
  /// `study` and `navigation` must outlive the presenter.
  AnalysisPresenter(Study& study, NavigationPosition& navigation, RunJob runJob,
                    QObject* parent = nullptr);
  ~AnalysisPresenter() override;

  // --- the path and its lumen -----------------------------------------------------------------
  ItemId pathItem() const { return pathId_; }
  const PathData* path() const { return path_ ? &path_->data() : nullptr; }
  std::shared_ptr<const nav::PathFrames> frames() const { return frames_; }
  /// The navigation position it follows (a finding is requested through it: requestFinding).
  NavigationPosition& navigation() const { return navigation_; }
  double pathLengthMm() const { return frames_ ? frames_->length() : 0.0; }
  /// The path's lumen (null when the path names none, or it is not in the study).
  std::shared_ptr<const LumenItem> lumen() const { return lumen_; }
  /// The active volume (what the cross-section and the CPR show).
  std::shared_ptr<const Volume> volume() const;
  /// Why the panes have nothing to show, as a sentence that says what to do; empty when the path
  /// and its lumen are there.
  QString hint() const;

  // --- the profile ----------------------------------------------------------------------------
  double stepMm() const { return options_.stepMm; }
  double minStenosisPercent() const { return options_.stenosis.minStenosisPercent; }
  /// A new step recomputes the profile; a new threshold only grades it again (findStenoses).
  void setStepMm(double mm);
  void setMinStenosisPercent(double percent);
  /// Two healthy reference points the user picked (arc lengths, mm): the narrowest point
  /// between them is graded against their mean diameter instead of the automatic references.
  /// nullopt goes back to the automatic grading. The pair is sorted; equal points are refused.
  void setReferencePoints(std::optional<std::pair<double, double>> sMm);
  std::optional<std::pair<double, double>> referencePoints() const;
  /// Puts the profile's stenoses into the study as Point measurements at their narrowest
  /// points (named with their grading, the values in the description), one undo step, so the
  /// Measurements pane lists them and flies the camera there. Returns how many were added.
  std::size_t addStenosesToStudy();
  /// Starts the profile's job through the workstation's job slot (progress and cancel in the
  /// status bar; refused while other work holds it), a running one canceled first: the pane's
  /// Compute button and Tools > Measure. A new path, lumen or step starts it on its own instead,
  /// as a job of the presenter's own (profileProgress; progress and cancel in the pane), so that
  /// automatic work never takes the slot from what the user starts (opening, saving).
  void computeProfile();
  void cancelProfile();
  bool computing() const { return profileJob_ != nullptr; }
  /// The last profile of the current path (null before the first, or while there is none).
  const measure::LumenProfile* profile() const { return profile_.get(); }
  int sampleCount() const { return profile_ ? static_cast<int>(profile_->samples.size()) : 0; }

  // --- the position inspected -----------------------------------------------------------------
  /// Arc length (mm) of the cross-section shown and of the profile's and the CPR's marker.
  double positionMm() const { return positionMm_; }
  /// Inspects arc length `sMm` (clamped to the path) and asks the camera to go there.
  Q_INVOKABLE void setPosition(double sMm);
  /// The cross-section of the lumen at the position (null without a path and lumen).
  const measure::CrossSection* section() const { return section_.get(); }
  /// The active volume in the section's plane, `pixels` per side over +-halfWidthMm.
  PlaneImage sectionImage(double halfWidthMm, int pixels) const;

  // --- the curved planar reformation ------------------------------------------------------------
  const measure::CprOptions& cprOptions() const { return cprOptions_; }
  /// New options compute the image again (a running job is canceled and restarted).
  void setCprOptions(const measure::CprOptions& options);
  /// Null before the first image, without a path or volume, and after a failure.
  std::shared_ptr<const measure::CprImage> cpr() const { return cpr_; }
  bool cprComputing() const { return cprJob_ != nullptr; }
  void cancelCpr();
  /// Images with more pixels than this are computed in a background job.
  static constexpr double kCprSynchronousPixels = 250000;

 signals:
  /// Another path, its content, or its lumen changed (the profile is being computed again).
  void pathChanged();
  void profileChanged();
  /// Only the stenoses changed (a new threshold).
  void stenosesChanged();
  void computingChanged(bool computing);
  void profileProgress(double fraction, const QString& message);
  void positionChanged(double sMm);
  void sectionChanged();
  void cprChanged();
  void cprComputingChanged(bool computing);
  void cprProgress(double fraction, const QString& message);
  /// Something could not be done; `message` says why.
  void failed(const QString& message);

 private:
  /// The path to analyse: the one the camera flies when it is the active volume's, else the
  /// newest path of the active volume.
  ItemId choosePath() const;
  /// Picks the path again; a different path, content or lumen resets the results.
  void resolve();
  void forget();
  void startProfile(bool inStatusBar);
  void updateSection();
  void startCpr();
  void onNavigationChanged();

  Study& study_;
  NavigationPosition& navigation_;
  RunJob runJob_;
  ItemId pathId_ = 0;
  std::shared_ptr<const PathItem> path_;
  PathData pathContent_;  ///< what path_ held when resolved (detects edits in place)
  std::shared_ptr<const LumenItem> lumen_;
  std::shared_ptr<const nav::PathFrames> frames_;
  measure::ProfileOptions options_;
  std::shared_ptr<measure::LumenProfile> profile_;
  QPointer<BackgroundJob> profileJob_;
  double positionMm_ = 0;
  std::shared_ptr<const measure::CrossSection> section_;
  measure::CprOptions cprOptions_;
  std::shared_ptr<const measure::CprImage> cpr_;
  QPointer<BackgroundJob> cprJob_;
  bool cprPending_ = false;  ///< options changed while a job ran: start again when it ends
  unsigned generation_ = 0;  ///< invalidates results of jobs for an older path
};

}  // namespace viren
