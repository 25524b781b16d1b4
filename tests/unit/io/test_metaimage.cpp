// MetaImage reader and writer: round trips, ITK's TransformMatrix convention, byte order,
// compression, separate data files, the real blobs volume, and bad input.
#include <gtest/gtest.h>

#include "IoTestHelpers.h"
#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/io/ByteSource.h"
#include "viren/io/HeaderText.h"
#include "viren/io/Inflate.h"
#include "viren/io/MetaImageFormat.h"
#include "viren/io/RawVoxels.h"

using namespace viren;
using namespace viren::io;
namespace fs = std::filesystem;

namespace {

using test::kVoxels8;

Volume readPath(const fs::path& p) {
  return MetaImageReader().read(p.string(), nullProgress().range());
}
Volume readText(const std::string& b, const std::string& baseDir = {}) {
  return MetaImageReader::readFromBuffer(b, baseDir);
}

std::string errorOf(const std::string& bytes, const std::string& baseDir = {}) {
  return test::errorMessageOf([&] { readText(bytes, baseDir); });
}

/// A 2x2x2 MET_UCHAR header with `extra` lines before ElementDataFile.
std::string header8(const std::string& extra, const std::string& type = "MET_UCHAR",
                    const std::string& dataFile = "LOCAL") {
  return "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = " + type + "\n" + extra +
         "ElementDataFile = " + dataFile + "\n";
}

}  // namespace

class MetaImageRoundTrip
    : public ::testing::TestWithParam<std::tuple<ScalarType, std::string, bool>> {};

TEST_P(MetaImageRoundTrip, VoxelsAndGeometryIdentical) {
  const auto [type, ext, compress] = GetParam();
  const auto dir = test::scratchDir("mha_rt");
  for (const ImageGeometry& g : test::roundTripGeometries()) {
    Volume v = test::makePatternVolume(g, type);
    const fs::path p = dir / ("v" + ext);
    MetaImageWriter(compress).write(v, p.string(), nullProgress().range());
    if (ext == ".mhd") {
      EXPECT_TRUE(fs::exists(dir / (compress ? "v.zraw" : "v.raw")));
    }
    const Volume r = readPath(p);
    test::expectSameVoxels(v, r);
    test::expectSameGeometry(g, r.geometry(), 1e-12, 1e-9);
    EXPECT_EQ(r.metadata().sourceFormat, "MetaImage");
    EXPECT_EQ(r.metadata().sourcePath, p.string());
  }
}

INSTANTIATE_TEST_SUITE_P(AllTypes, MetaImageRoundTrip,
                         ::testing::Combine(::testing::ValuesIn(test::allScalarTypes()),
                                            ::testing::Values(std::string(".mha"),
                                                              std::string(".mhd")),
                                            ::testing::Bool()));

TEST(MetaImage, DefaultCompression) {
  const auto dir = test::scratchDir("mha_default");
  const Volume v = test::makePatternVolume(test::anisotropicGeometry(), ScalarType::Int16);
  MetaImageWriter().write(v, (dir / "a.mha").string(), nullProgress().range());
  MetaImageWriter().write(v, (dir / "b.mhd").string(), nullProgress().range());
  const std::string mha = test::readAll(dir / "a.mha");
  EXPECT_NE(mha.find("CompressedData = True\n"), std::string::npos);
  EXPECT_NE(mha.find("CompressedDataSize = "), std::string::npos);
  EXPECT_NE(mha.find("ElementDataFile = LOCAL\n"), std::string::npos);
  const std::string mhd = test::readAll(dir / "b.mhd");
  EXPECT_NE(mhd.find("CompressedData = False\n"), std::string::npos);
  EXPECT_NE(mhd.find("ElementDataFile = b.raw\n"), std::string::npos);
  EXPECT_EQ(fs::file_size(dir / "b.raw"), v.byteSize());
}

TEST(MetaImage, TransformMatrixFollowsItk) {
  // ITK's MetaImageIO: numbers 3i..3i+2 are the direction of grid axis i. Here axis 0 points
  // along +y, axis 1 along -x, axis 2 along +z.
  const std::string h =
      header8("ElementSpacing = 1 2 3\nOffset = 10 20 30\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\n");
  const ImageGeometry g = readText(h + kVoxels8).geometry();
  EXPECT_EQ(g.direction, (Mat3{0, -1, 0, 1, 0, 0, 0, 0, 1}));
  test::expectWorld(g, {1, 0, 0}, {10, 21, 30});
  test::expectWorld(g, {0, 1, 0}, {8, 20, 30});
  test::expectWorld(g, {1, 2, 3}, {6, 21, 39});
  // The writer puts it back the same way.
  const Volume v = readText(h + kVoxels8);
  EXPECT_NE(MetaImageWriter::header(v, "LOCAL", -1).find("TransformMatrix = 0 1 0 -1 0 0 0 0 1\n"),
            std::string::npos);
}

