#pragma once
// A small tmpfs mounted over a scratch folder for the full-disk and read-only tests. Mounting
// needs root (CI and the development machines run as root); elsewhere ok() is false and the
// test skips with reason().
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "TestData.h"

namespace viren::test {

class SmallDisk {
 public:
  /// `bytes`: the file system's size (tmpfs rounds up to pages); `readOnly`: mounted read-only
  /// (with `seed` written into it first, so there is something to overwrite).
  explicit SmallDisk(const std::string& name, std::size_t bytes, bool readOnly = false,
                     const std::string& seedName = "", const std::string& seedText = "") {
    dir_ = scratchDir("disk_" + name);
    const std::string opts = "size=" + std::to_string(bytes) + ",mode=0777";
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, opts.c_str()) != 0) {
      reason_ = std::string("cannot mount a small tmpfs here (") + std::strerror(errno) +
                "; needs root): full-disk test skipped";
      return;
    }
    mounted_ = true;
    if (!seedName.empty()) std::ofstream(dir_ / seedName) << seedText;
    if (readOnly &&
        ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, opts.c_str()) != 0) {
      reason_ = std::string("cannot remount read-only (") + std::strerror(errno) + ")";
      return;
    }
    ok_ = true;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;

  bool ok() const { return ok_; }
  const std::string& reason() const { return reason_; }
  std::filesystem::path path(const std::string& file) const { return dir_ / file; }
  const std::filesystem::path& dir() const { return dir_; }
  /// Names in the folder (to check that no temporary file is left behind).
  std::size_t fileCount() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++n;
    return n;
  }

 private:
  std::filesystem::path dir_;
  bool mounted_ = false, ok_ = false;
  std::string reason_;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

}  // namespace viren::test

#define VIREN_REQUIRE_DISK(disk) \
  if (!(disk).ok()) GTEST_SKIP() << (disk).reason()
