#pragma once
// A TCP server that is not a DICOM node, for the network failure tests: it accepts connections
// on a free port of 127.0.0.1 and then either stays silent (keeps them open, never answers) or
// closes each one at once. Header-only, POSIX sockets and a thread; stopped by the destructor.

#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <thread>
#include <vector>

namespace viren::test {

class TcpStub {
 public:
  enum class Mode { Silent, CloseAfterAccept };

  explicit TcpStub(Mode mode) : mode_(mode) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    socklen_t len = sizeof addr;
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
        ::listen(fd_, 8) != 0 || ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0)
      return;
    port_ = ntohs(addr.sin_port);
    thread_ = std::thread([this] { run(); });
  }

  ~TcpStub() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    for (const int c : open_) ::close(c);
    if (fd_ >= 0) ::close(fd_);
  }

  TcpStub(const TcpStub&) = delete;
  TcpStub& operator=(const TcpStub&) = delete;

  /// The port it listens on; 0 when it could not listen.
  int port() const { return port_; }
  int accepted() const { return accepted_.load(); }

 private:
  void run() {
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      const int c = ::accept(fd_, nullptr, nullptr);
      if (c < 0) continue;
      ++accepted_;
      if (mode_ == Mode::CloseAfterAccept)
        ::close(c);
      else
        open_.push_back(c);
    }
  }

  Mode mode_;
  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> accepted_{0};
  std::vector<int> open_;
  std::thread thread_;
};

}  // namespace viren::test
