// The Overview pane on its own (no main window): a helical lumen (a tube mask built here on an
// anisotropic grid, the study's label map) with its centre line as the study's path, and the
// navigation presenter's background job, which prepares the lumen and its surface from the label
// map and publishes them as study items; then what a user sees and does: the hint without a
// path; surface, skeleton, path and camera in the view; the frustum glued to the endoscope camera
// as it moves; the path drawn in its colour and the picture changing with the surface opacity; a
// click on the path (and a double click on the wall) moving the endoscope there, a drag turning
// only the overview; the hint again once the path is removed. Also: closing the study while and
// after the lumen is prepared, a path that names its lumen and surface, several volumes, and the
// overview's VTK pipeline (OverviewScene) rendered offscreen without its widget.
#include <gtest/gtest.h>

#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QImage>
#include <QLabel>
#include <QLineF>
#include <QMouseEvent>
#include <QPushButton>
#include <QSlider>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "ImageCompare.h"
#include "NavigationPresenter.h"
#include "OverviewPane.h"
#include "OverviewScene.h"
#include "OverviewView.h"
#include "UiNavigationHost.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/LabelMap.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/nav/PathFrames.h"
#include "viren/surface/Surface.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

using namespace viren;

namespace {

// The helix: radius 14 mm about the z axis, 1.25 turns from z = -25 to 25 mm (about 121 mm
// long); the lumen is everything within 4 mm of it.
constexpr double kHelixRadius = 14, kTurns = 1.25, kZ0 = -25, kZ1 = 25, kLumenRadius = 4;

Vec3 helixAt(double t) {  // t in [0, 1]; the helix has constant speed, so s = t x length
  const double a = 2 * M_PI * kTurns * t;
  return {kHelixRadius * std::cos(a), kHelixRadius * std::sin(a), kZ0 + (kZ1 - kZ0) * t};
}

double helixLength() { return std::hypot(2 * M_PI * kTurns * kHelixRadius, kZ1 - kZ0); }

/// Points along the helix about `stepMm` apart, both ends included.
std::vector<Vec3> helixPoints(double stepMm) {
  const int n = static_cast<int>(std::ceil(helixLength() / stepMm));
  std::vector<Vec3> pts;
  for (int i = 0; i <= n; ++i) pts.push_back(helixAt(static_cast<double>(i) / n));
  return pts;
}

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}
double dist(const Vec3& a, const nav::dvec3& b) { return dist(a, Vec3{b.x, b.y, b.z}); }
nav::dvec3 glmOf(const Vec3& v) { return {v[0], v[1], v[2]}; }

/// The lumen as a 0/1 uint8 mask on a 0.8 x 0.9 x 1.25 mm grid centred on the origin.
std::shared_ptr<Volume> helixMask() {
  ImageGeometry g;
  g.spacing = {0.8, 0.9, 1.25};
  g.dimensions = {52, 46, 52};
  for (int a = 0; a < 3; ++a) g.origin[a] = -(g.dimensions[a] - 1) * g.spacing[a] / 2;
  auto mask = std::make_shared<Volume>(g, ScalarType::UInt8);
  const std::vector<Vec3> dense = helixPoints(0.2);
  std::uint8_t* v = mask->dataAs<std::uint8_t>();
  const double r2 = kLumenRadius * kLumenRadius;
  for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
    for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
      for (std::int64_t i = 0; i < g.dimensions[0]; ++i) {
        const Vec3 p = g.indexToWorld({double(i), double(j), double(k)});
        // Far from the helix's cylinder or beyond its ends: background, no search needed.
        if (std::abs(std::hypot(p[0], p[1]) - kHelixRadius) > kLumenRadius + 1 ||
            p[2] < kZ0 - kLumenRadius - 1 || p[2] > kZ1 + kLumenRadius + 1)
          continue;
        bool inside = false;
        for (const Vec3& q : dense) {
          const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
          if (dx * dx + dy * dy + dz * dz <= r2) {
            inside = true;
            break;
          }
        }
        v[i + g.dimensions[0] * (j + g.dimensions[1] * k)] = inside;
      }
  return mask;
}

/// Pixels that look like the path tube (cyan, also through the translucent surface).
int pathPixels(const QImage& img0) {
  const QImage img = img0.convertToFormat(QImage::Format_RGB32);
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QRgb p = img.pixel(x, y);
      n += qRed(p) < 110 && qGreen(p) > 120 && qBlue(p) > 140;
    }
  return n;
}

