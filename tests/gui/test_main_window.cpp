// The workstation window end to end: plugins, loading off the GUI thread, errors, status bar
// readout, layout presets and their save/restore, Help > Modules, job cancel.
#include <gtest/gtest.h>

#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QSettings>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>
#include <QToolButton>
#include <thread>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "ModulesDialog.h"
#include "TestData.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PluginManager.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {
class Workstation : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("gui_workstation"); }
};
}  // namespace

TEST_F(Workstation, IoModuleIsRunning) {
  const PluginSpec* io = plugins->plugin("io");
  ASSERT_NE(io, nullptr) << "io plugin not found in "
                         << plugins->searchPaths().join(":").toStdString();
  EXPECT_EQ(io->state, PluginState::Running) << io->errorString.toStdString();
  EXPECT_GE(modules->readers.size(), 5u);
}

TEST_F(Workstation, OpensVolumeAndShowsReadout) {
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1200, 700);
  w.show();
  auto [ok, error] = test::openAndWait(w, QString::fromStdString(phantomPath));
  ASSERT_TRUE(ok) << error.toStdString();
  ASSERT_EQ(w.study().itemsOf<VolumeItem>().size(), 1u);
  ASSERT_TRUE(w.viewer().volume());
  EXPECT_EQ(w.viewer().volume()->geometry().dimensions, (std::array<std::int64_t, 3>{64, 64, 40}));
  EXPECT_TRUE(w.windowTitle().contains("Synthetic head phantom")) << w.windowTitle().toStdString();
  // Moving the mouse over the axial view reports world mm, voxel index and HU.
  SliceView* axial = w.sliceView(0);
  ASSERT_NE(axial, nullptr);
  QTest::qWait(50);
  QTest::mouseMove(axial, axial->rect().center());
  QMouseEvent move(QEvent::MouseMove, QPointF(axial->rect().center()), Qt::NoButton, Qt::NoButton,
                   Qt::NoModifier);
  QApplication::sendEvent(axial, &move);
  const QString text = w.cursorReadout()->text();
  EXPECT_TRUE(text.contains("mm (LPS)")) << text.toStdString();
  EXPECT_TRUE(text.contains("voxel (")) << text.toStdString();
  EXPECT_TRUE(text.contains("HU")) << text.toStdString();
}

TEST_F(Workstation, BadFilesGiveAnErrorAndKeepTheStudy) {
  MainWindow w(*modules, *plugins, {false, false});
  auto [ok1, e1] = test::openAndWait(w, QString::fromStdString(phantomPath));
  ASSERT_TRUE(ok1);
  const auto truncated = dir / "truncated.nrrd";
  {
    QFile in(QString::fromStdString(phantomPath));
    ASSERT_TRUE(in.open(QIODevice::ReadOnly));
    const QByteArray bytes = in.readAll();
    QFile out(QString::fromStdString(truncated.string()));
    ASSERT_TRUE(out.open(QIODevice::WriteOnly));
    out.write(bytes.left(bytes.size() / 3));
  }
  auto [ok2, e2] = test::openAndWait(w, QString::fromStdString(truncated.string()));
  EXPECT_FALSE(ok2);
  EXPECT_FALSE(e2.isEmpty());
  auto [ok3, e3] = test::openAndWait(w, QString::fromStdString((dir / "missing.nii").string()));
  EXPECT_FALSE(ok3);
  EXPECT_TRUE(e3.contains("no such file")) << e3.toStdString();
  EXPECT_EQ(w.study().itemsOf<VolumeItem>().size(), 1u);  // nothing lost
}

TEST_F(Workstation, LayoutPresetsAndRestore) {
  {
    MainWindow w(*modules, *plugins, {true, false});
    w.resize(1200, 700);
    w.show();
    QTest::qWait(20);
    EXPECT_TRUE(w.layouts().presetNames().contains("Slices"));
    ASSERT_TRUE(w.layouts().applyPreset("Axial only"));
    QTest::qWait(20);
    EXPECT_TRUE(w.layouts().dock("viren.slice.axial")->isVisible());
    EXPECT_FALSE(w.layouts().dock("viren.slice.coronal")->isVisible());
    w.close();  // saves the user's layout
  }
  {
    MainWindow w(*modules, *plugins, {true, false});
    w.show();
    QTest::qWait(20);
    EXPECT_TRUE(w.layouts().dock("viren.slice.axial")->isVisible());
    EXPECT_FALSE(w.layouts().dock("viren.slice.coronal")->isVisible());  // restored
    ASSERT_TRUE(w.layouts().applyPreset("Slices"));
    QTest::qWait(20);
    for (const char* id :
         {"viren.slice.axial", "viren.slice.coronal", "viren.slice.sagittal", "viren.study"})
      EXPECT_TRUE(w.layouts().dock(id)->isVisible()) << id;
  }
}

