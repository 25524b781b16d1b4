#pragma once
/// \file Progress.h
/// Progress and cancellation for long work. Thread-safe: the worker reports, the GUI polls.

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

namespace viren {

/// Progress of one job: fraction in [0, 1], a message, a busy flag and a cancel flag.
/// A Progress can hand out sub-ranges (`sub`) so nested steps report into one bar.
///
/// Honest progress: the fraction never goes backwards and reaches 1 only when the work is done
/// (each stage reports into its own sub-range; the last stage's end is the job's end). A stage
/// that cannot say how far it is calls setBusy(message): the GUI then shows a busy
/// (indeterminate) bar with the message instead of a fraction, until the next setFraction.
class Progress {
 public:
  Progress() = default;
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Report the fraction (0..1) of the current range; clamped, never goes backwards. Ends a
  /// busy stage (isBusy() becomes false).
  void setFraction(double f);
  void setMessage(const std::string& message);
  /// Starts a stage that cannot report a fraction: sets the message and isBusy() until the next
  /// setFraction (the fraction stays where it is).
  void setBusy(const std::string& message);
  double fraction() const { return fraction_.load(); }
  std::string message() const;
  /// True during a stage started with setBusy (no fraction known).
  bool isBusy() const { return busy_.load(); }

  /// Called on the reporting thread after every setFraction, setMessage and setBusy, for whoever
  /// wants each report rather than a poll (tests that check a pipeline's reports in order, or
  /// cancel at a given point). Set it before the work starts; it must be cheap, must not throw,
  /// and must be thread-safe where the work reports from several threads.
  void setObserver(std::function<void(const Progress&)> observer) {
    observer_ = std::move(observer);
  }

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
    void setBusy(const std::string& m) const { p_.setBusy(m); }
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
  std::atomic<bool> busy_{false};
  mutable std::mutex mutex_;
  std::string message_;
  std::function<void(const Progress&)> observer_;
};

/// A Progress nobody watches, for callers that do not care.
Progress& nullProgress();

}  // namespace viren
