// viren: the VirEn workstation (command line in Launcher.h).
#include <QApplication>
#include <QSurfaceFormat>
#include <iostream>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkOutputWindow.h>

#include "Launcher.h"
#include "MainWindow.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PluginManager.h"

using namespace viren;

int main(int argc, char** argv) {
  // VTK's OpenGL widgets need their surface format before the application exists.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  // Settings (layout, recent files) are stored under organisation and application name.
  QApplication app(argc, argv);
  Q_INIT_RESOURCE(viren);  // resources live in the viren_workstation static library
  QApplication::setOrganizationName("VirEn");
  QApplication::setApplicationName("Workstation");
  QApplication::setApplicationVersion(VIREN_VERSION);
  // VTK's errors and warnings go to stderr (in a console or the session's log), so a problem in a
  // VTK filter, reader or the OpenGL context is seen instead of silenced.
  vtkOutputWindow::GetInstance()->SetDisplayModeToAlwaysStdErr();

  ModuleContext modules;
  PluginManager plugins;
  plugins.setSearchPaths(PluginManager::defaultSearchPaths());
  plugins.discover();
  // The logic side of every plugin loads before the window exists; the window then calls each
  // UI module's initializeUi in the same order.
  plugins.loadAll(modules);
  for (const QString& e : plugins.errors())
    std::cerr << "viren: warning: module " << e.toStdString() << "\n";

  int rc = 0;
  {
    // The window first (its plugins' item loaders are command-line options), settings after
    // the arguments said whether to use them.
    // Settings off until parsed: a --no-settings run must not read (or later write) the user's
    // layout even once.
    MainWindow w(modules, plugins, {false, true});
    Launcher launcher(w);
    // The early exits (bad arguments, an unknown layout) leave through the same shutdown as a
    // normal run, so every plugin's aboutToShutdown runs and its objects go in order.
    if (!launcher.parse(QCoreApplication::arguments())) {
      rc = 2;
    } else {
      w.setOptions({launcher.useSettings(), !launcher.screenshot()});
      // start() returns a code only when it fails before the event loop (unknown layout).
      const int early = launcher.start();
      if (early >= 0) {
        rc = early;
      } else {
        const int code = QApplication::exec();
        // A failure the launcher recorded (a screenshot that could not be written) wins over the
        // event loop's own code.
        rc = launcher.exitCode() != 0 ? launcher.exitCode() : code;
      }
    }
  }
  // After the window (and every pane a plugin made) is gone, but while the plugins' code is
  // still loaded.
  plugins.shutdown(modules);
  return rc;
}
