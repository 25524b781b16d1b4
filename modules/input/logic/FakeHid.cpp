/// \file FakeHid.cpp
/// The scripted HID backend (Hid.h): devices attached, denied and detached by a test or a replay
/// script, their reports queued per device and read with a timeout on the backend's condition
/// variable (never a busy wait), and makeDefaultBackend (`VIREN_HID_REPLAY=FILE`).

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "viren/core/Error.h"
#include "viren/input/Devices.h"
#include "viren/input/Hid.h"

namespace viren::input {

struct FakeHidBackend::Slot {
  HidDeviceInfo info;
  bool denied = false;
  bool attached = true;  ///< false once detached (its open handles fail)
  std::deque<std::vector<std::uint8_t>> reports;
};

class FakeHidBackend::Device : public HidDevice {
 public:
  Device(FakeHidBackend& owner, std::shared_ptr<Slot> slot)
      : owner_(owner), slot_(std::move(slot)) {}

  int read(std::uint8_t* buffer, std::size_t size, int timeoutMs) override {
    std::unique_lock lock(owner_.mutex_);
    const auto ready = [&] { return !slot_->attached || !slot_->reports.empty(); };
    if (timeoutMs < 0)
      owner_.cv_.wait(lock, ready);
    else if (!owner_.cv_.wait_for(lock, std::chrono::milliseconds(timeoutMs), ready))
      return 0;
    if (!slot_->attached) {
      error_ = "the device was unplugged";
      return -1;
    }
    const std::vector<std::uint8_t> report = std::move(slot_->reports.front());
    slot_->reports.pop_front();
    const std::size_t n = std::min(size, report.size());
    std::copy_n(report.begin(), n, buffer);
    return static_cast<int>(n);
  }
  std::string error() const override { return error_; }

