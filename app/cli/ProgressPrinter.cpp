#include "ProgressPrinter.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace viren {

ProgressPrinter::ProgressPrinter(Progress& p) : progress_(p) {
  thread_ = std::thread([this] {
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
    if (tty && printed) std::fprintf(stderr, "\r%70s\r", "");
  });
}

ProgressPrinter::~ProgressPrinter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

}  // namespace viren
