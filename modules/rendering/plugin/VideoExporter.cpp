#include "VideoExporter.h"

#include <QDir>
#include <QFileInfo>
#include <QMainWindow>
#include <QMessageBox>
#include <QStatusBar>
#include <chrono>
#include <condition_variable>
#include <mutex>

#include "VideoExportDialog.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/Finding.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/nav/PathFrames.h"
#include "viren/render/FlyThrough.h"
#include "viren/ui/SaveGuard.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

// One frame asked for by the worker and rendered on the GUI thread. Shared by both (the queued
// call may run after the worker gave up on a cancel: `abandoned` tells it not to render).
struct FrameExchange {
  std::mutex mutex;
  std::condition_variable ready;
  nav::Camera camera;
  render::FrameOptions options;
  render::Frame frame;
  std::string error;
  bool done = false, abandoned = false;
};

}  // namespace

/// Lives on the GUI thread for one export: the offscreen renderer (made, used and destroyed
/// there) and the volume whose voxels it shares. Deleted after the job has finished; a queued
/// render still pending then is dropped with it (Qt discards events of a deleted receiver).
class FrameServer : public QObject {
 public:
  FrameServer(std::shared_ptr<const Volume> volume, render::LumenPreset preset)
      : volume_(std::move(volume)), renderer_(*volume_), preset_(preset) {}

  void render(const std::shared_ptr<FrameExchange>& ex) {
    nav::Camera camera;
    render::FrameOptions options;
    {
      std::lock_guard<std::mutex> lock(ex->mutex);
      if (ex->abandoned) return;
      camera = ex->camera;
      options = ex->options;
    }
    options.preset = preset_;
    render::Frame frame;
    std::string error;
    // Nothing may leave a queued call: the error goes back to the worker, which fails the job.
    try {
      frame = renderer_.render(camera, options);
    } catch (const std::exception& e) {
      error = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(ex->mutex);
      ex->frame = std::move(frame);
      ex->error = std::move(error);
      ex->done = true;
    }
    ex->ready.notify_all();
  }

  // Called on the worker thread: asks the GUI thread for the frame and waits for it, checking
  // Cancel every 50 ms.
  render::Frame frameFor(const nav::Camera& camera, const render::FrameOptions& options,
                         const Progress& progress) {
    auto ex = std::make_shared<FrameExchange>();
    ex->camera = camera;
    ex->options = options;
    QMetaObject::invokeMethod(
        this, [this, ex] { render(ex); }, Qt::QueuedConnection);
    std::unique_lock<std::mutex> lock(ex->mutex);
    while (!ex->done) {
      ex->ready.wait_for(lock, std::chrono::milliseconds(50));
      if (!ex->done && progress.isCanceled()) {
        ex->abandoned = true;
        throw Canceled();
      }
    }
    if (!ex->error.empty()) throw Error(ex->error);
    return std::move(ex->frame);
  }

 private:
  std::shared_ptr<const Volume> volume_;
  render::EndoscopicRenderer renderer_;
  render::LumenPreset preset_;
};

VideoExporter::VideoExporter(UiContext& ui, std::function<ItemId()> flownPath,
                             std::function<double()> fieldOfView)
    : ui_(ui), flownPath_(std::move(flownPath)), fieldOfView_(std::move(fieldOfView)) {}

// The box is parented to the main window, which may outlive the exporter. A running export's
// worker asks the frame server for frames: it is stopped (it sees Cancel within 50 ms) before
// the server goes.
VideoExporter::~VideoExporter() {
  if (job_ && job_->isRunning()) {
    job_->cancel();
    job_->wait();
  }
  delete server_.data();
  if (box_) delete box_.data();
}

std::vector<std::shared_ptr<PathItem>> VideoExporter::paths() const {
  std::vector<std::shared_ptr<PathItem>> out;
  if (!ui_.study.activeVolume()) return out;
  for (const auto& p : ui_.study.itemsOf<PathItem>())
    if (ui_.study.belongsToActiveVolume(p->id()) && p->data().pointsMm.size() >= 2)
      out.push_back(p);
  return out;
}

bool VideoExporter::canExport() const { return !paths().empty(); }

VideoExportSettings VideoExporter::settings() const {
  VideoExportSettings s = last_;
  if (!hasLast_ && fieldOfView_) s.fieldOfViewDeg = fieldOfView_();
  const auto ps = paths();
  bool present = false;
  for (const auto& p : ps) present |= p->id() == s.path;
  if (!present) {
    const ItemId flown = flownPath_ ? flownPath_() : 0;
    s.path = ps.empty() ? 0 : ps.front()->id();
    for (const auto& p : ps)
      if (p->id() == flown) s.path = flown;
  }
  if (s.file.isEmpty()) s.file = QDir::home().filePath("flythrough.mp4");
  return s;
}

namespace {

render::FlyThroughOptions flyOptions(const VideoExportSettings& s) {
  render::FlyThroughOptions o;
  o.frame.width = s.width;
  o.frame.height = s.height;
  o.frame.fieldOfViewDeg = s.fieldOfViewDeg;
  o.frame.preset = s.preset;
  o.fps = s.fps;
  o.speedMmPerS = s.speedMmPerS;
  o.direction = s.direction >= 0 ? 1 : -1;
  o.overlay.arcLength = s.arcLengthOverlay;
  return o;
}

}  // namespace

