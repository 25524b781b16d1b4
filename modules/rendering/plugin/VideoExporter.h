#pragma once
/// \file VideoExporter.h
/// File > Export fly-through video...: the settings (a path of the active volume, direction,
/// speed, frame rate, size, field of view, lumen preset, overlays, output file), their checks,
/// and the export as one BackgroundJob (progress "frame i of n" and Cancel in the status bar).
///
/// Threads: the frames are rendered on the GUI thread and encoded on the job's worker thread.
/// The job's loop (writeFlyThrough) asks for each frame through a queued call to a FrameServer
/// that lives on the GUI thread and owns the offscreen EndoscopicRenderer; it waits for the frame
/// (checking Cancel every 50 ms, so a cancel or the window's close never waits on a GUI thread
/// that is itself waiting), then draws the overlay, encodes and writes it while the GUI thread
/// handles events. VTK's OpenGL render windows are made current on the thread that renders;
/// keeping every render on the GUI thread, beside the panes' own QVTKOpenGLNativeWidgets, is
/// what works the same under Xvfb (Mesa) and on a GPU driver, which a second rendering thread
/// need not.

#include <QObject>
#include <QPointer>
#include <QString>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "viren/core/StudyItem.h"
#include "viren/render/EndoscopicRenderer.h"

class QMessageBox;

namespace viren {

class BackgroundJob;

class PathItem;
struct UiContext;

struct VideoExportSettings {
  ItemId path = 0;    ///< a PathItem of the active volume
  int direction = 1;  ///< +1 from the path's start, -1 from its end
  double speedMmPerS = 10;
  double fps = 25;
  int width = 640, height = 480;
  double fieldOfViewDeg = 100;
  render::LumenPreset preset = render::LumenPreset::Air;
  bool arcLengthOverlay = true;
  bool findingsOverlay = true;
  QString file;  ///< .mp4 or .avi
};

/// What a finished export wrote.
struct VideoExportResult {
  QString file;
  int frames = 0;
  int markers = 0;  ///< findings marked in the overlay
  double seconds = 0;
};

class VideoExporter : public QObject {
  Q_OBJECT
 public:
  /// Object names of the message boxes (children of the main window) and of the dialog.
  static constexpr const char* kResultBox = "VideoResultBox";
  static constexpr const char* kErrorBox = "VideoErrorBox";

  /// `flownPath` and `fieldOfView`: the endoscopic view's path and field of view, the dialog's
  /// first choice.
  VideoExporter(UiContext& ui, std::function<ItemId()> flownPath,
                std::function<double()> fieldOfView);
  ~VideoExporter() override;

  UiContext& ui() { return ui_; }
  /// The paths of the active volume, in study order.
  std::vector<std::shared_ptr<PathItem>> paths() const;
  /// The menu action's state: a volume with at least one path.
  bool canExport() const;
  /// The settings the dialog opens with: the last ones, on the flown path when the last path is
  /// gone (else the first).
  VideoExportSettings settings() const;
  /// Why `s` cannot be exported ("" when it can): no such path, no output file, a missing
  /// folder, a bad option or too many frames (checkFlyThrough's message), an output that is a
  /// file the study was read from. `frames` gets the frame count when it can.
  QString problem(const VideoExportSettings& s, int* frames = nullptr) const;
  /// Opens the dialog (modal); Export starts the job. Without a path, or while an export runs,
  /// an error box says so instead.
  void openDialog();
  /// Checks `s` (problem()), prepares the renderer and starts the job; problems and failures
  /// arrive as failed() and an error box, the result as exported() and the result box, a cancel
  /// as canceled() and a status bar message.
  void start(const VideoExportSettings& s);
  bool isRunning() const { return running_; }
  const std::optional<VideoExportResult>& lastResult() const { return result_; }

 signals:
  void exported();
  void failed(const QString& message);
  void canceled();

 private:
  void fail(const QString& message);
  void showBox(bool error, const QString& text);
  UiContext& ui_;
  std::function<ItemId()> flownPath_;
  std::function<double()> fieldOfView_;
  VideoExportSettings last_;
  bool hasLast_ = false;
  bool running_ = false;
  std::optional<VideoExportResult> result_;
  QPointer<QMessageBox> box_;
  QPointer<BackgroundJob> job_;  ///< the running export (the main window owns it)
  QPointer<QObject> server_;     ///< its frame server (deleted when the job has finished)
};

}  // namespace viren
