// Streaming gzip: VirEn's own members (libdeflate, both cores), other gzip and zlib streams
// (zlib), skips, truncation, corruption and the bomb limits of the readers.
#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "SmallDisk.h"
#include "TestData.h"
#include "ZlibStream.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"
#include "viren/io/ByteSource.h"
#include "viren/io/GzipStream.h"
#include "viren/io/HeaderText.h"
#include "viren/io/Inflate.h"
#include "viren/io/MetaImageFormat.h"
#include "viren/io/NiftiFormat.h"
#include "viren/io/NrrdFormat.h"
#include "viren/io/RawVoxels.h"

using namespace viren;
using namespace viren::io;
namespace fs = std::filesystem;

namespace {

/// CT-like bytes: smooth values with noise, so that compression is neither trivial nor absent.
std::string sampleData(std::size_t n, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (std::size_t i = 0; i < n; ++i)
    s[i] = static_cast<char>((i / 7 % 50) + (rng() % 4 == 0 ? rng() % 20 : 0));
  return s;
}

/// A single-member gzip (or zlib) stream as other tools write it: zlib's deflate.
std::string zlibStream(const std::string& data, bool gzip, int level = 6) {
  return test::zlibDeflate(data, gzip, level);
}

std::string inflateAll(const std::string& compressed, std::uint64_t n, std::size_t piece,
                       std::uint64_t* fast = nullptr) {
  auto src = ByteSource::fromMemory(std::make_shared<std::string>(compressed));
  InflateStream z(*src, 0, src->size(), "test data");
  std::string out(n, '\0');
  std::uint64_t got = 0;
  while (got < n) {
    const std::uint64_t k = z.read(out.data() + got, std::min<std::uint64_t>(piece, n - got));
    if (k == 0) break;
    got += k;
  }
  out.resize(got);
  if (fast) *fast = z.fastMembers();
  return out;
}

}  // namespace

