#include "DicomBrowserUi.h"

#include <QDockWidget>
#include <QFileInfo>
#include <QMainWindow>
#include <QMessageBox>
#include <QScrollArea>
#include <iostream>

#include "BrowserModel.h"
#include "DicomBrowserPane.h"
#include "PacsNodesDialog.h"
#include "SendToPacsDialog.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/Study.h"
#include "viren/core/StudyItem.h"
#include "viren/core/Volume.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

using namespace dicomnet;

namespace {

/// The "DICOM Browser" layout: the browser on the left (56 % of the width) where the Slices presets
/// put the study pane, the axial view beside it and the coronal and sagittal views stacked on
/// the right (the docks split as in "Axial focus", which the other presets rearrange cleanly),
/// every other pane hidden. Shares of the window, so it fits 1366 as 1920 pixels.
void arrangeBrowser(LayoutManager& lm) {
  QMainWindow* w = lm.window();
  QDockWidget *br = lm.dock(DicomBrowserUi::kPaneId), *ax = lm.dock(pane::kAxial),
              *co = lm.dock(pane::kCoronal), *sa = lm.dock(pane::kSagittal);
  // In the study pane's place (tabbed with it; the study pane stays hidden), so that the docks
  // are split exactly as after "Axial focus".
  QDockWidget* st = lm.dock(pane::kStudy);
  w->addDockWidget(Qt::LeftDockWidgetArea, st);
  w->tabifyDockWidget(st, br);
  w->addDockWidget(Qt::RightDockWidgetArea, ax);
  w->splitDockWidget(ax, co, Qt::Horizontal);
  w->splitDockWidget(co, sa, Qt::Vertical);
  lm.showOnly({DicomBrowserUi::kPaneId, pane::kAxial, pane::kCoronal, pane::kSagittal});
  const int W = w->width();
  w->resizeDocks({br, ax, co}, {W * 56 / 100, W * 26 / 100, W * 18 / 100}, Qt::Horizontal);
}

}  // namespace

DicomBrowserUi::DicomBrowserUi(UiContext& ui, const std::string& moduleName)
    : ui_(ui), name_(moduleName), nodes_(std::make_unique<NodeStore>(ui.useSettings)) {
  // A tree with thumbnails wants the room of a view, not a tab of a tool column.
  PaneFactory pane{kPaneId, tr("DICOM Browser"), Qt::LeftDockWidgetArea,
                   [this](UiContext&, QWidget* parent) -> QWidget* {
                     // In a scroll area: the pane's rows of controls do not set a minimum
                     // width for the dock, so other layouts can squeeze it while they
                     // rearrange the docks (it scrolls when it is narrower than its controls).
                     auto* scroll = new QScrollArea(parent);
                     scroll->setObjectName("DicomBrowserScroll");
                     scroll->setWidgetResizable(true);
                     scroll->setFrameShape(QFrame::NoFrame);
                     pane_ = new DicomBrowserPane(*this);
                     scroll->setWidget(pane_);
                     return scroll;
                   },
                   PaneRole::View};
  ui.panes.add(name_, std::make_unique<PaneFactory>(std::move(pane)));
  if (ui.layoutPresets)
    ui.layoutPresets->add(name_, std::make_unique<LayoutPresetEntry>(LayoutPresetEntry{
                                     tr("DICOM Browser"),
                                     {kPaneId, pane::kAxial, pane::kCoronal, pane::kSagittal},
                                     arrangeBrowser}));
  registerActions();
  registerDropHandler();
}

// The registries' entries go with the window that owns them.
DicomBrowserUi::~DicomBrowserUi() = default;

NodeStore& DicomBrowserUi::nodes() {
  // The launcher decides about settings after the plugins registered: asked on use.
  nodes_->setUseSettings(ui_.useSettings);
  return *nodes_;
}

std::string DicomBrowserUi::databaseFile() const {
  return ui_.studyDatabase.isEmpty() ? StudyDb::defaultPath() : ui_.studyDatabase.toStdString();
}

StudyDb* DicomBrowserUi::database(QString* why) {
  const std::string file = databaseFile();
  if (db_ && db_->file() == file) return db_.get();
  db_.reset();
  try {
    db_ = std::make_unique<StudyDb>(file);
  } catch (const std::exception& e) {
    if (why) *why = QString::fromUtf8(e.what());
    return nullptr;
  }
  return db_.get();
}

void DicomBrowserUi::startJob(const QString& title, std::function<void(Progress&)> work,
                              std::function<void(bool, bool, const QString&)> done) {
  auto* job = new BackgroundJob(title, std::move(work));
  connect(job, &BackgroundJob::finished, this,
          [done = std::move(done)](bool ok, bool canceled, const QString& error) {
            if (done) done(ok, canceled, error);
          });
  if (ui_.runJob) {
    ui_.runJob(job);
  } else {  // no main window (tests of the pane alone)
    job->setParent(this);
    connect(job, &BackgroundJob::finished, job, &QObject::deleteLater);
    job->start();
  }
}

