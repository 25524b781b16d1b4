// Corrupt, truncated and hostile session archives: always a clear IoError, never a crash.
#include <gtest/gtest.h>

#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "SessionTestData.h"
#include "SmallDisk.h"
#include "viren/core/Session.h"

namespace fs = std::filesystem;
using namespace viren;
using namespace viren::test;

namespace {

void put(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

std::string readError(const fs::path& p, const Registries& r) {
  try {
    session::readSession(p.string(), r.readers, {}, nullProgress().range());
  } catch (const IoError& e) {
    return e.what();
  }
  return {};
}

std::uint32_t le32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<std::uint8_t>(s[at + i]);
  return v;
}
void setLe32(std::string& s, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

// A valid session of every item type, its bytes.
std::string validSession(const fs::path& dir, const Registries& r) {
  Study study;
  fullStudy(study, writtenVolume(r, dir / "ct.nrrd"));
  session::writeSession(session::snapshotOf(study), (dir / "ok.viren").string(), r.writers, {},
                        nullProgress().range());
  return slurp(dir / "ok.viren");
}

// The offset of the central directory entry of `name`.
std::size_t centralEntry(const std::string& zip, const std::string& name) {
  const std::string sig("PK\x01\x02", 4);
  for (std::size_t p = zip.find(sig); p != std::string::npos; p = zip.find(sig, p + 1))
    if (zip.compare(p + 46, name.size(), name) == 0) return p;
  return std::string::npos;
}

}  // namespace

TEST(SessionCorrupt, NotAZipNoManifestAndMissingFile) {
  const fs::path dir = scratchDir("session_notzip");
  Registries r;
  put(dir / "text.viren", "this is not a zip archive at all, just text");
  EXPECT_NE(readError(dir / "text.viren", r).find("not a session file"), std::string::npos);
  EXPECT_FALSE(session::isSessionFile((dir / "text.viren").string()));
  put(dir / "empty.viren", "");
  EXPECT_NE(readError(dir / "empty.viren", r).find("not a zip"), std::string::npos);
  EXPECT_NE(readError(dir / "none.viren", r).find("no such file"), std::string::npos);
  EXPECT_FALSE(session::isSessionFile((dir / "none.viren").string()));
  EXPECT_FALSE(session::isSessionFile(dir.string()));

  // A zip whose only entry is not the manifest (renamed in both headers).
  std::string zip = validSession(dir, r);
  EXPECT_TRUE(session::isSessionFile((dir / "ok.viren").string()));
  for (std::size_t p = zip.find("manifest.json"); p != std::string::npos;
       p = zip.find("manifest.json", p + 1))
    zip.replace(p, 13, "manifest.text");
  put(dir / "nomanifest.viren", zip);
  EXPECT_NE(readError(dir / "nomanifest.viren", r).find("no manifest.json"), std::string::npos);
}

TEST(SessionCorrupt, HostileEntriesAreRefusedWithAReason) {
  const fs::path dir = scratchDir("session_hostile");
  Registries r;
  const std::string good = validSession(dir, r);

  // An entry name climbing out of the archive.
  {
    std::string zip = good;
    const std::size_t p = centralEntry(zip, "paths/");
    ASSERT_NE(p, std::string::npos);
    zip.replace(p + 46, 6, "../../");
    put(dir / "dotdot.viren", zip);
    EXPECT_NE(readError(dir / "dotdot.viren", r).find(".."), std::string::npos)
        << readError(dir / "dotdot.viren", r);
  }
  // An absurd size: a stored entry whose sizes claim 4 GB - 2.
  {
    std::string zip = good;
    const std::size_t p = centralEntry(zip, "labelmaps/");
    ASSERT_NE(p, std::string::npos);
    setLe32(zip, p + 20, 0xfffffffeu);
    setLe32(zip, p + 24, 0xfffffffeu);
    put(dir / "huge.viren", zip);
    EXPECT_NE(readError(dir / "huge.viren", r).find("outside the data area"), std::string::npos)
        << readError(dir / "huge.viren", r);
  }
  // A deflated entry claiming more than deflate can give.
  {
    std::string zip = good;
    const std::size_t p = centralEntry(zip, "findings/");
    ASSERT_NE(p, std::string::npos);
    zip[p + 10] = 8;
    setLe32(zip, p + 24, 0x7fffffffu);
    put(dir / "bomb.viren", zip);
    EXPECT_NE(readError(dir / "bomb.viren", r).find("impossible size"), std::string::npos)
        << readError(dir / "bomb.viren", r);
  }
  // A flipped data byte: the CRC says so.
  {
    std::string zip = good;
    const std::size_t p = centralEntry(zip, "paths/");
    const std::size_t local = le32(zip, p + 42);
    const std::size_t nameLen = static_cast<std::uint8_t>(zip[local + 26]);
    zip[local + 30 + nameLen + 3] ^= 0x20;
    put(dir / "crc.viren", zip);
    EXPECT_NE(readError(dir / "crc.viren", r).find("CRC mismatch"), std::string::npos)
        << readError(dir / "crc.viren", r);
  }
  // A central directory pointing past the end of the file.
  {
    std::string zip = good;
    setLe32(zip, zip.size() - 6, static_cast<std::uint32_t>(zip.size() + 100));
    put(dir / "cd.viren", zip);
    EXPECT_NE(readError(dir / "cd.viren", r).find("outside the file"), std::string::npos)
        << readError(dir / "cd.viren", r);
  }
}

TEST(SessionCorrupt, RandomTruncationsAndBitFlipsNeverCrash) {
  const fs::path dir = scratchDir("session_fuzz");
  Registries r;
  const std::string good = validSession(dir, r);
  std::mt19937 rng(14);
  int refused = 0, read = 0;
  // Every truncation is refused: the end record is gone or the entries run past it.
  for (int t = 0; t < 60; ++t) {
    const std::size_t len = std::uniform_int_distribution<std::size_t>(0, good.size() - 1)(rng);
    put(dir / "cut.viren", good.substr(0, len));
    EXPECT_FALSE(readError(dir / "cut.viren", r).empty()) << "truncated to " << len;
    ++refused;
  }
  // Bit flips: refused with a message or (a flip in a field nothing depends on, such as an
  // entry's time) read; never another exception or a crash.
  for (int t = 0; t < 200; ++t) {
    std::string zip = good;
    const int flips = std::uniform_int_distribution<int>(1, 4)(rng);
    for (int k = 0; k < flips; ++k) {
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, zip.size() - 1)(rng);
      zip[at] = static_cast<char>(zip[at] ^ (1 << std::uniform_int_distribution<int>(0, 7)(rng)));
    }
    put(dir / "flip.viren", zip);
    try {
      session::readSession((dir / "flip.viren").string(), r.readers, {}, nullProgress().range());
      ++read;
    } catch (const IoError& e) {
      EXPECT_GT(std::string(e.what()).size(), 10u);
      ++refused;
    }
  }
  std::printf("[ fuzz     ] %d refused, %d read\n", refused, read);
  EXPECT_GE(refused, 60 + 100);
}
