// Tools > Surface > Export surface... through the workstation as a user drives it: the colon
// phantom with its lumen as label map, the dialog filled (Browse... picks the file and the
// format), Export runs as a background job, the result box reports what the file holds and what
// extractSurface gives for the same mask; a folder that does not exist keeps the dialog open with
// the reason; an empty mask ends in an error box.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSpinBox>
#include <QTest>
#include <QTimer>
#include <cmath>
#include <filesystem>
#include <functional>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "TestData.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"
#include "viren/surface/Surface.h"

using namespace viren;

namespace {

template <typename T>
T* child(QWidget* w, const char* name) {
  T* c = w ? w->findChild<T*>(name) : nullptr;
  EXPECT_NE(c, nullptr) << name;
  return c;
}

/// The action at menu path "Tools" > "Surface" > text in the main window's menu bar.
QAction* menuAction(MainWindow& w, const QString& top, const QString& sub, const QString& text) {
  for (QAction* m : w.menuBar()->actions()) {
    if (!m->menu() || m->text().remove('&') != top) continue;
    for (QAction* s : m->menu()->actions()) {
      if (!s->menu() || s->text() != sub) continue;
      for (QAction* a : s->menu()->actions())
        if (a->text() == text) return a;
    }
  }
  return nullptr;
}

QMessageBox* waitForBox(MainWindow& w, const char* name) {
  for (int i = 0; i < 100; ++i) {
    for (QMessageBox* b : w.findChildren<QMessageBox*>(name))
      if (b->isVisible()) return b;
    QTest::qWait(20);
  }
  return nullptr;
}

}  // namespace

