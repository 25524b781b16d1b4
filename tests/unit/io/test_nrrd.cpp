// NRRD reader and writer: round trips of every type and geometry, hand-written headers of the
// variants other tools write, and bad input that must fail with a message, never crash.
#include <gtest/gtest.h>

#include "IoTestHelpers.h"
#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/io/ByteSource.h"
#include "viren/io/HeaderText.h"
#include "viren/io/Inflate.h"
#include "viren/io/NrrdFormat.h"
#include "viren/io/RawVoxels.h"

using namespace viren;
using namespace viren::io;
namespace fs = std::filesystem;

namespace {

using test::kVoxels8;

Volume readPath(const fs::path& p) { return NrrdReader().read(p.string(), nullProgress().range()); }

Volume readText(const std::string& bytes, const std::string& baseDir = {}) {
  return NrrdReader::readFromBuffer(bytes, baseDir);
}

std::string errorOf(const std::string& bytes, const std::string& baseDir = {}) {
  return test::errorMessageOf([&] { readText(bytes, baseDir); });
}

/// A minimal raw 2x2x2 header with attached data.
std::string header8(const std::string& extra, const std::string& type = "uchar") {
  return "NRRD0004\ntype: " + type + "\ndimension: 3\nsizes: 2 2 2\n" + extra + "\n\n";
}

/// A raw 2x2x2 uchar file in `space` with its geometry `fields` (each line ending in "\n"),
/// followed by kVoxels8.
std::string spaceFile8(const std::string& space, const std::string& fields,
                       const std::string& magic = "NRRD0004") {
  return magic + "\ntype: uchar\ndimension: 3\nspace: " + space + "\nsizes: 2 2 2\n" + fields +
         "encoding: raw\n\n" + kVoxels8;
}

}  // namespace

class NrrdRoundTrip : public ::testing::TestWithParam<std::tuple<ScalarType, bool, bool>> {};

TEST_P(NrrdRoundTrip, VoxelsAndGeometryIdentical) {
  const auto [type, compress, detached] = GetParam();
  const auto dir = test::scratchDir("nrrd_rt");
  for (const ImageGeometry& g : test::roundTripGeometries()) {
    Volume v = test::makePatternVolume(g, type);
    v.metadata().seriesDescription = "round trip\nsecond line";
    const fs::path p = dir / (detached ? "v.nhdr" : "v.nrrd");
    NrrdWriter(compress).write(v, p.string(), nullProgress().range());
    if (detached) {
      EXPECT_TRUE(fs::exists(dir / (compress ? "v.raw.gz" : "v.raw")));
    }
    const Volume r = readPath(p);
    test::expectSameVoxels(v, r);
    test::expectSameGeometry(g, r.geometry(), 1e-12, 1e-9);
    EXPECT_EQ(r.metadata().sourceFormat, "NRRD");
    EXPECT_EQ(r.metadata().sourcePath, p.string());
    EXPECT_EQ(r.metadata().seriesDescription, "round trip second line");
  }
}

INSTANTIATE_TEST_SUITE_P(AllTypes, NrrdRoundTrip,
                         ::testing::Combine(::testing::ValuesIn(test::allScalarTypes()),
                                            ::testing::Bool(), ::testing::Bool()));

TEST(Nrrd, WriterHeaderIsWhatSlicerReads) {
  Volume v = test::makePatternVolume(test::obliqueMirroredGeometry(), ScalarType::Int16);
  const std::string h = NrrdWriter::header(v, true, "");
  for (const char* line :
       {"NRRD0004\n", "type: short\n", "dimension: 3\n", "space: left-posterior-superior\n",
        "sizes: 7 5 4\n", "kinds: domain domain domain\n", "endian: little\n", "encoding: gzip\n",
        "space origin: (-120.5,33.25,-402.75)\n"})
    EXPECT_NE(h.find(line), std::string::npos) << line;
  EXPECT_EQ(h.substr(h.size() - 2), "\n\n");
  // Mirrored x axis: the first direction vector points to -x.
  EXPECT_NE(h.find("space directions: (-0.606217782649107"), std::string::npos) << h;
}

TEST(Nrrd, AnisotropicWorldPositions) {
  Volume v = test::makePatternVolume(test::anisotropicGeometry(), ScalarType::Int16);
  const auto dir = test::scratchDir("nrrd_aniso");
  NrrdWriter().write(v, (dir / "a.nrrd").string(), nullProgress().range());
  const Volume r = readPath(dir / "a.nrrd");
  test::expectWorld(r.geometry(), {1, 2, 3}, {-120.5 + 0.7, 33.25 + 1.4, -402.75 + 3.75}, 1e-9);
}

