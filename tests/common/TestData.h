#pragma once
// Where tests find the real data (../shared/data beside the repository) and scratch space.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace viren::test {

/// ../shared/data next to the source tree, or $VIREN_SHARED_DATA; empty path when absent.
inline std::filesystem::path sharedDataDir() {
  if (const char* env = std::getenv("VIREN_SHARED_DATA")) return env;
  std::filesystem::path p = std::filesystem::path(VIREN_SOURCE_DIR) / ".." / "shared" / "data";
  if (std::filesystem::exists(p)) return std::filesystem::canonical(p);
  return {};
}

/// A shared-data file or folder, or empty when the data is not there.
inline std::filesystem::path sharedData(const std::string& relative) {
  auto dir = sharedDataDir();
  if (dir.empty()) return {};
  auto p = dir / relative;
  return std::filesystem::exists(p) ? p : std::filesystem::path{};
}

/// A fresh scratch folder in the temp dir (removed and recreated), unique per process so that
/// ctest -j can run tests of one suite side by side.
inline std::filesystem::path scratchDir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() /
           ("viren_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace viren::test

/// Skips the current test with a message when a shared-data path is missing.
#define VIREN_REQUIRE_SHARED_DATA(var, relative)  \
  auto var = ::viren::test::sharedData(relative); \
  if (var.empty())                                \
  GTEST_SKIP() << "shared data '" << (relative)   \
               << "' not found (../shared/data); skipping real-data test"