int differingPixels(const QImage& a0, const QImage& b0) {
  const QImage a = a0.convertToFormat(QImage::Format_RGB32);
  const QImage b = b0.convertToFormat(QImage::Format_RGB32);
  if (a.size() != b.size()) return a.width() * a.height();
  int n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
      n += std::abs(qRed(p) - qRed(q)) + std::abs(qGreen(p) - qGreen(q)) +
               std::abs(qBlue(p) - qBlue(q)) >
           24;
    }
  return n;
}

bool waitFor(const std::function<bool()>& done, int ms) {
  for (int i = 0; i < ms / 20 && !done(); ++i) QTest::qWait(20);
  return done();
}

template <typename T>
T* child(QWidget* w, const char* name) {
  T* c = w->findChild<T*>(name);
  EXPECT_NE(c, nullptr) << name;
  return c;
}

/// A drag with the left button, as a user turns the overview (QTest::mouseMove only moves the
/// cursor, so the moves are sent as events).
void leftDrag(QWidget* w, QPoint from, QPoint to) {
  QTest::mousePress(w, Qt::LeftButton, Qt::NoModifier, from);
  for (int i = 1; i <= 8; ++i) {
    const QPoint p = from + (to - from) * i / 8;
    QMouseEvent move(QEvent::MouseMove, p, w->mapToGlobal(p), Qt::NoButton, Qt::LeftButton,
                     Qt::NoModifier);
    QApplication::sendEvent(w, &move);
  }
  QTest::mouseRelease(w, Qt::LeftButton, Qt::NoModifier, to);
}

/// What the pane needs around it: the study, the slice viewer state, the registries and a
/// runJob that starts the job as the main window does (without its status bar). The navigation
/// prepares the collision field and the surface in a background job.
class OverviewGui : public ::testing::Test {
 protected:
  OverviewGui()
      : ui{study, viewer, modules, panes, actions, tools, nullptr, [this](BackgroundJob* job) {
             job->setParent(&jobOwner);
             QObject::connect(job, &BackgroundJob::finished, job, &QObject::deleteLater);
             job->start();
           }} {
    navigation = std::make_unique<NavigationPresenter>(host);
  }
  ~OverviewGui() override {
    // A job still running (a failed test) ends before the navigation it reports to.
    for (BackgroundJob* j : jobOwner.findChildren<BackgroundJob*>()) j->wait();
    navigation.reset();
  }

  /// Adds the helical lumen as a label map and the path through it (derived from the label map,
  /// naming no lumen or surface item, as a PATH.json read from disk) with its skeleton to the
  /// study; returns the path's id.
  ItemId addHelixPath() {
    auto labels = std::make_shared<LabelMapItem>(helixMask());
    labels->setName("helix lumen");
    labelMap = study.addItem(labels);
    PathData d;
    d.pointsMm = helixPoints(1.0);
    d.radiusMm.assign(d.pointsMm.size(), kLumenRadius);
    // Two skeleton branches, split where the path's middle is (as a tree rooted at the start).
    const std::size_t mid = d.pointsMm.size() / 2;
    d.skeletonMm.emplace_back(d.pointsMm.begin(), d.pointsMm.begin() + mid + 1);
    d.skeletonMm.emplace_back(d.pointsMm.begin() + mid, d.pointsMm.end());
    path = d.pointsMm;
    arc.assign(1, 0.0);
    for (std::size_t k = 1; k < path.size(); ++k)
      arc.push_back(arc.back() + dist(path[k - 1], path[k]));
    auto item = std::make_shared<PathItem>(std::move(d));
    item->setName("helix");
    Provenance prov;
    prov.sources = {labelMap};
    prov.operation = "read PATH.json";
    item->setProvenance(prov);
    return study.addItem(item);
  }

  Study study;
  SliceViewerModel viewer;
  ModuleContext modules;
  PaneRegistry panes;
  ActionRegistry actions;
  ToolRegistry tools;
  QObject jobOwner;
  UiContext ui;
  UiNavigationHost host{ui};
  std::unique_ptr<NavigationPresenter> navigation;
  ItemId labelMap = 0;
  std::vector<Vec3> path;   ///< the path's points
  std::vector<double> arc;  ///< their arc lengths, mm
};

}  // namespace

