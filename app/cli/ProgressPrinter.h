#pragma once
#include <condition_variable>
#include <mutex>
#include <thread>

#include "viren/core/Progress.h"

namespace viren {

/// Prints a Progress on stderr from a watcher thread while a command runs: a redrawn line on a
/// terminal, otherwise one line per 10 % step (so logs stay short).
class ProgressPrinter {
 public:
  explicit ProgressPrinter(Progress& p);
  ~ProgressPrinter();

 private:
  Progress& progress_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace viren