TEST(SurfaceGui, ExportDialogRunsInTheBackgroundAndReportsTheMesh) {
  PluginManager plugins;
  ModuleContext modules;
  test::loadPlugins(plugins, modules);
  const PluginSpec* spec = plugins.plugin("surface");
  ASSERT_NE(spec, nullptr);
  ASSERT_EQ(spec->state, PluginState::Running) << spec->errorString.toStdString();

  // The colon phantom on a coarse anisotropic grid (about the default's extent) and its lumen.
  const auto dir = test::scratchDir("gui_surface");
  PhantomOptions o;
  o.kind = "colon";
  o.dimensions = {80, 80, 60};
  o.spacing = {1.6, 1.6, 2.4};
  o.noiseHu = 15;
  const std::string ctPath = (dir / "colon.nrrd").string(),
                    maskPath = (dir / "lumen.nrrd").string();
  writeVolume(modules.writers, makePhantom(o), ctPath, nullProgress().range());
  o.noiseHu = 0;
  const Volume clean = makePhantom(o);
  Volume lumen(clean.geometry(), ScalarType::UInt8);
  std::int64_t lumenVoxels = 0;
  for (std::int64_t i = 0; i < clean.geometry().voxelCount(); ++i) {
    const bool air = clean.dataAs<std::int16_t>()[i] < -500;
    lumen.dataAs<std::uint8_t>()[i] = air;
    lumenVoxels += air;
  }
  writeVolume(modules.writers, lumen, maskPath, nullProgress().range());
  const double lumenMl = lumenVoxels * 1.6 * 1.6 * 2.4 / 1000;

  {
    MainWindow w(modules, plugins, {false, false});
    w.resize(1400, 900);
    w.show();
    ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ctPath)).first);
    bool loaded = false, done = false;
    w.loadItem("labelmap", QString::fromStdString(maskPath), [&](bool ok, const QString&) {
      loaded = ok;
      done = true;
    });
    for (int i = 0; i < 3000 && !done; ++i) QTest::qWait(20);  // `done` runs after the job
    ASSERT_TRUE(loaded);

    QAction* exportAction = menuAction(w, "Tools", "Surface", "Export surface...");
    ASSERT_NE(exportAction, nullptr) << "Tools > Surface > Export surface... missing";

    // Fill the dialog: no file yet keeps it open with the reason; Browse... with the VTP filter
    // and a name without extension gives a .vtp file; Export closes it and starts the job.
    const std::string vtp = (dir / "colon_lumen.vtp").string();
    test::withDialog(exportAction, [&](QDialog* d) {
      EXPECT_EQ(d->objectName(), "SurfaceExportDialog");
      auto* mask = child<QComboBox>(d, "SurfaceMaskCombo");
      ASSERT_NE(mask, nullptr);
      EXPECT_EQ(mask->count(), 1);
      EXPECT_EQ(mask->currentText(), "lumen.nrrd");
      auto* label = child<QComboBox>(d, "SurfaceLabelCombo");
      ASSERT_NE(label, nullptr);
      EXPECT_TRUE(label->isEnabled());
      EXPECT_EQ(label->currentData().toInt(), 0);  // all labels
      EXPECT_GE(label->count(), 2);
      child<QSpinBox>(d, "SurfaceReduction")->setValue(1);
      child<QSpinBox>(d, "SurfaceSmoothing")->setValue(20);
      child<QDoubleSpinBox>(d, "SurfacePassBand")->setValue(0.08);
      child<QDoubleSpinBox>(d, "SurfaceDecimation")->setValue(0);
      auto* buttons = child<QDialogButtonBox>(d, "SurfaceDialogButtons");
      ASSERT_NE(buttons, nullptr);
      auto* file = child<QLineEdit>(d, "SurfaceFileEdit");
      file->clear();
      QTest::mouseClick(buttons->button(QDialogButtonBox::Ok), Qt::LeftButton);
      EXPECT_TRUE(d->isVisible());
      EXPECT_TRUE(child<QLabel>(d, "SurfaceDialogStatus")->text().contains("output file"));

      QTimer::singleShot(300, [&] {
        auto* fd = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
        if (!fd) {  // not the file dialog: close whatever is modal so the test goes on
          ADD_FAILURE() << "no file dialog";
          if (QWidget* m = QApplication::activeModalWidget()) m->close();
          return;
        }
        fd->setDirectory(QString::fromStdString(dir.string()));
        fd->selectNameFilter("VTK polygon data (*.vtp)");
        if (auto* name = fd->findChild<QLineEdit*>("fileNameEdit")) name->setText("colon_lumen");
        static_cast<QDialog*>(fd)->accept();
      });
      QTest::mouseClick(child<QPushButton>(d, "SurfaceBrowseButton"), Qt::LeftButton);
      EXPECT_EQ(file->text().toStdString(), vtp);
      const QString outDir = QString(VIREN_BINARY_DIR) + "/tests/output";
      QDir().mkpath(outDir);
      d->grab().save(outDir + "/surface_dialog.png");
      QTest::mouseClick(buttons->button(QDialogButtonBox::Ok), Qt::LeftButton);
      EXPECT_FALSE(d->isVisible());
    });
    EXPECT_TRUE(w.isBusy());  // the extraction runs as a job, not on the GUI thread
    test::waitIdle(w);
    ASSERT_FALSE(w.isBusy());
    QMessageBox* box = waitForBox(w, "SurfaceResultBox");
    ASSERT_NE(box, nullptr) << "no result box";
    box->grab().save(QString(VIREN_BINARY_DIR) + "/tests/output/surface_result.png");
    const qlonglong triangles = box->property("triangles").toLongLong();
    const double area = box->property("areaMm2").toDouble(),
                 ml = box->property("volumeMl").toDouble();
    EXPECT_EQ(box->property("file").toString().toStdString(), vtp);
    EXPECT_TRUE(box->text().contains(QString::number(triangles))) << box->text().toStdString();
    EXPECT_TRUE(box->text().contains(QString::fromStdString(vtp))) << box->text().toStdString();
    EXPECT_TRUE(box->text().contains("ml")) << box->text().toStdString();
    // The file holds the mesh reported; extractSurface on the same mask with the same options
    // gives the same numbers; the enclosed volume is the lumen's.
    ASSERT_TRUE(std::filesystem::exists(vtp));
    EXPECT_EQ(surface::readSurface(vtp)->GetNumberOfPolys(), triangles);
    surface::SurfaceOptions so;
    so.smoothingIterations = 20;
    so.passBand = 0.08;
    const surface::SurfaceResult direct = surface::extractSurface(lumen, so);
    EXPECT_EQ(direct.triangles, triangles);
    EXPECT_NEAR(direct.areaMm2, area, 1e-6 * area);
    EXPECT_NEAR(direct.volumeMl, ml, 1e-6 * ml);
    EXPECT_NEAR(ml, lumenMl, 0.03 * lumenMl);
    std::printf("GUI export: %lld triangles, %.0f mm2, %.2f ml (lumen voxels %.2f ml)\n", triangles,
                area, ml, lumenMl);
    box->accept();

    // The dialog remembers the settings; a folder that does not exist keeps it open; then STL
    // with 50 % decimation.
    const std::string stl = (dir / "colon_lumen_half.stl").string();
    test::withDialog(exportAction, [&](QDialog* d) {
      EXPECT_EQ(child<QSpinBox>(d, "SurfaceSmoothing")->value(), 20);
      auto* file = child<QLineEdit>(d, "SurfaceFileEdit");
      EXPECT_EQ(file->text().toStdString(), vtp);
      auto* ok = child<QDialogButtonBox>(d, "SurfaceDialogButtons")->button(QDialogButtonBox::Ok);
      file->setText(QString::fromStdString((dir / "no_such_folder" / "x.stl").string()));
      QTest::mouseClick(ok, Qt::LeftButton);
      EXPECT_TRUE(d->isVisible());
      EXPECT_TRUE(child<QLabel>(d, "SurfaceDialogStatus")->text().contains("no such folder"));
      file->setText(QString::fromStdString((dir / "x.xyz").string()));
      QTest::mouseClick(ok, Qt::LeftButton);
      EXPECT_TRUE(d->isVisible());
      EXPECT_TRUE(child<QLabel>(d, "SurfaceDialogStatus")->text().contains(".stl, .obj, .ply"));
      file->setText(QString::fromStdString(stl));
      child<QDoubleSpinBox>(d, "SurfaceDecimation")->setValue(50);
      QTest::mouseClick(ok, Qt::LeftButton);
      EXPECT_FALSE(d->isVisible());
    });
    test::waitIdle(w);
    QMessageBox* half = waitForBox(w, "SurfaceResultBox");
    ASSERT_NE(half, nullptr);
    const double ratio = half->property("triangles").toDouble() / triangles;
    EXPECT_GT(ratio, 0.4);
    EXPECT_LT(ratio, 0.6);
    EXPECT_EQ(surface::readSurface(stl)->GetNumberOfPolys(),
              half->property("triangles").toLongLong());
    EXPECT_NEAR(half->property("volumeMl").toDouble(), ml, 0.02 * ml);
    half->accept();

    // An empty label map: the job fails and an error box says why.
    auto empty = LabelMapItem::emptyLike(lumen);
    empty->setName("empty");
    const ItemId emptyId = w.study().addItem(empty);
    test::withDialog(exportAction, [&](QDialog* d) {
      auto* mask = child<QComboBox>(d, "SurfaceMaskCombo");
      EXPECT_EQ(mask->count(), 2);
      mask->setCurrentIndex(mask->findData(QVariant::fromValue<qulonglong>(emptyId)));
      EXPECT_EQ(mask->currentText(), "empty");
      child<QLineEdit>(d, "SurfaceFileEdit")
          ->setText(QString::fromStdString((dir / "e.stl").string()));
      QTest::mouseClick(
          child<QDialogButtonBox>(d, "SurfaceDialogButtons")->button(QDialogButtonBox::Ok),
          Qt::LeftButton);
    });
    test::waitIdle(w);
    QMessageBox* error = waitForBox(w, "SurfaceErrorBox");
    ASSERT_NE(error, nullptr);
    EXPECT_TRUE(error->text().contains("no object voxels")) << error->text().toStdString();
    EXPECT_FALSE(std::filesystem::exists(dir / "e.stl"));
    error->accept();
  }
  plugins.shutdown(modules);
}
