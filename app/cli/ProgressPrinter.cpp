#include "ProgressPrinter.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace viren {

ProgressPrinter::ProgressPrinter(Progress& p) : progress_(p) {
  // A watcher thread that polls the Progress, so the command's work never waits on stderr and
  // needs no knowledge of the printer.
  thread_ = std::thread([this] {
    // A terminal gets one line redrawn in place (\r); a log file or pipe gets a line only when
    // the 10 % step or the message changes, so logs stay short.
    const bool tty = isatty(STDERR_FILENO);
    int lastStep = -1;
    std::string lastMessage;
    bool printed = false;
    while (true) {
      {
        // Wakes at once when the command ends (a plain sleep kept every command alive for up
        // to 200 ms after its work was done).
        std::unique_lock<std::mutex> lock(mutex_);
        if (wake_.wait_for(lock, std::chrono::milliseconds(200), [this] { return stop_; })) break;
      }
      const double f = progress_.fraction();
      const std::string m = progress_.message();
      const int step = static_cast<int>(f * 10);
      // Nothing reported yet: a quick command prints nothing at all.
      if (f <= 0 && m.empty()) continue;
      if (tty) {
        std::fprintf(stderr, "\r[%3d%%] %-60.60s", static_cast<int>(f * 100), m.c_str());
        printed = true;
      } else if (step != lastStep || m != lastMessage) {
        std::fprintf(stderr, "[%3d%%] %s\n", static_cast<int>(f * 100), m.c_str());
      }
      lastStep = step;
      lastMessage = m;
    }
    // Wipes the progress line (67 characters wide) so the command's own output starts on a
    // clean line.
    if (tty && printed) std::fprintf(stderr, "\r%70s\r", "");
  });
}

// stop_ is set under the mutex so the waiting thread cannot miss the notification.
ProgressPrinter::~ProgressPrinter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

}  // namespace viren
