// viren: the VirEn workstation.
//   viren [FILE_OR_DICOM_DIR] [--labelmap MASK] [--path PATH.json] [--crosshair X,Y,Z]
//         [--layout NAME] [--screenshot OUT.png] [--size WxH]
#include <QApplication>
#include <QBuffer>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QMessageBox>
#include <QScreen>
#include <QSurfaceFormat>
#include <QTimer>
#include <functional>
#include <iostream>
#include <memory>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkObject.h>

#include "MainWindow.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/CliArgs.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PathItem.h"
#include "viren/core/PluginManager.h"
#include "viren/core/Study.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

int main(int argc, char** argv) {
  // VTK's OpenGL widgets need their surface format before the application exists.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  Q_INIT_RESOURCE(viren);  // resources live in the viren_workstation static library
  QApplication::setOrganizationName("VirEn");
  QApplication::setApplicationName("Workstation");
  QApplication::setApplicationVersion(VIREN_VERSION);
  vtkObject::GlobalWarningDisplayOff();

  QCommandLineParser parser;
  parser.setApplicationDescription("VirEn virtual endoscopy workstation");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("path", "Volume file or DICOM folder to open");
  QCommandLineOption shot("screenshot",
                          "Open PATH, render the default layout, write OUT.png, exit.", "OUT.png");
  QCommandLineOption size("size", "Window size for --screenshot (default 1400x900).", "WxH",
                          "1400x900");
  QCommandLineOption layout("layout", "Layout preset to apply (default: Slices).", "NAME");
  QCommandLineOption noSettings("no-settings", "Do not restore or save the user's layout.");
  QCommandLineOption labelMap("labelmap", "Label map (uint8, same grid) to show over the volume.",
                              "MASK");
  QCommandLineOption crosshair("crosshair", "Crosshair position in world LPS mm.", "X,Y,Z");
  QCommandLineOption pathFile(
      "path", "Centerline (PATH.json of viren-cli centerline) to fly along.", "PATH.json");
  parser.addOptions({shot, size, layout, noSettings, labelMap, crosshair, pathFile});
  parser.process(app);
  const QStringList pos = parser.positionalArguments();
  const bool screenshot = parser.isSet(shot);

  ModuleContext modules;
  PluginManager plugins;
  plugins.setSearchPaths(PluginManager::defaultSearchPaths());
  plugins.discover();
  plugins.loadAll(modules);
  for (const QString& e : plugins.errors())
    std::cerr << "viren: warning: module " << e.toStdString() << "\n";

  MainWindow::Options opt;
  opt.useSettings = !screenshot && !parser.isSet(noSettings);
  opt.interactive = !screenshot;
  int rc = 0;
  {
    MainWindow w(modules, plugins, opt);
    if (parser.isSet(layout) && !w.layouts().applyPreset(parser.value(layout))) {
      std::cerr << "viren: unknown layout '" << parser.value(layout).toStdString()
                << "' (have: " << w.layouts().presetNames().join(", ").toStdString() << ")\n";
      return 2;
    }
    QSize screenshotSize;
    if (screenshot) {
      try {  // the one strict size parser of viren-cli: "1400x900junk" is refused
        const auto wh =
            CliArgs::parseSize(parser.value(size).toStdString(), "--size", 2, 'x', 200, 8000);
        screenshotSize = QSize(static_cast<int>(wh[0]), static_cast<int>(wh[1]));
      } catch (const std::exception& e) {
        std::cerr << "viren: " << e.what() << "\n";
        return 2;
      }
      w.resize(screenshotSize);
    }
    w.show();
    // Again once shown: showing lays the docks out first, which can grow the window (past the
    // screen, too).
    if (screenshot) {
      w.resize(screenshotSize);
    } else if (QScreen* sc = w.screen()) {
      const QSize avail = sc->availableGeometry().size();
      if (w.width() > avail.width() || w.height() > avail.height())
        w.resize(w.size().boundedTo(avail));
    }
    // --crosshair X,Y,Z once the volume is shown; false (and exit 2) when it does not parse.
    auto applyCrosshair = [&]() -> bool {
      if (!parser.isSet(crosshair)) return true;
      Vec3 c{};
      try {  // three finite numbers: nan and inf are refused with the reason
        c = CliArgs::parseVec3(parser.value(crosshair).toStdString(), "--crosshair");
      } catch (const std::exception& e) {
        std::cerr << "viren: " << e.what() << "; --crosshair takes X,Y,Z in world LPS mm\n";
        rc = 2;
        QApplication::exit(2);
        return false;
      }
      w.viewer().setCrosshair(c);
      return true;
    };
    // --path PATH.json into the study (the endoscopic and overview panes fly along it); false
    // (and exit 2) when it cannot be read.
    auto applyPath = [&]() -> bool {
      if (!parser.isSet(pathFile)) return true;
      try {
        auto item = std::make_shared<PathItem>(readPathJson(parser.value(pathFile).toStdString()));
        item->setName(QFileInfo(parser.value(pathFile)).fileName().toStdString());
        w.study().addItem(item);
      } catch (const std::exception& e) {
        std::cerr << "viren: " << e.what() << "\n";
        if (!screenshot) {  // the user goes on with the study; the path is not there
          QMessageBox::warning(&w, QObject::tr("Cannot open the path"),
                               QString::fromUtf8(e.what()));
          return false;
        }
        rc = 2;
        QApplication::exit(2);
        return false;
      }
      return true;
    };
    std::function<void()> grabAndQuit;  // outlives the block below: its timers call it again
    if (screenshot) {
      const QString out = parser.value(shot);
      grabAndQuit = [&w, out, &rc, &grabAndQuit] {
        // Wait for background work the load started (a path's collision field and surface).
        if (w.isBusy() || BackgroundJob::runningCount() > 0) {
          QTimer::singleShot(100, &w, grabAndQuit);
          return;
        }
        // Let the layout settle, then grab the window as the user sees it.
        QTimer::singleShot(500, &w, [&w, out, &rc] {
          QApplication::processEvents();
          const QImage img = w.grab().toImage();
          // Encoded in memory, written through AtomicFile (QImage::save does not say why).
          QByteArray png;
          QBuffer buffer(&png);
          std::string why = "the window could not be grabbed";
          bool written = false;
          // The format from the extension, as QImage::save(file) picks it (PNG without one).
          const QString suffix = QFileInfo(out).suffix();
          const QByteArray format = suffix.isEmpty() ? QByteArray("PNG") : suffix.toLatin1();
          if (!img.isNull() && buffer.open(QIODevice::WriteOnly) &&
              img.save(&buffer, format.constData())) {
            try {
              writeFileAtomically(out.toStdString(), std::string_view(png.constData(), png.size()));
              written = true;
            } catch (const std::exception& e) {
              why = e.what();
            }
          }
          if (!written) {
            std::cerr << "viren: cannot write screenshot " << out.toStdString() << ": " << why
                      << "\n";
            rc = 1;
          } else {
            std::cout << "wrote " << out.toStdString() << " (" << img.width() << "x" << img.height()
                      << ")\n";
          }
          QApplication::exit(rc);
        });
      };
      if (pos.isEmpty()) {
        QTimer::singleShot(0, &w, [&] {
          if (applyPath()) grabAndQuit();
        });
      } else {
        QTimer::singleShot(0, &w, [&] {
          w.openPath(pos[0], [&](bool ok, const QString&) {
            if (!ok) {
              rc = 2;
              QApplication::exit(2);
              return;
            }
            if (!applyCrosshair()) return;
            if (!parser.isSet(labelMap)) {
              if (applyPath()) grabAndQuit();
              return;
            }
            w.openLabelMap(parser.value(labelMap), [&](bool ok2, const QString&) {
              if (!ok2) {
                rc = 2;
                QApplication::exit(2);
                return;
              }
              if (applyPath()) grabAndQuit();
            });
          });
        });
      }
    } else if (pos.isEmpty()) {
      QTimer::singleShot(0, &w, [&] { applyPath(); });
    } else if (!pos.isEmpty()) {
      QTimer::singleShot(0, &w, [&] {
        w.openPath(pos[0], [&](bool ok, const QString&) {
          if (!ok) return;
          applyCrosshair();
          if (parser.isSet(labelMap))
            w.openLabelMap(parser.value(labelMap), [&](bool, const QString&) { applyPath(); });
          else
            applyPath();
        });
      });
    }
    const int code = app.exec();
    if (rc == 0) rc = code;
  }
  plugins.shutdown(modules);
  return rc;
}
