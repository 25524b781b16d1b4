/// \file Hidapi.cpp
/// The hidapi (hidraw) backend: the real devices under /dev/hidraw*. hid_init once per process
/// (std::call_once), hid_exit never (another library of the process may use hidapi too). When a
/// device cannot be opened, the message says why in words the user can act on: a missing udev
/// rule (no permission on the hidraw node), a device that went away, or hidapi's own reason.

#include <hidapi/hidapi.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <cwchar>
#include <mutex>

#include "viren/core/Error.h"
#include "viren/input/Hid.h"

namespace viren::input {

namespace {

/// hidapi's wide strings (UTF-32 on Linux) as UTF-8.
std::string utf8(const wchar_t* text) {
  std::string out;
  if (!text) return out;
  for (; *text; ++text) {
    auto c = static_cast<std::uint32_t>(*text);
    if (c > 0x10ffff || (c >= 0xd800 && c <= 0xdfff)) c = 0xfffd;
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xc0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3f));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xe0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (c & 0x3f));
    } else {
      out += static_cast<char>(0xf0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3f));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (c & 0x3f));
    }
  }
  return out;
}

/// hid_init once; throws when hidapi cannot start (its reason).
void initHidapi() {
  static std::once_flag once;
  static int result = 0;
  static std::string reason;
  std::call_once(once, [] {
    result = hid_init();
    if (result != 0) reason = utf8(hid_error(nullptr));
  });
  if (result != 0)
    throw Error("hidapi could not start" + (reason.empty() ? std::string() : ": " + reason));
}

/// Why `path` cannot be opened: the node's access checked the way the user can fix it.
std::string whyOpenFailed(const std::string& path) {
  const std::string hidError = utf8(hid_error(nullptr));
  if (path.rfind("/dev/hidraw", 0) == 0) {
    if (::access(path.c_str(), R_OK | W_OK) != 0) {
      const int e = errno;
      if (e == EACCES || e == EPERM) return noPermissionMessage(path);
      if (e == ENOENT) return "the device is gone (" + path + " no longer exists)";
      return "cannot open " + path + ": " + std::strerror(e);
    }
  }
  if (!hidError.empty() && hidError != "Success") return "cannot open " + path + ": " + hidError;
  return "cannot open " + path;
}

class HidapiDevice : public HidDevice {
 public:
  explicit HidapiDevice(hid_device* handle) : handle_(handle) {}
  ~HidapiDevice() override { hid_close(handle_); }
  HidapiDevice(const HidapiDevice&) = delete;
  HidapiDevice& operator=(const HidapiDevice&) = delete;

  int read(std::uint8_t* buffer, std::size_t size, int timeoutMs) override {
    const int n = hid_read_timeout(handle_, buffer, size, timeoutMs);
    if (n < 0) {
      const std::string why = utf8(hid_error(handle_));
      error_ = why.empty() ? "the device could not be read (unplugged?)" : why;
    }
    return n;
  }
  std::string error() const override { return error_; }

 private:
  hid_device* handle_;
  std::string error_;
};

class HidapiBackend : public HidBackend {
 public:
  HidapiBackend() { initHidapi(); }
  std::string name() const override { return "hidapi (hidraw)"; }

  std::vector<HidDeviceInfo> enumerate() override {
    std::vector<HidDeviceInfo> out;
    // hidapi's enumeration and error state are not documented as thread-safe.
    const std::lock_guard lock(mutex_);
    hid_device_info* list = hid_enumerate(0, 0);
    for (const hid_device_info* d = list; d; d = d->next) {
      HidDeviceInfo info;
      info.path = d->path ? d->path : "";
      info.vendor = d->vendor_id;
      info.product = d->product_id;
      info.manufacturer = utf8(d->manufacturer_string);
      info.productName = utf8(d->product_string);
      info.serial = utf8(d->serial_number);
      info.interfaceNumber = d->interface_number;
      info.usagePage = d->usage_page;
      info.usage = d->usage;
      out.push_back(std::move(info));
    }
    hid_free_enumeration(list);
    return out;
  }

  std::unique_ptr<HidDevice> open(const HidDeviceInfo& device, std::string& whyNot) override {
    const std::lock_guard lock(mutex_);
    hid_device* handle = hid_open_path(device.path.c_str());
    if (!handle) {
      whyNot = whyOpenFailed(device.path);
      return nullptr;
    }
    whyNot.clear();
    return std::make_unique<HidapiDevice>(handle);
  }

 private:
  std::mutex mutex_;
};

}  // namespace

std::string noPermissionMessage(const std::string& path) {
  return "no permission to read and write " + path +
         ": install the udev rule (packaging/udev/70-viren-6dof.rules, installed by "
         "packaging/install-deps.sh) and plug the device in again";
}

std::unique_ptr<HidBackend> makeHidapiBackend() { return std::make_unique<HidapiBackend>(); }

}  // namespace viren::input