// The frustum's geometry: apex at the camera, the image plane's centre `distance` along
// forward, its size from the vertical field of view and the aspect, the up arrow along up.
TEST(OverviewFrustum, CornersFromFieldOfViewAspectAndDistance) {
  const nav::Camera c =
      nav::Camera::looking({1, 2, 3}, glm::normalize(nav::dvec3(1, 1, 0)), {0, 0, 1});
  const Frustum f = frustumOf(c, 90, 2.0, 10);
  EXPECT_NEAR(dist(f.apex, c.position), 0, 1e-12);
  nav::dvec3 centre(0.0);
  for (const Vec3& k : f.corners) centre += glmOf(k) / 4.0;
  EXPECT_NEAR(glm::length(centre - (c.position + 10.0 * c.forward())), 0, 1e-9);
  // tan(45 deg) = 1: 20 mm high, 40 mm wide; bottom left, bottom right, top right, top left.
  EXPECT_NEAR(dist(f.corners[0], f.corners[1]), 40, 1e-9);
  EXPECT_NEAR(dist(f.corners[1], f.corners[2]), 20, 1e-9);
  EXPECT_GT(glm::dot(glmOf(f.corners[1]) - glmOf(f.corners[0]), c.right()), 0);
  EXPECT_GT(glm::dot(glmOf(f.corners[3]) - glmOf(f.corners[0]), c.up()), 0);
  EXPECT_NEAR(glm::dot(glm::normalize(glmOf(f.upTip) - c.position), c.up()), 1, 1e-12);
  EXPECT_NEAR(f.distanceMm, 10, 0);
}

