// The File menu: open a volume, a DICOM folder, a session or an item; the recent files (volumes,
// folders and sessions alike: openPath tells a session by its content); close; save the session
// (Ctrl+S), save it as (Ctrl+Shift+S), export the study's work as separate files, save the
// volume; preferences (the autosave interval); quit.
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QMenuBar>
#include <QSettings>
#include <QSpinBox>

#include "Autosave.h"
#include "MainWindow.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"

namespace viren {

namespace {
// Length of File > Open Recent; older entries drop off the end.
constexpr int kMaxRecent = 10;
}  // namespace

void MainWindow::createFileMenu() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(
      tr("&Open File..."), this,
      [this] {
        QStringList filters;
        QStringList all;
        // The filter list is built from the registered readers, so a format plugin's extensions
        // appear without the workstation knowing them.
        for (auto* r : modules_.readers.all()) {
          QStringList pats;
          for (const auto& f : r->fileFilters()) pats << QString::fromStdString(f);
          if (pats.isEmpty()) continue;
          all << pats;
          filters << QString("%1 (%2)").arg(QString::fromStdString(r->formatName()),
                                            pats.join(' '));
        }
        filters.prepend(tr("All volumes and sessions (%1 *.viren)").arg(all.join(' ')));
        filters << tr("Sessions (*.viren)");
        // DICOM files often have no extension at all, hence the catch-all filter.
        filters << tr("DICOM files (*)");
        const QString path =
            QFileDialog::getOpenFileName(this, tr("Open volume"), QString(), filters.join(";;"));
        if (!path.isEmpty()) openPath(path);
      },
      QKeySequence::Open);
  file->addAction(
      tr("Open &DICOM Folder..."), this,
      [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Open DICOM folder"));
        if (!dir.isEmpty()) openPath(dir);
      },
      QKeySequence(tr("Ctrl+Shift+O")));
  file->addAction(tr("Open &Session..."), this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open session"),
                                                      QFileInfo(sessionFile_).absolutePath(),
                                                      tr("Sessions (*.viren);;All files (*)"));
    if (!path.isEmpty()) openSession(path);
  });
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  rebuildRecentMenu();
  // The plugins' item loaders (label map, path): the workstation knows none of the formats.
  for (auto* loader : itemLoaders_.all())
    file->addAction(tr("Open %1...").arg(loader->description), this, [this, loader] {
      const QString path = QFileDialog::getOpenFileName(
          this, tr("Open %1").arg(loader->description), QString(), loader->fileFilter);
      if (!path.isEmpty()) loadItem(*loader, path);
    });
  file->addAction(tr("&Add Volume to Study..."), this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Add a volume of this patient"));
    if (!path.isEmpty()) addVolumeToStudy(path);
  });
  file->addAction(tr("&Close Study"), this, &MainWindow::closeStudy, QKeySequence::Close);
  file->addSeparator();
  // The menu items have nobody waiting for the result; the save reports its own errors.
  file->addAction(
      tr("&Save Session"), this, [this] { saveSession([](bool) {}); }, QKeySequence::Save);
  file->addAction(
      tr("Save Session &As..."), this, [this] { saveSessionAs([](bool) {}); },
      QKeySequence::SaveAs);
  file->addAction(tr("Export Study &Work..."), this, [this] { saveStudyWork([](bool) {}); });
  file->addAction(tr("Save &Volume As..."), this, &MainWindow::saveVolumeAs);
  // The plugins' File actions (Export report..., Export fly-through video...) go here, with the
  // saves (ModuleActions.h).
  file->addSeparator()->setObjectName("ModuleActionsAnchor");
  file->addAction(tr("&Preferences..."), this, [this] {
    QDialog d(this);
    d.setObjectName("PreferencesDialog");
    d.setWindowTitle(tr("Preferences"));
    auto* form = new QFormLayout(&d);
    auto* minutes = new QSpinBox(&d);
    minutes->setObjectName("AutosaveMinutes");
    minutes->setRange(0, 120);
    minutes->setSuffix(tr(" min"));
    minutes->setSpecialValueText(tr("off"));
    minutes->setValue(autosave_->intervalSeconds() / 60);
    minutes->setToolTip(
        tr("While the study has unsaved changes, a recovery file is written this often; after "
           "a crash the next start offers it back."));
    form->addRow(tr("Autosave every"), minutes);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &d);
    connect(buttons, &QDialogButtonBox::accepted, &d, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &d, &QDialog::reject);
    form->addRow(buttons);
    if (d.exec() != QDialog::Accepted) return;
    autosave_->setIntervalSeconds(minutes->value() * 60);
    if (options_.useSettings) QSettings().setValue("session/autosaveMinutes", minutes->value());
  });
  file->addSeparator();
  file->addAction(tr("&Quit"), this, &QWidget::close, QKeySequence::Quit);
}

void MainWindow::addRecent(const QString& path) {
  // Absolute paths, so the same file opened from two working directories is one entry.
  const QString abs = QFileInfo(path).absoluteFilePath();
  recent_.removeAll(abs);
  recent_.prepend(abs);
  while (recent_.size() > kMaxRecent) recent_.removeLast();
  if (options_.useSettings) QSettings().setValue("recentFiles", recent_);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  if (!recentMenu_) return;
  recentMenu_->clear();
  // A session among them opens as a session (openPath looks at the file).
  for (const QString& p : recent_) recentMenu_->addAction(p, this, [this, p] { openPath(p); });
  if (!recent_.isEmpty()) {
    recentMenu_->addSeparator();
    recentMenu_->addAction(tr("Clear"), this, [this] {
      recent_.clear();
      if (options_.useSettings) QSettings().remove("recentFiles");
      rebuildRecentMenu();
    });
  }
  recentMenu_->setEnabled(!recent_.isEmpty());
}

}  // namespace viren
