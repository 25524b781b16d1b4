/// \file DeviceManager.cpp
/// The scan thread (enumerate, open what appeared, release what vanished or failed) and one
/// reader thread per open device (DeviceManager.h).
///
/// Threads and locks: `Impl::mutex` guards the open devices' map, the device list, the events
/// and the scan thread's flags; each open device's `stateMutex` guards its snapshot (the reader
/// writes it, active()/snapshots() copy it). A reader never takes `Impl::mutex` while holding
/// its `stateMutex`. Threads are joined without holding either. `scanMutex` makes one scan at a
/// time (the scan thread's and scanNow()'s), and stop() takes it after the scan thread ended,
/// so no scan opens a device after stop() released them.

#include "viren/input/DeviceManager.h"

#include <pthread.h>
#include <csignal>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#include "viren/core/Error.h"

namespace viren::input {

namespace {

constexpr int kReadTimeoutMs = 50;  ///< a reader notices stop() within this

/// The manager's threads take no signals: hidapi's read returns -1 when its poll() is
/// interrupted (EINTR), which would read as an unplugged device; the process's signal handlers
/// (viren-cli's SIGINT / SIGTERM cancel) run on the other threads.
void blockSignalsOnThisThread() {
  sigset_t all;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, nullptr);
}
constexpr std::size_t kMaxEvents = 100;

std::string deviceTitle(const DeviceStatus& d) {
  return d.known.name + " (" + vidPidText(d.info.vendor, d.info.product) + ")";
}

/// The known devices among `all`, one entry per usable HID interface: entries of one path
/// (hidapi lists a path once per top-level collection) give the multi-axis one (usage page 1,
/// usage 8) where listed; of the interfaces of one device (vendor, product, serial), only the
/// multi-axis ones when the backend reports usages and any is multi-axis.
std::vector<DeviceStatus> usableDevices(const std::vector<HidDeviceInfo>& all) {
  std::map<std::string, HidDeviceInfo> byPath;
  std::vector<std::string> order;
  const auto multiAxis = [](const HidDeviceInfo& i) { return i.usagePage == 1 && i.usage == 8; };
  for (const HidDeviceInfo& info : all) {
    if (!findKnownDevice(info.vendor, info.product) || info.path.empty()) continue;
    const auto it = byPath.find(info.path);
    if (it == byPath.end()) {
      byPath.emplace(info.path, info);
      order.push_back(info.path);
    } else if (multiAxis(info) && !multiAxis(it->second)) {
      it->second = info;
    }
  }
  using Key = std::tuple<std::uint16_t, std::uint16_t, std::string>;
  std::set<Key> withMultiAxis;
  for (const auto& [path, info] : byPath)
    if (multiAxis(info)) withMultiAxis.insert({info.vendor, info.product, info.serial});
  std::vector<DeviceStatus> out;
  for (const std::string& path : order) {
    const HidDeviceInfo& info = byPath.at(path);
    if (!multiAxis(info) && withMultiAxis.count({info.vendor, info.product, info.serial})) continue;
    DeviceStatus s;
    s.info = info;
    s.known = *findKnownDevice(info.vendor, info.product);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

std::vector<DeviceStatus> probeDevices(HidBackend& backend) {
  std::vector<DeviceStatus> out = usableDevices(backend.enumerate());
  for (DeviceStatus& d : out) {
    std::unique_ptr<HidDevice> device = backend.open(d.info, d.whyNot);
    d.open = device != nullptr;
    if (d.open) d.whyNot.clear();
    if (!d.open && d.whyNot.empty()) d.whyNot = "cannot open " + d.info.path;
  }
  return out;
}

struct DeviceManager::Impl {
  /// One open device and its reader thread.
  struct Open {
    std::uint64_t sequence = 0;  ///< the order of opening (active() takes the lowest)
    std::unique_ptr<HidDevice> device;
    std::thread reader;
    std::atomic<bool> stop{false};
    std::atomic<bool> failed{false};  ///< the reader ended with a read error
    std::string error;                ///< the read error (written before `failed`)
    mutable std::mutex stateMutex;
    DeviceSnapshot snapshot;
  };

  Impl(HidBackend& b, std::chrono::milliseconds period) : backend(b), scanPeriod(period) {}

  HidBackend& backend;
  const std::chrono::milliseconds scanPeriod;
  std::function<void(const DeviceSnapshot&)> observer;

  mutable std::mutex mutex;
  std::condition_variable wake;  ///< the scan thread's sleep: stop or a reader's failure
  bool stopping = false;
  bool rescan = false;
  std::thread scanThread;
  std::map<std::string, std::shared_ptr<Open>> open;  ///< by path
  std::map<std::string, std::string> refused;         ///< path -> why it could not be opened
  std::vector<DeviceStatus> devices;
  std::deque<DeviceEvent> events;
  std::uint64_t nextSequence = 1;

  std::mutex scanMutex;

  void event(DeviceEvent::Kind kind, const DeviceStatus& d, std::string message) {
    events.push_back({kind, d, std::move(message)});
    while (events.size() > kMaxEvents) events.pop_front();
  }

  void readLoop(Open& o) {
    std::uint8_t buffer[64];
    while (!o.stop.load()) {
      const int n = o.device->read(buffer, sizeof buffer, kReadTimeoutMs);
      if (n < 0) {
        o.error = o.device->error();
        o.failed.store(true);
        {
          const std::lock_guard lock(mutex);
          rescan = true;
        }
        wake.notify_all();
        return;
      }
      if (n == 0) continue;
      DeviceSnapshot copy;
      {
        const std::lock_guard lock(o.stateMutex);
        const std::uint64_t held = o.snapshot.state.buttons;
        try {
          if (applyReport(o.snapshot.device.known.format, buffer, static_cast<std::size_t>(n),
                          o.snapshot.state))
            ++o.snapshot.reports;
          o.snapshot.pressedSinceTaken |= o.snapshot.state.buttons & ~held;
        } catch (const Error&) {
          ++o.snapshot.malformed;
        }
        o.snapshot.lastReport = std::chrono::steady_clock::now();
        if (observer) copy = o.snapshot;
      }
      if (observer) observer(copy);
    }
  }

  /// Stops and joins the readers of `released` and closes their devices (no lock held).
  static void release(std::vector<std::shared_ptr<Open>>& released) {
    for (auto& o : released) o->stop.store(true);
    for (auto& o : released) {
      if (o->reader.joinable()) o->reader.join();
      o->device.reset();  // hid_close after the reader stopped
    }
    released.clear();
  }

  void scan() {
    const std::lock_guard scanLock(scanMutex);
    std::vector<DeviceStatus> listed;
    try {
      listed = usableDevices(backend.enumerate());
    } catch (const std::exception&) {
      return;  // the backend failed this time: the devices stay as they were until the next scan
    }
    std::set<std::string> paths;
    for (const DeviceStatus& d : listed) paths.insert(d.info.path);

    // Release what vanished or failed.
    std::vector<std::shared_ptr<Open>> released;
    std::set<std::string> failedNow;
    {
      const std::lock_guard lock(mutex);
      for (auto it = open.begin(); it != open.end();) {
        const bool gone = !paths.count(it->first);
        const bool failed = it->second->failed.load();
        if (!gone && !failed) {
          ++it;
          continue;
        }
        const DeviceStatus& d = it->second->snapshot.device;  // written once, before the reader
        if (gone)
          event(DeviceEvent::Kind::Detached, d, deviceTitle(d) + " disconnected");
        else
          event(DeviceEvent::Kind::ReadFailed, d,
                deviceTitle(d) + ": reading failed (" + it->second->error +
                    "); it is opened again at the next scan");
        if (failed && !gone) failedNow.insert(it->first);
        released.push_back(it->second);
        it = open.erase(it);
      }
      for (auto it = refused.begin(); it != refused.end();) {
        if (paths.count(it->first)) {
          ++it;
          continue;
        }
        for (const DeviceStatus& d : devices)
          if (d.info.path == it->first)
            event(DeviceEvent::Kind::Detached, d, deviceTitle(d) + " disconnected");
        it = refused.erase(it);
      }
    }
    release(released);

    // Open what is new (a device that failed a read waits for the next scan).
    std::vector<DeviceStatus> toOpen;
    {
      const std::lock_guard lock(mutex);
      for (const DeviceStatus& d : listed)
        if (!open.count(d.info.path) && !failedNow.count(d.info.path)) toOpen.push_back(d);
    }
    for (DeviceStatus& d : toOpen) {
      std::string why;
      std::unique_ptr<HidDevice> device = backend.open(d.info, why);
      if (!device) {
        if (why.empty()) why = "cannot open " + d.info.path;
        const std::lock_guard lock(mutex);
        auto [it, added] = refused.emplace(d.info.path, why);
        if (added || it->second != why) {
          it->second = why;
          DeviceStatus s = d;
          s.whyNot = why;
          event(DeviceEvent::Kind::OpenFailed, s, deviceTitle(s) + " cannot be used: " + why);
        }
        continue;
      }
      auto o = std::make_shared<Open>();
      o->device = std::move(device);
      o->snapshot.device = d;
      o->snapshot.device.open = true;
      o->snapshot.device.whyNot.clear();
      {
        const std::lock_guard lock(mutex);
        o->sequence = nextSequence++;
        refused.erase(d.info.path);
        open.emplace(d.info.path, o);
        event(DeviceEvent::Kind::Attached, o->snapshot.device,
              deviceTitle(o->snapshot.device) + " connected");
      }
      Open* raw = o.get();
      o->reader = std::thread([this, raw] {
        blockSignalsOnThisThread();
        readLoop(*raw);
      });
    }

    // The list of what is attached now.
    const std::lock_guard lock(mutex);
    devices.clear();
    for (DeviceStatus d : listed) {
      const auto o = open.find(d.info.path);
      d.open = o != open.end();
      if (!d.open) {
        const auto r = refused.find(d.info.path);
        d.whyNot = r != refused.end() ? r->second : "not opened yet (it failed a read)";
      }
      devices.push_back(std::move(d));
    }
  }

  void scanLoop() {
    for (;;) {
      scan();
      std::unique_lock lock(mutex);
      wake.wait_for(lock, scanPeriod, [this] { return stopping || rescan; });
      if (stopping) return;
      rescan = false;
    }
  }

  std::vector<std::shared_ptr<Open>> openByAge() const {
    std::vector<std::shared_ptr<Open>> out;
    {
      const std::lock_guard lock(mutex);
      for (const auto& [path, o] : open) out.push_back(o);
    }
    std::sort(out.begin(), out.end(),
              [](const auto& a, const auto& b) { return a->sequence < b->sequence; });
    return out;
  }
};

DeviceManager::DeviceManager(std::unique_ptr<HidBackend> backend,
                             std::chrono::milliseconds scanPeriod)
    : backend_(std::move(backend)) {
  if (!backend_) throw Error("DeviceManager: no HID backend");
  if (scanPeriod.count() <= 0) scanPeriod = std::chrono::milliseconds(1);
  impl_ = std::make_unique<Impl>(*backend_, scanPeriod);
}

DeviceManager::~DeviceManager() { stop(); }

void DeviceManager::start() {
  const std::lock_guard lock(impl_->mutex);
  if (impl_->scanThread.joinable()) return;
  impl_->stopping = false;
  impl_->rescan = false;
  impl_->scanThread = std::thread([this] {
    blockSignalsOnThisThread();
    impl_->scanLoop();
  });
}

void DeviceManager::stop() {
  {
    const std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  if (impl_->scanThread.joinable()) impl_->scanThread.join();
  const std::lock_guard scanLock(impl_->scanMutex);
  std::vector<std::shared_ptr<Impl::Open>> released;
  {
    const std::lock_guard lock(impl_->mutex);
    for (auto& [path, o] : impl_->open) released.push_back(o);
    impl_->open.clear();
    impl_->refused.clear();
    impl_->devices.clear();
  }
  Impl::release(released);
}

bool DeviceManager::running() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->scanThread.joinable() && !impl_->stopping;
}

void DeviceManager::scanNow() { impl_->scan(); }

std::vector<DeviceStatus> DeviceManager::devices() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->devices;
}

std::vector<DeviceEvent> DeviceManager::takeEvents() {
  const std::lock_guard lock(impl_->mutex);
  std::vector<DeviceEvent> out(impl_->events.begin(), impl_->events.end());
  impl_->events.clear();
  return out;
}

std::optional<DeviceSnapshot> DeviceManager::active() const {
  for (const auto& o : impl_->openByAge()) {
    if (o->failed.load()) continue;
    const std::lock_guard lock(o->stateMutex);
    return o->snapshot;
  }
  return std::nullopt;
}

std::optional<DeviceSnapshot> DeviceManager::takeActive() {
  for (const auto& o : impl_->openByAge()) {
    if (o->failed.load()) continue;
    const std::lock_guard lock(o->stateMutex);
    DeviceSnapshot copy = o->snapshot;
    o->snapshot.pressedSinceTaken = 0;
    return copy;
  }
  return std::nullopt;
}

std::vector<DeviceSnapshot> DeviceManager::snapshots() const {
  std::vector<DeviceSnapshot> out;
  for (const auto& o : impl_->openByAge()) {
    const std::lock_guard lock(o->stateMutex);
    out.push_back(o->snapshot);
  }
  return out;
}

void DeviceManager::setReportObserver(std::function<void(const DeviceSnapshot&)> observer) {
  impl_->observer = std::move(observer);
}

}  // namespace viren::input
