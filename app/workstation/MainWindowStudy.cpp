// The study's lifecycle in the workstation: opening a study (which closes the one open, asking
// what to do with its unsaved work), adding a volume of the same patient, closing, and saving
// the study's work. Reading runs off the GUI thread (readInBackground).
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMessageBox>
#include <QStatusBar>
#include <QTimer>
#include <iostream>

#include "MainWindow.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/LabelMap.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Session.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/ui/SaveGuard.h"
#include "viren/ui/SliceViewerModel.h"

namespace viren {

namespace {

/// A file name from an item's name: letters, digits, '.', '-' and '_' kept, the rest '_'.
QString fileStem(const std::string& name) {
  QString s = QString::fromStdString(name).trimmed();
  for (QChar& c : s)
    if (!(c.isLetterOrNumber() || c == '.' || c == '-' || c == '_')) c = '_';
  // Trailing dots are dropped: Windows strips them silently, and "name." + ".nrrd" would read
  // oddly anyway.
  while (s.endsWith('.')) s.chop(1);
  return s.isEmpty() ? QString("item") : s;
}

/// A volume computed in the session (an enhanced copy): Save writes it; one read from a file
/// is not written again.
bool isDerivedVolume(const StudyItem& item) {
  return dynamic_cast<const VolumeItem*>(&item) && !item.provenance().sources.empty();
}

/// Whether two volumes can be of one patient: equal patient IDs, or either unknown (files
/// without DICOM identity); two different known IDs cannot.
bool samePatient(const VolumeMetadata& a, const VolumeMetadata& b) {
  const QString ia = QString::fromStdString(a.patientId).trimmed();
  const QString ib = QString::fromStdString(b.patientId).trimmed();
  return ia.isEmpty() || ib.isEmpty() || ia == ib;
}

}  // namespace

void MainWindow::readInBackground(
    const QString& path,
    std::function<QString(std::shared_ptr<Volume> volume, bool canceled, const QString& error)>
        handle,
    std::function<void(bool, const QString&)> done, bool allowExternal) {
  // Shared between the worker (which fills them) and the finished handler (which reads them
  // on the GUI thread); the job's finished signal orders the two, so no lock is needed.
  auto result = std::make_shared<std::shared_ptr<Volume>>();
  auto refused = std::make_shared<std::string>();  // a data file outside the header's folder
  // Absolute, so the volume's recorded source path (provenance, Save's checks) does not depend
  // on the current directory.
  const std::string p = QFileInfo(path).absoluteFilePath().toStdString();
  auto* job = new BackgroundJob(tr("Loading %1").arg(QFileInfo(path).fileName()),
                                [this, result, refused, p, allowExternal](Progress& progress) {
                                  ReadOptions options;
                                  options.allowExternalData = allowExternal;
                                  try {
                                    *result = std::make_shared<Volume>(
                                        readVolume(modules_.readers, p, progress.range(), options));
                                  } catch (const ExternalDataRefused& e) {
                                    // Remember which data file the header pointed at, then let the
                                    // job fail as usual; the finished handler decides whether to
                                    // ask the user.
                                    *refused = e.dataFile();
                                    throw;
                                  }
                                });
  connect(
      job, &BackgroundJob::finished, this,
      [this, path, result, refused, handle, done](bool ok, bool canceled, const QString& error) {
        if (!ok && !refused->empty() && options_.interactive) {
          // Ask once the job slot is free, then read again with the answer.
          QTimer::singleShot(0, this, [this, path, refused, handle, done, error] {
            const auto answer = QMessageBox::warning(
                this, tr("Data file outside the folder"),
                tr("%1 reads its voxels from\n\n%2\n\nwhich lies outside the header's "
                   "folder. A header can name any file this way; read it only if you "
                   "trust where the study came from. Read it?")
                    .arg(QFileInfo(path).fileName(), QString::fromStdString(*refused)),
                QMessageBox::Yes | QMessageBox::No, QMessageBox::No);
            if (answer == QMessageBox::Yes) {
              // A second, complete read with permission, rather than resuming the first one: the
              // reader refused before reading any voxels.
              readInBackground(path, handle, done, true);
            } else {
              const QString why = handle(nullptr, false, error);
              if (done) done(false, why);
            }
          });
          return;
        }
        // `handle` turns the outcome into an error text (empty on success); it runs on the GUI
        // thread, so it may add the volume to the study.
        const QString why = handle(ok ? *result : nullptr, canceled, error);
        // After runJob's own handler has freed the job slot, so `done` may start another.
        if (done) QTimer::singleShot(0, this, [done, why] { done(why.isEmpty(), why); });
      });
  runJob(job);
}

void MainWindow::openPath(const QString& path, std::function<void(bool, const QString&)> done) {
  // A session (told by its content, not its name) opens as one: from the command line, the
  // recent files and a drop alike.
  if (session::isSessionFile(path.toStdString())) {
    openSession(path, std::move(done));
    return;
  }
  if (job_) {  // one job at a time; the notice says which one runs
    const QString why = tr("\"Open %1\" was not started: \"%2\" is still running.")
                            .arg(QFileInfo(path).fileName(), job_->title());
    showBusyNotice(why);
    if (done) QTimer::singleShot(0, this, [done, why] { done(false, why); });
    return;
  }
  // Opening a file opens a new study. The question about the open study's unsaved work comes
  // first; the open study is closed only once the new volume has been read, so a failed or
  // canceled read leaves it as it was.
  // The loaded volume replaces the open study (newStudy = true).
  whenStudyMayClose(
      tr("Open %1").arg(QFileInfo(path).fileName()),
      [this, path, done] { loadVolume(path, true, done); },
      [this, done] {
        if (done) QTimer::singleShot(0, this, [done] { done(false, tr("canceled")); });
      });
}

// Same read path as openPath, but the volume joins the open study (after a patient check)
// instead of replacing it, and no question about unsaved work is needed.
void MainWindow::addVolumeToStudy(const QString& path,
                                  std::function<void(bool, const QString&)> done) {
  loadVolume(path, false, std::move(done));
}

void MainWindow::loadVolume(const QString& path, bool newStudy,
                            std::function<void(bool, const QString&)> done) {
  readInBackground(
      path,
      [this, path, newStudy](std::shared_ptr<Volume> v, bool canceled,
                             const QString& error) -> QString {
        if (!v) {
          if (canceled) {
            statusBar()->showMessage(tr("Loading canceled"), 5000);
            return tr("canceled");
          }
          showError(tr("Cannot open %1").arg(QFileInfo(path).fileName()), error);
          return error;
        }
        const VolumeMetadata& md = v->metadata();
        if (!newStudy) {
          // A volume of another patient never joins this study: its seeds, label maps and paths
          // would be drawn on the wrong patient's images.
          for (const auto& other : study_->itemsOf<VolumeItem>())
            if (!samePatient(other->volume()->metadata(), md)) {
              const QString why =
                  tr("%1 belongs to another patient (ID %2, the study's is %3); open it as a "
                     "study of its own (File > Open).")
                      .arg(QFileInfo(path).fileName(), QString::fromStdString(md.patientId),
                           QString::fromStdString(other->volume()->metadata().patientId));
              showError(tr("Cannot add %1").arg(QFileInfo(path).fileName()), why);
              return why;
            }
        } else {
          // Only now, with the new volume in hand, is the old study closed (see openPath).
          clearStudy();
        }
        auto item = std::make_shared<VolumeItem>(v);
        // The series description names a DICOM series better than its folder; files without one
        // are named after the file.
        item->setName(md.seriesDescription.empty() ? QFileInfo(path).fileName().toStdString()
                                                   : md.seriesDescription);
        // No source items: a volume read from disk is an original, which is what keeps Save from
        // writing it again (isDerivedVolume).
        item->setProvenance({{}, "read " + md.sourceFormat, md.sourcePath});
        // The new volume becomes the one shown, also when it was added to an existing study.
        study_->setActiveVolume(study_->addItem(item));
        addRecent(path);
        statusBar()->showMessage(tr("Loaded %1").arg(path), 5000);
        return {};
      },
      std::move(done));
}

void MainWindow::saveVolumeAs() {
  auto item = study_->itemAs<VolumeItem>(study_->activeVolume());
  if (!item) {
    showError(tr("Save volume"), tr("There is no volume to save."));
    return;
  }
  QStringList filters;
  // One filter per registered writer, so the dialog offers exactly the formats that can be
  // written.
  for (auto* w : modules_.writers.all()) {
    QStringList pats;
    for (const auto& e : w->extensions()) pats << "*" + QString::fromStdString(e);
    filters << QString("%1 (%2)").arg(QString::fromStdString(w->formatName()), pats.join(' '));
  }
  const QString path = QFileDialog::getSaveFileName(this, tr("Save volume as"),
                                                    QString::fromStdString(item->name()) + ".nrrd",
                                                    filters.join(";;"));
  if (path.isEmpty()) return;
  const std::string p = path.toStdString();
  // The job keeps its own reference: the item may be removed (study closed) while it writes.
  std::shared_ptr<const Volume> v = item->volume();
  // Checked before the job starts, so a typo in the extension is reported at once rather
  // than as a failed job.
  if (!findWriter(modules_.writers, p)) {
    showError(tr("Save volume"), tr("Unknown extension: %1").arg(path));
    return;
  }
  // Asks before replacing a file the open study was read from (the original would be gone);
  // the writer names every file it writes, so a header/data pair is checked as two outputs.
  if (!confirmOutputsAgainstStudy(this, *study_, volumeOutputFiles(modules_.writers, p),
                                  tr("Save volume")))
    return;
  auto* job = new BackgroundJob(
      tr("Saving %1").arg(QFileInfo(path).fileName()),
      [this, v, p](Progress& progress) { writeVolume(modules_.writers, *v, p, progress.range()); });
  connect(
      job, &BackgroundJob::finished, this,
      [this, path](bool ok, bool canceled, const QString& err) {
        if (ok)
          statusBar()->showMessage(tr("Saved %1").arg(path), 5000);
        else if (!canceled)  // canceled, or refused while another job runs (the status bar says so)
          showError(tr("Cannot save %1").arg(path), err);
      });
  runJob(job);
}

void MainWindow::clearStudy() {
  // Panes hear Study::aboutToClear and stop their own jobs (the navigation's preparation, ...)
  // and forget points, markers and results; then every item goes, and the views show nothing.
  study_->clear();
  viewer_->reset();
  updateTitle();
}

void MainWindow::closeStudy() {
  if (job_) {
    showBusyNotice(tr("\"Close study\" was not done: \"%1\" is still running.").arg(job_->title()));
    return;
  }
  whenStudyMayClose(
      tr("Close study"), [this] { clearStudy(); }, [] {});
}

// Savers are matched by the item's type name, which plugins register with their saver;
// items without one (seeds, lumens, surfaces) are not written.
const ItemSaver* MainWindow::saverFor(const StudyItem& item) const {
  for (auto* s : itemSavers_.all())
    if (s->typeName.toStdString() == item.typeName()) return s;
  return nullptr;
}

void MainWindow::whenStudyMayClose(const QString& title, std::function<void()> proceed,
                                   std::function<void()> cancel) {
  // Without a user there is nobody to ask; scripted runs proceed and discard.
  if (!study_->isModified() || !options_.interactive) {
    proceed();
    return;
  }
  QMessageBox box(QMessageBox::Warning, title,
                  tr("The open study has unsaved changes. Save the session before closing it?"),
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
  box.setObjectName("UnsavedStudyBox");
  box.setDefaultButton(QMessageBox::Save);
  box.setInformativeText(
      sessionFile_.isEmpty()
          ? tr("Save writes the whole reading (items, views, camera, layout) into a session "
               "file you choose.")
          : tr("Save writes the whole reading into %1.").arg(sessionFile_));
  switch (box.exec()) {
    case QMessageBox::Discard:
      proceed();
      return;
    case QMessageBox::Save:
      // The save runs in a job; closing (or opening the next study) waits for its outcome, and a
      // failed save keeps the study open.
      saveSession([proceed, cancel](bool ok) { ok ? proceed() : cancel(); });
      return;
    default:
      cancel();
  }
}

// Two phases: on the GUI thread, choose files and let each saver snapshot its item (prepare);
// then one job does all the writing, so the study may change meanwhile without tearing a
// file. The undo stack is marked clean only if every write succeeded.
void MainWindow::saveStudyWork(std::function<void(bool ok)> done) {
  struct Write {
    QString file;
    std::function<void(const Progress::Range&)> work;
  };
  auto writes = std::make_shared<std::vector<Write>>();
  const QString folder = options_.interactive
                             ? QFileDialog::getExistingDirectory(
                                   this, tr("Save the study's work into the folder"), saveFolder_)
                             : saveFolder_;
  if (folder.isEmpty()) {
    done(false);
    return;
  }
  saveFolder_ = folder;
  QStringList taken;
  auto fileFor = [&](const StudyItem& item, const QString& suffix) {
    // Two items of one name get "name_2", "name_3": one save never writes a file twice.
    QString stem = fileStem(item.name());
    // An item already named "x.nrrd" is not written as "x.nrrd.nrrd".
    if (stem.endsWith(suffix, Qt::CaseInsensitive)) stem.chop(suffix.size());
    QString file = QDir(folder).filePath(stem + suffix);
    for (int n = 2; taken.contains(file); ++n)
      file = QDir(folder).filePath(QString("%1_%2%3").arg(stem).arg(n).arg(suffix));
    taken << file;
    return file;
  };
  try {
    for (const auto& item : study_->items()) {
      if (auto v = std::dynamic_pointer_cast<VolumeItem>(item); v && isDerivedVolume(*v)) {
        const QString file = fileFor(*item, ".nrrd");
        std::shared_ptr<const Volume> vol = v->volume();
        const std::string f = file.toStdString();
        writes->push_back({file, [this, vol, f](const Progress::Range& r) {
                             writeVolume(modules_.writers, *vol, f, r);
                           }});
      } else if (const ItemSaver* s = saverFor(*item)) {
        // prepare() may throw (an item it cannot write); then nothing at all is written.
        const QString file = fileFor(*item, s->suffix);
        writes->push_back({file, s->prepare(*ui_, *item, file.toStdString())});
      }
    }
  } catch (const std::exception& e) {
    showError(tr("Cannot save the study"), QString::fromUtf8(e.what()));
    done(false);
    return;
  }
  std::vector<std::string> outputs;
  QStringList existing;
  for (const Write& w : *writes) {
    outputs.push_back(w.file.toStdString());
    if (QFileInfo::exists(w.file)) existing << QFileInfo(w.file).fileName();
  }
  // Overwriting files of an earlier save is the usual case, but it should be a choice.
  if (!existing.isEmpty() && options_.interactive &&
      QMessageBox::question(
          this, tr("Save the study"),
          tr("These files exist in %1 and will be replaced:\n\n%2\n\nReplace them?")
              .arg(folder, existing.join("\n")),
          QMessageBox::Yes | QMessageBox::No, QMessageBox::No) != QMessageBox::Yes) {
    done(false);
    return;
  }
  if (!confirmOutputsAgainstStudy(this, *study_, outputs, tr("Save the study"))) {
    done(false);
    return;
  }
  auto* job = new BackgroundJob(tr("Saving the study"), [writes](Progress& p) {
    // Each file gets an equal share of the job's progress bar.
    const double n = static_cast<double>(writes->size());
    for (std::size_t i = 0; i < writes->size(); ++i) {
      p.setMessage(QFileInfo((*writes)[i].file).fileName().toStdString());
      (*writes)[i].work(p.range(i / n, (i + 1) / n));
    }
  });
  connect(
      job, &BackgroundJob::finished, this,
      [this, folder, writes, done](bool ok, bool canceled, const QString& err) {
        if (ok) {
          study_->undoStack().setClean();
          statusBar()->showMessage(
              tr("Saved %n file(s) into %1", nullptr, static_cast<int>(writes->size())).arg(folder),
              5000);
        } else if (!canceled) {
          showError(tr("Cannot save the study"), err);
        }
        // After runJob's own handler freed the job slot: `done` may open the next study.
        QTimer::singleShot(0, this, [done, ok] { done(ok); });
      });
  runJob(job);
}

}  // namespace viren