TEST(Nrrd, RasSpaceIsConvertedToLps) {
  const std::string h = spaceFile8(
      "right-anterior-superior",
      "space directions: (0.5,0,0) (0,0.5,0) (0,0,2)\nspace origin: (10,20,30)\n", "NRRD0005");
  const Volume v = readText(h);
  const ImageGeometry& g = v.geometry();
  EXPECT_EQ(g.spacing, (Vec3{0.5, 0.5, 2}));
  EXPECT_EQ(g.direction, (Mat3{-1, 0, 0, 0, -1, 0, 0, 0, 1}));
  test::expectWorld(g, {0, 0, 0}, {-10, -20, 30});
  test::expectWorld(g, {1, 1, 1}, {-10.5, -20.5, 32});
  EXPECT_EQ(v.valueAt(1, 1, 1), 7);
}

TEST(Nrrd, MirroredDirectionsKeepTheirSign) {
  // The case VTK's reader gets wrong (docs/pitfalls.md).
  const std::string h =
      spaceFile8("left-posterior-superior",
                 "space directions: (-0.88,0,0) (0,-0.88,0) (0,0,1.5)\nspace origin: (1,2,3)\n");
  const ImageGeometry g = readText(h).geometry();
  EXPECT_NEAR(g.spacing[0], 0.88, 1e-12);
  EXPECT_NEAR(g.spacing[2], 1.5, 1e-12);
  EXPECT_EQ(g.direction, (Mat3{-1, 0, 0, 0, -1, 0, 0, 0, 1}));
  test::expectWorld(g, {1, 1, 1}, {1 - 0.88, 2 - 0.88, 4.5});
}

TEST(Nrrd, LasSpace) {
  const std::string h =
      spaceFile8("LAS", "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (1,2,3)\n");
  const ImageGeometry g = readText(h).geometry();
  test::expectWorld(g, {0, 0, 0}, {1, -2, 3});
  test::expectWorld(g, {0, 1, 0}, {1, -3, 3});
}

TEST(Nrrd, ObliqueSpaceDirections) {
  // 90-degree rotation about z with spacing (2, 3, 4).
  const std::string h =
      spaceFile8("left-posterior-superior", "space directions: (0, 2, 0) (-3, 0,0) ( 0,0,4)\n");
  const ImageGeometry g = readText(h).geometry();
  EXPECT_EQ(g.spacing, (Vec3{2, 3, 4}));
  test::expectWorld(g, {1, 1, 1}, {-3, 2, 4});
}

TEST(Nrrd, BigEndianShortRaw) {
  const std::string h =
      "NRRD0004\ntype: signed short\ndimension: 3\nsizes: 2 2 1\nendian: big\nencoding: raw\n\n" +
      test::bigEndian16({-1024, 1, 300, 3071});
  const Volume v = readText(h);
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  EXPECT_EQ(v.valueAt(0, 0, 0), -1024);
  EXPECT_EQ(v.valueAt(0, 1, 0), 300);
  EXPECT_EQ(v.valueAt(1, 1, 0), 3071);
}

TEST(Nrrd, BigEndianFloatGzip) {
  std::string data;
  for (float f : {1.5f, -2.25f}) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    for (int s = 24; s >= 0; s -= 8) data += static_cast<char>((u >> s) & 0xff);
  }
  const std::string h =
      "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 1 1\nendian: big\n"
      "encoding: gz\n\n" +
      gzipCompress(data);
  const Volume v = readText(h);
  EXPECT_EQ(v.scalarType(), ScalarType::Float32);
  EXPECT_EQ(v.valueAt(0, 0, 0), 1.5);
  EXPECT_EQ(v.valueAt(1, 0, 0), -2.25);
}