TEST_F(Workstation, ModulesDialogListsPlugins) {
  MainWindow w(*modules, *plugins, {false, false});
  PaneRegistry panes;
  ActionRegistry actions;
  ToolRegistry tools;
  UiContext ui{w.study(), w.viewer(), *modules, panes, actions, tools, &w, {}};
  ModulesDialog d(*plugins, *modules, ui);
  auto* table = d.findChild<QTableWidget*>("ModulesTable");
  ASSERT_NE(table, nullptr);
  bool foundIo = false;
  for (int r = 0; r < table->rowCount(); ++r)
    if (table->item(r, 0)->text() == "io") {
      foundIo = true;
      EXPECT_EQ(table->item(r, 2)->text(), "running");
      EXPECT_TRUE(table->item(r, 3)->text().contains("readers"));
    }
  EXPECT_TRUE(foundIo);
}

TEST_F(Workstation, CancelButtonStopsAJob) {
  MainWindow w(*modules, *plugins, {false, false});
  w.show();
  auto* job = new BackgroundJob("slow work", [](Progress& p) {
    for (int i = 0; i < 2000; ++i) {
      p.throwIfCanceled();
      p.setFraction(i / 2000.0);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  QSignalSpy done(job, &BackgroundJob::finished);
  w.runJob(job);
  auto* cancel = w.findChild<QToolButton*>("CancelJobButton");
  ASSERT_NE(cancel, nullptr);
  QTest::qWait(50);
  EXPECT_TRUE(cancel->isVisible());
  QTest::mouseClick(cancel, Qt::LeftButton);
  ASSERT_TRUE(done.wait(5000));
  EXPECT_TRUE(done.first()[1].toBool());  // canceled
  EXPECT_FALSE(w.isBusy());
}

// A starter that chains the next job from the finished handler of its last one (the command
// line's --labelmap then --path does) is not refused by the job that just ended, and the ended
// job's clean-up does not hide the next one's progress.
TEST_F(Workstation, AJobStartedWhenTheLastOneFinishesRuns) {
  MainWindow w(*modules, *plugins, {false, false});
  w.show();
  auto* first = new BackgroundJob("first", [](Progress&) {});
  auto* second = new BackgroundJob(
      "second", [](Progress&) { std::this_thread::sleep_for(std::chrono::milliseconds(300)); });
  QSignalSpy secondDone(second, &BackgroundJob::finished);
  bool chained = false;
  QObject::connect(first, &BackgroundJob::finished, &w, [&] {
    chained = true;
    w.runJob(second);
  });
  w.runJob(first);
  ASSERT_TRUE(QTest::qWaitFor([&] { return chained; }, 5000));
  QTest::qWait(50);
  EXPECT_TRUE(w.isBusy());  // the second one is the window's job now
  EXPECT_TRUE(w.findChild<QToolButton*>("CancelJobButton")->isVisible());
  ASSERT_TRUE(secondDone.wait(5000));
  EXPECT_TRUE(secondDone.first()[0].toBool());   // ok
  EXPECT_FALSE(secondDone.first()[1].toBool());  // not canceled (a refusal is a cancel)
  EXPECT_FALSE(w.isBusy());
}

TEST_F(Workstation, UndoRenameThroughEditMenu) {
  MainWindow w(*modules, *plugins, {false, false});
  auto [ok, e] = test::openAndWait(w, QString::fromStdString(phantomPath));
  ASSERT_TRUE(ok);
  const ItemId id = w.study().activeVolume();
  w.study().renameItemUndoable(id, "renamed CT");
  EXPECT_TRUE(w.windowTitle().startsWith("* "));
  w.study().undoStack().undo();
  EXPECT_EQ(w.study().item(id)->name(), "Synthetic head phantom");
  EXPECT_FALSE(w.windowTitle().startsWith("* "));
}
