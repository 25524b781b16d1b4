#pragma once
/// \file DeviceManager.h
/// The 6-DOF devices attached, found and read in the background: one thread enumerates the HID
/// devices every `scanPeriod` (hot-plug: a device plugged in is opened, one pulled out is
/// released, each within two scan periods) and one reader thread per open device decodes its
/// reports into its DeviceState. The owner polls: events() for the status bar, active() for the
/// state that drives the navigation. Only devices of the known-device table (Devices.h) are
/// opened; on a device with several HID interfaces, the one with usage page 1 usage 8 (multi-axis
/// controller) when the backend reports usages.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viren/input/Devices.h"
#include "viren/input/Hid.h"

namespace viren::input {

struct DeviceStatus {
  HidDeviceInfo info;
  KnownDevice known;
  bool open = false;   ///< opened (being read)
  std::string whyNot;  ///< why it could not be opened ("" when open)
};

struct DeviceEvent {
  enum class Kind { Attached, Detached, OpenFailed, ReadFailed };
  Kind kind = Kind::Attached;
  DeviceStatus device;
  std::string message;  ///< for the status bar: "SpaceNavigator (046d:c626) connected"
};

/// One device's state as last read.
struct DeviceSnapshot {
  DeviceStatus device;
  DeviceState state;
  std::uint64_t reports = 0;    ///< reports decoded since it was opened
  std::uint64_t malformed = 0;  ///< reports refused by applyReport
  /// Buttons that went down since the last takeActive() (latched by the reader, so a press and
  /// release between two polls of a stalled GUI thread still acts).
  std::uint64_t pressedSinceTaken = 0;
  std::chrono::steady_clock::time_point lastReport{};
};

/// Enumerates `backend` once and tries to open each known device (closing it again): the list
/// `viren-cli input-devices` prints.
std::vector<DeviceStatus> probeDevices(HidBackend& backend);

class DeviceManager {
 public:
  explicit DeviceManager(std::unique_ptr<HidBackend> backend,
                         std::chrono::milliseconds scanPeriod = std::chrono::milliseconds(500));
  ~DeviceManager();  ///< stop()
  DeviceManager(const DeviceManager&) = delete;
  DeviceManager& operator=(const DeviceManager&) = delete;

  HidBackend& backend() { return *backend_; }
  /// Starts the scan thread (the first scan at once). Idempotent.
  void start();
  /// Stops the scan and reader threads and closes every device. Idempotent.
  void stop();
  bool running() const;
  /// One scan on the caller's thread (tests): opens what appeared, releases what vanished.
  void scanNow();

  /// Every known device attached at the last scan, open or not.
  std::vector<DeviceStatus> devices() const;
  /// The events since the last call, oldest first.
  std::vector<DeviceEvent> takeEvents();
  /// The device that drives: the open one opened first (nullopt without one).
  std::optional<DeviceSnapshot> active() const;
  /// active(), and its pressedSinceTaken cleared: what the drive's poll takes.
  std::optional<DeviceSnapshot> takeActive();
  /// Every open device's snapshot.
  std::vector<DeviceSnapshot> snapshots() const;
  /// Called on a reader thread after each decoded report (latency benchmark, tests); set it
  /// before start().
  void setReportObserver(std::function<void(const DeviceSnapshot&)> observer);

 private:
  struct Impl;
  std::unique_ptr<HidBackend> backend_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace viren::input