TEST(Nrrd, TypeSpellings) {
  const std::vector<std::pair<std::string, ScalarType>> spellings = {
      {"uchar", ScalarType::UInt8},
      {"unsigned char", ScalarType::UInt8},
      {"uint8", ScalarType::UInt8},
      {"uint8_t", ScalarType::UInt8},
      {"signed char", ScalarType::Int8},
      {"int8", ScalarType::Int8},
      {"short", ScalarType::Int16},
      {"short int", ScalarType::Int16},
      {"signed short", ScalarType::Int16},
      {"signed short int", ScalarType::Int16},
      {"int16", ScalarType::Int16},
      {"int16_t", ScalarType::Int16},
      {"ushort", ScalarType::UInt16},
      {"unsigned short", ScalarType::UInt16},
      {"unsigned short int", ScalarType::UInt16},
      {"uint16", ScalarType::UInt16},
      {"int", ScalarType::Int32},
      {"signed int", ScalarType::Int32},
      {"int32", ScalarType::Int32},
      {"uint", ScalarType::UInt32},
      {"unsigned int", ScalarType::UInt32},
      {"uint32_t", ScalarType::UInt32},
      {"float", ScalarType::Float32},
      {"double", ScalarType::Float64},
      {"longlong", ScalarType::Int32},
      {"unsigned long long", ScalarType::Int32},
      {"Unsigned  Short", ScalarType::UInt16}};
  for (const auto& [name, expected] : spellings) {
    const int size = name.find("long") != std::string::npos ? 8 : scalarTypeSize(expected);
    const std::string h = header8("endian: little\nencoding: raw", name) +
                          std::string(8 * static_cast<std::size_t>(size), '\0');
    try {
      EXPECT_EQ(readText(h).scalarType(), expected) << name;
    } catch (const IoError& e) {
      ADD_FAILURE() << name << ": " << e.what();
    }
  }
}

TEST(Nrrd, AsciiTextAndHexEncodings) {
  for (const char* enc : {"ascii", "text", "txt"}) {
    const Volume v =
        readText(header8(std::string("encoding: ") + enc, "short") + "-5 4 3\n2 1 0 -1 1000\n");
    EXPECT_EQ(v.valueAt(0, 0, 0), -5) << enc;
    EXPECT_EQ(v.valueAt(1, 1, 1), 1000) << enc;
  }
  const Volume hex = readText(header8("endian: big\nencoding: hex", "ushort") +
                              "0001 0002 00ff\n0100 ffff 0000 1234 abcd\n");
  EXPECT_EQ(hex.valueAt(0, 0, 0), 1);
  EXPECT_EQ(hex.valueAt(1, 1, 0), 256);
  EXPECT_EQ(hex.valueAt(0, 0, 1), 65535);
  EXPECT_EQ(hex.valueAt(1, 1, 1), 0xabcd);
}

TEST(Nrrd, FourDimensionsWithATrivialAxis) {
  const std::string h =
      "NRRD0004\ntype: uchar\ndimension: 4\nspace: left-posterior-superior\nsizes: 1 2 2 2\n"
      "space directions: none (2,0,0) (0,2,0) (0,0,2)\nkinds: list domain domain domain\n"
      "encoding: raw\n\n" +
      kVoxels8;
  const Volume v = readText(h);
  EXPECT_EQ(v.geometry().dimensions, (std::array<std::int64_t, 3>{2, 2, 2}));
  EXPECT_EQ(v.geometry().spacing, (Vec3{2, 2, 2}));
  EXPECT_EQ(v.valueAt(1, 1, 1), 7);
  // Without space directions: a first or last axis of size 1 is dropped.
  EXPECT_EQ(
      readText("NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 2 2 1\nencoding: raw\n\n" + kVoxels8)
          .geometry()
          .dimensions,
      (std::array<std::int64_t, 3>{2, 2, 2}));
  // Three components are refused.
  EXPECT_NE(errorOf("NRRD0004\ntype: uchar\ndimension: 4\nsizes: 3 2 2 2\nencoding: raw\n\n" +
                    kVoxels8 + kVoxels8 + kVoxels8)
                .find("single-component"),
            std::string::npos);
}

TEST(Nrrd, LegacySpacings) {
  const Volume v = readText(header8("spacings: 0.5 nan -2\nencoding: raw") + kVoxels8);
  EXPECT_EQ(v.geometry().spacing, (Vec3{0.5, 1, 2}));
  EXPECT_EQ(v.geometry().direction, (Mat3{1, 0, 0, 0, 1, 0, 0, 0, -1}));
  EXPECT_THROW(readText(header8("spacings: 0 1 1\nencoding: raw") + kVoxels8), IoError);
}

TEST(Nrrd, ByteSkipAndLineSkip) {
  EXPECT_EQ(readText(header8("byte skip: 3\nencoding: raw") + "abc" + kVoxels8).valueAt(1, 0, 0),
            1);
  EXPECT_EQ(
      readText(header8("line skip: 2\nencoding: raw") + "l1\nline 2\n" + kVoxels8).valueAt(1, 1, 1),
      7);
  EXPECT_EQ(
      readText(header8("byte skip: -1\nencoding: raw") + "junk junk" + kVoxels8).valueAt(0, 0, 0),
      0);
  // Byte skip of a compressed encoding applies to the decompressed bytes.
  EXPECT_EQ(readText(header8("byte skip: 2\nencoding: gzip") + gzipCompress("xy" + kVoxels8))
                .valueAt(1, 1, 1),
            7);
  EXPECT_THROW(readText(header8("byte skip: -1\nencoding: gzip") + gzipCompress(kVoxels8)),
               IoError);
  EXPECT_THROW(readText(header8("line skip: 5\nencoding: raw") + "a\n"), IoError);
}

