#pragma once
// Shared steps of the workstation GUI tests: load the module plugins, open a file and wait.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QSettings>
#include <QString>
#include <QTest>
#include <QTimer>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>

#include "MainWindow.h"
#include "TestData.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PluginManager.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"

namespace viren::test {

/// The action of `w` (a menu or tool bar entry) whose text without mnemonics is `text`; null
/// when there is none.
inline QAction* findAction(QWidget* w, const QString& text) {
  for (QAction* a : w->findChildren<QAction*>())
    if (a->text().remove('&') == text) return a;
  return nullptr;
}

/// Triggers `action` (which opens a modal dialog) and runs `drive` on the dialog once it shows;
/// a dialog `drive` leaves open is rejected, so the test never hangs in exec().
inline void withDialog(QAction* action, const std::function<void(QDialog*)>& drive) {
  bool ran = false;
  QTimer::singleShot(200, [&] {
    auto* d = qobject_cast<QDialog*>(QApplication::activeModalWidget());
    ran = true;
    EXPECT_NE(d, nullptr);
    if (!d) return;
    drive(d);
    if (d->isVisible()) d->reject();
  });
  action->trigger();
  EXPECT_TRUE(ran);
}

/// Discovers and loads the plugins of the build tree (VIREN_PLUGIN_PATH is set by ctest).
inline void loadPlugins(PluginManager& plugins, ModuleContext& modules) {
  plugins.setSearchPaths(PluginManager::defaultSearchPaths());
  plugins.discover();
  plugins.loadAll(modules);
}

/// Opens a path in the window and waits for the background load; returns (ok, error).
/// `expectBusy`: the load must have started as a job when openPath returns (false where a
/// question comes first, e.g. about the open study's unsaved work).
inline std::pair<bool, QString> openAndWait(MainWindow& w, const QString& path,
                                            bool expectBusy = true) {
  bool finished = false, ok = false;
  QString error;
  w.openPath(path, [&](bool o, const QString& e) {
    finished = true;
    ok = o;
    error = e;
  });
  if (expectBusy) {
    EXPECT_TRUE(w.isBusy());  // loading runs as a job, not on the GUI thread
  }
  for (int i = 0; i < 300 && !finished; ++i) QTest::qWait(20);
  EXPECT_TRUE(finished);
  return {ok, error};
}

/// Waits (up to `ms`) until the main window's job and every other background job have ended.
inline void waitIdle(MainWindow& w, int ms = 60000) {
  for (int i = 0; i < ms / 20 && (w.isBusy() || BackgroundJob::runningCount() > 0); ++i)
    QTest::qWait(20);
}

/// A test suite with the build tree's plugins loaded once and a 64 x 64 x 40 head phantom
/// (2.2 x 2.2 x 3.5 mm) written to a scratch folder; QSettings are cleared before each test.
/// A derived suite calls setUpSuite("its_scratch_name") from its SetUpTestSuite.
class WorkstationSuite : public ::testing::Test {
 protected:
  static void setUpSuite(const std::string& scratchName) {
    plugins = new PluginManager;
    modules = new ModuleContext;
    loadPlugins(*plugins, *modules);
    dir = scratchDir(scratchName);
    PhantomOptions o;
    o.dimensions = {64, 64, 40};
    o.spacing = {2.2, 2.2, 3.5};
    phantomPath = (dir / "head.nrrd").string();
    writeVolume(modules->writers, makePhantom(o), phantomPath, nullProgress().range());
  }
  static void TearDownTestSuite() {
    plugins->shutdown(*modules);
    delete plugins;
    delete modules;
    plugins = nullptr;
    modules = nullptr;
  }
  void SetUp() override { QSettings().clear(); }

  static inline PluginManager* plugins = nullptr;
  static inline ModuleContext* modules = nullptr;
  static inline std::filesystem::path dir;
  static inline std::string phantomPath;
};

}  // namespace viren::test
