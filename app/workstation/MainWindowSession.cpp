// Sessions in the workstation: open a `.viren` (read in a job, then the study replaced and the
// workstation's state restored), save and save as (the snapshot on the GUI thread, the write in a
// job through the atomic writer), and crash recovery (Autosave.h: the recovery files written
// while there is unsaved work, offered again at the next start).
#include <QApplication>
#include <QCheckBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMessageBox>
#include <QPushButton>
#include <QStatusBar>
#include <QTimer>
#include <iostream>

#include "Autosave.h"
#include "MainWindow.h"
#include "SessionState.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Session.h"
#include "viren/core/Study.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SaveGuard.h"

namespace viren {

namespace {

/// "head.nrrd (volume), colon mask (labelmap)": what a study holds, for messages.
QString itemList(const Study& study) {
  QStringList names;
  for (const auto& item : study.items())
    names << QString("%1 (%2)").arg(QString::fromStdString(item->name()),
                                    QString::fromStdString(item->typeName()));
  return names.join(", ");
}

}  // namespace

void MainWindow::setUpSessions() {
  registerWorkstationState(sessionState_, *layouts_, *viewer_, *study_);
  autosave_ = new Autosave(
      Autosave::Host{[this] { return study_->isModified(); }, [this] { return isBusy(); },
                     [this](const QString& file) -> BackgroundJob* {
                       BackgroundJob* job = sessionWriteJob(file, false);
                       if (!job) return nullptr;
                       // Its own job, not the window's one slot: the user's next job is not
                       // refused while the recovery is written.
                       job->setParent(this);
                       connect(job, &BackgroundJob::finished, job, &QObject::deleteLater);
                       job->start();
                       return job;
                     },
                     [this](const QString& message) { statusBar()->showMessage(message, 10000); }},
      this);
  connect(&study_->undoStack(), &UndoStack::changed, autosave_, &Autosave::noteEdit);
  // A lumen or surface prepared again from the study's own items (the navigation does so after a
  // session is opened: a session does not store them) is no edit: a clean study stays clean.
  // `derived` is set while such an item is added, `wasClean` is the stack before the push.
  struct Derivation {
    bool derived = false, wasClean = true;
  };
  auto d = std::make_shared<Derivation>();
  connect(study_.get(), &Study::itemAdded, this, [this, d](ItemId id) {
    auto item = study_->item(id);
    if (std::dynamic_pointer_cast<LumenItem>(item) || std::dynamic_pointer_cast<SurfaceItem>(item))
      d->derived = true;
  });
  connect(&study_->undoStack(), &UndoStack::changed, this, [this, d] {
    UndoStack& undo = study_->undoStack();
    if (d->derived && d->wasClean && !undo.isClean() && undo.canUndo()) undo.setClean();
    d->derived = false;
    d->wasClean = undo.isClean();
  });
  // A study closed (its work discarded, or another opened) leaves nothing to recover.
  connect(study_.get(), &Study::cleared, autosave_, [this] {
    autosave_->clear();
    sessionFile_.clear();
    autosave_->setSessionFile({});
  });
}

BackgroundJob* MainWindow::sessionWriteJob(const QString& file, bool embedVolumes) {
  if (study_->items().empty()) return nullptr;
  // On the GUI thread: what edits change is copied now, so the write may run while the user
  // goes on.
  const QByteArray ui =
      QJsonDocument(gatherSessionState(sessionState_)).toJson(QJsonDocument::Compact);
  auto snapshot =
      std::make_shared<session::Snapshot>(session::snapshotOf(*study_, ui.toStdString()));
  const std::string f = file.toStdString();
  session::SaveOptions options;
  options.embedVolumes = embedVolumes;
  return new BackgroundJob(tr("Saving session %1").arg(QFileInfo(file).fileName()),
                           [this, snapshot, f, options](Progress& p) {
                             session::writeSession(*snapshot, f, modules_.writers, options,
                                                   p.range());
                           });
}

void MainWindow::writeSession(const QString& file, bool embedVolumes,
                              std::function<void(bool, const QString&)> done) {
  auto finish = [this, done](bool ok, const QString& why) {
    if (done) QTimer::singleShot(0, this, [done, ok, why] { done(ok, why); });
  };
  if (job_) {
    const QString why =
        tr("\"Save session\" was not started: \"%1\" is still running.").arg(job_->title());
    showBusyNotice(why);
    finish(false, why);
    return;
  }
  BackgroundJob* job = sessionWriteJob(file, embedVolumes);
  if (!job) {
    const QString why = tr("There is no study to save.");
    showError(tr("Save session"), why);
    finish(false, why);
    return;
  }
  const quint64 editsBefore = autosave_->editCount();
  const QString abs = QFileInfo(file).absoluteFilePath();
  connect(
      job, &BackgroundJob::finished, this,
      [this, abs, embedVolumes, editsBefore, finish](bool ok, bool canceled, const QString& err) {
        if (!ok) {
          if (canceled) {
            statusBar()->showMessage(tr("Saving the session canceled"), 5000);
          } else {
            showError(tr("Cannot save the session %1").arg(QFileInfo(abs).fileName()),
                      tr("%1\n\nThe file on disk was left as it was.").arg(err));
          }
          finish(false, canceled ? tr("canceled") : err);
          return;
        }
        sessionFile_ = abs;
        embedVolumes_ = embedVolumes;
        autosave_->setSessionFile(abs);
        // An edit made while the file was written is not in it: the study stays modified.
        if (autosave_->editCount() == editsBefore) {
          study_->undoStack().setClean();
          autosave_->clear();  // saved: nothing to recover
        }
        addRecent(abs);
        updateTitle();
        statusBar()->showMessage(tr("Saved session %1").arg(abs), 5000);
        finish(true, {});
      });
  runJob(job);
}

void MainWindow::saveSession(std::function<void(bool)> done) {
  if (sessionFile_.isEmpty()) {
    saveSessionAs(std::move(done));
    return;
  }
  writeSession(sessionFile_, embedVolumes_, [done](bool ok, const QString&) { done(ok); });
}

void MainWindow::saveSessionAs(std::function<void(bool)> done) {
  if (!options_.interactive) {
    // Nobody to ask where: only the session the study already has.
    if (sessionFile_.isEmpty()) {
      showError(tr("Save session"), tr("The study has no session file yet."));
      done(false);
      return;
    }
    writeSession(sessionFile_, embedVolumes_, [done](bool ok, const QString&) { done(ok); });
    return;
  }
  // Qt's own dialog (not the platform's), so that it can carry the "Embed volumes" choice.
  QFileDialog dialog(this, tr("Save session as"));
  dialog.setObjectName("SaveSessionDialog");
  dialog.setOption(QFileDialog::DontUseNativeDialog);
  dialog.setAcceptMode(QFileDialog::AcceptSave);
  dialog.setNameFilter(tr("Sessions (*.viren)"));
  dialog.setDefaultSuffix("viren");
  if (!sessionFile_.isEmpty()) dialog.selectFile(sessionFile_);
  auto* embed =
      new QCheckBox(tr("Embed volumes (the session travels without the study's files)"), &dialog);
  embed->setObjectName("EmbedVolumesCheck");
  embed->setChecked(embedVolumes_);
  if (auto* grid = qobject_cast<QGridLayout*>(dialog.layout()))
    grid->addWidget(embed, grid->rowCount(), 0, 1, grid->columnCount());
  if (dialog.exec() != QDialog::Accepted || dialog.selectedFiles().isEmpty()) {
    done(false);
    return;
  }
  const QString file = dialog.selectedFiles().front();
  // A session written over a file the study was read from would lose the original.
  if (!confirmOutputsAgainstStudy(this, *study_, {file.toStdString()}, tr("Save session"))) {
    done(false);
    return;
  }
  writeSession(file, embed->isChecked(), [done](bool ok, const QString&) { done(ok); });
}

void MainWindow::openSession(const QString& file, std::function<void(bool, const QString&)> done) {
  if (job_) {
    const QString why = tr("\"Open %1\" was not started: \"%2\" is still running.")
                            .arg(QFileInfo(file).fileName(), job_->title());
    showBusyNotice(why);
    if (done) QTimer::singleShot(0, this, [done, why] { done(false, why); });
    return;
  }
  // As openPath: the question first, the open study closed only once the session is read.
  whenStudyMayClose(
      tr("Open %1").arg(QFileInfo(file).fileName()),
      [this, file, done] { readSession(file, false, done); },
      [this, done] {
        if (done) QTimer::singleShot(0, this, [done] { done(false, tr("canceled")); });
      });
}

void MainWindow::readSession(const QString& file, bool recovered,
                             std::function<void(bool, const QString&)> done) {
  auto loaded = std::make_shared<session::Loaded>();
  const std::string f = QFileInfo(file).absoluteFilePath().toStdString();
  auto* job = new BackgroundJob(
      tr("Opening session %1").arg(QFileInfo(file).fileName()), [this, loaded, f](Progress& p) {
        *loaded = session::readSession(f, modules_.readers, {}, p.range());
      });
  connect(job, &BackgroundJob::finished, this,
          [this, file, loaded, recovered, done](bool ok, bool canceled, const QString& error) {
            QString why;
            if (!ok) {
              if (canceled) {
                statusBar()->showMessage(tr("Opening the session canceled"), 5000);
                why = tr("canceled");
              } else {
                showError(tr("Cannot open the session %1").arg(QFileInfo(file).fileName()), error);
                why = error;
              }
            } else {
              // Only now, with the session in hand, does the open study go.
              clearStudy();
              QStringList warnings;
              for (const std::string& w : loaded->warnings) warnings << QString::fromStdString(w);
              const QJsonObject ui =
                  QJsonDocument::fromJson(QByteArray::fromStdString(loaded->uiJson)).object();
              const auto idMap = session::addToStudy(*study_, std::move(*loaded));
              warnings << restoreSessionState(sessionState_, ui, idMap);
              if (recovered) {
                // Work never saved as it is: modified, and saving asks where.
                study_->undoStack().resetClean();
                autosave_->noteEdit();  // and not yet in this process's recovery file
              } else {
                sessionFile_ = QFileInfo(file).absoluteFilePath();
                autosave_->setSessionFile(sessionFile_);
                addRecent(file);
              }
              updateTitle();
              statusBar()->showMessage(tr("Opened %1").arg(file), 5000);
              if (!warnings.isEmpty()) {
                for (const QString& w : warnings)
                  std::cerr << "viren: " << file.toStdString() << ": " << w.toStdString() << "\n";
                if (options_.interactive)
                  QMessageBox::warning(
                      this, tr("Session %1").arg(QFileInfo(file).fileName()),
                      tr("The session was opened; note:\n\n%1").arg(warnings.join("\n")));
              }
            }
            if (done) QTimer::singleShot(0, this, [done, why] { done(why.isEmpty(), why); });
          });
  runJob(job);
}

void MainWindow::offerRecovery(bool autoAccept, std::function<void(bool, const QString&)> done) {
  for (const Autosave::Record& r : Autosave::orphans(Autosave::recoveryFolder())) {
    const QString when = r.saved.toLocalTime().toString("yyyy-MM-dd HH:mm");
    if (!autoAccept) {
      QMessageBox box(QMessageBox::Question, tr("Recover unsaved work"),
                      tr("Recover the unsaved work of %1?").arg(when), QMessageBox::NoButton, this);
      box.setObjectName("RecoveryBox");
      box.setInformativeText(
          r.sessionFile.isEmpty()
              ? tr("VirEn ended without saving a study that was never saved as a session.")
              : tr("VirEn ended without saving the changes to %1.").arg(r.sessionFile));
      QPushButton* recover = box.addButton(tr("Recover"), QMessageBox::AcceptRole);
      QPushButton* discard = box.addButton(tr("Discard"), QMessageBox::DestructiveRole);
      box.addButton(tr("Later"), QMessageBox::RejectRole);
      box.setDefaultButton(recover);
      box.exec();
      if (box.clickedButton() == discard) {
        Autosave::remove(r);
        continue;
      }
      if (box.clickedButton() != recover) continue;  // Later: offered again next time
    }
    readSession(r.recoveryFile, true, [this, r, when, done](bool ok, const QString& why) {
      if (!ok) {
        // Kept: a recovery that cannot be read now (a volume on a drive not mounted) may be
        // read later.
        done(false, why);
        return;
      }
      autosave_->adopt(r);
      done(true, tr("%1: %2").arg(when, itemList(*study_)));
    });
    return;
  }
  done(false, {});
}

}  // namespace viren