TEST(Nrrd, DetachedHeaderFromBufferAndFile) {
  const auto dir = test::scratchDir("nrrd_detached");
  test::writeAll(dir / "data.raw.gz", gzipCompress(kVoxels8));
  const std::string h = header8("encoding: gzip\ndata file: data.raw.gz");
  EXPECT_EQ(readText(h, dir.string()).valueAt(1, 1, 1), 7);
  test::writeAll(dir / "d.nhdr", h);
  EXPECT_EQ(readPath(dir / "d.nhdr").valueAt(1, 0, 0), 1);
  // From memory without a directory: refused, never read from the working directory.
  EXPECT_NE(errorOf(h).find("cannot be read here"), std::string::npos);
  EXPECT_THROW(readText(header8("encoding: raw\ndata file: missing.raw"), dir.string()), IoError);
  EXPECT_THROW(readText(header8("encoding: raw\ndata file: LIST\na.raw\nb.raw"), dir.string()),
               IoError);
  EXPECT_THROW(readText(header8("encoding: raw\ndata file: s%03d.raw 1 2 1"), dir.string()),
               IoError);
}

TEST(Nrrd, MetadataAndComments) {
  const Volume v = readText(
      "NRRD0004\n# a comment\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n"
      "content: CT chest\nencoding: raw\nmodality:=CT\npatient note:=a:b\n\n" +
      kVoxels8);
  EXPECT_EQ(v.metadata().seriesDescription, "CT chest");
  EXPECT_EQ(v.metadata().modality, "CT");
  EXPECT_EQ(v.metadata().extra.at("patient note"), "a:b");
  EXPECT_EQ(v.metadata().sourceFormat, "NRRD");
}

TEST(Nrrd, CrLfHeader) {
  const std::string h =
      "NRRD0004\r\ntype: uchar\r\ndimension: 3\r\nsizes: 2 2 2\r\nencoding: raw\r\n\r\n" + kVoxels8;
  EXPECT_EQ(readText(h).valueAt(1, 1, 1), 7);
}

TEST(Nrrd, CanRead) {
  const auto dir = test::scratchDir("nrrd_canread");
  test::writeAll(dir / "x.bin", header8("encoding: raw") + kVoxels8);
  test::writeAll(dir / "y.nrrd", "garbage");
  test::writeAll(dir / "z.txt", "garbage");
  NrrdReader r;
  EXPECT_EQ(r.canRead((dir / "x.bin").string()), 2);
  EXPECT_EQ(r.canRead((dir / "y.nrrd").string()), 1);
  EXPECT_EQ(r.canRead((dir / "z.txt").string()), 0);
  EXPECT_EQ(r.canRead((dir / "missing.nhdr").string()), 1);
}

// ---- bad input ----------------------------------------------------------------------------

