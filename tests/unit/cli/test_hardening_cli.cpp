// Issue 10's classes through the command line, as a user (or an attacker) meets them: outputs
// that are inputs, detached data outside the header's folder, full disks and read-only folders
// (a small tmpfs, where the machine lets the test mount one), and decompression bombs with the
// peak memory of the process measured.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>
#include <csignal>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "CliRunner.h"
#include "RawNrrd.h"
#include "SmallDisk.h"
#include "TestData.h"
#include "ZlibStream.h"
#include "viren/core/Volume.h"
#include "viren/io/GzipStream.h"
#include "viren/io/NiftiFormat.h"
#include "viren/io/NrrdFormat.h"

namespace fs = std::filesystem;
using viren::test::runCli;
using viren::test::slurp;

namespace {

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

/// A straight tube (radius 5 voxels) along z in a 24 x 24 x 60 uint8 mask, 1 mm voxels.
void writeTube(const fs::path& path) {
  viren::test::TestGrid g;
  g.nx = 24, g.ny = 24, g.nz = 60;
  std::vector<unsigned char> v(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0);
  for (int k = 2; k < g.nz - 2; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        if ((i - 12) * (i - 12) + (j - 12) * (j - 12) <= 25)
          v[static_cast<std::size_t>(i + g.nx * (j + g.ny * k))] = 1;
  viren::test::writeRawNrrdU8(path.string(), g, v);
}
const char* kTubeEnds = "--start 12,12,3 --end 12,12,56";

struct Measured {
  int code = -1;
  long maxRssKb = 0;
  std::string err;
};

/// Runs viren-cli (exec'd, so the rusage is its own) and returns its peak resident memory.
Measured runMeasured(const std::string& args) {
  Measured m;
  const auto dir = viren::test::scratchDir("cli_measured");
  const std::string errFile = (dir / "err.txt").string();
  const std::string cmd =
      "exec " + viren::test::cliPath() + " " + args + " >/dev/null 2>" + errFile;
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  if (wait4(pid, &status, 0, &ru) == pid) {
    m.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    m.maxRssKb = ru.ru_maxrss;
  }
  m.err = slurp(errFile);
  return m;
}

std::string gzipZlib(const std::string& data) { return viren::test::zlibDeflate(data, true, 1); }

// Under AddressSanitizer (the asan preset) a process's resident memory includes the shadow
// memory and the quarantine of freed blocks: a peak would measure ASan, not the readers.
#ifdef __SANITIZE_ADDRESS__
constexpr bool kPeakMemoryMeaningful = false;
#else
constexpr bool kPeakMemoryMeaningful = true;
#endif

}  // namespace

// ---- outputs that are inputs -----------------------------------------------------------------

TEST(HardeningCli, AnOutputThatIsTheInputIsRefused) {
  const auto dir = viren::test::scratchDir("hard_same");
  ASSERT_EQ(runCli("phantom head --size 32,32,20 -o " + q(dir / "scan.nrrd")).code, 0);
  writeTube(dir / "tube.nrrd");
  const std::string before = slurp(dir / "scan.nrrd"), tube = slurp(dir / "tube.nrrd");
  const std::vector<std::string> cases = {
      "convert " + q(dir / "scan.nrrd") + " " + q(dir / "scan.nrrd"),
      "convert " + q(dir / "scan.nrrd") + " " + q(dir / "sub" / ".." / "scan.nrrd"),
      "segment " + q(dir / "scan.nrrd") + " --seed 0,0,0 --lower -2000 --upper 3000 -o " +
          q(dir / "scan.nrrd"),
      "enhance " + q(dir / "scan.nrrd") + " --filter median -o " + q(dir / "scan.nrrd"),
      "skeleton " + q(dir / "tube.nrrd") + " -o " + q(dir / "tube.nrrd"),
      "centerline " + q(dir / "tube.nrrd") + " " + kTubeEnds + " -o " + q(dir / "tube.nrrd"),
      "centerline " + q(dir / "tube.nrrd") + " " + kTubeEnds + " --skeleton " +
          q(dir / "tube.nrrd") + " -o " + q(dir / "p.json"),
  };
  fs::create_directories(dir / "sub");
  for (const auto& c : cases) {
    const auto r = runCli(c);
    EXPECT_EQ(r.code, 2) << c << "\n" << r.err;
    EXPECT_NE(r.err.find("refusing to write"), std::string::npos) << c << "\n" << r.err;
  }
  EXPECT_EQ(slurp(dir / "scan.nrrd"), before);
  EXPECT_EQ(slurp(dir / "tube.nrrd"), tube);
  // Two outputs naming one file.
  const auto r = runCli("centerline " + q(dir / "tube.nrrd") + " " + kTubeEnds + " --skeleton " +
                        q(dir / "x.nrrd") + " -o " + q(dir / "x.nrrd"));
  EXPECT_EQ(r.code, 2) << r.err;
}

TEST(HardeningCli, AnOutputThatWouldReplaceTheInputsDataFileIsRefused) {
  // The case: scan.nhdr reads scan.raw; writing scan.mhd would write scan.raw.
  const auto dir = viren::test::scratchDir("hard_detached");
  ASSERT_EQ(runCli("phantom head --size 32,32,20 -o " + q(dir / "x.nrrd")).code, 0);
  viren::io::NrrdWriter(false).write(
      viren::io::NrrdReader().read((dir / "x.nrrd").string(), viren::nullProgress().range()),
      (dir / "scan.nhdr").string(), viren::nullProgress().range());
  ASSERT_TRUE(fs::exists(dir / "scan.raw"));
  const std::string raw = slurp(dir / "scan.raw");
  for (const std::string& c :
       {"segment " + q(dir / "scan.nhdr") + " --seed 0,0,0 --lower -2000 --upper 3000 -o " +
            q(dir / "scan.mhd"),
        "convert " + q(dir / "scan.nhdr") + " " + q(dir / "scan.mhd"),
        "enhance " + q(dir / "scan.nhdr") + " --filter median -o " + q(dir / "scan.mhd")}) {
    const auto r = runCli(c);
    EXPECT_EQ(r.code, 2) << c << "\n" << r.err;
    EXPECT_NE(r.err.find("scan.raw"), std::string::npos) << r.err;
  }
  EXPECT_EQ(slurp(dir / "scan.raw"), raw);
  EXPECT_FALSE(fs::exists(dir / "scan.mhd"));
  // Another name is fine.
  EXPECT_EQ(runCli("convert " + q(dir / "scan.nhdr") + " " + q(dir / "copy.mhd")).code, 0);
}

// ---- data files outside the header's folder ------------------------------------------------

TEST(HardeningCli, DetachedDataOutsideTheHeadersFolderNeedsPermission) {
  const auto dir = viren::test::scratchDir("hard_external");
  fs::create_directories(dir / "study");
  fs::create_directories(dir / "elsewhere");
  std::ofstream(dir / "elsewhere" / "secret.raw", std::ios::binary) << std::string(64, 'S');
  std::ofstream(dir / "study" / "inside.raw", std::ios::binary) << std::string(64, 'I');
  fs::create_symlink(dir / "elsewhere" / "secret.raw", dir / "study" / "link.raw");
  auto nrrd = [&](const std::string& name, const std::string& dataFile) {
    std::ofstream(dir / "study" / name)
        << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\ndata file: "
        << dataFile << "\n";
    return dir / "study" / name;
  };
  const fs::path relative = nrrd("rel.nhdr", "../elsewhere/secret.raw");
  const fs::path absolute = nrrd("abs.nhdr", (dir / "elsewhere" / "secret.raw").string());
  const fs::path viaLink = nrrd("link.nhdr", "link.raw");
  const fs::path inside = nrrd("ok.nhdr", "inside.raw");
  std::ofstream(dir / "study" / "abs.mhd")
      << "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\n"
         "ElementDataFile = "
      << (dir / "elsewhere" / "secret.raw").string() << "\n";
  for (const fs::path& h : {relative, absolute, viaLink, dir / "study" / "abs.mhd"}) {
    const auto r = runCli("convert " + q(h) + " " + q(dir / "out.nrrd"));
    EXPECT_EQ(r.code, 2) << h << "\n" << r.err;
    EXPECT_NE(r.err.find("--allow-external-data"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.nrrd"));
    const auto allowed = runCli("--allow-external-data info " + q(h));
    EXPECT_EQ(allowed.code, 0) << h << "\n" << allowed.err;
  }
  EXPECT_EQ(runCli("info " + q(inside)).code, 0);
}

// ---- full disk and read-only folder ----------------------------------------------------------

TEST(HardeningCli, FullDiskFailsEveryWriterAndKeepsWhatWasThere) {
  viren::test::SmallDisk disk("cli_full", 8192, false, "keep.txt", "keep");
  VIREN_REQUIRE_DISK(disk);
  const auto dir = viren::test::scratchDir("hard_full_in");
  ASSERT_EQ(runCli("phantom head --size 64,64,40 --noise 20 -o " + q(dir / "ct.nrrd")).code, 0);
  writeTube(dir / "tube.nrrd");
  const std::string ct = q(dir / "ct.nrrd"), tube = q(dir / "tube.nrrd");
  auto out = [&](const std::string& name) { return q(disk.path(name)); };
  std::ofstream{disk.path("ct.nii.gz")}.close();  // cannot hold anything more: an empty old output
  const std::vector<std::string> cases = {
      "convert " + ct + " " + out("ct.nrrd"),
      "convert " + ct + " " + out("ct.nhdr"),
      "convert " + ct + " " + out("ct.nii.gz"),
      "convert " + ct + " " + out("ct.mha"),
      "convert " + ct + " " + out("ct.vti"),
      "phantom head --size 64,64,40 -o " + out("ph.nrrd"),
      "segment " + ct + " --seed 0,0,0 --lower -2000 --upper 3000 --max-distance 25 -o " +
          out("m.seg.nrrd"),
      "enhance " + ct + " --filter median -o " + out("e.nrrd"),
      "skeleton " + tube + " --no-prune -o " + out("s.mhd"),  // raw data: 34 KB
      "centerline " + tube + " " + kTubeEnds + " --step-mm 0.1 -o " + out("p.json"),
      "surface " + tube + " -o " + out("t.stl"),
      "surface " + tube + " -o " + out("t.obj"),
      "surface " + tube + " -o " + out("t.ply"),
      "surface " + tube + " -o " + out("t.vtp"),
  };
  for (const auto& c : cases) {
    const auto r = runCli(c);
    EXPECT_EQ(r.code, 2) << c << "\n" << r.out << r.err;  // a message and exit 2: no crash
    EXPECT_NE(r.err.find("No space left"), std::string::npos) << c << "\n" << r.err;
  }
  EXPECT_EQ(slurp(disk.path("keep.txt")), "keep");
  EXPECT_TRUE(fs::exists(disk.path("ct.nii.gz")));
  EXPECT_EQ(disk.fileCount(), 2u);  // no partial outputs, no temporary files
}

TEST(HardeningCli, ReadOnlyFolderGivesTheReason) {
  viren::test::SmallDisk disk("cli_ro", 1 << 20, true, "old.nrrd", "old");
  VIREN_REQUIRE_DISK(disk);
  const auto dir = viren::test::scratchDir("hard_ro_in");
  ASSERT_EQ(runCli("phantom head --size 16,16,8 -o " + q(dir / "ct.nrrd")).code, 0);
  const auto r = runCli("convert " + q(dir / "ct.nrrd") + " " + q(disk.path("old.nrrd")));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("Read-only"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(disk.path("old.nrrd")), "old");
}

// ---- decompression bombs and the memory of a read -------------------------------------------

TEST(HardeningCli, BombsAreRefusedInLittleMemory) {
  const auto dir = viren::test::scratchDir("hard_bombs");
  const std::string zeros(4 << 20, '\0');
  const std::string gz = viren::io::gzipMembers(zeros, 6);
  // 1. gzip NRRD whose byte skip inflates 3 GB before the voxels.
  std::ofstream(dir / "skip.nrrd", std::ios::binary)
      << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 8 8 8\nencoding: gzip\nbyte skip: "
         "3000000000\n\n"
      << gz;
  // 2. gzip NRRD declaring 8 GB (int64 voxels, so under the voxel-count limit) that a few KB of
  //    gzip cannot hold.
  std::ofstream(dir / "big.nrrd", std::ios::binary)
      << "NRRD0004\ntype: int64\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\n\n"
      << gz;
  // 3. .nii.gz whose vox_offset is 1.5 GB.
  {
    std::string hdr(352, '\0');
    auto put = [&](std::size_t off, auto v) { std::memcpy(hdr.data() + off, &v, sizeof v); };
    put(0, std::int32_t{348});
    put(40, std::int16_t{3});
    for (int i = 1; i <= 3; ++i) put(40 + 2 * i, std::int16_t{8});
    for (int i = 4; i < 8; ++i) put(40 + 2 * i, std::int16_t{1});
    put(70, std::int16_t{2});  // uint8
    put(72, std::int16_t{8});
    for (int i = 0; i < 4; ++i) put(76 + 4 * i, 1.0f);
    put(108, 1.5e9f);
    std::memcpy(hdr.data() + 344, "n+1\0", 4);
    std::ofstream(dir / "offset.nii.gz", std::ios::binary)
        << viren::io::gzipMembers(hdr + zeros, 6);
  }
  for (const char* name : {"skip.nrrd", "big.nrrd", "offset.nii.gz"}) {
    const Measured m = runMeasured("info " + q(dir / name));
    EXPECT_EQ(m.code, 2) << name << "\n" << m.err;
    if (kPeakMemoryMeaningful) {
      EXPECT_LT(m.maxRssKb, 150 * 1024) << name;
    }
    std::cout << "[ bomb ] " << name << " (" << fs::file_size(dir / name) / 1024 << " KB): exit "
              << m.code << ", peak " << m.maxRssKb / 1024
              << " MB: " << m.err.substr(0, m.err.find('\n')) << "\n";
  }
}

TEST(HardeningCli, GzipReadsPeakAtTheVolumePlusAFixedBuffer) {
  if (!kPeakMemoryMeaningful) GTEST_SKIP() << "peak memory is not the readers' under ASan";
  const auto dir = viren::test::scratchDir("hard_memory");
  long volumeKb = 0;
  {  // freed before measuring: a forked child starts with the test's resident memory
    viren::ImageGeometry g;
    g.dimensions = {512, 512, 256};  // 128 MB of int16
    viren::Volume v(g, viren::ScalarType::Int16);
    auto* p = v.dataAs<std::int16_t>();
    for (std::int64_t i = 0; i < g.voxelCount(); ++i)
      p[i] = static_cast<std::int16_t>((i % 512) * 3 - 1000 + (i * 2654435761u >> 28));
    viren::io::NrrdWriter().write(v, (dir / "ours.nrrd").string(), viren::nullProgress().range());
    // The same voxels as one zlib gzip member, as ITK, 3D Slicer and teem write them.
    const std::string header = viren::io::NrrdWriter::header(v, true, "");
    std::ofstream(dir / "theirs.nrrd", std::ios::binary)
        << header << gzipZlib(std::string(static_cast<const char*>(v.data()), v.byteSize()));
    volumeKb = static_cast<long>(v.byteSize() / 1024);
  }
  writeTube(dir / "tiny.nrrd");
  const long base = runMeasured("info " + q(dir / "tiny.nrrd")).maxRssKb;
  for (const char* name : {"ours.nrrd", "theirs.nrrd"}) {
    const Measured m = runMeasured("info " + q(dir / name));
    ASSERT_EQ(m.code, 0) << m.err;
    const double ratio = static_cast<double>(m.maxRssKb - base) / volumeKb;
    std::cout << "[ memory ] " << name << ": peak " << m.maxRssKb / 1024 << " MB, "
              << "baseline " << base / 1024 << " MB, volume " << volumeKb / 1024
              << " MB: (peak - baseline) / volume = " << ratio << "\n";
    EXPECT_LE(ratio, 1.1) << name;
  }
}

TEST(HardeningCli, InterruptedWritesLeaveNoTemporaryFiles) {
  // SIGTERM (or Ctrl-C) cancels the command like a Cancel button: the write unwinds, its
  // temporary file is removed, the exit code is 128 + the signal.
  const auto dir = viren::test::scratchDir("hard_signal");
  {
    viren::ImageGeometry g;
    g.dimensions = {512, 512, 256};
    viren::Volume v(g, viren::ScalarType::Int16);
    auto* p = v.dataAs<std::int16_t>();
    for (std::int64_t i = 0; i < g.voxelCount(); ++i)
      p[i] = static_cast<std::int16_t>((i * 2654435761u) >> 20);
    viren::io::NrrdWriter(false).write(v, (dir / "big.nhdr").string(),
                                       viren::nullProgress().range());
  }
  int interrupted = 0;
  for (int delayMs : {150, 300, 450}) {
    const std::string out = (dir / "out.nii.gz").string();
    const pid_t pid = fork();
    if (pid == 0) {
      execl(viren::test::cliPath().c_str(), "viren-cli", "convert", (dir / "big.nhdr").c_str(),
            out.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    usleep(delayMs * 1000);
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal instead of unwinding";
    const int code = WEXITSTATUS(status);
    EXPECT_TRUE(code == 0 || code == 128 + SIGTERM) << code;
    interrupted += code == 128 + SIGTERM;
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_NE(e.path().filename().string().rfind(".viren-", 0), 0u) << e.path();
    fs::remove(out);
  }
  std::cout << "[ signal ] " << interrupted << " of 3 conversions interrupted, none left a "
            << "temporary file\n";
}

TEST(HardeningCli, RescaledReadsPeakAtTheConvertedVolumePlusAFixedBuffer) {
  if (!kPeakMemoryMeaningful) GTEST_SKIP() << "peak memory is not the readers' under ASan";
  // NIfTI with a rescale: uint16 with intercept -1024 becomes int16 (the type depends on the
  // values: a range pass, then the conversion), int16 with slope 0.5 becomes float32. Raw and
  // gzip (one zlib member, as other tools write .nii.gz).
  const auto dir = viren::test::scratchDir("hard_rescale");
  struct Case {
    std::string name;
    viren::ScalarType stored;
    float slope, intercept;
    int targetBytes;
  };
  const std::vector<Case> cases = {{"u16_minus1024", viren::ScalarType::UInt16, 1.0f, -1024.0f, 2},
                                   {"i16_half", viren::ScalarType::Int16, 0.5f, 0.0f, 4}};
  long voxels = 0;
  for (const Case& c : cases) {
    viren::ImageGeometry g;
    g.dimensions = {512, 512, 192};
    viren::Volume v(g, c.stored);
    voxels = static_cast<long>(g.voxelCount());
    auto* p = static_cast<std::uint16_t*>(v.data());
    for (std::int64_t i = 0; i < g.voxelCount(); ++i)
      p[i] = static_cast<std::uint16_t>(1000 + (i % 512) * 4 + (i * 2654435761u) % 7);
    std::string bytes = viren::io::NiftiWriter::encode(v);
    std::memcpy(bytes.data() + 112, &c.slope, 4);
    std::memcpy(bytes.data() + 116, &c.intercept, 4);
    std::ofstream(dir / (c.name + ".nii"), std::ios::binary) << bytes;
    std::ofstream(dir / (c.name + ".nii.gz"), std::ios::binary)
        << viren::test::zlibDeflate(bytes, true, 1);
  }
  writeTube(dir / "tiny.nrrd");
  const long base = runMeasured("info " + q(dir / "tiny.nrrd")).maxRssKb;
  for (const Case& c : cases)
    for (const char* ext : {".nii", ".nii.gz"}) {
      const std::string f = c.name + ext;
      const Measured m = runMeasured("info " + q(dir / f));
      ASSERT_EQ(m.code, 0) << f << "\n" << m.err;
      const double volumeKb = static_cast<double>(voxels) * c.targetBytes / 1024.0;
      const double ratio = (m.maxRssKb - base) / volumeKb;
      std::cout << "[ memory ] " << f << ": peak " << m.maxRssKb / 1024 << " MB, converted volume "
                << static_cast<long>(volumeKb / 1024)
                << " MB: (peak - baseline) / volume = " << ratio << "\n";
      // 1.1 x the volume plus the fixed buffers (8 MB of conversion, 4 MB of input, zlib's).
      EXPECT_LE(m.maxRssKb - base, 1.1 * volumeKb + 16 * 1024) << f;
    }
}