TEST(MetaImage, WriterMatchesItkFieldsAndOrientation) {
  const Volume v = test::makePatternVolume(test::anisotropicGeometry(), ScalarType::Int16);
  const std::string h = MetaImageWriter::header(v, "LOCAL", -1);
  for (const char* line :
       {"ObjectType = Image\n", "NDims = 3\n", "BinaryData = True\n",
        "BinaryDataByteOrderMSB = False\n", "TransformMatrix = 1 0 0 0 1 0 0 0 1\n",
        "Offset = -120.5 33.25 -402.75\n", "AnatomicalOrientation = RAI\n",
        "ElementSpacing = 0.7 0.7 1.25\n", "DimSize = 7 5 4\n", "ElementType = MET_SHORT\n"})
    EXPECT_NE(h.find(line), std::string::npos) << line;
  EXPECT_EQ(h.substr(h.size() - 24), "ElementDataFile = LOCAL\n");
  const Volume m = test::makePatternVolume(test::obliqueMirroredGeometry(), ScalarType::Int16);
  EXPECT_NE(MetaImageWriter::header(m, "LOCAL", -1).find("AnatomicalOrientation = LAI\n"),
            std::string::npos);
}

TEST(MetaImage, SynonymsForSpacingOriginAndMatrix) {
  const ImageGeometry a =
      readText(header8("ElementSize = 2 2 2\nOrigin = 1 2 3\nRotation = 1 0 0 0 -1 0 0 0 -1\n") +
               kVoxels8)
          .geometry();
  EXPECT_EQ(a.spacing, (Vec3{2, 2, 2}));
  EXPECT_EQ(a.origin, (Vec3{1, 2, 3}));
  EXPECT_EQ(a.direction, (Mat3{1, 0, 0, 0, -1, 0, 0, 0, -1}));
  const ImageGeometry b =
      readText(
          header8("ElementSpacing = 1 1 1\nPosition = 4 5 6\nOrientation = 1 0 0 0 1 0 0 0 1\n") +
          kVoxels8)
          .geometry();
  EXPECT_EQ(b.origin, (Vec3{4, 5, 6}));
  // ElementSpacing wins over ElementSize.
  EXPECT_EQ(readText(header8("ElementSize = 9 9 9\nElementSpacing = 1 2 3\n") + kVoxels8)
                .geometry()
                .spacing,
            (Vec3{1, 2, 3}));
}

TEST(MetaImage, BigEndianData) {
  for (const char* key : {"BinaryDataByteOrderMSB", "ElementByteOrderMSB"}) {
    const std::string h = "ObjectType = Image\nNDims = 3\nDimSize = 2 2 1\n" + std::string(key) +
                          " = True\nElementType = MET_SHORT\nElementDataFile = LOCAL\n";
    const Volume v = readText(h + test::bigEndian16({-1024, 1, 300, 3071}));
    EXPECT_EQ(v.valueAt(0, 0, 0), -1024) << key;
    EXPECT_EQ(v.valueAt(1, 1, 0), 3071) << key;
  }
}

TEST(MetaImage, CompressedWithAndWithoutSize) {
  const std::string z = zlibCompress(kVoxels8);
  EXPECT_EQ(readText(header8("CompressedData = True\nCompressedDataSize = " +
                             std::to_string(z.size()) + "\n") +
                     z + "trailing junk")
                .valueAt(1, 1, 1),
            7);
  EXPECT_EQ(readText(header8("CompressedData = True\n") + z).valueAt(1, 1, 1), 7);
  // gzip-wrapped streams are accepted too.
  EXPECT_EQ(readText(header8("CompressedData = True\n") + gzipCompress(kVoxels8)).valueAt(0, 1, 0),
            2);
}

TEST(MetaImage, HeaderSizeAndAscii) {
  const auto dir = test::scratchDir("mha_headersize");
  test::writeAll(dir / "d.raw", "0123456789" + kVoxels8);
  EXPECT_EQ(
      readText(header8("HeaderSize = 10\n", "MET_UCHAR", "d.raw"), dir.string()).valueAt(1, 0, 0),
      1);
  EXPECT_EQ(
      readText(header8("HeaderSize = -1\n", "MET_UCHAR", "d.raw"), dir.string()).valueAt(1, 1, 1),
      7);
  EXPECT_EQ(readText(header8("BinaryData = False\n", "MET_FLOAT") + "1.5 2 3 4\n5 6 7 -8.25")
                .valueAt(1, 1, 1),
            -8.25);
}

