// The Centerline pane through the workstation as a user drives it: a tube phantom with its lumen
// as label map, start and target from the crosshair, Compute as a background job, the path
// over the axial view and in the 3D view, Save path..., and a start outside the object giving an
// error message instead of a crash. And the slice views' world overlays the pane draws with.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QOpenGLWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTest>
#include <QTimer>
#include <cmath>
#include <fstream>

#include "GuiTestSupport.h"
#include "ImageCompare.h"
#include "MainWindow.h"
#include "TestData.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/LabelMap.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {

/// Centre of the phantom tube (radius 6 mm) at height z for a grid of half height `halfZ` mm
/// (as modules/io/logic/Phantoms.cpp draws it).
Vec3 tubeCentre(double z, double halfZ) {
  const double t = z / halfZ;
  return {18 * std::sin(t * M_PI), 10 * std::sin(t * M_PI * 0.5), z};
}

template <typename T>
T* child(QWidget* w, const char* name) {
  T* c = w->findChild<T*>(name);
  EXPECT_NE(c, nullptr) << name;
  return c;
}

}  // namespace

TEST(PathfindingGui, CenterlineThroughTubeAndErrorForStartOutside) {
  PluginManager plugins;
  ModuleContext modules;
  test::loadPlugins(plugins, modules);
  const PluginSpec* spec = plugins.plugin("pathfinding");
  ASSERT_NE(spec, nullptr);
  ASSERT_EQ(spec->state, PluginState::Running) << spec->errorString.toStdString();

  // The tube phantom (60 x 60 x 40 voxels of 1 x 1 x 2 mm) and its lumen as a 0/1 mask.
  const auto dir = test::scratchDir("gui_pathfinding");
  PhantomOptions o;
  o.kind = "tube";
  o.dimensions = {60, 60, 40};
  o.spacing = {1.0, 1.0, 2.0};
  o.noiseHu = 15;
  const std::string ctPath = (dir / "tube.nrrd").string(), maskPath = (dir / "lumen.nrrd").string();
  writeVolume(modules.writers, makePhantom(o), ctPath, nullProgress().range());
  o.noiseHu = 0;
  const Volume clean = makePhantom(o);
  Volume lumen(clean.geometry(), ScalarType::UInt8);
  for (std::int64_t i = 0; i < clean.geometry().voxelCount(); ++i)
    lumen.dataAs<std::uint8_t>()[i] = clean.dataAs<std::int16_t>()[i] < -500;
  writeVolume(modules.writers, lumen, maskPath, nullProgress().range());
  const double halfZ = (o.dimensions[2] - 1) * o.spacing[2] / 2;
  const Vec3 start = tubeCentre(-31, halfZ), target = tubeCentre(31, halfZ);

  const QString outDir = QString(VIREN_BINARY_DIR) + "/tests/output";
  QDir().mkpath(outDir);
  {
    MainWindow w(modules, plugins, {false, false});
    w.resize(1400, 900);
    w.show();
    ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ctPath)).first);
    bool loaded = false;
    w.loadItem("labelmap", QString::fromStdString(maskPath),
               [&](bool ok, const QString&) { loaded = ok; });
    test::waitIdle(w);
    ASSERT_TRUE(loaded);
    ASSERT_EQ(w.study().itemsOf<LabelMapItem>().size(), 1u);

    // The pane is a tab of the module column; the menu offers its actions too.
    QDockWidget* dock = w.layouts().dock("viren.pathfinding");
    ASSERT_NE(dock, nullptr);
    EXPECT_EQ(dock->windowTitle(), "Centerline");
    dock->raise();
    QWidget* pane = w.findChild<QWidget*>("CenterlinePane");
    ASSERT_NE(pane, nullptr);
    bool hasAction = false;
    for (QAction* a : w.findChildren<QAction*>()) hasAction |= a->text() == "Compute centerline";
    EXPECT_TRUE(hasAction);
    QTest::qWait(100);

    auto* maskCombo = child<QComboBox>(pane, "PathMaskCombo");
    ASSERT_NE(maskCombo, nullptr);
    EXPECT_EQ(maskCombo->count(), 1);
    EXPECT_EQ(maskCombo->currentText(), "lumen.nrrd");

    // Start and target from the crosshair.
    w.viewer().setCrosshair(start);
    QTest::mouseClick(child<QPushButton>(pane, "SetStartButton"), Qt::LeftButton);
    w.viewer().setCrosshair(target);
    QTest::mouseClick(child<QPushButton>(pane, "SetTargetButton"), Qt::LeftButton);
    EXPECT_EQ(child<QLineEdit>(pane, "PathStartEdit")->text(),
              QString("%1, %2, -31.0").arg(start[0], 0, 'f', 1).arg(start[1], 0, 'f', 1));

    w.grab().save(outDir + "/pathfinding_setup.png");

    // Compute in the background and wait for the job; the pane then shows the result tab.
    auto* tabs = child<QTabWidget>(pane, "PathTabs");
    ASSERT_NE(tabs, nullptr);
    QTest::mouseClick(child<QPushButton>(pane, "ComputePathButton"), Qt::LeftButton);
    EXPECT_TRUE(w.isBusy());
    test::waitIdle(w);
    ASSERT_FALSE(w.isBusy());
    EXPECT_EQ(tabs->currentIndex(), 1);
    const QString lengthText = child<QLabel>(pane, "PathLengthValue")->text();
    const double length = lengthText.section(' ', 0, 0).toDouble();
    // The tube's centre line from z = -31 to 31 mm is 85 mm long (it swings 18 mm sideways).
    EXPECT_GT(length, 72.0) << lengthText.toStdString();
    EXPECT_LT(length, 98.0) << lengthText.toStdString();
    const int points = child<QLabel>(pane, "PathPointsValue")->text().toInt();
    EXPECT_GT(points, 60);
    EXPECT_GE(child<QLabel>(pane, "PathEndPointsValue")->text().toInt(), 2);
    EXPECT_FALSE(child<QLabel>(pane, "PathSecondsValue")->text().startsWith('-'));
    // The result is in the study as a path the endoscopic view and the overview fly along.
    const auto paths = w.study().itemsOf<PathItem>();
    ASSERT_EQ(paths.size(), 1u);
    EXPECT_EQ(paths[0]->name(), "Centerline of lumen.nrrd");
    EXPECT_EQ(paths[0]->data().pointsMm.size(), static_cast<std::size_t>(points));
    // With its lumen and that lumen's surface, whose volumes the result tab shows.
    ASSERT_EQ(w.study().itemsOf<LumenItem>().size(), 1u);
    ASSERT_EQ(w.study().itemsOf<SurfaceItem>().size(), 1u);
    EXPECT_EQ(paths[0]->data().lumenId, w.study().itemsOf<LumenItem>()[0]->id());
    EXPECT_EQ(child<QLabel>(pane, "PathLumenVolumeValue")->text(),
              QString("lumen (cavities filled) %1 ml")
                  .arg(w.study().itemsOf<LumenItem>()[0]->volumeMl(), 0, 'f', 1));
    EXPECT_TRUE(child<QLabel>(pane, "PathMeshVolumeValue")->text().startsWith("mesh encloses "));

    // Overlays in the slice views: skeleton, the published path item, start and target markers.
    QStringList ids;
    for (const WorldOverlay& ov : w.viewer().overlays().world) ids << ov.id;
    for (const QString& id :
         {QString("pathfinding.skeleton"), QString("pathfinding.path/%1").arg(paths[0]->id()),
          QString("pathfinding.start"), QString("pathfinding.target")})
      EXPECT_TRUE(ids.contains(id)) << id.toStdString();

    // The axial view (a fixed-size view of the same viewer state): at the start slice the start
    // marker's green; at z = 0 the path in full colour where it crosses the slice, gone when the
    // path is hidden.
    w.viewer().setCrosshair(start);
    SliceView axial(w.viewer(), SliceOrientation::Axial);
    axial.resize(300, 300);
    EXPECT_GT(test::countColourPixels(axial.grab().toImage(), QColor(60, 230, 90), 30), 20);
    w.viewer().setCrosshair(tubeCentre(-1, halfZ));
    const QImage axialImage = axial.grab().toImage();
    axialImage.save(outDir + "/pathfinding_axial.png");
    EXPECT_GT(test::countColourPixels(axialImage, QColor(0, 230, 255), 30), 15);
    auto* showPath = child<QCheckBox>(pane, "PathShowPath");
    showPath->setChecked(false);
    EXPECT_EQ(test::countColourPixels(axial.grab().toImage(), QColor(0, 230, 255), 30), 0);
    showPath->setChecked(true);

    // The 3D view shows every part and draws the path tube.
    auto* view3d = w.findChild<QOpenGLWidget*>("PathView3D");
    ASSERT_NE(view3d, nullptr);
    const QStringList parts = view3d->property("parts").toStringList();
    for (const char* p : {"surface", "skeleton", "path", "start", "target"})
      EXPECT_TRUE(parts.contains(p)) << p << " missing: " << parts.join(',').toStdString();
    QTest::qWait(200);
    const QImage scene = view3d->grabFramebuffer();
    scene.save(outDir + "/pathfinding_3d.png");
    int cyan = 0;
    const QImage s32 = scene.convertToFormat(QImage::Format_RGB32);
    for (int y = 0; y < s32.height(); ++y)
      for (int x = 0; x < s32.width(); ++x) {
        const QRgb p = s32.pixel(x, y);
        cyan += qRed(p) < 110 && qGreen(p) > 120 && qBlue(p) > 140;
      }
    EXPECT_GT(cyan, 50);
    w.grab().save(outDir + "/pathfinding_window.png");

    // Save path...: PATH.json with the shown number of points.
    const std::string saved = (dir / "saved_path.json").string();
    QTimer::singleShot(300, [&] {
      if (auto* d = qobject_cast<QFileDialog*>(QApplication::activeModalWidget())) {
        d->setDirectory(QString::fromStdString(dir.string()));
        if (auto* name = d->findChild<QLineEdit*>("fileNameEdit")) name->setText("saved_path.json");
        static_cast<QDialog*>(d)->accept();  // QFileDialog::accept, public through QDialog
      }
    });
    QTest::mouseClick(child<QPushButton>(pane, "SavePathButton"), Qt::LeftButton);
    std::ifstream f(saved);
    const std::string text{std::istreambuf_iterator<char>(f), {}};
    const QJsonObject j = QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
    EXPECT_EQ(j["points_mm"].toArray().size(), points);
    EXPECT_NEAR(j["length_mm"].toDouble(), length, 0.1);

    // A start in the tissue beside the tube: an error message, no crash, the result kept.
    tabs->setCurrentIndex(0);
    w.viewer().setCrosshair({-25, 25, -31});
    QTest::mouseClick(child<QPushButton>(pane, "SetStartButton"), Qt::LeftButton);
    QTest::mouseClick(child<QPushButton>(pane, "ComputePathButton"), Qt::LeftButton);
    test::waitIdle(w);
    ASSERT_FALSE(w.isBusy());
    QMessageBox* box = nullptr;
    for (int i = 0; i < 50 && !box; ++i) {
      box = pane->findChild<QMessageBox*>("PathErrorBox");
      if (!box) QTest::qWait(20);
    }
    ASSERT_NE(box, nullptr);
    EXPECT_TRUE(box->isVisible());
    EXPECT_TRUE(box->text().contains("outside")) << box->text().toStdString();
    EXPECT_TRUE(child<QLabel>(pane, "PathStatus")->text().contains("outside"));
    box->accept();
    EXPECT_EQ(child<QLabel>(pane, "PathLengthValue")->text(), lengthText);
    // The window still works: back to the good start, compute again.
    w.viewer().setCrosshair(start);
    QTest::mouseClick(child<QPushButton>(pane, "SetStartButton"), Qt::LeftButton);
    QTest::mouseClick(child<QPushButton>(pane, "ComputePathButton"), Qt::LeftButton);
    test::waitIdle(w);
    QMessageBox* again = pane->findChild<QMessageBox*>("PathErrorBox");
    EXPECT_TRUE(!again || !again->isVisible());
    EXPECT_EQ(child<QLabel>(pane, "PathLengthValue")->text(), lengthText);

    // Start and target on the same point (issue 10): the pane gives the CLI's message, no
    // one-point path.
    tabs->setCurrentIndex(0);
    w.viewer().setCrosshair(start);
    QTest::mouseClick(child<QPushButton>(pane, "SetTargetButton"), Qt::LeftButton);
    QTest::mouseClick(child<QPushButton>(pane, "ComputePathButton"), Qt::LeftButton);
    test::waitIdle(w);
    QMessageBox* same = nullptr;
    for (int i = 0; i < 50; ++i) {
      same = pane->findChild<QMessageBox*>("PathErrorBox");
      if (same && same->isVisible()) break;
      QTest::qWait(20);
    }
    ASSERT_NE(same, nullptr);
    EXPECT_TRUE(same->isVisible());
    EXPECT_TRUE(
        same->text().contains("start and target are the same point (after snapping to "
                              "the centerline"))
        << same->text().toStdString();
    same->accept();
    EXPECT_EQ(child<QLabel>(pane, "PathLengthValue")->text(), lengthText);
    EXPECT_EQ(w.study().itemsOf<PathItem>().size(), 1u);
    EXPECT_GE(w.study().itemsOf<PathItem>()[0]->data().pointsMm.size(), 2u);
    // The recomputation replaced the first result's items (one undo step), it added none.
    EXPECT_EQ(w.study().itemsOf<LumenItem>().size(), 1u);
    EXPECT_EQ(w.study().itemsOf<SurfaceItem>().size(), 1u);
  }
  plugins.shutdown(modules);
}

