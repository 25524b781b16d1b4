#include "viren/core/BackgroundJob.h"

#include <QThread>
#include <atomic>
#include <exception>

#include "viren/core/Error.h"

namespace viren {

namespace {
std::atomic<int> runningJobs{0};
}

int BackgroundJob::runningCount() { return runningJobs.load(); }

BackgroundJob::BackgroundJob(QString title, std::function<void(Progress&)> work, QObject* parent)
    : QObject(parent), title_(std::move(title)), work_(std::move(work)) {
  poll_.setInterval(100);
  connect(&poll_, &QTimer::timeout, this, [this] {
    emit progressChanged(progress_.fraction(), QString::fromStdString(progress_.message()));
  });
}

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
  thread_ = QThread::create([this] {
    try {
      work_(progress_);
      ok_ = true;
    } catch (const Canceled&) {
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

void BackgroundJob::refuse(const QString& why) {
  if (running_ || thread_ || refused_) return;
  refused_ = true;
  canceled_ = true;
  error_ = why;
  progress_.cancel();
  emit finished(false, true, why);
}

void BackgroundJob::onThreadFinished() {
  poll_.stop();
  running_ = false;
  --runningJobs;
  emit progressChanged(progress_.fraction(), QString::fromStdString(progress_.message()));
  emit finished(ok_, canceled_, error_);
}

void BackgroundJob::wait() {
  if (thread_) thread_->wait();
}

}  // namespace viren
