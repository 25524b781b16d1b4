#pragma once
/// \file BackgroundJob.h
/// Runs long work on a worker thread and reports progress and the result back on the thread that
/// started it (the GUI thread). The GUI shows progress() in its status bar with a cancel button.

#include <QObject>
#include <QString>
#include <QTimer>
#include <functional>
#include <memory>

#include "viren/core/Progress.h"

class QThread;

namespace viren {

class BackgroundJob : public QObject {
  Q_OBJECT
 public:
  /// `work` runs on a worker thread; it reports into the Progress and may throw (viren::Canceled
  /// when canceled, any std::exception on failure). `title` is shown beside the progress bar.
  BackgroundJob(QString title, std::function<void(Progress&)> work, QObject* parent = nullptr);
  ~BackgroundJob() override;

  const QString& title() const { return title_; }
  Progress& progress() { return progress_; }
  bool isRunning() const { return running_; }

  /// Starts the worker thread. Emits progressChanged periodically and finished once.
  void start();
  /// Asks the work to stop (it sees isCanceled() and throws viren::Canceled).
  void cancel() { progress_.cancel(); }
  /// Ends a job that was never started, because another one is running (the main window runs
  /// one job at a time): emits finished(false, true, why) at once, so whoever started it hears
  /// why without an error box over the running job (which would block its Cancel button).
  void refuse(const QString& why);
  /// True when the job ended through refuse().
  bool wasRefused() const { return refused_; }
  /// Blocks until the worker ends (tests, the CLI).
  void wait();
  /// Jobs started and not yet finished, in the whole program (the main window's job and the
  /// modules' own, e.g. the navigation's preparation): a screenshot waits until it is 0.
  static int runningCount();

 signals:
  void progressChanged(double fraction, const QString& message);
  /// ok: finished normally. canceled: stopped by cancel(), or refused (then `error` says why,
  /// see refuse()). error: the message otherwise.
  void finished(bool ok, bool canceled, const QString& error);

 private:
  void onThreadFinished();
  QString title_;
  std::function<void(Progress&)> work_;
  Progress progress_;
  QThread* thread_ = nullptr;
  QTimer poll_;
  bool running_ = false;
  bool ok_ = false, canceled_ = false, refused_ = false;
  QString error_;
};

}  // namespace viren