TEST_F(OverviewGui, HelixSceneFrustumOpacityAndPicking) {
  const QString outDir = QString(VIREN_BINARY_DIR) + "/tests/output";
  QDir().mkpath(outDir);

  OverviewPane pane(*navigation, nullptr);
  pane.resize(600, 500);
  pane.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&pane));
  OverviewView* view = pane.view();
  ASSERT_NE(view, nullptr);
  EXPECT_EQ(view->objectName(), "OverviewView");

  // No path yet: the hint, not an empty view.
  auto* hint = child<QLabel>(&pane, "OverviewHint");
  ASSERT_NE(hint, nullptr);
  EXPECT_TRUE(hint->isVisible());
  EXPECT_FALSE(view->isVisible());
  EXPECT_TRUE(hint->text().startsWith("No path yet")) << hint->text().toStdString();
  EXPECT_TRUE(hint->text().contains("PATH.json"));
  EXPECT_FALSE(view->parts().contains("camera"));

  // The path arrives: the view replaces the hint; the surface follows from the background job.
  addHelixPath();
  EXPECT_FALSE(hint->isVisible());
  EXPECT_TRUE(view->isVisible());
  ASSERT_TRUE(waitFor([&] { return navigation->surface() && navigation->clearance(); }, 60000));
  // The path named no lumen: the navigation prepared it from the path's label map and published
  // it and its surface as study items (label map -> lumen -> surface), named in the path.
  {
    const auto lumens = study.itemsOf<LumenItem>();
    const auto surfaces = study.itemsOf<SurfaceItem>();
    ASSERT_EQ(lumens.size(), 1u);
    ASSERT_EQ(surfaces.size(), 1u);
    EXPECT_EQ(lumens[0]->provenance().sources, std::vector<ItemId>{labelMap});
    EXPECT_EQ(lumens[0]->provenance().operation, "prepare lumen");
    EXPECT_TRUE(lumens[0]->parameters().fillCavities);
    EXPECT_EQ(surfaces[0]->provenance().sources, std::vector<ItemId>{lumens[0]->id()});
    EXPECT_EQ(navigation->lumen(), lumens[0]);
    EXPECT_EQ(navigation->surface().Get(), surfaces[0]->mesh());
    const PathData& d = study.itemsOf<PathItem>().front()->data();
    EXPECT_EQ(d.lumenId, lumens[0]->id());
    EXPECT_EQ(d.surfaceId, surfaces[0]->id());
    // The lumen is cropped to the object's box (with a margin), in the label map's world frame.
    const ImageGeometry& lg = lumens[0]->lumen()->geometry();
    EXPECT_LT(lg.voxelCount(), helixMask()->geometry().voxelCount());
    EXPECT_TRUE(study.undoStack().canUndo());  // published undoably
  }
  QTest::qWait(100);
  EXPECT_TRUE(view->isValid());  // the view has its OpenGL context
  const QStringList parts = view->parts();
  for (const char* p : {"surface", "skeleton", "path", "camera"})
    EXPECT_TRUE(parts.contains(p)) << p << " missing: " << parts.join(',').toStdString();
  EXPECT_EQ(view->property("parts").toStringList(), parts);

  // The read-out: the surface's area and volume (a tube of radius 4 mm, 121 mm long: about
  // 3200 mm2 and 6.3 ml) and the camera's place on the path.
  const double area = navigation->surfaceAreaMm2(), volume = navigation->surfaceEnclosedVolumeMl();
  EXPECT_GT(area, 2400);
  EXPECT_LT(area, 4200);
  EXPECT_GT(volume, 4.5);
  EXPECT_LT(volume, 8.0);
  auto* info = child<QLabel>(&pane, "OverviewInfo");
  ASSERT_NE(info, nullptr);
  EXPECT_TRUE(info->text().contains(QString::number(area, 'f', 0) + QString::fromUtf8(" mm\u00b2")))
      << info->text().toStdString();
  EXPECT_TRUE(info->text().contains("encloses " + QString::number(volume, 'f', 1) + " ml"))
      << info->text().toStdString();
  // The lumen's own volume (voxels, cavities filled), said as such: pi 4^2 x 121 mm = 6.1 ml.
  const double lumenMl = navigation->lumenVolumeMl();
  EXPECT_GT(lumenMl, 5.0);
  EXPECT_LT(lumenMl, 7.5);
  EXPECT_TRUE(info->text().contains("lumen volume (cavities filled) " +
                                    QString::number(lumenMl, 'f', 1) + " ml"))
      << info->text().toStdString();
  EXPECT_TRUE(info->text().contains("camera at 0.0 of")) << info->text().toStdString();

  // The frustum follows the endoscope camera.
  const Vec3 apexAtStart = view->frustum().apex;
  navigation->setAspect(1.5);
  navigation->jumpToPath(40);
  EXPECT_TRUE(info->text().contains("camera at 40.0 of")) << info->text().toStdString();
  {
    const nav::Camera& c = navigation->camera();
    const Frustum& f = view->frustum();
    EXPECT_NEAR(dist(f.apex, c.position), 0, 1e-9);
    EXPECT_GT(dist(f.apex, apexAtStart), 20);
    nav::dvec3 centre(0.0);
    for (const Vec3& k : f.corners) centre += glmOf(k) / 4.0;
    EXPECT_GT(glm::dot(glm::normalize(centre - c.position), c.forward()), 0.9999);
    EXPECT_NEAR(glm::length(centre - c.position), f.distanceMm, 1e-9);
    // The image plane lies max(5 mm, 1.2 x the lumen radius at the camera) ahead: about 5 mm.
    EXPECT_NEAR(f.distanceMm, std::max(5.0, 1.2 * navigation->radiusAtCamera()), 1e-9);
    EXPECT_GE(f.distanceMm, 5.0);
    const double height = dist(f.corners[1], f.corners[2]),
                 width = dist(f.corners[0], f.corners[1]);
    EXPECT_NEAR(width / height, 1.5, 1e-9);
    EXPECT_NEAR(height, 2 * f.distanceMm * std::tan(navigation->fieldOfView() * M_PI / 360), 1e-9);
    EXPECT_GT(glm::dot(glm::normalize(glmOf(f.upTip) - c.position), c.up()), 0.9999);
  }
  navigation->turn(0.4, 0.2);  // a turned view: the frustum turns with it
  {
    const nav::Camera& c = navigation->camera();
    const Frustum& f = view->frustum();
    nav::dvec3 centre(0.0);
    for (const Vec3& k : f.corners) centre += glmOf(k) / 4.0;
    EXPECT_GT(glm::dot(glm::normalize(centre - c.position), c.forward()), 0.9999);
    EXPECT_GT(glm::dot(glm::normalize(glmOf(f.upTip) - c.position), c.up()), 0.9999);
  }

  // The picture: the path in its colour through the translucent wall, the camera glyph in its
  // own; an opaque wall hides the path and changes the picture.
  navigation->jumpToPath(20);
  view->renderNow();
  QTest::qWait(50);
  const QImage translucent = view->grabFramebuffer();
  translucent.save(outDir + "/overview_translucent.png");
  const int pathTranslucent = pathPixels(translucent);
  EXPECT_GT(pathTranslucent, 50);
  EXPECT_GT(test::countColourPixels(translucent, OverviewView::cameraColor(), 40), 10);
  auto* opacity = child<QSlider>(&pane, "OverviewOpacity");
  ASSERT_NE(opacity, nullptr);
  EXPECT_EQ(opacity->value(), 30);
  opacity->setValue(100);
  EXPECT_DOUBLE_EQ(view->surfaceOpacity(), 1.0);
  EXPECT_EQ(child<QLabel>(&pane, "OverviewOpacityValue")->text(), "100 %");
  view->renderNow();
  QTest::qWait(50);
  const QImage opaque = view->grabFramebuffer();
  opaque.save(outDir + "/overview_opaque.png");
  EXPECT_GT(differingPixels(translucent, opaque), 500);
  EXPECT_LT(pathPixels(opaque), pathTranslucent / 2);
  opacity->setValue(30);

  // The Camera check box hides the glyph.
  auto* showCamera = child<QCheckBox>(&pane, "OverviewShowCamera");
  ASSERT_NE(showCamera, nullptr);
  showCamera->setChecked(false);
  EXPECT_FALSE(view->parts().contains("camera"));
  view->renderNow();
  QTest::qWait(50);
  EXPECT_EQ(test::countColourPixels(view->grabFramebuffer(), OverviewView::cameraColor(), 40), 0);
  showCamera->setChecked(true);
  EXPECT_TRUE(view->parts().contains("camera"));

  // A click on the path far from the camera moves the camera there. The overview looks from
  // anterior (along +y): take a path point whose tangent lies nearly in the screen plane, well
  // inside the view, with no other part of the helix projected near it.
  navigation->jumpToPath(10);
  auto target = [&](double minS) -> std::optional<std::size_t> {
    for (std::size_t i = 1; i + 1 < path.size(); ++i) {
      const double s = arc[i];
      if (s < minS || s > arc.back() - 10) continue;
      const nav::dvec3 t = glm::normalize(glmOf(path[i + 1]) - glmOf(path[i - 1]));
      if (std::abs(t.y) > 0.4) continue;
      const QPoint p = view->projectToWidget(path[i]);
      if (!view->rect().adjusted(30, 30, -30, -30).contains(p)) continue;
      bool alone = true;
      for (std::size_t k = 0; k < path.size() && alone; ++k)
        if (std::abs(arc[k] - s) > 15)
          alone = QLineF(view->projectToWidget(path[k]), p).length() > 60;
      if (alone) return i;
    }
    return std::nullopt;
  };
  const auto clickAt = target(60);
  ASSERT_TRUE(clickAt.has_value());
  const Vec3 goal = path[*clickAt];
  EXPECT_GT(dist(goal, navigation->camera().position), 30);
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, view->projectToWidget(goal));
  EXPECT_LT(dist(goal, navigation->camera().position), 1.0)
      << "camera at s = " << navigation->pathPosition() << ", clicked s = " << arc[*clickAt];
  EXPECT_NEAR(dist(view->frustum().apex, navigation->camera().position), 0, 1e-9);

  // Beside the path (on the wall, 0.6 lumen radii off the centre line across the screen) a
  // click does nothing; a double click moves the camera to the path point next to it.
  navigation->jumpToPath(10);
  const auto wallAt = target(50);
  ASSERT_TRUE(wallAt.has_value());
  const nav::dvec3 t = glm::normalize(glmOf(path[*wallAt + 1]) - glmOf(path[*wallAt - 1]));
  const nav::dvec3 across = glm::normalize(glm::cross(t, nav::dvec3(0, 1, 0)));
  const nav::dvec3 wallPoint = glmOf(path[*wallAt]) + 0.6 * kLumenRadius * across;
  const QPoint wallPixel = view->projectToWidget({wallPoint.x, wallPoint.y, wallPoint.z});
  const nav::dvec3 before = navigation->camera().position;
  EXPECT_FALSE(view->pickPathAt(wallPixel));
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, wallPixel);
  EXPECT_LT(glm::length(navigation->camera().position - before), 1e-9);
  QTest::mouseDClick(view, Qt::LeftButton, Qt::NoModifier, wallPixel);
  EXPECT_LT(dist(path[*wallAt], navigation->camera().position), 3.0)
      << "camera at s = " << navigation->pathPosition() << ", wall at s = " << arc[*wallAt];

  // A drag turns the overview, not the endoscope.
  const nav::dvec3 beforeDrag = navigation->camera().position;
  const QPoint goalBefore = view->projectToWidget(goal);
  leftDrag(view, QPoint(300, 240), QPoint(380, 270));
  EXPECT_LT(glm::length(navigation->camera().position - beforeDrag), 1e-9);
  EXPECT_NE(view->projectToWidget(goal), goalBefore);
  // Reset view looks from anterior again.
  auto* reset = child<QPushButton>(&pane, "OverviewResetView");
  QTest::mouseClick(reset, Qt::LeftButton);
  EXPECT_LT(QLineF(view->projectToWidget(goal), goalBefore).length(), 2.0);
  pane.grab().save(outDir + "/overview_pane.png");

  // In a narrow dock the control row breaks into two lines; wide again, one.
  auto rowOf = [&](QWidget* w) { return w->mapTo(&pane, QPoint(0, 0)).y(); };
  EXPECT_LT(std::abs(rowOf(showCamera) - rowOf(opacity)), 12);
  pane.resize(300, 500);  // as narrow as the wider half allows
  QTest::qWait(50);
  EXPECT_LT(pane.width(), 450);
  EXPECT_GT(rowOf(showCamera), rowOf(opacity) + 12);
  EXPECT_GT(rowOf(reset), rowOf(opacity) + 12);
  pane.grab().save(outDir + "/overview_pane_narrow.png");
  pane.resize(600, 500);
  QTest::qWait(50);
  EXPECT_LT(std::abs(rowOf(showCamera) - rowOf(opacity)), 12);

  // The path removed: the hint again, no camera.
  study.removeItem(study.itemsOf<PathItem>().front()->id());
  EXPECT_TRUE(hint->isVisible());
  EXPECT_FALSE(view->parts().contains("camera"));
  EXPECT_FALSE(view->parts().contains("path"));
  EXPECT_TRUE(info->text().isEmpty());
}

