#pragma once
/// \file Hid.h
/// The HID layer: a backend enumerates HID devices and opens them; an open device reads input
/// reports. Two backends: hidapi's hidraw backend (the real devices under /dev/hidraw*), and a
/// fake one that replays recorded report streams, hot-plug events and vanishing devices
/// included (tests, the benchmark, and `VIREN_HID_REPLAY=FILE` for demonstrations without a
/// device).
///
/// Replay files (`FakeHidBackend::parseScript`), one step per line, `#` starts a comment:
///   attach VID:PID PATH [NAME...]   a device appears (hot-plug)
///   deny VID:PID PATH [NAME...]     a device appears that cannot be opened (no permission)
///   detach PATH                     the device vanishes (its reads fail from then on)
///   wait MS                         the replay pauses MS milliseconds
///   PATH: HEX BYTES                 an input report from that device ("fake0: 01 64 00 ...")
///   HEX BYTES                       an input report from the device attached last
///   loop                            start again from the top (the devices are detached first)

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace viren::input {

struct HidDeviceInfo {
  std::string path;  ///< the backend's handle ("/dev/hidraw3", "fake0")
  std::uint16_t vendor = 0, product = 0;
  std::string manufacturer, productName, serial;
  int interfaceNumber = -1;
  std::uint16_t usagePage = 0, usage = 0;  ///< 0 when the backend does not know them
};

class HidDevice {
 public:
  virtual ~HidDevice() = default;
  /// Reads one input report into `buffer` (report ID first). Returns its length, 0 when none
  /// came within `timeoutMs`, or -1 when the device failed (unplugged); error() says why.
  virtual int read(std::uint8_t* buffer, std::size_t size, int timeoutMs) = 0;
  virtual std::string error() const = 0;
};

class HidBackend {
 public:
  virtual ~HidBackend() = default;
  virtual std::string name() const = 0;  ///< "hidapi (hidraw)", "replay of FILE"
  /// Every HID device attached now. May be called from any thread.
  virtual std::vector<HidDeviceInfo> enumerate() = 0;
  /// Opens the device; null with `whyNot` set when it cannot ("no permission to read
  /// /dev/hidraw3: install packaging/udev/70-viren-6dof.rules ..."). May be called from any
  /// thread.
  virtual std::unique_ptr<HidDevice> open(const HidDeviceInfo& device, std::string& whyNot) = 0;
};

/// hidapi's hidraw backend (hid_init once per process; hid_exit never, other users may share it).
std::unique_ptr<HidBackend> makeHidapiBackend();

/// Why a device node cannot be opened for want of permission, with what to do about it (the
/// hidapi backend's message, and the fake backend's for a denied device).
std::string noPermissionMessage(const std::string& path);

/// The backend the workstation and viren-cli use: a FakeHidBackend replaying the file
/// `VIREN_HID_REPLAY` names when that variable is set (throws viren::Error when it cannot be
/// read), else hidapi's. The replay's steps up to its first `wait` or `loop` run before this
/// returns (so the devices a script attaches first are there at the first enumeration), the
/// rest on the replay thread.
std::unique_ptr<HidBackend> makeDefaultBackend();

/// A scripted backend (see the file comment). Thread-safe: the test or the replay thread
/// attaches, detaches and pushes reports while the DeviceManager's threads enumerate and read.
class FakeHidBackend : public HidBackend {
 public:
  struct Step {
    enum class Kind { Attach, Deny, Detach, Wait, Report, Loop };
    Kind kind = Kind::Report;
    HidDeviceInfo device;  ///< Attach, Deny; path only for Detach and Report
    int waitMs = 0;
    std::vector<std::uint8_t> report;
    int line = 0;  ///< line of the script, for messages
  };
  /// Reads a replay script; throws viren::Error naming the line for a malformed one.
  static std::vector<Step> parseScript(const std::string& text);

  FakeHidBackend() = default;
  ~FakeHidBackend() override;  ///< stops the replay thread
  std::string name() const override { return name_; }
  void setName(std::string name) { name_ = std::move(name); }
  std::vector<HidDeviceInfo> enumerate() override;
  std::unique_ptr<HidDevice> open(const HidDeviceInfo& device, std::string& whyNot) override;

  /// A device appears; `denied`: opening it fails as without permission.
  void attach(const HidDeviceInfo& device, bool denied = false);
  /// The device vanishes: enumerate() no longer lists it and reads of open handles fail.
  void detach(const std::string& path);
  /// Queues an input report of the device at `path` (ignored when it is not attached).
  void push(const std::string& path, std::vector<std::uint8_t> report);
  /// Runs `steps` at once on the caller's thread, waits included.
  void run(const std::vector<Step>& steps);
  /// Runs `steps` on a thread of its own (a `loop` step repeats until stop or destruction).
  void startReplay(std::vector<Step> steps) { startReplay(std::move(steps), 0); }
  /// The same from step `from` (the steps before it ran already, with run()); a `loop` goes
  /// back to step 0.
  void startReplay(std::vector<Step> steps, std::size_t from);
  void stopReplay();
  /// Reports queued but not read yet, over all devices.
  std::size_t pending() const;
  /// The most reports queued per device; older ones are dropped beyond it (as a device's
  /// kernel buffer does when nobody reads).
  static constexpr std::size_t kMaxQueued = 1024;

 private:
  struct Slot;
  class Device;
  bool applyDeviceStep(const Step& s, std::vector<std::string>& attached);
  std::string name_ = "fake";
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, std::shared_ptr<Slot>> slots_;  ///< attached devices by path
  std::thread replay_;
  bool stopReplay_ = false;
};

}  // namespace viren::input