 private:
  FakeHidBackend& owner_;
  std::shared_ptr<Slot> slot_;
  std::string error_;
};

namespace {

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

std::string joined(const std::vector<std::string>& t, std::size_t from) {
  std::string out;
  for (std::size_t i = from; i < t.size(); ++i) out += (out.empty() ? "" : " ") + t[i];
  return out;
}

HidDeviceInfo scriptedDevice(const std::vector<std::string>& t, const std::string& where) {
  if (t.size() < 3) throw Error(where + ": '" + t[0] + "' needs VID:PID and a PATH");
  HidDeviceInfo d;
  try {
    parseVidPid(t[1], d.vendor, d.product);
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
  d.path = t[2];
  if (d.path.back() == ':') throw Error(where + ": the PATH '" + d.path + "' ends in ':'");
  const KnownDevice* known = findKnownDevice(d.vendor, d.product);
  d.productName = t.size() > 3 ? joined(t, 3) : (known ? known->name : std::string());
  d.manufacturer = known ? "3Dconnexion" : "";
  d.interfaceNumber = 0;
  // The fake devices are multi-axis controllers (usage page 1, usage 8) like the real ones.
  d.usagePage = 1;
  d.usage = 8;
  return d;
}

}  // namespace

std::vector<FakeHidBackend::Step> FakeHidBackend::parseScript(const std::string& text) {
  std::vector<Step> steps;
  std::istringstream in(text);
  std::string line, lastPath;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = "line " + std::to_string(number);
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    const std::vector<std::string> t = tokens(line);
    if (t.empty()) continue;
    Step s;
    s.line = number;
    if (t[0] == "attach" || t[0] == "deny") {
      s.kind = t[0] == "attach" ? Step::Kind::Attach : Step::Kind::Deny;
      s.device = scriptedDevice(t, where);
      lastPath = s.device.path;
    } else if (t[0] == "detach") {
      if (t.size() != 2) throw Error(where + ": 'detach' takes one PATH");
      s.kind = Step::Kind::Detach;
      s.device.path = t[1];
    } else if (t[0] == "wait") {
      if (t.size() != 2) throw Error(where + ": 'wait' takes one number of milliseconds");
      char* end = nullptr;
      errno = 0;
      const long ms = std::strtol(t[1].c_str(), &end, 10);
      if (errno != 0 || end == t[1].c_str() || *end != '\0' || ms < 0 || ms > 600000)
        throw Error(where + ": 'wait " + t[1] + "': the wait must be 0 to 600000 ms");
      s.kind = Step::Kind::Wait;
      s.waitMs = static_cast<int>(ms);
    } else if (t[0] == "loop") {
      if (t.size() != 1) throw Error(where + ": 'loop' takes nothing");
      s.kind = Step::Kind::Loop;
    } else {
      s.kind = Step::Kind::Report;
      std::string hex = line;
      if (t[0].back() == ':') {
        s.device.path = t[0].substr(0, t[0].size() - 1);
        if (s.device.path.empty()) throw Error(where + ": a report of an empty PATH");
        hex = joined(t, 1);
        if (t.size() == 1) throw Error(where + ": the report of '" + s.device.path + "' is empty");
      } else {
        if (lastPath.empty())
          throw Error(where + ": a report before any 'attach' (or a step that is not one of " +
                      "attach, deny, detach, wait, loop, PATH: HEX, HEX: '" + t[0] + "')");
        s.device.path = lastPath;
      }
      try {
        s.report = parseHexReport(hex);
      } catch (const Error& e) {
        throw Error(where + ": not a step (attach, deny, detach, wait, loop or a report in hex): " +
                    e.what());
      }
    }
    steps.push_back(std::move(s));
  }
  return steps;
}

FakeHidBackend::~FakeHidBackend() { stopReplay(); }

std::vector<HidDeviceInfo> FakeHidBackend::enumerate() {
  const std::lock_guard lock(mutex_);
  std::vector<HidDeviceInfo> out;
  out.reserve(slots_.size());
  for (const auto& [path, slot] : slots_) out.push_back(slot->info);
  return out;
}

std::unique_ptr<HidDevice> FakeHidBackend::open(const HidDeviceInfo& device, std::string& whyNot) {
  const std::lock_guard lock(mutex_);
  const auto it = slots_.find(device.path);
  if (it == slots_.end()) {
    whyNot = "the device is gone (" + device.path + " is not attached)";
    return nullptr;
  }
  if (it->second->denied) {
    whyNot = noPermissionMessage(device.path);
    return nullptr;
  }
  whyNot.clear();
  return std::make_unique<Device>(*this, it->second);
}

void FakeHidBackend::attach(const HidDeviceInfo& device, bool denied) {
  {
    const std::lock_guard lock(mutex_);
    auto& slot = slots_[device.path];
    if (slot) slot->attached = false;  // attached again: the old handles are of the old device
    slot = std::make_shared<Slot>();
    slot->info = device;
    slot->denied = denied;
  }
  cv_.notify_all();
}

void FakeHidBackend::detach(const std::string& path) {
  {
    const std::lock_guard lock(mutex_);
    const auto it = slots_.find(path);
    if (it == slots_.end()) return;
    it->second->attached = false;
    it->second->reports.clear();
    slots_.erase(it);
  }
  cv_.notify_all();
}

void FakeHidBackend::push(const std::string& path, std::vector<std::uint8_t> report) {
  {
    const std::lock_guard lock(mutex_);
    const auto it = slots_.find(path);
    if (it == slots_.end()) return;
    auto& queue = it->second->reports;
    if (queue.size() >= kMaxQueued) queue.pop_front();
    queue.push_back(std::move(report));
  }
  cv_.notify_all();
}

std::size_t FakeHidBackend::pending() const {
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [path, slot] : slots_) n += slot->reports.size();
  return n;
}

namespace {

/// The devices a pass of a script attached (detached at its `loop`).
void detachAll(FakeHidBackend& backend, std::vector<std::string>& attached) {
  for (const std::string& path : attached) backend.detach(path);
  attached.clear();
}

}  // namespace

