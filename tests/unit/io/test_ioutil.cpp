// Tests of the shared I/O helpers: size limits, compression streams, byte order, text parsing,
// geometry cleaning and stored-type conversion.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "IoTestHelpers.h"
#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/io/ByteSource.h"
#include "viren/io/HeaderGeometry.h"
#include "viren/io/HeaderText.h"
#include "viren/io/Inflate.h"
#include "viren/io/RawVoxels.h"

using namespace viren;
using namespace viren::io;

namespace {

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "<no IoError>";
}

ImageGeometry smallGeometry(std::int64_t n = 4) {
  ImageGeometry g;
  g.dimensions = {n, 1, 1};
  return g;
}

template <typename T>
std::string bytesOf(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

}  // namespace

TEST(IoUtilText, TrimSplitLower) {
  EXPECT_EQ(trim("  a b \r\n"), "a b");
  EXPECT_EQ(trim(""), "");
  EXPECT_EQ(toLower("MeT_Short"), "met_short");
  EXPECT_EQ(splitWhitespace(" 1  2\t3\n"), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(split("a,,b", ','), (std::vector<std::string>{"a", "", "b"}));
}

TEST(IoUtilText, ParseNumbers) {
  EXPECT_EQ(parseDouble(" 1.5 "), 1.5);
  EXPECT_EQ(parseDouble("+2e3"), 2000.0);
  EXPECT_TRUE(std::isnan(*parseDouble("nan")));
  EXPECT_FALSE(parseDouble("1.5x"));
  EXPECT_FALSE(parseDouble(""));
  // Underflow reads as zero whichever case the exponent's e has; overflow stays infinite.
  EXPECT_EQ(parseDouble("1e-400"), 0.0);
  EXPECT_EQ(parseDouble("1E-400"), 0.0);
  EXPECT_EQ(parseDouble("-1E-400"), 0.0);
  EXPECT_TRUE(std::isinf(*parseDouble("1E+400")));
  EXPECT_EQ(parseInt("-42"), -42);
  EXPECT_FALSE(parseInt("4.2"));
  EXPECT_FALSE(parseInt("99999999999999999999999"));
  EXPECT_EQ(parseNumbers("1 2 3", 3, "f"), (std::vector<double>{1, 2, 3}));
  EXPECT_THROW(parseNumbers("1 2", 3, "f"), IoError);
  EXPECT_THROW(parseNumbers("1 a 3", 3, "f"), IoError);
}

TEST(IoUtilText, FormatDoubleRoundTrips) {
  for (double v : {0.1, 1.0 / 3.0, -177.95632934570312, 1e-300, 123456789.123456789, 0.7}) {
    EXPECT_EQ(*parseDouble(formatDouble(v)), v) << formatDouble(v);
  }
  EXPECT_EQ(formatDouble(-0.0), "0");
  EXPECT_EQ(formatDouble(1.25), "1.25");
}

TEST(IoUtilLimits, RefusesZeroAndNegativeDimensions) {
  EXPECT_NE(errorOf([] {
              checkDeclaredSize({0, 10, 10}, 2, -1, "T: 'sizes'");
            }).find("at least 1"),
            std::string::npos);
  EXPECT_THROW(checkDeclaredSize({10, -1, 10}, 2, -1, "T"), IoError);
}

TEST(IoUtilLimits, RefusesAbsurdSizesWithAClearMessage) {
  const std::string msg = errorOf([] {
    checkDeclaredSize({100000, 100000, 100000}, 2, -1, "NRRD header: 'sizes'");
  });
  EXPECT_NE(msg.find("NRRD header: 'sizes' declares 100000 x 100000 x 100000 voxels"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("refusing"), std::string::npos) << msg;
  EXPECT_NE(msg.find("PB"), std::string::npos) << msg;
  // Overflowing products and just-over limits.
  EXPECT_THROW(checkDeclaredSize({1LL << 40, 1LL << 40, 1LL << 40}, 8, -1, "T"), IoError);
  EXPECT_THROW(checkDeclaredSize({2048, 1024, 1025}, 1, -1, "T"), IoError);  // > 2^31 voxels
  EXPECT_THROW(checkDeclaredSize({2048, 2048, 520}, 8, -1, "T"), IoError);   // > 16 GiB
  EXPECT_EQ(checkDeclaredSize({2048, 1024, 1024}, 1, -1, "T"), 1ULL << 31);
}

TEST(IoUtilLimits, RefusesTruncatedRawDataBeforeAllocating) {
  const std::string msg = errorOf([] { checkDeclaredSize({64, 64, 16}, 2, 4000, "T"); });
  EXPECT_NE(msg.find("file is truncated: header declares 131072 bytes of voxel data"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("file holds 4000"), std::string::npos) << msg;
  EXPECT_EQ(checkDeclaredSize({64, 64, 16}, 2, 131072, "T"), 131072u);
}

TEST(IoUtilCompression, GzipAndZlibRoundTrip) {
  const std::string data = test::randomBytes(300000, 1) + std::string(500000, 'x');
  for (const std::string& c : {gzipCompress(data), zlibCompress(data)}) {
    EXPECT_LT(c.size(), data.size());
    EXPECT_EQ(inflateExactly(c, data.size(), "test"), data);
  }
  EXPECT_TRUE(isGzip(gzipCompress("abc")));
  EXPECT_FALSE(isGzip(zlibCompress("abc")));
  EXPECT_EQ(inflateExactly(gzipCompress(""), 0, "empty"), "");
}

TEST(IoUtilCompression, StopsAtTheDeclaredSize) {
  const std::string data(100000, 'a');
  EXPECT_EQ(inflateExactly(gzipCompress(data), 1000, "test"), std::string(1000, 'a'));
}

TEST(IoUtilCompression, FailsWhenDataEndsBeforeTheDeclaredSize) {
  const std::string c = gzipCompress(std::string(5000, 'a'));
  const std::string msg = errorOf([&] { inflateExactly(c, 6000, "NRRD gzip data"); });
  EXPECT_NE(msg.find("ends after 5000 of 6000 bytes"), std::string::npos) << msg;
  // A truncated stream ends early too.
  const std::string big = gzipCompress(test::randomBytes(100000, 2));
  EXPECT_THROW(inflateExactly(big.substr(0, big.size() / 2), 100000, "t"), IoError);
}

TEST(IoUtilCompression, DoesNotAllocateTheDeclaredSizeUpFront) {
  // A 20-byte stream that claims 15 GiB: must fail fast, not allocate 15 GiB.
  const std::string c = gzipCompress("tiny");
  const double ms =
      test::millisecondsOf([&] { EXPECT_THROW(inflateExactly(c, 15ULL << 30, "t"), IoError); });
  EXPECT_LT(ms, 2000);
}

TEST(IoUtilCompression, CorruptDataThrows) {
  std::string c = gzipCompress(test::randomBytes(10000, 3));
  for (std::size_t i = 20; i < c.size(); i += 7) c[i] = static_cast<char>(c[i] ^ 0x5a);
  EXPECT_THROW(inflateExactly(c, 10000, "t"), IoError);
  EXPECT_THROW(inflateExactly("\x1f\x8b garbage garbage", 10, "t"), IoError);
  EXPECT_THROW(inflateExactly(test::randomBytes(1000, 4), 10, "t"), IoError);
}

TEST(IoUtilCompression, FollowsConcatenatedGzipMembers) {
  const std::string c = gzipCompress("hello ") + gzipCompress("world");
  EXPECT_EQ(inflateExactly(c, 11, "t"), "hello world");
}

TEST(IoUtilCompression, IncrementalInflater) {
  const std::string data = test::randomBytes(1000, 5);
  const std::string c = zlibCompress(data);
  Inflater inf(c, "t");
  std::string out;
  EXPECT_TRUE(inf.inflateTo(out, 10));
  EXPECT_EQ(out, data.substr(0, 10));
  EXPECT_TRUE(inf.inflateTo(out, 1000));
  EXPECT_EQ(out, data);
  EXPECT_FALSE(inf.inflateTo(out, 1001));
}

TEST(IoUtilBytes, SwapBytes) {
  std::uint16_t a[2] = {0x1234, 0xabcd};
  swapBytes(a, 2, 2);
  EXPECT_EQ(a[0], 0x3412);
  EXPECT_EQ(a[1], 0xcdab);
  std::uint32_t b = 0x11223344;
  swapBytes(&b, 1, 4);
  EXPECT_EQ(b, 0x44332211u);
  std::uint64_t c = 0x0102030405060708ULL;
  swapBytes(&c, 1, 8);
  EXPECT_EQ(c, 0x0807060504030201ULL);
  const std::string bytes("\x00\x00\x01\x5c", 4);
  EXPECT_EQ(readValue<std::int32_t>(bytes, 0, hostIsLittleEndian()), 348);
  EXPECT_THROW(readValue<std::int32_t>(bytes, 2, false), IoError);
}

TEST(IoUtilGeometry, CleansAndChecks) {
  ImageGeometry g = test::obliqueMirroredGeometry();
  const ImageGeometry before = g;
  std::string warning;
  checkAndCleanGeometry(g, "T", &warning);
  EXPECT_TRUE(g.approxEquals(before, 1e-12));
  EXPECT_TRUE(warning.empty());

  // Sheared: replaced by the nearest orthonormal matrix, with a warning.
  g.direction = {1, 0.2, 0, 0, 1, 0, 0, 0, 1};
  checkAndCleanGeometry(g, "T", &warning);
  EXPECT_FALSE(warning.empty());
  EXPECT_EQ(g.validate(), "");
  const Mat3 dtd = matMul(transpose(g.direction), g.direction);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(dtd[i], (i % 4 == 0) ? 1.0 : 0.0, 1e-12);

  g.direction = {1, 1, 0, 0, 0, 0, 0, 0, 1};  // parallel columns
  EXPECT_THROW(checkAndCleanGeometry(g, "T", nullptr), IoError);
  g.direction = {1, 0, 0, 0, 0, 0, 0, 0, 1};  // zero column
  EXPECT_THROW(checkAndCleanGeometry(g, "T", nullptr), IoError);
  g = test::anisotropicGeometry();
  g.spacing[1] = 0;
  EXPECT_THROW(checkAndCleanGeometry(g, "T", nullptr), IoError);
  g = test::anisotropicGeometry();
  g.origin[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(checkAndCleanGeometry(g, "T", nullptr), IoError);
}

TEST(IoUtilGeometry, AffineDecomposition) {
  // Columns: axis steps; last column: origin.
  const std::array<double, 12> m = {0, 0, -1.5, 100, 1.2, 0, 0, -50, 0, 2.5, 0, 25};
  const ImageGeometry g = geometryFromAffine(m, {2, 3, 4}, "T");
  EXPECT_DOUBLE_EQ(g.spacing[0], 1.2);
  EXPECT_DOUBLE_EQ(g.spacing[1], 2.5);
  EXPECT_DOUBLE_EQ(g.spacing[2], 1.5);
  test::expectWorld(g, {1, 2, 3}, {100 - 4.5, -50 + 1.2, 25 + 5});
  EXPECT_THROW(geometryFromAffine({0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0}, {1, 1, 1}, "T"), IoError);
}

TEST(IoUtilConvert, KeepsTypeWithoutScaling) {
  std::string bytes = bytesOf(std::vector<std::int16_t>{-1000, 0, 5, 3000});
  Volume v = makeVolume(smallGeometry(), StoredType::Int16, !hostIsLittleEndian(), bytes);
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  EXPECT_EQ(v.valueAt(0, 0, 0), -1000);
  EXPECT_EQ(v.valueAt(3, 0, 0), 3000);
}

TEST(IoUtilConvert, SwapsForeignByteOrder) {
  std::string bytes("\x01\x02\xff\xfe\x00\x10\x80\x00", 8);  // big-endian 16-bit values
  Volume v = makeVolume(smallGeometry(), StoredType::Int16, true, bytes);
  EXPECT_EQ(v.valueAt(0, 0, 0), 0x0102);
  EXPECT_EQ(v.valueAt(1, 0, 0), -2);
  EXPECT_EQ(v.valueAt(2, 0, 0), 16);
  EXPECT_EQ(v.valueAt(3, 0, 0), -32768);
}

TEST(IoUtilConvert, IntegralRescaleKeepsOrWidensIntegerType) {
  // uint16 CT with intercept -1024: result -1024..3071 does not fit uint16 -> int16.
  std::string bytes = bytesOf(std::vector<std::uint16_t>{0, 1024, 2000, 4095});
  Volume v =
      makeVolume(smallGeometry(), StoredType::UInt16, !hostIsLittleEndian(), bytes, 1.0, -1024.0);
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  EXPECT_EQ(v.valueAt(0, 0, 0), -1024);
  EXPECT_EQ(v.valueAt(3, 0, 0), 3071);
  // Fits the stored type: kept.
  bytes = bytesOf(std::vector<std::int16_t>{-100, 0, 100, 200});
  v = makeVolume(smallGeometry(), StoredType::Int16, !hostIsLittleEndian(), bytes, 2.0, 10.0);
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  EXPECT_EQ(v.valueAt(0, 0, 0), -190);
  EXPECT_EQ(v.valueAt(3, 0, 0), 410);
  // Beyond int16: int32.
  bytes = bytesOf(std::vector<std::int16_t>{-30000, 0, 100, 30000});
  v = makeVolume(smallGeometry(), StoredType::Int16, !hostIsLittleEndian(), bytes, 3.0, 0.0);
  EXPECT_EQ(v.scalarType(), ScalarType::Int32);
  EXPECT_EQ(v.valueAt(3, 0, 0), 90000);
}

TEST(IoUtilConvert, FractionalRescaleGivesFloat) {
  std::string bytes = bytesOf(std::vector<std::uint8_t>{0, 1, 2, 255});
  Volume v = makeVolume(smallGeometry(), StoredType::UInt8, false, bytes, 0.5, -1.25);
  EXPECT_EQ(v.scalarType(), ScalarType::Float32);
  EXPECT_FLOAT_EQ(static_cast<float>(v.valueAt(1, 0, 0)), -0.75f);
  EXPECT_FLOAT_EQ(static_cast<float>(v.valueAt(3, 0, 0)), 126.25f);
  // Float64 data stay float64.
  bytes = bytesOf(std::vector<double>{1, 2, 3, 4});
  v = makeVolume(smallGeometry(), StoredType::Float64, !hostIsLittleEndian(), bytes, 0.1, 0);
  EXPECT_EQ(v.scalarType(), ScalarType::Float64);
  EXPECT_DOUBLE_EQ(v.valueAt(2, 0, 0), 0.1 * 3);
}

TEST(IoUtilConvert, SlopeZeroOrNotFiniteMeansNoScaling) {
  for (double slope :
       {0.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    std::string bytes = bytesOf(std::vector<std::int16_t>{1, 2, 3, 4});
    Volume v =
        makeVolume(smallGeometry(), StoredType::Int16, !hostIsLittleEndian(), bytes, slope, 100.0);
    EXPECT_EQ(v.scalarType(), ScalarType::Int16);
    EXPECT_EQ(v.valueAt(3, 0, 0), 4);
  }
}

TEST(IoUtilConvert, SixtyFourBitIntegers) {
  std::string bytes = bytesOf(std::vector<std::int64_t>{-5, 0, 7, 2000000000});
  Volume v = makeVolume(smallGeometry(), StoredType::Int64, !hostIsLittleEndian(), bytes);
  EXPECT_EQ(v.scalarType(), ScalarType::Int32);
  EXPECT_EQ(v.valueAt(3, 0, 0), 2000000000);
  bytes = bytesOf(std::vector<std::uint64_t>{0, 1, 3000000000ULL, 4});
  v = makeVolume(smallGeometry(), StoredType::UInt64, !hostIsLittleEndian(), bytes);
  EXPECT_EQ(v.scalarType(), ScalarType::UInt32);
  EXPECT_EQ(v.valueAt(2, 0, 0), 3000000000.0);
  bytes = bytesOf(std::vector<std::uint64_t>{0, 1, 1ULL << 40, 4});
  v = makeVolume(smallGeometry(), StoredType::UInt64, !hostIsLittleEndian(), bytes);
  EXPECT_EQ(v.scalarType(), ScalarType::Float64);
  EXPECT_EQ(v.valueAt(2, 0, 0), std::ldexp(1.0, 40));
}

TEST(IoUtilConvert, AsciiVoxels) {
  std::string bytes = parseAsciiVoxels("1 -2,3\n 1e2 999 -999", 6, StoredType::Int8, "T");
  Volume v = makeVolume(smallGeometry(6), StoredType::Int8, false, bytes);
  EXPECT_EQ(v.valueAt(1, 0, 0), -2);
  EXPECT_EQ(v.valueAt(3, 0, 0), 100);
  EXPECT_EQ(v.valueAt(4, 0, 0), 127);  // clamped, never undefined
  EXPECT_EQ(v.valueAt(5, 0, 0), -128);
  EXPECT_THROW(parseAsciiVoxels("1 2", 3, StoredType::Int8, "T"), IoError);
  EXPECT_THROW(parseAsciiVoxels("1 x 3", 3, StoredType::Int8, "T"), IoError);
  // More values declared than characters: refused before allocating.
  EXPECT_THROW(parseAsciiVoxels("1 2", 1ULL << 33, StoredType::Float64, "T"), IoError);
}

TEST(IoUtilFiles, ReadFileAndSources) {
  const auto dir = test::scratchDir("ioutil_files");
  const auto p = (dir / "a.bin").string();
  writeFile(p, "hello world");
  EXPECT_EQ(fileSize(p), 11u);
  EXPECT_EQ(readFile(p, 100), "hello world");
  EXPECT_THROW(readFile(p, 5), IoError);
  EXPECT_EQ(readFilePrefix(p, 5), "hello");
  EXPECT_THROW(fileSize((dir / "missing").string()), IoError);
  auto src = ByteSource::fromFile(p);
  EXPECT_EQ(src->readString(6, 100), "world");
  char buf[3];
  EXPECT_THROW(src->read(10, buf, 3), IoError);
  EXPECT_TRUE(hasExtension("X/Y.NII.GZ", ".nii.gz"));
  EXPECT_FALSE(hasExtension("a.nii", ".nii.gz"));
  EXPECT_EQ(resolveRelative("/a/b", "c.raw"), "/a/b/c.raw");
  EXPECT_EQ(resolveRelative("/a/b", "/abs/c.raw"), "/abs/c.raw");
}

TEST(IoUtilGuard, TurnsStandardExceptionsIntoIoError) {
  EXPECT_THROW(guardReader("X", []() -> int { throw std::bad_alloc(); }), IoError);
  EXPECT_THROW(guardReader("X", []() -> int { throw std::out_of_range("o"); }), IoError);
  EXPECT_THROW(guardReader("X", []() -> int { throw Canceled(); }), Canceled);
  EXPECT_EQ(guardReader("X", [] { return 3; }), 3);
}
