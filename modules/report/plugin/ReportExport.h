#pragma once
/// \file ReportExport.h
/// Report export in the report plugin: `viren-cli report` (ReportCommand.cpp) and the
/// workstation's File > Export report... (ReportExporter: a dialog for the format, the
/// impression, anonymize and the file; the images rendered on the GUI thread, the content built
/// and written in a BackgroundJob with progress and cancel; a box on failure).

#include <QObject>
#include <QString>
#include <memory>

#include "viren/core/CliCommand.h"

namespace viren {

struct UiContext;

std::unique_ptr<CliCommand> makeReportCommand();

/// What the export dialog asks.
struct ReportExportSettings {
  QString format = "pdf";  ///< "pdf", "html", "dcm"
  QString impression;
  bool anonymize = false;
  QString file;
};

class ReportExporter : public QObject {
  Q_OBJECT
 public:
  explicit ReportExporter(UiContext& ui);
  /// Opens the dialog (modal), then exports with its settings.
  void openDialog();
  /// Exports without the dialog (tests, scripts): renders the missing images now, then starts
  /// the job. Failures are shown in a box and emitted.
  void start(const ReportExportSettings& settings);
  bool isRunning() const { return running_; }
  const ReportExportSettings& lastSettings() const { return last_; }

 signals:
  void exported(const QString& file);
  void failed(const QString& message);
  void canceled();

 private:
  void fail(const QString& message);
  UiContext& ui_;
  ReportExportSettings last_;
  bool running_ = false;
};

}  // namespace viren
