#include "Launcher.h"

#include <QApplication>
#include <QBuffer>
#include <QFileInfo>
#include <QMessageBox>
#include <QScreen>
#include <QTimer>
#include <algorithm>
#include <iostream>

#include "MainWindow.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/CliArgs.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

Launcher::Launcher(MainWindow& window) : w_(window) {
  parser_.setApplicationDescription("VirEn virtual endoscopy workstation");
  parser_.addHelpOption();
  parser_.addVersionOption();
  parser_.addPositionalArgument("path", "Volume file, DICOM folder or session (.viren) to open");
  parser_.addOptions({screenshot_, size_, layout_, noSettings_, crosshair_, recover_, db_});
  // The workstation knows no item format itself: each loader a plugin registered is an option.
  std::vector<ItemLoader*> loaders = w_.itemLoaders().all();
  // By the loaders' declared order (a path refers to its label map, so the label map loads
  // first); stable so equal orders keep registration order.
  std::stable_sort(loaders.begin(), loaders.end(),
                   [](const ItemLoader* a, const ItemLoader* b) { return a->order < b->order; });
  for (const ItemLoader* l : loaders) {
    items_.emplace_back(l, QCommandLineOption(l->option, l->description, l->valueName));
    parser_.addOption(items_.back().second);
  }
}

bool Launcher::parse(const QStringList& arguments) {
  parser_.process(arguments);  // --help, --version and unknown options exit here, as in Qt
  if (parser_.isSet(db_)) {
    const QString db = parser_.value(db_);
    if (db.trimmed().isEmpty() || QFileInfo(db).isDir()) {
      std::cerr << "viren: --db takes a database file, not '" << db.toStdString() << "'\n";
      return false;
    }
    // Read by the plugins when they first open the database (after this, before the window
    // shows).
    w_.uiContext().studyDatabase = QFileInfo(db).absoluteFilePath();
  }
  if (screenshot()) {
    try {  // the one strict size parser of viren-cli: "1400x900junk" is refused
      const auto wh =
          CliArgs::parseSize(parser_.value(size_).toStdString(), "--size", 2, 'x', 200, 8000);
      screenshotSize_ = QSize(static_cast<int>(wh[0]), static_cast<int>(wh[1]));
    } catch (const std::exception& e) {
      std::cerr << "viren: " << e.what() << "\n";
      return false;
    }
  }
  return true;
}

int Launcher::start() {
  if (parser_.isSet(layout_) && !w_.layouts().applyPreset(parser_.value(layout_))) {
    std::cerr << "viren: unknown layout '" << parser_.value(layout_).toStdString()
              << "' (have: " << w_.layouts().presetNames().join(", ").toStdString() << ")\n";
    return 2;
  }
  // Screenshots use a fixed size so they are reproducible whatever the screen; an interactive
  // start fits the window to the screen instead.
  if (screenshot()) w_.resize(screenshotSize_);
  w_.show();
  // Again once shown: showing lays the docks out first, which can grow the window. The preset
  // is applied again at the final size, so its proportions are those of the window shown.
  if (screenshot()) {
    w_.resize(screenshotSize_);
    w_.layouts().applyPreset(parser_.isSet(layout_) ? parser_.value(layout_) : "Slices");
    w_.resize(screenshotSize_);
  } else {
    w_.layouts().fitToScreen();
  }
  // Loading starts from the event loop, once the window is on screen, so its progress and any
  // dialog appear over a visible window.
  QTimer::singleShot(0, &w_, [this] { openStudy(); });
  return -1;
}

// Remembers the code for exitCode() and ends the event loop; callers return right after.
void Launcher::fail(int code) {
  rc_ = code;
  QApplication::exit(code);
}

bool Launcher::applyCrosshair() {
  if (!parser_.isSet(crosshair_)) return true;
  Vec3 c{};
  try {  // three finite numbers: nan and inf are refused with the reason
    c = CliArgs::parseVec3(parser_.value(crosshair_).toStdString(), "--crosshair");
  } catch (const std::exception& e) {
    std::cerr << "viren: " << e.what() << "; --crosshair takes X,Y,Z in world LPS mm\n";
    fail(2);
    return false;
  }
  // The model clamps the point to the volume, so an X,Y,Z outside it is not an error.
  w_.viewer().setCrosshair(c);
  return true;
}

