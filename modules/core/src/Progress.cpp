#include "viren/core/Progress.h"

#include <algorithm>

#include "viren/core/Error.h"

namespace viren {

void Progress::setFraction(double f) {
  busy_.store(false);
  f = std::clamp(f, 0.0, 1.0);
  double cur = fraction_.load();
  while (f > cur && !fraction_.compare_exchange_weak(cur, f)) {
  }
  if (observer_) observer_(*this);
}

void Progress::setMessage(const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    message_ = message;
  }
  if (observer_) observer_(*this);
}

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

void Progress::throwIfCanceled() const {
  if (isCanceled()) throw Canceled();
}

void Progress::Range::setFraction(double f) const {
  f = std::clamp(f, 0.0, 1.0);
  p_.setFraction(begin_ + (end_ - begin_) * f);
}

Progress::Range Progress::Range::sub(double begin, double end) const {
  return Range(p_, begin_ + (end_ - begin_) * begin, begin_ + (end_ - begin_) * end);
}

Progress& nullProgress() {
  static Progress p;
  return p;
}

}  // namespace viren