// The study closes while the lumen is being prepared, and again once it is: the presenter stops
// its job and forgets the path, camera, field and surface; the job's result is dropped (no items
// appear in the closed study).
TEST_F(OverviewGui, ClosingTheStudyForgetsThePathAndStopsThePreparation) {
  addHelixPath();
  EXPECT_TRUE(navigation->preparing());
  study.clear();
  EXPECT_FALSE(navigation->preparing());
  EXPECT_EQ(navigation->path(), nullptr);
  EXPECT_EQ(navigation->pathItem(), 0u);
  EXPECT_EQ(navigation->frames(), nullptr);
  QTest::qWait(50);
  for (BackgroundJob* j : jobOwner.findChildren<BackgroundJob*>()) j->wait();
  for (BackgroundJob* j : navigation->findChildren<BackgroundJob*>()) j->wait();
  QTest::qWait(50);
  EXPECT_TRUE(study.items().empty());
  EXPECT_EQ(navigation->clearance(), nullptr);

  addHelixPath();
  ASSERT_TRUE(waitFor([&] { return navigation->surface() && navigation->clearance(); }, 60000));
  navigation->jumpToPath(30);
  EXPECT_GT(navigation->pathPosition(), 0);
  study.clear();
  EXPECT_EQ(navigation->path(), nullptr);
  EXPECT_EQ(navigation->clearance(), nullptr);
  EXPECT_EQ(navigation->surface(), nullptr);
  EXPECT_EQ(navigation->lumen(), nullptr);
  EXPECT_EQ(navigation->pathPosition(), 0.0);
  EXPECT_EQ(navigation->camera().position, nav::dvec3(0.0));
  EXPECT_FALSE(navigation->autopilotRunning());
}

