#pragma once
/// \file Autosave.h
/// Crash recovery for the workstation. While the study has unsaved changes, a recovery session
/// is written every few minutes (QSettings "session/autosaveMinutes", default 2, 0 = off; the
/// environment variable VIREN_AUTOSAVE_SECONDS overrides it, for tests) in the background, never
/// blocking the window and skipped while another job runs; a failure is a status bar message.
///
/// Where: beside the session (`.NAME.viren.recovery` in its folder) when the study was saved as
/// a session and that folder is writable, else in the recovery folder
/// (QStandardPaths::AppDataLocation + "/recovery", or VIREN_RECOVERY_DIR). Whose: every running
/// workstation with a recovery file has an owner record in the recovery folder,
/// `<pid>-<start ms>.json` ({"format": "viren-recovery", "pid", "program", "started", "saved",
/// "recovery", "session"}), written atomically after each recovery file. A clean save of the
/// session, closing the study and a clean exit remove both; after a crash (SIGKILL, power
/// loss) they stay, and the next start finds the records whose process is gone (orphans()).

#include <QDateTime>
#include <QObject>
#include <QString>
#include <functional>
#include <vector>

class QTimer;

namespace viren {

class BackgroundJob;

class Autosave : public QObject {
  Q_OBJECT
 public:
  /// What an owner record says.
  struct Record {
    QString recordFile;    ///< the record itself (in the recovery folder)
    QString recoveryFile;  ///< the recovery session
    QString sessionFile;   ///< the session it was the unsaved work of ("" for an unsaved study)
    qint64 pid = 0;
    QString program;  ///< the program's file name (a reused pid of another program is gone)
    QDateTime started, saved;
  };
  /// What the autosave needs from the window: whether there is unsaved work, whether another job
  /// runs, and a way to write a session of the study to a file in a job it starts itself (not
  /// through the window's one job slot; null when nothing can be written now).
  struct Host {
    std::function<bool()> modified;
    std::function<bool()> busy;
    std::function<BackgroundJob*(const QString& file)> startWrite;
    std::function<void(const QString& message)> status;
  };

  Autosave(Host host, QObject* parent);
  ~Autosave() override;

  /// VIREN_RECOVERY_DIR, else AppDataLocation + "/recovery".
  static QString recoveryFolder();
  /// The interval from the environment or the settings (`useSettings`), seconds; 0 = off.
  static int configuredIntervalSeconds(bool useSettings);
  /// Starts (interval > 0) or stops the timer.
  void setIntervalSeconds(int seconds);
  int intervalSeconds() const { return interval_; }

  /// The session the study is saved as now ("" for none): the recovery file moves beside it.
  void setSessionFile(const QString& file);
  /// Where the next recovery is written.
  QString recoveryFile() const;
  /// An edit happened (the undo stack changed): there is something new to write.
  void noteEdit() {
    ++edits_;
    dirty_ = true;
  }
  /// Counts every edit since the window opened (a save compares it before and after).
  quint64 editCount() const { return edits_; }
  /// Writes now if there is unsaved work not yet written (what the timer calls).
  void writeIfNeeded();
  /// The work is saved or discarded: this process's recovery file and record go, and records of
  /// an earlier run recovered into this one (adopt()).
  void clear();
  /// Records of an earlier run whose work was recovered into this study: removed once this
  /// process has written its own recovery file, or on clear().
  void adopt(const Record& record) { adopted_.push_back(record); }
  /// The running write stops (the window closes).
  void stop();

  /// Owner records in `folder` whose process has ended, newest first. Records that do not parse
  /// or name no recovery file that exists are removed.
  static std::vector<Record> orphans(const QString& folder);
  /// Deletes a record and its recovery file.
  static void remove(const Record& record);

 signals:
  /// A recovery file was written (tests wait for it).
  void written(const QString& file);

 private:
  void finished(bool ok, const QString& error);
  void writeRecord();

  Host host_;
  QTimer* timer_ = nullptr;
  int interval_ = 0;
  QString sessionFile_;
  QString written_;  ///< the recovery file on disk now ("" for none)
  QString pending_;  ///< the one the running job writes
  BackgroundJob* job_ = nullptr;
  bool dirty_ = false;
  quint64 edits_ = 0;
  QDateTime started_;
  std::vector<Record> adopted_;
};

}  // namespace viren