/// The device steps of a script (attach, deny, detach, report); false for waits and loops, which
/// run() and the replay thread each treat their own way.
bool FakeHidBackend::applyDeviceStep(const Step& s, std::vector<std::string>& attached) {
  switch (s.kind) {
    case Step::Kind::Attach:
    case Step::Kind::Deny:
      attach(s.device, s.kind == Step::Kind::Deny);
      attached.push_back(s.device.path);
      return true;
    case Step::Kind::Detach:
      detach(s.device.path);
      return true;
    case Step::Kind::Report:
      push(s.device.path, s.report);
      return true;
    case Step::Kind::Wait:
    case Step::Kind::Loop:
      return false;
  }
  return false;
}

void FakeHidBackend::run(const std::vector<Step>& steps) {
  std::vector<std::string> attached;
  for (const Step& s : steps) {
    if (applyDeviceStep(s, attached)) continue;
    if (s.kind == Step::Kind::Wait) {
      std::this_thread::sleep_for(std::chrono::milliseconds(s.waitMs));
    } else {
      // run() does not repeat: a loop ends it, as the replay's would start over.
      detachAll(*this, attached);
      return;
    }
  }
}

void FakeHidBackend::startReplay(std::vector<Step> steps, std::size_t from) {
  stopReplay();
  {
    const std::lock_guard lock(mutex_);
    stopReplay_ = false;
  }
  replay_ = std::thread([this, steps = std::move(steps), from] {
    std::vector<std::string> attached;
    for (const Step& s : steps)
      if (&s - steps.data() < static_cast<std::ptrdiff_t>(from) &&
          (s.kind == Step::Kind::Attach || s.kind == Step::Kind::Deny))
        attached.push_back(s.device.path);
    // Waits on the condition variable so that stopReplay() ends them at once.
    const auto pause = [this](int ms) {
      std::unique_lock lock(mutex_);
      return !cv_.wait_for(lock, std::chrono::milliseconds(ms), [this] { return stopReplay_; });
    };
    std::size_t i = from;
    bool waited = false;  // a pass without waits would spin: a loop then pauses 100 ms
    while (i < steps.size()) {
      {
        const std::lock_guard lock(mutex_);
        if (stopReplay_) return;
      }
      const Step& s = steps[i++];
      if (applyDeviceStep(s, attached)) continue;
      if (s.kind == Step::Kind::Wait) {
        waited = waited || s.waitMs > 0;
        if (!pause(s.waitMs)) return;
      } else {  // loop
        detachAll(*this, attached);
        if (!waited && !pause(100)) return;
        waited = false;
        i = 0;
      }
    }
  });
}

void FakeHidBackend::stopReplay() {
  {
    const std::lock_guard lock(mutex_);
    stopReplay_ = true;
  }
  cv_.notify_all();
  if (replay_.joinable()) replay_.join();
}

std::unique_ptr<HidBackend> makeDefaultBackend() {
  const char* file = std::getenv("VIREN_HID_REPLAY");
  if (!file || !*file) return makeHidapiBackend();
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw Error(std::string("cannot read the HID replay VIREN_HID_REPLAY=") + file + ": " +
                std::strerror(errno));
  // A replay script is text of a few kB: a larger file (a recording of hours, /dev/zero) is
  // refused before it fills the memory.
  constexpr std::size_t kMaxScriptBytes = 16u << 20;
  std::string text;
  char chunk[65536];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxScriptBytes)
      throw Error(std::string("the HID replay ") + file + " is larger than 16 MiB: not a script");
  }
  if (in.bad()) throw Error(std::string("cannot read the HID replay ") + file);
  std::vector<FakeHidBackend::Step> steps;
  try {
    steps = FakeHidBackend::parseScript(text);
  } catch (const Error& e) {
    throw Error(std::string("the HID replay ") + file + ": " + e.what());
  }
  auto backend = std::make_unique<FakeHidBackend>();
  backend->setName(std::string("replay of ") + file);
  std::size_t first = 0;
  while (first < steps.size() && steps[first].kind != FakeHidBackend::Step::Kind::Wait &&
         steps[first].kind != FakeHidBackend::Step::Kind::Loop)
    ++first;
  backend->run({steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(first)});
  if (first < steps.size()) backend->startReplay(std::move(steps), first);
  return backend;
}

}  // namespace viren::input