TEST(NrrdBadInput, TruncatedRawData) {
  const std::string msg = errorOf(
      "NRRD0004\ntype: short\ndimension: 3\nsizes: 64 64 16\nendian: little\n"
      "encoding: raw\n\n" +
      std::string(4000, '\0'));
  EXPECT_NE(msg.find("file is truncated: header declares 131072 bytes of voxel data"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("file holds 4000"), std::string::npos) << msg;
}

TEST(NrrdBadInput, AbsurdSizesFailFastWithoutAllocating) {
  for (const char* enc : {"raw", "gzip", "ascii", "hex"}) {
    const std::string h = std::string("NRRD0004\ntype: short\ndimension: 3\n") +
                          "sizes: 100000 100000 100000\nendian: little\nencoding: " + enc + "\n\n" +
                          std::string(100, '\0');
    ASSERT_LT(h.size(), 200u);
    std::string msg;
    const double ms = test::millisecondsOf([&] { msg = errorOf(h); });
    EXPECT_LT(ms, 1000) << enc;
    EXPECT_NE(msg.find("declares 100000 x 100000 x 100000 voxels"), std::string::npos) << msg;
    EXPECT_NE(msg.find("refusing"), std::string::npos) << msg;
  }
  // Large but allowed sizes with little data: refused because the data are missing.
  for (const char* enc : {"raw", "gzip", "ascii", "hex"}) {
    const std::string h = std::string("NRRD0004\ntype: short\ndimension: 3\n") +
                          "sizes: 1000 1000 1000\nendian: little\nencoding: " + enc + "\n\n" +
                          (std::string(enc) == "gzip" ? gzipCompress("abc") : "12 34");
    const double ms = test::millisecondsOf([&] { EXPECT_THROW(readText(h), IoError); });
    EXPECT_LT(ms, 1000) << enc;
  }
}

TEST(NrrdBadInput, CorruptGzip) {
  std::string z = gzipCompress(test::randomBytes(1000, 7));
  for (std::size_t i = 12; i < z.size(); i += 5) z[i] = static_cast<char>(~z[i]);
  EXPECT_NE(errorOf(header8("encoding: gzip") + z).find("NRRD"), std::string::npos);
  EXPECT_THROW(readText(header8("encoding: gzip") + "not gzip at all"), IoError);
  const std::string good = gzipCompress(test::randomBytes(8, 1));
  EXPECT_THROW(readText(header8("encoding: gzip") + good.substr(0, good.size() - 12)), IoError);
}

TEST(NrrdBadInput, MissingOrWrongFields) {
  const std::string d = kVoxels8;
  EXPECT_NE(errorOf("NRRD0004\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n" + d).find("'type'"),
            std::string::npos);
  EXPECT_NE(
      errorOf("NRRD0004\ntype: uchar\nsizes: 2 2 2\nencoding: raw\n\n" + d).find("'dimension'"),
      std::string::npos);
  EXPECT_NE(errorOf("NRRD0004\ntype: uchar\ndimension: 3\nencoding: raw\n\n" + d).find("'sizes'"),
            std::string::npos);
  EXPECT_NE(errorOf("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n\n" + d).find("encoding"),
            std::string::npos);
  EXPECT_NE(errorOf(header8("encoding: raw", "quaternion") + d).find("unknown type"),
            std::string::npos);
  EXPECT_NE(errorOf(header8("encoding: bzip2") + d).find("bzip2"), std::string::npos);
  EXPECT_NE(errorOf(header8("encoding: zstd") + d).find("unknown encoding"), std::string::npos);
  EXPECT_THROW(readText(header8("endian: middle\nencoding: raw", "short") + d + d), IoError);
  EXPECT_THROW(readText("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2\nencoding: raw\n\n" + d),
               IoError);
  EXPECT_THROW(readText("NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\n\n" + d),
               IoError);
  EXPECT_THROW(readText("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 0 2\nencoding: raw\n\n" + d),
               IoError);
  EXPECT_THROW(readText(header8("space: left-posterior-superior-time\nencoding: raw") + d),
               IoError);
  EXPECT_THROW(
      readText(header8("space: LPS\nspace directions: (1,0,0) (0,1,0)\nencoding: raw") + d),
      IoError);
  EXPECT_THROW(readText(header8("space: LPS\nspace directions: (1,0,0) (0,0,0) (0,0,1)\n"
                                "encoding: raw") +
                        d),
               IoError);
  EXPECT_THROW(readText(header8("space: LPS\nspace directions: (1,0,0) (2,0,0) (0,0,1)\n"
                                "encoding: raw") +
                        d),
               IoError);
  EXPECT_THROW(readText(header8("space: LPS\nspace directions: (1,0 (0,1,0) (0,0,1)\n"
                                "encoding: raw") +
                        d),
               IoError);
  EXPECT_THROW(readText(header8("space: LPS\nspace origin: (1,nan,0)\nencoding: raw") + d),
               IoError);
  EXPECT_THROW(readText(header8("space directions: (1,0,0) (0,1,0) (0,0,1)\nencoding: raw") + d),
               IoError);
}

TEST(NrrdBadInput, EmptyAndGarbage) {
  EXPECT_NE(errorOf("").find("not a NRRD file"), std::string::npos);
  EXPECT_THROW(readText("NRRD"), IoError);
  EXPECT_THROW(readText("NRRD0004"), IoError);
  EXPECT_THROW(readText("NRRD0004\n\n"), IoError);
  for (unsigned seed = 0; seed < 200; ++seed) {
    const std::string junk = test::randomBytes(50 + seed * 7, seed);
    EXPECT_THROW(readText(junk), IoError);
    EXPECT_THROW(readText("NRRD0004\n" + junk), IoError);
    EXPECT_THROW(readText(header8("encoding: gzip") + junk), IoError);
  }
}

TEST(NrrdBadInput, ReadingAMissingFileThrowsIoError) {
  EXPECT_THROW(readPath("/nonexistent/x.nrrd"), IoError);
}