QString VideoExporter::problem(const VideoExportSettings& s, int* frames) const {
  if (!ui_.study.activeVolume()) return tr("There is no volume: open a study first.");
  const auto path = ui_.study.itemAs<PathItem>(s.path);
  if (!path || !ui_.study.belongsToActiveVolume(s.path) || path->data().pointsMm.size() < 2)
    return tr(
        "There is no path to fly: compute one (Centerline pane) or open one (Navigate > "
        "Open path...).");
  if (s.file.trimmed().isEmpty()) return tr("Choose the output file (Browse...).");
  const QFileInfo out(s.file.trimmed());
  if (!out.absoluteDir().exists())
    return tr("The folder %1 does not exist.").arg(out.absoluteDir().path());
  if (out.isDir()) return tr("%1 is a folder: name a .mp4 or .avi file.").arg(out.filePath());
  // A video never replaces what the study was read from (the CT, a label map, the path file),
  // checked first: it matters more than a wrong extension.
  const auto hit =
      inputsReplacedBy({out.absoluteFilePath().toStdString()}, studySourceFiles(ui_.study));
  if (!hit.empty())
    return tr("%1 is a file the study was read from; the video would overwrite it. Choose "
              "another name.")
        .arg(QString::fromStdString(hit.front()));
  try {
    const nav::PathFrames pf(path->data().pointsMm);
    const int n =
        render::checkFlyThrough(flyOptions(s), out.absoluteFilePath().toStdString(), pf.length());
    if (frames) *frames = n;
  } catch (const std::exception& e) {
    return QString::fromUtf8(e.what());
  }
  return {};
}

void VideoExporter::openDialog() {
  if (running_) {
    fail(tr("A fly-through video is being written already: wait for it or cancel it."));
    return;
  }
  if (!canExport()) {
    fail(
        tr("There is no path to fly: compute one (Centerline pane) or open one (Navigate > "
           "Open path...)."));
    return;
  }
  VideoExportDialog dialog(*this, ui_.mainWindow);
  if (dialog.exec() != QDialog::Accepted) return;
  start(dialog.settings());
}

void VideoExporter::start(const VideoExportSettings& s) {
  if (running_) {
    fail(tr("A fly-through video is being written already: wait for it or cancel it."));
    return;
  }
  const QString why = problem(s);
  if (!why.isEmpty()) {
    fail(why);
    return;
  }
  last_ = s;
  hasLast_ = true;
  const auto volumeItem = ui_.study.itemAs<VolumeItem>(ui_.study.activeVolume());
  const auto path = ui_.study.itemAs<PathItem>(s.path);
  if (!volumeItem || !volumeItem->volume()) {
    fail(tr("The active item is not a volume."));
    return;
  }
  render::FlyThroughOptions o = flyOptions(s);
  int markers = 0;
  // The findings of the active volume, numbered in path order as the findings pane and the
  // report number them.
  if (s.findingsOverlay) {
    int n = 0;
    for (const auto& f : findingsInPathOrder(ui_.study, ui_.study.activeVolume())) {
      ++n;
      const FindingData& d = f->data();
      o.overlay.markers.push_back(
          {nav::toGlm(d.pointMm), std::to_string(n) + " (" + d.category + ")"});
    }
    markers = n;
  }
  // The renderer is made here, on the GUI thread, where it renders; a volume it cannot show
  // fails now, before a job starts.
  FrameServer* server = nullptr;
  try {
    server = new FrameServer(volumeItem->volume(), s.preset);
  } catch (const std::exception& e) {
    fail(tr("The video cannot be rendered: %1").arg(QString::fromUtf8(e.what())));
    return;
  }
  auto frames = std::make_shared<nav::PathFrames>(path->data().pointsMm);
  const std::string file = QFileInfo(s.file.trimmed()).absoluteFilePath().toStdString();
  auto result = std::make_shared<VideoExportResult>();
  result->file = QString::fromStdString(file);
  result->markers = markers;
  auto* job =
      new BackgroundJob(tr("Fly-through video"), [server, frames, o, file, result](Progress& p) {
        const auto t0 = std::chrono::steady_clock::now();
        result->frames = render::writeFlyThrough(
            [server, &p](const nav::Camera& c, const render::FrameOptions& f) {
              return server->frameFor(c, f, p);
            },
            *frames, o, file, p.range());
        result->seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      });
  running_ = true;
  job_ = job;
  server_ = server;
  connect(job, &BackgroundJob::finished, this,
          [this, server, result](bool ok, bool wasCanceled, const QString& error) {
            running_ = false;
            server->deleteLater();  // the worker has ended: no frame is asked for any more
            if (ok) {
              result_ = *result;
              showBox(false, tr("Wrote %1 frames to %2\n\nFindings marked: %3\nTime: %4 s")
                                 .arg(result->frames)
                                 .arg(result->file)
                                 .arg(result->markers)
                                 .arg(result->seconds, 0, 'f', 1));
              emit exported();
            } else if (wasCanceled) {
              if (auto* w = qobject_cast<QMainWindow*>(ui_.mainWindow))
                w->statusBar()->showMessage(
                    error.isEmpty() ? tr("Fly-through video canceled: nothing was written") : error,
                    8000);
              emit canceled();
            } else {
              fail(tr("The video was not written: %1\n\nAn existing %2 is left as it was.")
                       .arg(error, result->file));
            }
          });
  ui_.runJob(job);
}

void VideoExporter::fail(const QString& message) {
  showBox(true, message);
  emit failed(message);
}

// Not modal for the event loop (open(), not exec()): job callbacks and tests carry on.
void VideoExporter::showBox(bool error, const QString& text) {
  if (box_) box_->deleteLater();
  auto* box = new QMessageBox(error ? QMessageBox::Warning : QMessageBox::Information,
                              error ? tr("Fly-through video failed") : tr("Fly-through video"),
                              text, QMessageBox::Ok, ui_.mainWindow);
  box->setObjectName(error ? kErrorBox : kResultBox);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box_ = box;
  box->open();
}

}  // namespace viren
