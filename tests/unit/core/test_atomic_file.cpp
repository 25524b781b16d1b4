// AtomicFile: every file VirEn writes goes to a temporary file beside the target, is checked,
// synced and renamed over it; a failure leaves the target as it was and no temporary file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "SmallDisk.h"
#include "TestData.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"

using namespace viren;
using viren::test::slurp;
namespace fs = std::filesystem;

namespace {
std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}
}  // namespace

TEST(AtomicFile, ReplacesTheTargetWhenCommitted) {
  const auto dir = test::scratchDir("atomic_ok");
  const auto target = dir / "out.json";
  std::ofstream(target) << "old";
  ::chmod(target.c_str(), 0640);
  {
    AtomicFile f(target.string());
    EXPECT_EQ(fs::path(f.tempPath()).parent_path(), dir);
    EXPECT_NE(f.tempPath().find("out.json"), std::string::npos);  // keeps the extension
    f.write("new contents");
    EXPECT_EQ(slurp(target), "old");  // nothing visible before the rename
    f.commit();
  }
  EXPECT_EQ(slurp(target), "new contents");
  EXPECT_EQ(entries(dir), 1u);
  struct stat st {};
  ASSERT_EQ(::stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);  // the replaced file's mode is kept
}

TEST(AtomicFile, UncommittedWriteLeavesTheTargetAndNoTemporary) {
  const auto dir = test::scratchDir("atomic_discard");
  const auto target = dir / "mask.nrrd";
  std::ofstream(target) << "original";
  {
    AtomicFile f(target.string());
    f.write("partial");
  }  // an exception or cancel unwinds here
  EXPECT_EQ(slurp(target), "original");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, MissingFolderAndFolderTargetAreRefused) {
  const auto dir = test::scratchDir("atomic_missing");
  try {
    AtomicFile f((dir / "no" / "such" / "out.nrrd").string());
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_THROW(AtomicFile(dir.string()), IoError);
}

TEST(AtomicFile, FullDiskFailsAndKeepsTheExistingFile) {
  test::SmallDisk disk("atomic_full", 64 * 1024, false, "out.raw", "precious");
  VIREN_REQUIRE_DISK(disk);
  const std::string big(1 << 20, 'x');
  try {
    AtomicFile f(disk.path("out.raw").string());
    f.write(big);
    f.commit();
    FAIL() << "a 1 MB write to a 64 KB disk succeeded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unchanged"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(disk.path("out.raw")), "precious");
  EXPECT_EQ(disk.fileCount(), 1u);  // no temporary file left
  // writeFileAtomically says the same.
  EXPECT_THROW(writeFileAtomically(disk.path("other.raw").string(), big), IoError);
  EXPECT_FALSE(fs::exists(disk.path("other.raw")));
  EXPECT_EQ(disk.fileCount(), 1u);
}

TEST(AtomicFile, ReadOnlyFolderIsRefusedWithTheReason) {
  test::SmallDisk disk("atomic_ro", 64 * 1024, true, "out.raw", "precious");
  VIREN_REQUIRE_DISK(disk);
  try {
    writeFileAtomically(disk.path("out.raw").string(), "new");
    FAIL() << "wrote into a read-only folder";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("Read-only"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(disk.path("out.raw")), "precious");
}

TEST(AtomicFile, WriteThroughTemporaryChecksTheThirdPartyWriter) {
  const auto dir = test::scratchDir("atomic_through");
  const auto target = dir / "fly.mp4";
  std::ofstream(target) << "old video";
  // A writer that reports failure, one that leaves a short file, one that throws.
  EXPECT_THROW(
      writeThroughTemporary(target.string(), "video", [](const std::string&) { return false; }),
      IoError);
  EXPECT_THROW(writeThroughTemporary(
                   target.string(), "video",
                   [](const std::string& p) {
                     std::ofstream(p) << "ab";
                     return true;
                   },
                   100),
               IoError);
  EXPECT_THROW(writeThroughTemporary(
                   target.string(), "video",
                   [](const std::string&) -> bool { throw std::runtime_error("encoder died"); }),
               IoError);
  EXPECT_EQ(slurp(target), "old video");
  EXPECT_EQ(entries(dir), 1u);
  std::string seen;
  writeThroughTemporary(target.string(), "video", [&](const std::string& p) {
    seen = p;
    std::ofstream(p) << "new video";
    return true;
  });
  EXPECT_EQ(fs::path(seen).extension(), ".mp4");  // writers that pick a container by name
  EXPECT_EQ(slurp(target), "new video");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, OutputsThatAreInputsAreRefused) {
  const auto dir = test::scratchDir("atomic_inputs");
  std::ofstream(dir / "scan.nhdr") << "header";
  std::ofstream(dir / "scan.raw") << "voxels";
  fs::create_directories(dir / "sub");
  fs::create_symlink(dir / "scan.raw", dir / "link.raw");
  fs::create_hard_link(dir / "scan.raw", dir / "hard.raw");
  const std::vector<std::string> inputs{(dir / "scan.nhdr").string(), (dir / "scan.raw").string()};
  // The input itself, written another way.
  EXPECT_THROW(checkOutputsAgainstInputs({(dir / "sub" / ".." / "scan.nhdr").string()}, inputs),
               IoError);
  // A file the input depends on, directly, through a symbolic link and a hard link.
  for (const char* name : {"scan.raw", "link.raw", "hard.raw"}) {
    try {
      checkOutputsAgainstInputs({(dir / "scan.mhd").string(), (dir / name).string()}, inputs);
      FAIL() << name;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("read from"), std::string::npos) << e.what();
    }
  }
  // Two outputs naming one file.
  EXPECT_THROW(
      checkOutputsAgainstInputs({(dir / "a.json").string(), (dir / "a.json").string()}, inputs),
      IoError);
  EXPECT_NO_THROW(checkOutputsAgainstInputs({(dir / "mask.nrrd").string()}, inputs));
  EXPECT_EQ(inputsReplacedBy({(dir / "link.raw").string()}, inputs).size(), 1u);
  EXPECT_TRUE(inputsReplacedBy({(dir / "new.raw").string()}, inputs).empty());
}

TEST(AtomicFile, ALinkIsKeptAndItsFileReplaced) {
  const auto dir = test::scratchDir("atomic_link");
  fs::create_directories(dir / "real");
  std::ofstream(dir / "real" / "data.nrrd") << "old";
  fs::create_symlink(dir / "real" / "data.nrrd", dir / "link.nrrd");
  writeFileAtomically((dir / "link.nrrd").string(), "new");
  EXPECT_TRUE(fs::is_symlink(dir / "link.nrrd"));
  EXPECT_EQ(slurp(dir / "real" / "data.nrrd"), "new");
  EXPECT_EQ(entries(dir / "real"), 1u);
}

TEST(AtomicFile, DevicesAreWrittenInPlace) {
  // /dev/null cannot be replaced by a rename (and must not be: as root that would turn it into
  // a regular file).
  writeFileAtomically("/dev/null", "discarded");
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(AtomicFile, LongFileNamesKeepTheirExtension) {
  const auto dir = test::scratchDir("atomic_long");
  const std::string name = std::string(240, 'n') + ".nii.gz";  // 247 characters: NAME_MAX 255
  AtomicFile f((dir / name).string());
  const std::string temp = fs::path(f.tempPath()).filename().string();
  EXPECT_EQ(temp.substr(temp.size() - 7), ".nii.gz");
  EXPECT_LE(temp.size(), 255u);
  f.write("x");
  f.commit();
  EXPECT_EQ(slurp(dir / name), "x");
}