TEST(MetaImage, FourDimensionsWithTrivialLastAxis) {
  const Volume v = readText(
      "ObjectType = Image\nNDims = 4\nDimSize = 2 2 2 1\nElementSpacing = 1 2 3 1\n"
      "Offset = 1 2 3 0\nTransformMatrix = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n"
      "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
      kVoxels8);
  EXPECT_EQ(v.geometry().spacing, (Vec3{1, 2, 3}));
  EXPECT_EQ(v.valueAt(1, 1, 1), 7);
}

TEST(MetaImage, MetadataFields) {
  const Volume v =
      readText(header8("Modality = MET_MOD_CT\nName = chest\nComment = hello\n") + kVoxels8);
  EXPECT_EQ(v.metadata().modality, "CT");
  EXPECT_EQ(v.metadata().seriesDescription, "chest");
  EXPECT_EQ(v.metadata().extra.at("Comment"), "hello");
}

TEST(MetaImage, CrLfHeader) {
  const std::string h =
      "ObjectType = Image\r\nNDims = 3\r\nDimSize = 2 2 2\r\nElementType = MET_UCHAR\r\n"
      "ElementDataFile = LOCAL\r\n";
  EXPECT_EQ(readText(h + kVoxels8).valueAt(1, 1, 1), 7);
}

TEST(MetaImage, CanRead) {
  const auto dir = test::scratchDir("mha_canread");
  test::writeAll(dir / "x.bin", header8("") + kVoxels8);
  test::writeAll(dir / "y.bin", "NDims = 3\n");
  test::writeAll(dir / "z.mhd", "junk");
  test::writeAll(dir / "w.txt", "junk");
  MetaImageReader r;
  EXPECT_EQ(r.canRead((dir / "x.bin").string()), 2);
  EXPECT_EQ(r.canRead((dir / "y.bin").string()), 2);
  EXPECT_EQ(r.canRead((dir / "z.mhd").string()), 1);
  EXPECT_EQ(r.canRead((dir / "w.txt").string()), 0);
}

TEST(MetaImageRealData, Blobs) {
  VIREN_REQUIRE_SHARED_DATA(p, "fiji_skeleton_blobs/blobs_input.mhd");
  const Volume v = readPath(p);
  EXPECT_EQ(v.geometry().dimensions, (std::array<std::int64_t, 3>{32, 32, 30}));
  EXPECT_EQ(v.scalarType(), ScalarType::UInt8);
  EXPECT_EQ(v.geometry().spacing, (Vec3{1, 1, 1}));
  EXPECT_EQ(v.geometry().origin, (Vec3{0, 0, 0}));
  const auto [lo, hi] = v.range();
  EXPECT_EQ(lo, 0);
  EXPECT_EQ(hi, 255);
  EXPECT_EQ(v.valueAt(1, 2, 3), 255);  // from the .raw bytes, read with python3
  std::size_t on = 0;
  const auto* d = v.dataAs<std::uint8_t>();
  for (std::int64_t i = 0; i < v.geometry().voxelCount(); ++i) on += d[i] == 255;
  EXPECT_EQ(on, 15375u);
}

// ---- bad input ----------------------------------------------------------------------------

