#pragma once
/// \file FindingLink.h
/// What the rendering plugin does for findings (issue 14), which the report plugin keeps: the
/// plugins know each other only through core (NavigationPosition.h) and the UI registries.
/// - the camera's pose is published with its position (cameraPoseOf);
/// - M in the endoscopic view picks the wall point under the mouse (EndoscopicView::pickWall,
///   the wall ruler's pick) and asks NavigationPosition::requestFinding with the camera;
///   findingAtViewRequested picks the wall at the view's centre (the "Mark finding" action);
/// - poseRequested is obeyed: the path flown, the camera put exactly at the pose;
/// - the key image sources "endoscopic" (the view as shown) and "overview" (with the markers);
/// - FindingActors: each finding as a sphere in its category's colour with its number, in the
///   overview.

#include <QObject>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "viren/core/Finding.h"

class vtkActor;
class vtkRenderer;
class vtkProp;

namespace viren {

class NavigationPresenter;
class Study;
struct UiContext;

/// The presenter's camera as a finding keeps it (position, view, up, field of view).
CameraPose cameraPoseOf(const NavigationPresenter& navigation);

/// Connects the presenter to the workstation's NavigationPosition for findings and registers
/// the two key image sources under the module `name`.
void registerFindingLink(UiContext& ui, const std::string& name, NavigationPresenter& navigation);

/// The study's findings of the active volume as spheres (their category's colour) with their
/// number in path order (findingsInPathOrder) beside them, in each renderer given; kept up to
/// date from the study's signals. `changed` asks the owner for a new frame.
class FindingActors : public QObject {
  Q_OBJECT
 public:
  FindingActors(Study& study, std::vector<vtkRenderer*> renderers, QObject* parent = nullptr);
  ~FindingActors() override;
  void rebuild();
  /// Markers drawn (tests).
  int markerCount() const { return static_cast<int>(spheres_.size()); }

 signals:
  void changed();

 private:
  Study& study_;
  /// Held: the view's renderer may go before this child of the view does.
  std::vector<vtkSmartPointer<vtkRenderer>> renderers_;
  std::vector<vtkSmartPointer<vtkActor>> spheres_;
  std::vector<vtkSmartPointer<vtkProp>> labels_;
};

}  // namespace viren