// The chain: open the positional path (if any), apply --crosshair, load the item options
// one after another, and for --screenshot grab once all of it has finished. Each step runs
// in the completion callback of the one before, since all of them load in background jobs.
void Launcher::openStudy() {
  auto then = [this] {
    loadItems(0, [this] {
      if (screenshot()) grabAndQuit();
    });
  };
  // A non-interactive start (--screenshot, --no-settings) never asks; --recover never asks.
  const bool autoRecover = parser_.isSet(recover_);
  if (!autoRecover && !useSettings()) {
    openPositional(then);
    return;
  }
  w_.offerRecovery(autoRecover, [this, then, autoRecover](bool recovered, const QString& what) {
    if (!recovered) {
      if (autoRecover)
        std::cerr << "viren: --recover: "
                  << (what.isEmpty() ? std::string("no unsaved work to recover")
                                     : what.toStdString())
                  << "\n";
      openPositional(then);
      return;
    }
    std::cout << "viren: recovered the unsaved work of " << what.toStdString() << "\n";
    if (!parser_.positionalArguments().isEmpty())
      std::cerr << "viren: " << parser_.positionalArguments().front().toStdString()
                << " not opened: the recovered work is the open study\n";
    reapplyLayout();
    if (applyCrosshair()) then();
  });
}

void Launcher::openPositional(std::function<void()> then) {
  const QStringList pos = parser_.positionalArguments();
  if (pos.isEmpty()) {
    then();
    return;
  }
  w_.openPath(pos[0], [this, then](bool ok, const QString&) {
    if (!ok) {  // the window said why (a dialog, or stderr for --screenshot)
      if (screenshot()) fail(2);
      return;
    }
    if (!w_.sessionFile().isEmpty()) reapplyLayout();
    if (applyCrosshair()) then();
  });
}

void Launcher::reapplyLayout() {
  if (screenshot()) w_.resize(screenshotSize_);
  if (parser_.isSet(layout_)) w_.layouts().applyPreset(parser_.value(layout_));
  if (screenshot()) w_.resize(screenshotSize_);
}

// Recursive through the callbacks rather than a loop: each item loads in a job, and the
// next may only start when the window's one job slot is free again.
void Launcher::loadItems(std::size_t next, std::function<void()> finished) {
  while (next < items_.size() && !parser_.isSet(items_[next].second)) ++next;
  if (next == items_.size()) {
    finished();
    return;
  }
  const ItemLoader* loader = items_[next].first;
  const QString file = parser_.value(items_[next].second);
  w_.loadItem(*loader, file, [this, next, finished, file](bool ok, const QString& error) {
    if (!ok) {
      std::cerr << "viren: cannot load " << file.toStdString() << ": " << error.toStdString()
                << "\n";
      if (screenshot()) {
        fail(2);
        return;
      }
      // Interactive: the loader's dialog said why; the user goes on with the study.
    }
    loadItems(next + 1, finished);
  });
}

void Launcher::grabAndQuit() {
  // Wait for background work the load started (a path's collision field and surface).
  if (w_.isBusy() || BackgroundJob::runningCount() > 0) {
    // Polled: jobs started by other jobs' completion (not through the launcher) have no single
    // signal to wait for.
    QTimer::singleShot(100, &w_, [this] { grabAndQuit(); });
    return;
  }
  // Let the layout settle, then grab the window as the user sees it.
  QTimer::singleShot(500, &w_, [this] {
    // Deliver pending paint and layout events so the grab shows the final state.
    QApplication::processEvents();
    const QString out = parser_.value(screenshot_);
    const QImage img = w_.grab().toImage();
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
      std::cerr << "viren: cannot write screenshot " << out.toStdString() << ": " << why << "\n";
      fail(1);
      return;
    }
    std::cout << "wrote " << out.toStdString() << " (" << img.width() << "x" << img.height()
              << ")\n";
    // The exit code so far: 0 when every step on the way succeeded.
    QApplication::exit(rc_);
  });
}

}  // namespace viren
