#include "viren/core/Progress.h"

#include <algorithm>

#include "viren/core/Error.h"

namespace viren {

// Called from the worker thread while the GUI polls: the fraction is an atomic that only
// grows (compare-exchange loop), so a stage that reports a smaller value does not make the
// bar jump back. Reporting a fraction ends a busy (indeterminate) phase.
void Progress::setFraction(double f) {
  busy_.store(false);
  f = std::clamp(f, 0.0, 1.0);
  double cur = fraction_.load();
  while (f > cur && !fraction_.compare_exchange_weak(cur, f)) {
  }
  // The observer (tests that check each report in order) runs here, on the reporting thread.
  if (observer_) observer_(*this);
}

void Progress::setMessage(const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    message_ = message;
  }
  if (observer_) observer_(*this);
}

// For a stage that cannot say how far it is (counting files, a VTK filter without progress).
void Progress::setBusy(const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    message_ = message;
  }
  busy_.store(true);
  if (observer_) observer_(*this);
}

std::string Progress::message() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return message_;
}

// Cancellation is cooperative: work calls this at points where unwinding is safe, and the
// Canceled exception carries the stop up to the job, which reports it as canceled.
void Progress::throwIfCanceled() const {
  if (isCanceled()) throw Canceled();
}

// A Range maps a stage's own 0..1 onto its share [begin, end] of the whole job, so nested
// algorithms can report progress without knowing where they sit in the pipeline.
void Progress::Range::setFraction(double f) const {
  f = std::clamp(f, 0.0, 1.0);
  p_.setFraction(begin_ + (end_ - begin_) * f);
}

Progress::Range Progress::Range::sub(double begin, double end) const {
  return Range(p_, begin_ + (end_ - begin_) * begin, begin_ + (end_ - begin_) * end);
}

// A shared sink for callers that do not want progress; it is never canceled.
Progress& nullProgress() {
  static Progress p;
  return p;
}

}  // namespace viren
