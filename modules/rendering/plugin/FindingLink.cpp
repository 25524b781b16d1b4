#include "FindingLink.h"

#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>

#include <QCursor>
#include <QMainWindow>

#include "EndoscopicView.h"
#include "NavigationPresenter.h"
#include "OverviewView.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/Study.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

/// Radius of a finding's sphere in the overview (mm): visible at an organ's scale, small beside
/// a lumen.
constexpr double kMarkerRadiusMm = 2.5;

Vec3 vec(const nav::dvec3& v) { return {v.x, v.y, v.z}; }

/// The view's picture scaled into `size` (aspect kept); null when the view is hidden.
QImage grabScaled(QVTKOpenGLNativeWidget* view, QSize size) {
  if (!view || !view->isVisible() || view->width() < 2 || view->height() < 2) return {};
  const QImage image = view->grabFramebuffer();
  if (image.isNull()) return {};
  return image.scaled(size, Qt::KeepAspectRatio, Qt::SmoothTransformation);
}

}  // namespace

CameraPose cameraPoseOf(const NavigationPresenter& navigation) {
  const nav::Camera& c = navigation.camera();
  return {vec(c.position), vec(c.forward()), vec(c.up()), navigation.fieldOfView()};
}

void registerFindingLink(UiContext& ui, const std::string& name, NavigationPresenter& navigation) {
  NavigationPresenter* s = &navigation;
  NavigationPosition* position = &ui.viewer.navigation();
  QWidget* window = ui.mainWindow;
  // The one endoscopic view of the workstation (the pane factory made it; none before).
  auto endoscopic = [window]() -> EndoscopicView* {
    return window ? window->findChild<EndoscopicView*>() : nullptr;
  };
  // M: the wall point under the mouse; the view's centre when the mouse is elsewhere.
  QObject::connect(
      s, &NavigationPresenter::findingMarkRequested, position, [s, position, endoscopic] {
        EndoscopicView* view = endoscopic();
        if (!view || !s->frames()) {
          emit s->failed(QObject::tr("A finding is marked on the wall while flying a path."));
          return;
        }
        QPoint at = view->mapFromGlobal(QCursor::pos());
        if (!view->rect().contains(at)) at = view->rect().center();
        const std::optional<Vec3> wall = view->pickWall(at);
        if (!wall) {
          emit s->failed(QObject::tr("There is no wall under the mouse to mark a finding on."));
          return;
        }
        position->requestFinding(*wall, true);
      });
  QObject::connect(position, &NavigationPosition::findingAtViewRequested, s,
                   [s, position, endoscopic](bool* picked) {
                     EndoscopicView* view = endoscopic();
                     if (!view || !view->isVisible() || !s->frames()) return;
                     const std::optional<Vec3> wall = view->pickWall(view->rect().center());
                     if (!wall) return;
                     if (picked) *picked = true;
                     position->requestFinding(*wall, true);
                   });
  // A finding's camera restored: its path flown, the camera exactly at the pose.
  QObject::connect(
      position, &NavigationPosition::poseRequested, s,
      [s](qulonglong path, double, const CameraPose& pose) {
        if (path != 0 && path != s->pathItem()) s->setPathItem(path);
        if ((path != 0 && path != s->pathItem()) || !s->frames()) return;
        s->setFieldOfView(pose.fieldOfViewDeg);
        try {
          s->setCameraPose(nav::Camera::looking(nav::toGlm(pose.positionMm),
                                                nav::toGlm(pose.forward), nav::toGlm(pose.up)));
        } catch (const std::exception& e) {
          emit s->failed(QString::fromUtf8(e.what()));  // a degenerate stored pose
        }
      });
  if (!ui.keyImages) return;
  ui.keyImages->add(name, std::make_unique<KeyImageSource>(
                              KeyImageSource{"endoscopic", QObject::tr("Endoscopic view"), 0,
                                             [s, endoscopic](const Vec3&, QSize size) -> QImage {
                                               EndoscopicView* view = endoscopic();
                                               if (!view || !s->frames()) return {};
                                               view->renderNow();
                                               return grabScaled(view, size);
                                             }}));
  ui.keyImages->add(
      name,
      std::make_unique<KeyImageSource>(KeyImageSource{
          "overview", QObject::tr("Overview"), 40, [window, s](const Vec3&, QSize size) -> QImage {
            OverviewView* view = window ? window->findChild<OverviewView*>() : nullptr;
            if (!view || !s->path()) return {};
            view->renderNow();  // the finding's marker is in the scene already
            return grabScaled(view, size);
          }}));
}

FindingActors::FindingActors(Study& study, std::vector<vtkRenderer*> renderers, QObject* parent)
    : QObject(parent), study_(study), renderers_(renderers.begin(), renderers.end()) {
  auto relevant = [this](ItemId id) {
    auto it = study_.item(id);
    return !it || it->typeName() == "finding";
  };
  connect(&study_, &Study::itemAdded, this, [this, relevant](ItemId id) {
    if (relevant(id)) rebuild();
  });
  connect(&study_, &Study::itemChanged, this, [this, relevant](ItemId id) {
    if (relevant(id)) rebuild();
  });
  connect(&study_, &Study::itemRemoved, this, &FindingActors::rebuild);
  connect(&study_, &Study::activeVolumeChanged, this, &FindingActors::rebuild);
  connect(&study_, &Study::cleared, this, &FindingActors::rebuild);
  rebuild();
}

FindingActors::~FindingActors() {
  for (const auto& r : renderers_) {
    for (auto& a : spheres_) r->RemoveActor(a);
    for (auto& l : labels_) r->RemoveViewProp(l);
  }
}

void FindingActors::rebuild() {
  for (const auto& r : renderers_) {
    for (auto& a : spheres_) r->RemoveActor(a);
    for (auto& l : labels_) r->RemoveViewProp(l);
  }
  spheres_.clear();
  labels_.clear();
  int number = 0;
  for (const auto& f : findingsInPathOrder(study_, study_.activeVolume())) {
    ++number;
    const FindingData& d = f->data();
    const auto rgb = findingCategoryColor(d.category);
    double color[3] = {rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0};
    auto sphere = vtkSmartPointer<vtkSphereSource>::New();
    sphere->SetCenter(d.pointMm.data());
    sphere->SetRadius(kMarkerRadiusMm);
    sphere->SetThetaResolution(16);
    sphere->SetPhiResolution(12);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputConnection(sphere->GetOutputPort());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(color);
    actor->PickableOff();
    auto label = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    label->SetInput(std::to_string(number).c_str());
    label->SetPosition(d.pointMm[0], d.pointMm[1], d.pointMm[2] + 1.5 * kMarkerRadiusMm);
    label->GetTextProperty()->SetColor(color);
    label->GetTextProperty()->SetFontSize(18);
    label->GetTextProperty()->BoldOn();
    label->GetTextProperty()->ShadowOn();
    label->PickableOff();
    for (const auto& r : renderers_) {
      r->AddActor(actor);
      r->AddViewProp(label);
    }
    spheres_.push_back(actor);
    labels_.push_back(label);
  }
  emit changed();
}

}  // namespace viren