// The generic world overlays of the slice views (what the Centerline pane draws with): full
// colour within half a slice step of the plane, faded up to fadeMm, omitted beyond; a polyline
// in full colour only where it crosses the slab; ids replace and remove.
TEST(WorldOverlay, SlabFullFadedOmittedAndReplacedById) {
  ImageGeometry g;
  g.dimensions = {40, 40, 20};
  g.spacing = {1, 1, 2};
  g.origin = {-19.5, -19.5, -19};
  auto v = std::make_shared<Volume>(g, ScalarType::Int16);
  SliceViewerModel m;
  m.setVolume(v);
  m.setWindowLevel({100, 1000});  // zeros show black
  m.setCrosshair({0, 0, 1});      // a voxel centre: the slab is z in [0, 2]
  const double z = 1;
  QSignalSpy changed(&m, &SliceViewerModel::displayChanged);

  WorldOverlay pts;
  pts.id = "test.points";
  pts.points = {{-10, -10, z}, {10, -10, z + 4}};  // in the slice; two slices away
  pts.color = QColor(0, 0, 255);
  pts.pointSize = 7;
  m.setWorldOverlay(pts);
  WorldOverlay faded = pts;
  faded.id = "test.faded";
  faded.points = {{10, 10, z + 4}};
  faded.fadeMm = 10;
  m.setWorldOverlay(faded);
  WorldOverlay line;
  line.id = "test.line";
  line.polyline = true;
  line.points = {{-15, 5, z - 6}, {-15, 15, z + 6}};  // crosses the slab around y = 10
  line.color = QColor(255, 0, 255);
  line.lineWidth = 5;
  line.fadeMm = 1e9;
  m.setWorldOverlay(line);
  EXPECT_EQ(changed.count(), 3);
  ASSERT_EQ(m.overlays().world.size(), 3u);

  SliceView view(m, SliceOrientation::Axial);
  view.resize(200, 200);
  const QImage img = view.grab().toImage().convertToFormat(QImage::Format_RGB32);
  const SliceFrame f = view.frame();
  auto at = [&](const Vec3& w) { return QColor(img.pixel(f.worldToScreen(w).toPoint())); };
  EXPECT_EQ(at({-10, -10, z}), QColor(0, 0, 255));  // in the slab: full colour
  EXPECT_EQ(at({10, -10, z}), QColor(0, 0, 0));     // two slices away, no fade: omitted
  const QColor dim = at({10, 10, z});               // two slices away, within fadeMm: faded
  EXPECT_EQ(dim.red(), 0);
  EXPECT_NEAR(dim.blue(), 0.35 * 255, 12);
  EXPECT_EQ(at({-15, 10, z}), QColor(255, 0, 255));  // the line inside the slab
  const QColor outside = at({-15, 6.5, z});          // the line above the slab: faded
  EXPECT_NEAR(outside.red(), 0.35 * 255, 12);
  EXPECT_NEAR(outside.blue(), 0.35 * 255, 12);

  // The same id replaces; remove takes it away, and a missing id changes nothing.
  pts.color = QColor(0, 255, 0);
  m.setWorldOverlay(pts);
  EXPECT_EQ(m.overlays().world.size(), 3u);
  EXPECT_EQ(m.overlays().world[0].color, QColor(0, 255, 0));
  m.removeWorldOverlay("test.faded");
  EXPECT_EQ(m.overlays().world.size(), 2u);
  const int before = changed.count();
  m.removeWorldOverlay("test.nothing");
  EXPECT_EQ(changed.count(), before);
}
