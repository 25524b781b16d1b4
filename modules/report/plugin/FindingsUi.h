#pragma once
/// \file FindingsUi.h
/// The report module's findings in the workstation, registered by one call: the presenter
/// (FindingsPresenter.h), the markers in every slice view (world overlays: a dot in the
/// category's colour with the finding's number, full in the slab that holds the point and faded
/// within 5 mm), the Findings pane ("viren.report.findings"), the Tools menu and tool bar action
/// "Mark finding", the slice views' right-click "Mark finding here", and the marking itself:
/// NavigationPosition::findingRequested (M in the endoscopic view, the lumen profile's menu, the
/// slice menu) marks at once with the default category, takes the key images of every
/// KeyImageSource (PNG), selects the new finding in the pane for editing.

#include <QObject>
#include <QStringList>
#include <memory>
#include <string>

#include "viren/core/Vec3.h"

namespace viren {

class FindingsPresenter;
class SliceViewerModel;
struct UiContext;

/// Draws the findings in the slice views (SliceViewerModel world overlays "finding.<id>").
class FindingOverlays : public QObject {
  Q_OBJECT
 public:
  FindingOverlays(FindingsPresenter& presenter, SliceViewerModel& viewer,
                  QObject* parent = nullptr);
  void refresh();

 private:
  FindingsPresenter& presenter_;
  SliceViewerModel& viewer_;
  QStringList ids_;
};

class FindingsUi : public QObject {
  Q_OBJECT
 public:
  FindingsUi(UiContext& ui, const std::string& moduleName);
  ~FindingsUi() override;
  FindingsPresenter& presenter() { return *presenter_; }
  /// Marks a finding at `pointMm` (the handler of NavigationPosition::findingRequested); a
  /// message box says why when it cannot.
  void mark(const Vec3& pointMm, bool fromCamera);
  /// The Mark finding action: the wall at the endoscopic view's centre while a path is flown,
  /// else the slice views' crosshair.
  void markAtView();

 private:
  UiContext& ui_;
  std::string name_;
  std::unique_ptr<FindingsPresenter> presenter_;
  std::unique_ptr<FindingOverlays> overlays_;
};

}  // namespace viren