// A path that names its lumen and surface (as the Centerline pane publishes it) is flown through
// them: nothing is prepared again, nothing new is published.
TEST_F(OverviewGui, APathWithItsLumenAndSurfaceUsesThem) {
  auto lumen = std::make_shared<LumenItem>(helixMask(), LumenParameters{});
  const ItemId lumenId = study.addItem(lumen);
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  for (const Vec3& p : helixPoints(5.0)) points->InsertNextPoint(p.data());
  mesh->SetPoints(points);
  auto surface = std::make_shared<SurfaceItem>(mesh, 123.0, 4.5);
  const ItemId surfaceId = study.addItem(surface);
  PathData d;
  d.pointsMm = helixPoints(1.0);
  d.lumenId = lumenId;
  d.surfaceId = surfaceId;
  study.addItem(std::make_shared<PathItem>(std::move(d)));
  EXPECT_EQ(navigation->surface().Get(), mesh.Get());  // at once: nothing to extract
  EXPECT_EQ(navigation->lumen(), lumen);
  EXPECT_DOUBLE_EQ(navigation->surfaceAreaMm2(), 123.0);
  EXPECT_DOUBLE_EQ(navigation->surfaceEnclosedVolumeMl(), 4.5);
  ASSERT_TRUE(waitFor([&] { return navigation->clearance() != nullptr; }, 60000));
  EXPECT_EQ(study.itemsOf<LumenItem>().size(), 1u);
  EXPECT_EQ(study.itemsOf<SurfaceItem>().size(), 1u);
  // The field is the lumen's: the helix's centre keeps about its radius.
  EXPECT_NEAR(navigation->clearance()->at(glmOf(helixAt(0.5))), kLumenRadius, 1.0);
}

