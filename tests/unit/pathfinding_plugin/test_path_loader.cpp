// The PATH.json item loader the pathfinding plugin registers ("path"), called as the workstation
// calls it but without the main window: read in the background, published undoably as a PathItem
// of the active volume; a file outside the parameter table (close_mm) or not a path refused with
// the reason, nothing added.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>

#include "PathLoader.h"
#include "TestData.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/path/Centerline.h"
#include "viren/path/CenterlineParameters.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

using namespace viren;

namespace {

void ensureApp() {
  static int argc = 1;
  static char name[] = "viren_pathfinding_plugin_tests";
  static char* argv[] = {name, nullptr};
  if (!QCoreApplication::instance()) new QCoreApplication(argc, argv);
}

void waitForJobs() {
  QElapsedTimer t;
  t.start();
  while (BackgroundJob::runningCount() > 0 && t.elapsed() < 60000)
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  QCoreApplication::processEvents();
}

std::string pathFile(const std::string& name, double closeMm) {
  path::CenterlineResult r;
  r.path.pointsMm = {{0, 0, 0}, {0, 0, 5}, {0, 3, 9}};
  r.path.radiusMm = {2, 2, 2};
  r.path.lengthMm = 10;
  r.preparation.closeHandlesMm = closeMm;
  const std::string f = (test::scratchDir("path_loader") / name).string();
  writeFileAtomically(f, path::centerlineToJson(r));
  return f;
}

}  // namespace

TEST(PathLoader, ReadsInTheBackgroundAndPublishesUndoably) {
  ensureApp();
  Study study;
  ImageGeometry g;
  g.dimensions = {4, 4, 4};
  auto ct = std::make_shared<VolumeItem>(std::make_shared<Volume>(g, ScalarType::Int16));
  const ItemId ctId = study.addItem(ct);
  SliceViewerModel viewer;
  ModuleContext modules;
  PaneRegistry panes;
  ActionRegistry actions;
  ToolRegistry tools;
  UiContext ui{study,
               viewer,
               modules,
               panes,
               actions,
               tools,
               nullptr,
               [](BackgroundJob* j) {
                 QObject::connect(j, &BackgroundJob::finished, j, &QObject::deleteLater);
                 j->start();
               },
               nullptr,
               nullptr};
  const auto loader = makePathLoader();
  EXPECT_EQ(loader->option, "path");
  bool done = false, ok = false;
  QString error;
  auto load = [&](const std::string& file) {
    done = false;
    loader->load(ui, QString::fromStdString(file), [&](bool o, const QString& e) {
      done = true;
      ok = o;
      error = e;
    });
    waitForJobs();
    ASSERT_TRUE(done);
  };

  // The largest closing radius the CLI accepts: read (before the table, the reader refused it).
  load(pathFile("max.json", path::kCloseMm.max));
  ASSERT_TRUE(ok) << error.toStdString();
  const auto paths = study.itemsOf<PathItem>();
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_EQ(paths[0]->data().pointsMm.size(), 3u);
  EXPECT_EQ(paths[0]->data().closeMm, path::kCloseMm.max);
  EXPECT_EQ(paths[0]->name(), "max.json");
  EXPECT_TRUE(study.belongsToActiveVolume(paths[0]->id()));
  EXPECT_EQ(study.sourceVolumeOf(paths[0]->id()), ctId);
  EXPECT_EQ(study.undoStack().undoText(), "Open path");
  study.undoStack().undo();
  EXPECT_TRUE(study.itemsOf<PathItem>().empty());

  // Beyond the table's range, or not a path: the reason, nothing added.
  load(pathFile("over.json", path::kCloseMm.max + 1));
  EXPECT_FALSE(ok);
  EXPECT_TRUE(error.contains("close_mm must be 0 to 50 mm")) << error.toStdString();
  const std::string junk = (test::scratchDir("path_loader") / "junk.json").string();
  writeFileAtomically(junk, std::string("{\"length_mm\": 3}"));
  load(junk);
  EXPECT_FALSE(ok);
  EXPECT_TRUE(error.contains("points_mm")) << error.toStdString();
  EXPECT_TRUE(study.itemsOf<PathItem>().empty());
}