TEST(GzipStream, OwnMembersRoundTripThroughLibdeflate) {
  const std::string data = sampleData(5'300'000);
  const std::string gz = gzipMembers(data);
  std::uint64_t fast = 0;
  EXPECT_EQ(inflateAll(gz, data.size(), data.size(), &fast), data);
  EXPECT_EQ(fast, 6u);  // 5.3 MB in 1 MiB members
  // Pieces that cut members anywhere.
  EXPECT_EQ(inflateAll(gz, data.size(), 999'983), data);
  EXPECT_EQ(inflateAll(gz, data.size(), 4097), data);
  // Every gzip reader reads the members as one stream (zlib's gzip decoding with concatenation).
  EXPECT_EQ(inflateExactly(gz, data.size(), "zlib check"), data);
}

TEST(GzipStream, OtherGzipAndZlibStreamsGoThroughZlib) {
  const std::string data = sampleData(3'000'000, 2);
  for (bool gzip : {true, false}) {
    std::uint64_t fast = 1;
    EXPECT_EQ(inflateAll(zlibStream(data, gzip), data.size(), 1'000'003, &fast), data);
    EXPECT_EQ(fast, 0u);
  }
  // Mixed concatenation: ours, another tool's, ours.
  const std::string a = sampleData(1'500'000, 3), b = sampleData(700'000, 4), c = sampleData(10, 5);
  const std::string mixed = gzipMembers(a) + zlibStream(b, true) + gzipMembers(c);
  EXPECT_EQ(inflateAll(mixed, a.size() + b.size() + c.size(), 65536), a + b + c);
}

TEST(GzipStream, SkipDropsBytesThroughAFixedBuffer) {
  const std::string data = sampleData(4'000'000, 6);
  for (const std::string& gz : {gzipMembers(data), zlibStream(data, true)}) {
    auto src = ByteSource::fromMemory(std::make_shared<std::string>(gz));
    InflateStream z(*src, 0, src->size(), "test");
    EXPECT_EQ(z.skip(3'000'001), 3'000'001u);
    std::string rest(data.size() - 3'000'001, '\0');
    z.readExactly(rest.data(), rest.size());
    EXPECT_EQ(rest, data.substr(3'000'001));
    EXPECT_LE(z.peakBufferBytes(), 8u << 20);
  }
}

TEST(GzipStream, TruncatedAndCorruptDataAreErrors) {
  const std::string data = sampleData(2'500'000, 7);
  for (const std::string& gz : {gzipMembers(data), zlibStream(data, true)}) {
    const std::string cut = gz.substr(0, gz.size() - 5000);
    auto src = ByteSource::fromMemory(std::make_shared<std::string>(cut));
    InflateStream z(*src, 0, src->size(), "cut data");
    std::string out(data.size(), '\0');
    try {
      z.readExactly(out.data(), out.size());
      FAIL() << "truncated stream read fully";
    } catch (const IoError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(m.find("ends after") != std::string::npos ||
                  m.find("truncated") != std::string::npos)
          << m;
    }
    std::string bad = gz;
    bad[bad.size() / 2] ^= 0x55;
    bad[bad.size() / 2 + 1] ^= 0x33;
    auto src2 = ByteSource::fromMemory(std::make_shared<std::string>(bad));
    InflateStream z2(*src2, 0, src2->size(), "bad data");
    EXPECT_THROW(
        {
          z2.readExactly(out.data(), out.size());
          z2.checkTrailer();  // what the readers do after the voxels
        },
        IoError);
  }
}

TEST(GzipStream, MemberWriterStreamsToAnAtomicFile) {
  const auto dir = test::scratchDir("gzip_writer");
  const std::string data = sampleData(7'777'777, 8);
  {
    AtomicFile f((dir / "x.gz").string());
    GzipMemberWriter w(f);
    for (std::size_t pos = 0; pos < data.size(); pos += 333'333)
      w.write(data.data() + pos, std::min<std::size_t>(333'333, data.size() - pos));
    w.finish();
    f.commit();
  }
  const std::string gz = test::slurp(dir / "x.gz");
  std::uint64_t fast = 0;
  EXPECT_EQ(inflateAll(gz, data.size(), data.size(), &fast), data);
  EXPECT_EQ(fast, 8u);
}

// ---- the readers' limits (decompression bombs) ---------------------------------------------

TEST(GzipBombs, NrrdByteSkipBeyondTheLimitIsRefusedBeforeInflating) {
  const std::string zeros(1 << 20, '\0');
  const std::string header =
      "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: gzip\nbyte skip: "
      "8000000000\n\n";
  try {
    NrrdReader::readFromBuffer(header + gzipMembers(zeros), "");
    FAIL() << "an 8 GB byte skip was accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("skip"), std::string::npos) << e.what();
  }
  // A small skip is streamed and dropped: the voxels after it are read.
  std::string payload(100, '\x07');
  payload += std::string(64, '\x09');
  const Volume v = NrrdReader::readFromBuffer(
      "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: gzip\nbyte skip: 100\n\n" +
          gzipMembers(payload),
      "");
  EXPECT_EQ(v.dataAs<std::uint8_t>()[0], 9);
  EXPECT_EQ(v.dataAs<std::uint8_t>()[63], 9);
}

TEST(GzipBombs, DeclaredSizesTheCompressedDataCannotHoldAreRefused) {
  // 1 GB declared, 1 KB of gzip: deflate cannot expand that far.
  const std::string header =
      "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\n\n";
  try {
    NrrdReader::readFromBuffer(header + gzipMembers(std::string(1000, 'a')), "");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot hold"), std::string::npos) << e.what();
  }
}

TEST(GzipBombs, NiftiGzipVoxOffsetBeyondTheLimitIsRefused) {
  ImageGeometry g;
  g.dimensions = {4, 4, 4};
  Volume v(g, ScalarType::Int16);
  std::string bytes = NiftiWriter::encode(v);
  const float offset = 2.0e9f;  // vox_offset
  std::memcpy(bytes.data() + 108, &offset, 4);
  bytes += std::string(1 << 20, '\0');
  try {
    NiftiReader::readFromBuffer(gzipMembers(bytes), "");
    FAIL() << "a 2 GB vox_offset in a .nii.gz was accepted";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_TRUE(m.find("skip") != std::string::npos || m.find("cannot hold") != std::string::npos)
        << m;
  }
}

// ---- writers: streamed gzip, readable back, every format ------------------------------------

TEST(GzipWriters, EveryFormatRoundTripsAndListsItsFiles) {
  const auto dir = test::scratchDir("gzip_formats");
  ImageGeometry g;
  g.dimensions = {97, 61, 43};
  g.spacing = {0.7, 0.8, 1.3};
  g.origin = {-10, 20, 30};
  Volume v(g, ScalarType::Int16);
  auto* p = v.dataAs<std::int16_t>();
  for (std::int64_t i = 0; i < g.voxelCount(); ++i)
    p[i] = static_cast<std::int16_t>(i % 3001 - 1000);
  struct Case {
    std::string name;
    std::size_t files;
  };
  const NrrdWriter nrrd;
  const NiftiWriter nifti;
  const MetaImageWriter meta;
  EXPECT_EQ(nrrd.filesWritten((dir / "a.nhdr").string()).size(), 2u);
  EXPECT_EQ(fs::path(nrrd.filesWritten((dir / "a.nhdr").string())[1]).filename(), "a.raw.gz");
  EXPECT_EQ(fs::path(meta.filesWritten((dir / "a.mhd").string())[1]).filename(), "a.raw");
  EXPECT_EQ(nrrd.filesWritten((dir / "a.nrrd").string()).size(), 1u);
  auto check = [&](const Volume& r) {
    ASSERT_EQ(r.geometry().dimensions, g.dimensions);
    EXPECT_EQ(std::memcmp(r.data(), v.data(), v.byteSize()), 0);
  };
  nrrd.write(v, (dir / "a.nrrd").string(), nullProgress().range());
  check(NrrdReader().read((dir / "a.nrrd").string(), nullProgress().range()));
  nrrd.write(v, (dir / "a.nhdr").string(), nullProgress().range());
  const Volume nh = NrrdReader().read((dir / "a.nhdr").string(), nullProgress().range());
  check(nh);
  EXPECT_EQ(nh.metadata().sourceFiles.size(), 2u);  // header and data file
  nifti.write(v, (dir / "a.nii.gz").string(), nullProgress().range());
  check(NiftiReader().read((dir / "a.nii.gz").string(), nullProgress().range()));
  nifti.write(v, (dir / "a.nii").string(), nullProgress().range());
  check(NiftiReader().read((dir / "a.nii").string(), nullProgress().range()));
  meta.write(v, (dir / "a.mha").string(), nullProgress().range());
  check(MetaImageReader().read((dir / "a.mha").string(), nullProgress().range()));
  meta.write(v, (dir / "a.mhd").string(), nullProgress().range());
  const Volume mh = MetaImageReader().read((dir / "a.mhd").string(), nullProgress().range());
  check(mh);
  EXPECT_EQ(mh.metadata().sourceFiles.size(), 2u);
  // Nothing but the outputs in the folder: no temporary files left.
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string()[0] == '.';
  EXPECT_EQ(n, 0u);
}

TEST(GzipWriters, FullDiskLeavesExistingFilesAndNoPartialOnes) {
  test::SmallDisk disk("gzip_full", 256 * 1024);
  VIREN_REQUIRE_DISK(disk);
  ImageGeometry g;
  g.dimensions = {256, 256, 64};
  Volume v(g, ScalarType::Int16);
  auto* p = v.dataAs<std::int16_t>();
  std::mt19937 rng(3);
  for (std::int64_t i = 0; i < g.voxelCount(); ++i) p[i] = static_cast<std::int16_t>(rng() % 4000);
  std::ofstream(disk.path("a.nhdr")) << "old header";
  for (const char* name : {"a.nrrd", "a.nhdr", "a.nii.gz", "a.nii", "a.mha", "a.mhd"}) {
    const std::string path = disk.path(name).string();
    auto write = [&] {
      if (io::hasExtension(path, ".nrrd") || io::hasExtension(path, ".nhdr"))
        NrrdWriter().write(v, path, nullProgress().range());
      else if (io::hasExtension(path, ".mha") || io::hasExtension(path, ".mhd"))
        MetaImageWriter().write(v, path, nullProgress().range());
      else
        NiftiWriter().write(v, path, nullProgress().range());
    };
    try {
      write();
      FAIL() << name << ": 8 MB written to a 256 KB disk";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(test::slurp(disk.path("a.nhdr")), "old header");
  EXPECT_EQ(disk.fileCount(), 1u);
}

TEST(GzipStream, ACorruptOrTruncatedTrailerIsAnErrorEvenPastTheDeclaredSize) {
  // 64 voxels declared; the stream holds 64 + 5000 bytes (more than declared) and its CRC is
  // broken, or its trailer is cut off: both used to read with success.
  std::string payload(64 + 5000, '\0');
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<char>(i * 7);
  const std::string header =
      "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: gzip\n\n";
  std::string good = test::zlibDeflate(payload, true);
  EXPECT_NO_THROW(NrrdReader::readFromBuffer(header + good, ""));
  std::string badCrc = good;
  badCrc[badCrc.size() - 6] ^= 0x40;
  EXPECT_THROW(NrrdReader::readFromBuffer(header + badCrc, ""), IoError);
  const std::string cut = good.substr(0, good.size() - 5);
  try {
    NrrdReader::readFromBuffer(header + cut, "");
    FAIL() << "a stream without its trailer was read";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(GzipStream, AVirenMemberWithAWrongSizeFieldIsCorrupt) {
  const std::string data = sampleData(300'000, 9);
  const std::string gz = gzipMembers(data);
  for (std::uint32_t wrong : {10u, 5000u, 0xfffffff0u}) {
    std::string bad = gz;
    std::memcpy(bad.data() + 16, &wrong, 4);  // the 'VZ' subfield's member size
    auto src = ByteSource::fromMemory(std::make_shared<std::string>(bad));
    InflateStream z(*src, 0, src->size(), "bad size");
    std::string out(data.size(), '\0');
    EXPECT_THROW(z.readExactly(out.data(), out.size()), IoError) << wrong;
  }
}