// With two volumes open, the presenter flies the active volume's newest path only.
TEST_F(OverviewGui, FliesTheActiveVolumesPathOnly) {
  ImageGeometry g;
  g.dimensions = {4, 4, 4};
  auto a = std::make_shared<VolumeItem>(std::make_shared<Volume>(g, ScalarType::Int16));
  auto b = std::make_shared<VolumeItem>(std::make_shared<Volume>(g, ScalarType::Int16));
  const ItemId va = study.addItem(a), vb = study.addItem(b);
  study.setActiveVolume(va);
  auto pathOf = [&](ItemId volume, const char* name) {
    PathData d;
    d.pointsMm = helixPoints(2.0);
    auto item = std::make_shared<PathItem>(std::move(d));
    item->setName(name);
    Provenance prov;
    prov.sources = {volume};
    item->setProvenance(prov);
    return study.addItem(item);
  };
  const ItemId pa = pathOf(va, "of a");
  const ItemId pb = pathOf(vb, "of b");  // not the active volume's: not taken
  EXPECT_EQ(navigation->pathItem(), pa);
  ASSERT_EQ(navigation->pathChoices().size(), 1u);
  EXPECT_EQ(navigation->pathChoices()[0].id, pa);
  study.setActiveVolume(vb);
  EXPECT_EQ(navigation->pathItem(), pb);
  ASSERT_EQ(navigation->pathChoices().size(), 1u);
  EXPECT_EQ(navigation->pathChoices()[0].id, pb);
}

namespace {
/// The window's pixels as a QImage (top row first).
QImage grabWindow(vtkRenderWindow* w) {
  const int width = w->GetSize()[0], height = w->GetSize()[1];
  unsigned char* px = w->GetPixelData(0, 0, width - 1, height - 1, 1);
  QImage img(width, height, QImage::Format_RGB888);
  for (int y = 0; y < height; ++y)  // VTK's first row is the bottom one
    std::copy(px + 3 * width * (height - 1 - y), px + 3 * width * (height - y), img.scanLine(y));
  delete[] px;
  return img;
}

/// Where `world` appears in the window's image (origin top left).
QPoint projected(vtkRenderer* r, const Vec3& world, int height) {
  r->SetWorldPoint(world[0], world[1], world[2], 1.0);
  r->WorldToDisplay();
  double d[3];
  r->GetDisplayPoint(d);
  return {static_cast<int>(std::lround(d[0])), static_cast<int>(std::lround(height - 1 - d[1]))};
}

/// Whether a pixel of the 5 x 5 block around `p` satisfies `test`.
bool near(const QImage& img, QPoint p, const std::function<bool(QRgb)>& test) {
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const QPoint q = p + QPoint(dx, dy);
      if (img.rect().contains(q) && test(img.pixel(q))) return true;
    }
  return false;
}
}  // namespace