TEST(MetaImageBadInput, TruncatedData) {
  const std::string msg = errorOf(
      "ObjectType = Image\nNDims = 3\nDimSize = 64 64 16\nElementType = MET_SHORT\n"
      "ElementDataFile = LOCAL\n" +
      std::string(4000, '\0'));
  EXPECT_NE(msg.find("file is truncated: header declares 131072 bytes of voxel data"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("file holds 4000"), std::string::npos) << msg;
}

TEST(MetaImageBadInput, CorruptOrShortCompressedData) {
  std::string z = zlibCompress(test::randomBytes(8, 3));
  std::string bad = z;
  for (std::size_t i = 2; i < bad.size(); i += 3) bad[i] = static_cast<char>(~bad[i]);
  EXPECT_THROW(readText(header8("CompressedData = True\n") + bad), IoError);
  EXPECT_THROW(readText(header8("CompressedData = True\n") + z.substr(0, 5)), IoError);
  EXPECT_THROW(readText(header8("CompressedData = True\nCompressedDataSize = 3\n") + z), IoError);
  EXPECT_THROW(readText(header8("CompressedData = True\n") + "plain"), IoError);
}

TEST(MetaImageBadInput, AbsurdSizesFailFast) {
  const std::string h =
      "ObjectType = Image\nNDims = 3\nDimSize = 100000 100000 100000\n"
      "ElementType = MET_SHORT\nElementDataFile = LOCAL\n";
  for (const std::string& extra : {std::string(), std::string("CompressedData = True\n")}) {
    std::string text = h;
    text.insert(text.find("ElementDataFile"), extra);
    std::string msg;
    const double ms = test::millisecondsOf([&] { msg = errorOf(text + std::string(64, 'x')); });
    EXPECT_LT(ms, 1000);
    EXPECT_NE(msg.find("declares 100000 x 100000 x 100000 voxels"), std::string::npos) << msg;
    EXPECT_NE(msg.find("refusing"), std::string::npos) << msg;
  }
  const double ms = test::millisecondsOf([&] {
    EXPECT_THROW(readText("NDims = 3\nDimSize = 1000 1000 1000\nElementType = MET_SHORT\n"
                          "CompressedData = True\nElementDataFile = LOCAL\n" +
                          zlibCompress("abc")),
                 IoError);
  });
  EXPECT_LT(ms, 1000);
}

TEST(MetaImageBadInput, UnsupportedOrMissingFields) {
  const std::string d = kVoxels8;
  EXPECT_NE(errorOf(header8("ElementNumberOfChannels = 3\n") + d).find("single-component"),
            std::string::npos);
  EXPECT_NE(errorOf(header8("", "MET_FLOAT_ARRAY") + d).find("not supported"), std::string::npos);
  EXPECT_NE(errorOf(header8("", "MET_BOGUS") + d).find("ElementType"), std::string::npos);
  EXPECT_NE(errorOf("ObjectType = Image\nNDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\n"
                    "ElementDataFile = LOCAL\n" +
                    d)
                .find("3D"),
            std::string::npos);
  EXPECT_NE(errorOf("ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n" + d)
                .find("ElementDataFile"),
            std::string::npos);
  EXPECT_NE(errorOf("ObjectType = Image\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
                    "ElementDataFile = LOCAL\n" +
                    d)
                .find("NDims"),
            std::string::npos);
  EXPECT_NE(
      errorOf("NDims = 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" + d).find("DimSize"),
      std::string::npos);
  EXPECT_NE(
      errorOf("NDims = 3\nDimSize = 2 2 2\nElementDataFile = LOCAL\n" + d).find("ElementType"),
      std::string::npos);
  EXPECT_THROW(readText("ObjectType = Tube\nNDims = 3\nDimSize = 2 2 2\n"
                        "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                        d),
               IoError);
  EXPECT_THROW(readText("NDims = 3\nDimSize = 2 0 2\nElementType = MET_UCHAR\n"
                        "ElementDataFile = LOCAL\n" +
                        d),
               IoError);
  EXPECT_THROW(readText(header8("ElementSpacing = 1 0 1\n") + d), IoError);
  EXPECT_THROW(readText(header8("ElementSpacing = 1 1\n") + d), IoError);
  EXPECT_THROW(readText(header8("TransformMatrix = 1 0 0 1 0 0 0 0 1\n") + d), IoError);
  EXPECT_THROW(readText(header8("Offset = 0 nan 0\n") + d), IoError);
  EXPECT_THROW(readText(header8("HeaderSize = -2\n") + d), IoError);
  // Separate data files.
  EXPECT_NE(errorOf(header8("", "MET_UCHAR", "x.raw")).find("cannot be read here"),
            std::string::npos);
  const auto dir = test::scratchDir("mha_missing");
  EXPECT_THROW(readText(header8("", "MET_UCHAR", "missing.raw"), dir.string()), IoError);
  EXPECT_THROW(readText(header8("", "MET_UCHAR", "LIST"), dir.string()), IoError);
  EXPECT_THROW(readText(header8("", "MET_UCHAR", "s%03d.raw 1 2 1"), dir.string()), IoError);
}

TEST(MetaImageBadInput, EmptyAndGarbage) {
  EXPECT_NE(errorOf("").find("ElementDataFile"), std::string::npos);
  for (unsigned seed = 0; seed < 200; ++seed) {
    const std::string junk = test::randomBytes(30 + seed * 7, seed);
    EXPECT_THROW(readText(junk), IoError);
    EXPECT_THROW(readText(header8("") + junk.substr(0, 3)), IoError);
    EXPECT_THROW(readText(header8("CompressedData = True\n") + junk), IoError);
  }
  EXPECT_THROW(readPath("/nonexistent/x.mha"), IoError);
}
