#include "viren/core/BackgroundJob.h"

#include <QThread>
#include <atomic>
#include <exception>

#include "viren/core/Error.h"

namespace viren {

// The count of running jobs of all windows and plugins, for callers that must wait until
// nothing runs (the screenshot mode waits on it before grabbing).
namespace {
std::atomic<int> runningJobs{0};
}

int BackgroundJob::runningCount() { return runningJobs.load(); }

BackgroundJob::BackgroundJob(QString title, std::function<void(Progress&)> work, QObject* parent)
    : QObject(parent), title_(std::move(title)), work_(std::move(work)) {
  // The worker never emits signals itself: the GUI thread polls its Progress ten times a
  // second, so a job that reports a million times costs no event-queue traffic.
  poll_.setInterval(100);
  connect(&poll_, &QTimer::timeout, this, [this] {
    emit progressChanged(progress_.fraction(), QString::fromStdString(progress_.message()));
  });
}

// A job destroyed while running (its owner went away) is canceled and waited for: the
// worker's lambda refers to this object and must not outlive it.
BackgroundJob::~BackgroundJob() {
  if (running_) --runningJobs;  // destroyed before its finished() was handled
  if (thread_) {
    progress_.cancel();
    thread_->wait();
    delete thread_;
  }
}

void BackgroundJob::start() {
  if (running_ || thread_ || refused_) return;
  running_ = true;
  ++runningJobs;
  // The work runs on its own QThread. Its outcome is stored in members that the GUI thread
  // reads only after QThread::finished, which orders the accesses.
  thread_ = QThread::create([this] {
    try {
      work_(progress_);
      ok_ = true;
    } catch (const Canceled&) {
      // Canceled is checked before the generic handlers: a cancel is not an error.
      canceled_ = true;
    } catch (const std::exception& e) {
      error_ = QString::fromUtf8(e.what());
    } catch (...) {
      error_ = QStringLiteral("unknown error");
    }
  });
  // finished() is emitted by the worker thread; the queued connection runs the handler here.
  connect(thread_, &QThread::finished, this, &BackgroundJob::onThreadFinished,
          Qt::QueuedConnection);
  poll_.start();
  thread_->start();
}

// Ends a job that was never started (another one runs): it reports finished as canceled
// with the reason, so whoever started it learns why, through the usual signal.
void BackgroundJob::refuse(const QString& why) {
  if (running_ || thread_ || refused_) return;
  refused_ = true;
  canceled_ = true;
  error_ = why;
  progress_.cancel();
  emit finished(false, true, why);
}

// On the GUI thread: one last progress report (the poll may have missed the final value),
// then finished().
void BackgroundJob::onThreadFinished() {
  poll_.stop();
  running_ = false;
  --runningJobs;
  emit progressChanged(progress_.fraction(), QString::fromStdString(progress_.message()));
  emit finished(ok_, canceled_, error_);
}

// Blocks the calling thread; only for shutdown, where the event loop no longer matters.
void BackgroundJob::wait() {
  if (thread_) thread_->wait();
}

}  // namespace viren
