#pragma once
/// \file SurfaceExporter.h
/// What Tools > Surface > Export surface... does: lists the study's masks (label maps, then uint8
/// volumes), keeps the dialog's last settings, copies the chosen mask (so later edits do not
/// reach a running job) and runs extractSurface and writeSurface as a background job
/// (UiContext::runJob: the status bar's progress and Cancel), then shows the result (triangles,
/// area, volume, the file written) or the error in a message box. When the study already holds
/// the mesh these settings would make (the SurfaceItem the Centerline published for this mask and
/// label, made with the same options), that mesh is written instead of a new one: one mesh, one
/// enclosed volume, in every pane.

#include <QObject>
#include <QPointer>
#include <QString>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "viren/core/MaskChoices.h"
#include "viren/core/StudyItem.h"
#include "viren/surface/Surface.h"

class QMessageBox;

namespace viren {

class SurfaceItem;
struct UiContext;

/// A study item that can give the surface: a label map, or a uint8 volume.
using SurfaceMaskChoice = MaskChoice;

/// What the dialog asks for.
struct SurfaceExportSettings {
  ItemId mask = 0;                  ///< the study item (0: none chosen yet)
  surface::SurfaceOptions options;  ///< label (0 = every nonzero voxel), reduction, smoothing...
  QString file;                     ///< .stl, .obj, .ply or .vtp
};

/// What an export produced.
struct SurfaceExportResult {
  QString file;
  QString maskName;
  int label = 0;
  std::int64_t triangles = 0;
  std::int64_t points = 0;
  double areaMm2 = 0;
  double volumeMl = 0;  ///< what the mesh encloses
  double seconds = 0;   ///< extraction and writing
  /// The study's SurfaceItem that was written (empty: the mesh was extracted for the export).
  QString studyItem;
};

class SurfaceExporter : public QObject {
  Q_OBJECT
 public:
  /// Object names of the message boxes (children of the main window).
  static constexpr const char* kResultBox = "SurfaceResultBox";
  static constexpr const char* kErrorBox = "SurfaceErrorBox";

  explicit SurfaceExporter(UiContext& ui);
  ~SurfaceExporter() override;

  UiContext& ui() { return ui_; }
  /// Label maps first, then uint8 volumes, in study order.
  std::vector<SurfaceMaskChoice> maskChoices() const;
  /// The label map derived from the active volume, else the first choice; 0 when there is none.
  ItemId defaultMask() const;
  /// The settings the dialog opens with: the last ones used, with the default mask when the last
  /// one is gone (then with all labels).
  SurfaceExportSettings settings() const;

  /// Opens the dialog (modal); OK starts the export. With no mask in the study, or an export
  /// running, an error box says so instead.
  void openDialog();
  /// Copies the mask and starts the job. Problems (no such mask, a job running) and failures of
  /// the job arrive as failed() and an error box; a result as exported() and the result box.
  void start(const SurfaceExportSettings& settings);
  bool isRunning() const { return running_; }
  /// The study's SurfaceItem of the active volume that `settings` would make again (derived
  /// from a lumen prepared from settings.mask with settings' label, same mesh options), or null.
  std::shared_ptr<SurfaceItem> studySurface(const SurfaceExportSettings& settings) const;
  /// The last successful export.
  const std::optional<SurfaceExportResult>& lastResult() const { return result_; }

 signals:
  void exported();
  void failed(const QString& message);
  void canceled();

 private:
  void fail(const QString& message);
  void showBox(bool error, const QString& text, const SurfaceExportResult* result);

  UiContext& ui_;
  SurfaceExportSettings last_;
  bool running_ = false;
  std::optional<SurfaceExportResult> result_;
  QPointer<QMessageBox> box_;
};

}  // namespace viren
