#include "Autosave.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSettings>
#include <QStandardPaths>
#include <QTimer>
#include <algorithm>
#include <cerrno>
#include <csignal>

#include "viren/core/AtomicFile.h"
#include "viren/core/BackgroundJob.h"

namespace viren {

namespace {

constexpr const char* kRecordFormat = "viren-recovery";
constexpr int kDefaultMinutes = 2;

/// Whether process `pid` still runs the program `program` (a pid reused by another program
/// after a crash and a reboot does not keep a recovery from being offered).
bool processAlive(qint64 pid, const QString& program) {
  if (pid <= 0) return false;
  if (pid == QCoreApplication::applicationPid()) return true;
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno != EPERM) return false;
  const QString exe = QFileInfo(QString("/proc/%1/exe").arg(pid)).symLinkTarget();
  // Without /proc (or its link unreadable) the pid alone decides.
  return exe.isEmpty() || program.isEmpty() || QFileInfo(exe).fileName() == program;
}

}  // namespace

Autosave::Autosave(Host host, QObject* parent)
    : QObject(parent), host_(std::move(host)), started_(QDateTime::currentDateTimeUtc()) {
  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, &Autosave::writeIfNeeded);
}

Autosave::~Autosave() { stop(); }

QString Autosave::recoveryFolder() {
  const QByteArray env = qgetenv("VIREN_RECOVERY_DIR");
  if (!env.isEmpty()) return QDir(QString::fromLocal8Bit(env)).absolutePath();
  return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/recovery";
}

int Autosave::configuredIntervalSeconds(bool useSettings) {
  bool ok = false;
  const int env = qEnvironmentVariableIntValue("VIREN_AUTOSAVE_SECONDS", &ok);
  if (ok) return std::max(0, env);
  const int minutes = useSettings
                          ? QSettings().value("session/autosaveMinutes", kDefaultMinutes).toInt()
                          : kDefaultMinutes;
  return std::max(0, minutes) * 60;
}

void Autosave::setIntervalSeconds(int seconds) {
  interval_ = std::max(0, seconds);
  if (interval_ > 0)
    timer_->start(interval_ * 1000);
  else
    timer_->stop();
}

void Autosave::setSessionFile(const QString& file) {
  sessionFile_ = file.isEmpty() ? QString() : QFileInfo(file).absoluteFilePath();
}

QString Autosave::recoveryFile() const {
  const QString own =
      QString("%1-%2").arg(QCoreApplication::applicationPid()).arg(started_.toMSecsSinceEpoch());
  if (!sessionFile_.isEmpty()) {
    const QFileInfo session(sessionFile_);
    // Beside the session, hidden, when its folder takes files.
    if (QFileInfo(session.absolutePath()).isWritable())
      return session.dir().filePath("." + session.fileName() + ".recovery");
  }
  return QDir(recoveryFolder()).filePath(own + ".viren");
}

void Autosave::writeIfNeeded() {
  if (job_ || !dirty_ || !host_.modified() || host_.busy()) return;
  const QString file = recoveryFile();
  if (!QDir().mkpath(QFileInfo(file).absolutePath())) {
    host_.status(tr("Autosave: cannot create the folder %1").arg(QFileInfo(file).absolutePath()));
    return;
  }
  BackgroundJob* job = host_.startWrite(file);
  if (!job) return;
  job_ = job;
  pending_ = file;
  dirty_ = false;  // what changes from now on is new
  connect(job, &BackgroundJob::finished, this,
          [this](bool ok, bool, const QString& error) { finished(ok, error); });
}

void Autosave::finished(bool ok, const QString& error) {
  job_ = nullptr;
  if (!ok) {
    dirty_ = true;  // try again next time
    host_.status(tr("Autosave failed: %1").arg(error));
    return;
  }
  // A recovery file of an earlier place (the session saved elsewhere since) goes.
  if (!written_.isEmpty() && written_ != pending_) QFile::remove(written_);
  written_ = pending_;
  try {
    writeRecord();
  } catch (const std::exception& e) {
    host_.status(tr("Autosave: cannot write the recovery record: %1").arg(e.what()));
    return;
  }
  // This process keeps the recovered work now: the earlier run's files are not needed.
  for (const Record& r : adopted_)
    if (r.recoveryFile != written_) remove(r);
  adopted_.clear();
  host_.status(tr("Autosaved at %1").arg(QTime::currentTime().toString("HH:mm")));
  emit written(written_);
}

void Autosave::writeRecord() {
  const QJsonObject o{{"format", kRecordFormat},
                      {"pid", QCoreApplication::applicationPid()},
                      {"program", QFileInfo(QCoreApplication::applicationFilePath()).fileName()},
                      {"started", started_.toString(Qt::ISODateWithMs)},
                      {"saved", QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs)},
                      {"recovery", written_},
                      {"session", sessionFile_}};
  const QString record = QDir(recoveryFolder())
                             .filePath(QString("%1-%2.json")
                                           .arg(QCoreApplication::applicationPid())
                                           .arg(started_.toMSecsSinceEpoch()));
  QDir().mkpath(recoveryFolder());
  writeFileAtomically(record.toStdString(), QJsonDocument(o).toJson().toStdString());
}

void Autosave::clear() {
  stop();
  if (!written_.isEmpty()) QFile::remove(written_);
  written_.clear();
  QFile::remove(QDir(recoveryFolder())
                    .filePath(QString("%1-%2.json")
                                  .arg(QCoreApplication::applicationPid())
                                  .arg(started_.toMSecsSinceEpoch())));
  for (const Record& r : adopted_) remove(r);
  adopted_.clear();
  dirty_ = false;
}

void Autosave::stop() {
  if (!job_) return;
  BackgroundJob* job = job_;
  job_ = nullptr;
  job->disconnect(this);
  job->cancel();
  job->wait();
  // Canceled before its rename, or finished: either way no half file is left (AtomicFile), but
  // a finished one names no record; it goes.
  if (!pending_.isEmpty() && pending_ != written_) QFile::remove(pending_);
}

std::vector<Autosave::Record> Autosave::orphans(const QString& folder) {
  std::vector<Record> out;
  const QDir dir(folder);
  for (const QFileInfo& fi : dir.entryInfoList({"*.json"}, QDir::Files)) {
    QFile f(fi.absoluteFilePath());
    if (!f.open(QIODevice::ReadOnly)) continue;
    const QJsonObject o = QJsonDocument::fromJson(f.readAll()).object();
    f.close();
    if (o.value("format").toString() != kRecordFormat) continue;  // not ours: left alone
    Record r;
    r.recordFile = fi.absoluteFilePath();
    r.recoveryFile = o.value("recovery").toString();
    r.sessionFile = o.value("session").toString();
    r.pid = static_cast<qint64>(o.value("pid").toDouble());
    r.program = o.value("program").toString();
    r.started = QDateTime::fromString(o.value("started").toString(), Qt::ISODateWithMs);
    r.saved = QDateTime::fromString(o.value("saved").toString(), Qt::ISODateWithMs);
    if (processAlive(r.pid, r.program)) continue;  // its owner still works on it
    if (r.recoveryFile.isEmpty() || !QFileInfo::exists(r.recoveryFile)) {
      QFile::remove(r.recordFile);  // nothing left to recover
      continue;
    }
    out.push_back(r);
  }
  std::sort(out.begin(), out.end(),
            [](const Record& a, const Record& b) { return a.saved > b.saved; });
  return out;
}

void Autosave::remove(const Record& record) {
  if (!record.recoveryFile.isEmpty()) QFile::remove(record.recoveryFile);
  QFile::remove(record.recordFile);
}

}  // namespace viren
