#pragma once
/// \file Progress.h
/// Progress and cancellation for long work. Thread-safe: the worker reports, the GUI polls.

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

namespace viren {

/// Progress of one job: fraction in [0, 1], a message and a cancel flag.
/// A Progress can hand out sub-ranges (`sub`) so nested steps report into one bar.
class Progress {
 public:
  Progress() = default;
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Report the fraction (0..1) of the current range; clamped, never goes backwards.
  void setFraction(double f);
  void setMessage(const std::string& message);
  double fraction() const { return fraction_.load(); }
  std::string message() const;

  void cancel() { canceled_.store(true); }
  bool isCanceled() const { return canceled_.load(); }
  /// Throws viren::Canceled when cancel() was called.
  void throwIfCanceled() const;

  /// A view that maps [0,1] of a step onto [begin, end] of this progress.
  class Range {
   public:
    Range(Progress& p, double begin, double end) : p_(p), begin_(begin), end_(end) {}
    void setFraction(double f) const;
    void setMessage(const std::string& m) const { p_.setMessage(m); }
    bool isCanceled() const { return p_.isCanceled(); }
    void throwIfCanceled() const { p_.throwIfCanceled(); }
    Range sub(double begin, double end) const;
    Progress& root() const { return p_; }

   private:
    Progress& p_;
    double begin_, end_;
  };
  Range range(double begin = 0.0, double end = 1.0) { return Range(*this, begin, end); }

 private:
  std::atomic<double> fraction_{0.0};
  std::atomic<bool> canceled_{false};
  mutable std::mutex mutex_;
  std::string message_;
};

/// A Progress nobody watches, for callers that do not care.
Progress& nullProgress();

}  // namespace viren