QString DicomBrowserUi::importSummary(const ImportResult& r) {
  QStringList parts;
  parts << countOf(r.added, "instance", "instances") + tr(" added");
  if (r.duplicates) parts << tr("%1 already in the database").arg(r.duplicates);
  if (r.skipped) parts << countOf(r.skipped, "file", "files") + tr(" not DICOM");
  if (r.failed) parts << tr("%1 failed").arg(r.failed);
  return parts.join(", ");
}

void DicomBrowserUi::importPaths(const QStringList& paths, ImportMode mode,
                                 std::function<void(const ImportResult&)> done) {
  std::vector<std::string> list;
  for (const QString& p : paths) list.push_back(QFileInfo(p).absoluteFilePath().toStdString());
  const std::string file = databaseFile();
  auto result = std::make_shared<ImportResult>();
  startJob(
      tr("Importing into the study database"),
      [file, list, mode, result](Progress& p) {
        StudyDb db(file);  // the worker's own connection (StudyDb.h: one per thread)
        *result = db.import(list, mode, p.range());
      },
      [this, result, done](bool ok, bool canceled, const QString& error) {
        if (!ok && !canceled) showError(tr("Import"), error);
        if (ok || canceled) {  // a canceled import keeps what it committed
          QStringList select;
          for (const std::string& uid : result->studyUids) select << QString::fromStdString(uid);
          emit databaseChanged(select);
        }
        if (ok && result->failed > 0) {
          QStringList lines;
          for (const std::string& e : result->errors) lines << QString::fromStdString(e);
          showError(tr("Import"), importSummary(*result) + "\n\n" + lines.join('\n'));
        }
        if (ok && done) done(*result);
      });
}

void DicomBrowserUi::showError(const QString& title, const QString& text) {
  if (ui_.interactive && ui_.mainWindow) {
    QMessageBox::warning(ui_.mainWindow, title, text);
  } else {
    std::cerr << "viren: " << title.toStdString() << ": " << text.toStdString() << "\n";
  }
}

void DicomBrowserUi::showPane() {
  if (!ui_.mainWindow) return;
  if (auto* dock = ui_.mainWindow->findChild<QDockWidget*>(kPaneId)) {
    dock->show();
    dock->raise();
  }
}

void DicomBrowserUi::editNodes() {
  PacsNodesDialog d(*this, ui_.mainWindow);
  if (d.exec() != QDialog::Accepted) return;
  QString why;
  if (!nodes().set(d.settings(), &why)) showError(tr("PACS Nodes"), why);
  emit nodesChanged();
}

void DicomBrowserUi::sendToPacs() {
  if (nodes().get().nodes.empty()) {
    showError(tr("Send to PACS"), tr("No PACS node is configured: add one in Tools > PACS Nodes."));
    return;
  }
  SendToPacsDialog d(*this, ui_.mainWindow);
  d.exec();
}

QStringList DicomBrowserUi::openStudyDicomFiles() const {
  QStringList files;
  for (const auto& item : ui_.study.itemsOf<VolumeItem>()) {
    const VolumeMetadata& m = item->volume()->metadata();
    if (m.sourceFormat != "DICOM") continue;
    for (const std::string& f : m.sourceFiles) {
      const QString path = QString::fromStdString(f);
      if (!files.contains(path)) files << path;
    }
  }
  return files;
}

void DicomBrowserUi::registerActions() {
  ui_.actions.add(
      name_, std::make_unique<ActionEntry>(ActionEntry{"Tools", tr("PACS Nodes..."), QKeySequence(),
                                                       [this](UiContext&) { editNodes(); }}));
  ActionEntry send{"File", tr("Send to PACS..."), QKeySequence(),
                   [this](UiContext&) { sendToPacs(); }};
  send.enabled = [this](UiContext&) { return !nodes().get().nodes.empty(); };
  ui_.actions.add(name_, std::make_unique<ActionEntry>(std::move(send)));
  ui_.actions.add(name_, std::make_unique<ActionEntry>(ActionEntry{
                             "File", tr("DICOM Browser"), QKeySequence(tr("Ctrl+Shift+B")),
                             [this](UiContext&) { showPane(); }}));
}

void DicomBrowserUi::registerDropHandler() {
  if (!ui_.dropHandlers) return;
  ui_.dropHandlers->add(
      name_,
      std::make_unique<DropHandler>(DropHandler{
          "viren.dicomnet.import", [](const QStringList& paths) { return dropIsForImport(paths); },
          [this](UiContext&, const QStringList& paths) {
            // Copied into the database's storage: a drop is often from removable
            // media (a CD, a USB stick) that is gone tomorrow.
            importPaths(paths, ImportMode::Copy, [this](const ImportResult& r) {
              showPane();
              if (r.added + r.duplicates == 0)
                showError(
                    tr("Import"),
                    tr("No DICOM instances were found in the drop (%1).").arg(importSummary(r)));
            });
          }}));
}

}  // namespace viren
