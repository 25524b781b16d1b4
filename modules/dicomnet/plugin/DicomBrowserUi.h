#pragma once
/// \file DicomBrowserUi.h
/// The dicomnet module in the workstation, registered by one object:
/// - the DICOM Browser pane ("viren.dicomnet.browser", DicomBrowserPane.h): the local study
///   database or a PACS node, the patient / study / series tree with filters and thumbnails,
///   import, remove, query, retrieve, open;
/// - Tools > PACS Nodes... (PacsNodesDialog.h): the nodes and the workstation's own AE, in
///   QSettings group "dicomnet" (in memory only under --no-settings);
/// - the drop handler "viren.dicomnet.import": a dropped folder (or two or more DICOM files)
///   is imported into the database, then the pane shows with the imported study selected;
/// - File > Send to PACS... (SendToPacsDialog.h): the open study's DICOM files or chosen files
///   by C-STORE to a node.
/// The database file is UiContext::studyDatabase (`viren --db FILE`), else
/// StudyDb::defaultPath(), read when first needed. Network and import work runs as
/// BackgroundJob through UiContext::runJob, one job at a time.

#include <QObject>
#include <QPointer>
#include <QString>
#include <QStringList>
#include <functional>
#include <memory>
#include <string>

#include "DicomBrowserPane.h"
#include "PacsNodes.h"
#include "Thumbnail.h"
#include "viren/core/Progress.h"
#include "viren/dicomnet/StudyDb.h"

namespace viren {

struct UiContext;

class DicomBrowserUi : public QObject {
  Q_OBJECT
 public:
  static constexpr const char* kPaneId = "viren.dicomnet.browser";

  DicomBrowserUi(UiContext& ui, const std::string& moduleName);
  ~DicomBrowserUi() override;

  UiContext& ui() { return ui_; }
  /// The configured nodes (QSettings unless UiContext::useSettings is false).
  dicomnet::NodeStore& nodes();
  dicomnet::ThumbnailCache& thumbnails() { return thumbnails_; }
  /// The database file: UiContext::studyDatabase, else StudyDb::defaultPath().
  std::string databaseFile() const;
  /// The GUI thread's database, opened on first use (and again when the file changed); null
  /// with `why` when it cannot be opened.
  dicomnet::StudyDb* database(QString* why);

  /// Runs `work` as a BackgroundJob through UiContext::runJob; `done(ok, canceled, error)` on
  /// the GUI thread (a refusal because another job runs arrives as canceled with the reason).
  void startJob(const QString& title, std::function<void(Progress&)> work,
                std::function<void(bool ok, bool canceled, const QString& error)> done);
  /// Imports `paths` in a job; on success databaseChanged(result's studies) and `done`.
  void importPaths(const QStringList& paths, dicomnet::ImportMode mode,
                   std::function<void(const dicomnet::ImportResult&)> done = {});
  /// Shows an error: a message box when the workstation is interactive, else stderr.
  void showError(const QString& title, const QString& text);
  /// An import's result in one line ("12 instances added, 3 already in the database").
  static QString importSummary(const dicomnet::ImportResult& r);

  /// The pane's dock shown and raised (the pane exists once the window created it).
  void showPane();
  DicomBrowserPane* pane() const { return pane_; }
  /// Tools > PACS Nodes...
  void editNodes();
  /// File > Send to PACS...
  void sendToPacs();
  /// The DICOM files the open study was read from (its volumes' source files that are DICOM).
  QStringList openStudyDicomFiles() const;

 signals:
  /// The database changed (an import, a retrieve, a removal); `select`: studies to select.
  void databaseChanged(const QStringList& select);
  void nodesChanged();

 private:
  void registerDropHandler();
  void registerActions();

  UiContext& ui_;
  std::string name_;
  std::unique_ptr<dicomnet::NodeStore> nodes_;
  dicomnet::ThumbnailCache thumbnails_;
  std::unique_ptr<dicomnet::StudyDb> db_;
  QPointer<DicomBrowserPane> pane_;
};

}  // namespace viren