// The overview's VTK pipeline without its widget, rendered offscreen: the helix surface
// (translucent) with the path tube inside it where the projection of the path says, the camera
// glyph in its colour, the background elsewhere; hidden surface and opaque surface change what
// the same pixels show.
TEST(OverviewScene, RendersTheSurfaceAndThePathOffscreen) {
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->SetSize(400, 300);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(0, 0, 0);
  window->AddRenderer(renderer);
  OverviewScene scene(renderer);

  PathData d;
  d.pointsMm = helixPoints(1.0);
  d.radiusMm.assign(d.pointsMm.size(), kLumenRadius);
  scene.setPath(&d);
  const surface::SurfaceResult mesh = surface::extractSurface(*helixMask());
  scene.setSurface(mesh.mesh);
  const nav::PathFrames frames(d.pointsMm);
  const nav::Camera camera = frames.cameraAt(20, 1);
  scene.setCamera(&camera, 100, 1.0, 5.0);
  scene.resetCamera();
  EXPECT_EQ(scene.parts(), QStringList({"surface", "path", "camera"}));  // no skeleton here
  window->Render();
  const QImage img = grabWindow(window);
  img.save(QString(VIREN_BINARY_DIR) + "/tests/output/overview_scene_offscreen.png");

  auto isPath = [](QRgb p) { return qRed(p) < 110 && qGreen(p) > 120 && qBlue(p) > 140; };
  // The wall: the surface's warm tint (red > green > blue), lit.
  auto isWall = [](QRgb p) {
    return qRed(p) > 25 && qRed(p) > qGreen(p) && qGreen(p) > qBlue(p) && qBlue(p) < 110;
  };
  auto isBackground = [](QRgb p) { return qRed(p) + qGreen(p) + qBlue(p) < 10; };
  const int h = img.height();
  // Samples along the path: the tube where the path projects, the wall a lumen radius beside it
  // across the screen (the view looks along +y: across is the path's tangent turned about y).
  int pathHits = 0, wallHits = 0, samples = 0;
  std::vector<QPoint> wallPixels;
  for (std::size_t i = 5; i + 5 < d.pointsMm.size(); i += 2) {
    const Vec3& c = d.pointsMm[i];
    const nav::dvec3 t = glm::normalize(glmOf(d.pointsMm[i + 1]) - glmOf(d.pointsMm[i - 1]));
    if (std::abs(t.y) > 0.5) continue;  // seen end-on: wall and tube overlap on screen
    const nav::dvec3 across = glm::normalize(glm::cross(t, nav::dvec3(0, 1, 0)));
    const nav::dvec3 w = glmOf(c) + 0.75 * kLumenRadius * across;
    ++samples;
    pathHits += near(img, projected(renderer, c, h), isPath);
    const QPoint wp = projected(renderer, {w.x, w.y, w.z}, h);
    wallHits += near(img, wp, isWall);
    wallPixels.push_back(wp);
  }
  ASSERT_GT(samples, 10);
  EXPECT_GE(pathHits, samples * 8 / 10) << pathHits << " of " << samples;
  EXPECT_GE(wallHits, samples * 8 / 10) << wallHits << " of " << samples;
  EXPECT_TRUE(isBackground(img.pixel(3, 3)));
  EXPECT_TRUE(isBackground(img.pixel(img.width() - 4, h - 4)));
  EXPECT_GT(test::countColourPixels(img, OverviewScene::cameraColor(), 40), 10);

  // The surface hidden: the wall's pixels show the background; the path stays.
  scene.setPartVisible(OverviewScene::kSurface, false);
  window->Render();
  const QImage bare = grabWindow(window);
  int wallLeft = 0;
  for (const QPoint& p : wallPixels) wallLeft += near(bare, p, isWall);
  // Most wall samples turn to background (a sample's neighbourhood may still touch the tube's
  // own shading, which can read as warm at its rim).
  EXPECT_LE(wallLeft, wallHits / 4) << wallLeft << " of " << wallHits << " wall samples left";
  EXPECT_GT(pathPixels(bare), 50);
  // Opaque: the wall hides the tube inside it.
  scene.setPartVisible(OverviewScene::kSurface, true);
  scene.setSurfaceOpacity(1.0);
  window->Render();
  EXPECT_LT(pathPixels(grabWindow(window)), pathPixels(img) / 2);
}
