#pragma once
// Shared steps of the workstation GUI tests: load the module plugins, open a file and wait.
#include <gtest/gtest.h>

#include <QString>
#include <QTest>
#include <utility>

#include "MainWindow.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PluginManager.h"

namespace viren::test {

/// Discovers and loads the plugins of the build tree (VIREN_PLUGIN_PATH is set by ctest).
inline void loadPlugins(PluginManager& plugins, ModuleContext& modules) {
  plugins.setSearchPaths(PluginManager::defaultSearchPaths());
  plugins.discover();
  plugins.loadAll(modules);
}

/// Opens a path in the window and waits for the background load; returns (ok, error).
inline std::pair<bool, QString> openAndWait(MainWindow& w, const QString& path) {
  bool finished = false, ok = false;
  QString error;
  w.openPath(path, [&](bool o, const QString& e) {
    finished = true;
    ok = o;
    error = e;
  });
  EXPECT_TRUE(w.isBusy());  // loading runs as a job, not on the GUI thread
  for (int i = 0; i < 300 && !finished; ++i) QTest::qWait(20);
  EXPECT_TRUE(finished);
  return {ok, error};
}

/// Waits (up to `ms`) until the main window's job and every other background job have ended.
inline void waitIdle(MainWindow& w, int ms = 60000) {
  for (int i = 0; i < ms / 20 && (w.isBusy() || BackgroundJob::runningCount() > 0); ++i)
    QTest::qWait(20);
}

}  // namespace viren::test
