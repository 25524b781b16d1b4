// NIfTI reader and writer: round trips, hand-made headers with known affines (sform, qform,
// pixdim), byte order, NIfTI-2, scaling, the real CT data, and bad input.
#include <gtest/gtest.h>

#include <limits>

#include "IoTestHelpers.h"
#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/io/ByteSource.h"
#include "viren/io/HeaderText.h"
#include "viren/io/Inflate.h"
#include "viren/io/NiftiFormat.h"
#include "viren/io/RawVoxels.h"

using namespace viren;
using namespace viren::io;
namespace fs = std::filesystem;

namespace {

Volume readPath(const fs::path& p) {
  return NiftiReader().read(p.string(), nullProgress().range());
}
Volume readBytes(const std::string& b) { return NiftiReader::readFromBuffer(b); }

std::string errorOf(const std::string& bytes) {
  return test::errorMessageOf([&] { readBytes(bytes); });
}

/// Writes values in a chosen byte order.
class Writer {
 public:
  Writer(std::size_t size, bool big) : b_(size, '\0'), big_(big) {}
  template <typename T>
  void put(std::size_t off, T v) {
    char tmp[sizeof(T)];
    std::memcpy(tmp, &v, sizeof(T));
    if (big_ == hostIsLittleEndian()) std::reverse(tmp, tmp + sizeof(T));
    std::memcpy(b_.data() + off, tmp, sizeof(T));
  }
  void raw(std::size_t off, const std::string& s) {
    std::memcpy(b_.data() + off, s.data(), s.size());
  }
  std::string& bytes() { return b_; }

 private:
  std::string b_;
  bool big_;
};

/// A hand-made NIfTI-1 header (352 bytes with the extension flag).
struct Nifti1 {
  bool big = false;
  std::array<std::int16_t, 8> dim{3, 2, 3, 4, 1, 1, 1, 1};
  std::int16_t datatype = 4, bitpix = 16;
  std::array<float, 8> pixdim{1, 1, 1, 1, 0, 0, 0, 0};
  float voxOffset = 352, slope = 0, inter = 0;
  std::uint8_t xyzt = 2;
  std::int16_t qform = 0, sform = 0;
  std::array<float, 3> quat{0, 0, 0}, qoff{0, 0, 0};
  std::array<float, 12> srow{};
  std::string magic{"n+1\0", 4};
  std::string descrip;

  std::string bytes() const {
    Writer w(352, big);
    w.put<std::int32_t>(0, 348);
    for (int i = 0; i < 8; ++i) w.put<std::int16_t>(40 + 2 * i, dim[i]);
    w.put<std::int16_t>(70, datatype);
    w.put<std::int16_t>(72, bitpix);
    for (int i = 0; i < 8; ++i) w.put<float>(76 + 4 * i, pixdim[i]);
    w.put<float>(108, voxOffset);
    w.put<float>(112, slope);
    w.put<float>(116, inter);
    w.bytes()[123] = static_cast<char>(xyzt);
    w.raw(148, descrip);
    w.put<std::int16_t>(252, qform);
    w.put<std::int16_t>(254, sform);
    for (int i = 0; i < 3; ++i) w.put<float>(256 + 4 * i, quat[i]);
    for (int i = 0; i < 3; ++i) w.put<float>(268 + 4 * i, qoff[i]);
    for (int i = 0; i < 12; ++i) w.put<float>(280 + 4 * i, srow[i]);
    w.raw(344, magic);
    return w.bytes();
  }
};

/// int16 voxels 0, 1, 2, ... in the chosen byte order.
std::string int16Ramp(std::size_t n, bool big) {
  Writer w(2 * n, big);
  for (std::size_t i = 0; i < n; ++i) w.put<std::int16_t>(2 * i, static_cast<std::int16_t>(i));
  return w.bytes();
}

}  // namespace

class NiftiRoundTrip : public ::testing::TestWithParam<std::tuple<ScalarType, bool>> {};

TEST_P(NiftiRoundTrip, VoxelsAndGeometryIdentical) {
  const auto [type, gz] = GetParam();
  const auto dir = test::scratchDir("nifti_rt");
  for (const ImageGeometry& g : test::roundTripGeometries()) {
    Volume v = test::makePatternVolume(g, type);
    v.metadata().seriesDescription = "round trip";
    const fs::path p = dir / (gz ? "v.nii.gz" : "v.nii");
    NiftiWriter().write(v, p.string(), nullProgress().range());
    const Volume r = readPath(p);
    test::expectSameVoxels(v, r);
    // NIfTI-1 stores the affine as float32: equal to float precision.
    test::expectSameGeometry(g, r.geometry(), 1e-6, 1e-4);
    EXPECT_EQ(r.metadata().sourceFormat, "NIfTI");
    EXPECT_EQ(r.metadata().seriesDescription, "round trip");
    EXPECT_EQ(r.metadata().extra.at("geometry from"), "sform");
  }
}

INSTANTIATE_TEST_SUITE_P(AllTypes, NiftiRoundTrip,
                         ::testing::Combine(::testing::ValuesIn(test::allScalarTypes()),
                                            ::testing::Bool()));

TEST(Nifti, WrittenQformMatchesTheSform) {
  for (const ImageGeometry& g : test::roundTripGeometries()) {
    std::string bytes = NiftiWriter::encode(test::makePatternVolume(g, ScalarType::Int16));
    bytes[254] = bytes[255] = 0;  // sform_code = 0: the reader must use the qform
    const Volume r = readBytes(bytes);
    EXPECT_EQ(r.metadata().extra.at("geometry from"), "qform");
    test::expectSameGeometry(g, r.geometry(), 1e-6, 1e-4);
  }
}

TEST(Nifti, QformOnlyHeaderWithKnownAffine) {
  // Quaternion of a 90-degree rotation about z (b = c = 0, d = sin 45), qfac -1, pixdim 2 3 4,
  // qoffset (10, 20, 30). RAS columns: (0,2,0), (-3,0,0), (0,0,-4). In LPS x and y flip sign.
  Nifti1 h;
  h.qform = 1;
  h.quat = {0, 0, static_cast<float>(std::sqrt(0.5))};
  h.pixdim = {-1, 2, 3, 4, 0, 0, 0, 0};
  h.qoff = {10, 20, 30};
  const Volume v = readBytes(h.bytes() + int16Ramp(24, false));
  const ImageGeometry& g = v.geometry();
  EXPECT_EQ(v.metadata().extra.at("geometry from"), "qform");
  EXPECT_NEAR(g.spacing[0], 2, 1e-6);
  EXPECT_NEAR(g.spacing[1], 3, 1e-6);
  EXPECT_NEAR(g.spacing[2], 4, 1e-6);
  test::expectWorld(g, {0, 0, 0}, {-10, -20, 30});
  // RAS (10 - 3*2, 20 + 2*1, 30 - 4*3) = (4, 22, 18) -> LPS (-4, -22, 18).
  test::expectWorld(g, {1, 2, 3}, {-4, -22, 18});
  EXPECT_EQ(v.valueAt(1, 2, 3), 1 + 2 * (2 + 3 * 3));
}

TEST(Nifti, QformHalfTurnAndInfinitePixdim) {
  // b = 1, c = d = 0: a 180-degree rotation about x, where a = sqrt(1 - b^2 - c^2 - d^2) is 0 and
  // the quaternion is renormalised (float rounding may make b^2 slightly above 1). RAS columns
  // (1,0,0), (0,-1,0), (0,0,-1) times pixdim; LPS flips x and y. An infinite pixdim is taken as
  // 1 mm, as a NaN one is.
  Nifti1 h;
  h.qform = 1;
  h.quat = {1, 0, 0};
  h.pixdim = {1, 2, std::numeric_limits<float>::infinity(), 4, 0, 0, 0, 0};
  h.qoff = {10, 20, 30};
  const Volume v = readBytes(h.bytes() + int16Ramp(24, false));
  const ImageGeometry& g = v.geometry();
  EXPECT_EQ(v.metadata().extra.at("geometry from"), "qform");
  EXPECT_NEAR(g.spacing[0], 2, 1e-6);
  EXPECT_NEAR(g.spacing[1], 1, 1e-6);
  EXPECT_NEAR(g.spacing[2], 4, 1e-6);
  // RAS (10 + 2*1, 20 - 1*2, 30 - 4*3) = (12, 18, 18) -> LPS (-12, -18, 18).
  test::expectWorld(g, {1, 2, 3}, {-12, -18, 18});
}

TEST(Nifti, SformWinsOverQform) {
  Nifti1 h;
  h.qform = 1;  // identity qform, ignored
  h.qoff = {1, 1, 1};
  h.sform = 2;
  h.srow = {0, 0, -1.5f, 100, 1.2f, 0, 0, -50, 0, 2.5f, 0, 25};
  const Volume v = readBytes(h.bytes() + int16Ramp(24, false));
  const ImageGeometry& g = v.geometry();
  EXPECT_EQ(v.metadata().extra.at("geometry from"), "sform");
  EXPECT_NEAR(g.spacing[0], 1.2, 1e-6);
  EXPECT_NEAR(g.spacing[1], 2.5, 1e-6);
  EXPECT_NEAR(g.spacing[2], 1.5, 1e-6);
  test::expectWorld(g, {0, 0, 0}, {-100, 50, 25});
  // RAS (100 - 4.5, -50 + 1.2, 25 + 5) -> LPS (-95.5, 48.8, 30).
  test::expectWorld(g, {1, 2, 3}, {-95.5, 48.8, 30});
}

TEST(Nifti, PixdimOnlyIsRasAxes) {
  Nifti1 h;
  h.pixdim = {1, 2, 3, 4, 0, 0, 0, 0};
  const ImageGeometry g = readBytes(h.bytes() + int16Ramp(24, false)).geometry();
  EXPECT_EQ(g.spacing, (Vec3{2, 3, 4}));
  EXPECT_EQ(g.direction, (Mat3{-1, 0, 0, 0, -1, 0, 0, 0, 1}));
  test::expectWorld(g, {1, 2, 3}, {-2, -6, 12});
}

TEST(Nifti, RasToLpsSign) {
  Nifti1 h;
  h.sform = 1;
  h.srow = {1, 0, 0, 5, 0, 1, 0, 6, 0, 0, 1, 7};
  const ImageGeometry g = readBytes(h.bytes() + int16Ramp(24, false)).geometry();
  EXPECT_EQ(g.origin, (Vec3{-5, -6, 7}));
  EXPECT_EQ(g.direction, (Mat3{-1, 0, 0, 0, -1, 0, 0, 0, 1}));
}

TEST(Nifti, BigEndianFile) {
  Nifti1 h;
  h.big = true;
  h.sform = 1;
  h.srow = {-0.5f, 0, 0, 10, 0, -0.5f, 0, 20, 0, 0, 2, 30};
  const std::string data = int16Ramp(24, true);
  const Volume v = readBytes(h.bytes() + data);
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  EXPECT_EQ(v.valueAt(1, 0, 0), 1);
  EXPECT_EQ(v.valueAt(1, 2, 3), 23);
  EXPECT_EQ(v.geometry().direction, (Mat3{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  test::expectWorld(v.geometry(), {1, 2, 3}, {-10 + 0.5, -20 + 1, 36});
  // gzipped as well.
  EXPECT_EQ(readBytes(gzipCompress(h.bytes() + data)).valueAt(1, 2, 3), 23);
}

TEST(Nifti, SlopeAndIntercept) {
  Nifti1 h;
  h.datatype = 512;  // uint16 with intercept -1024: integral, widened to int16
  h.slope = 1;
  h.inter = -1024;
  Volume v = readBytes(h.bytes() + int16Ramp(24, false));
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  EXPECT_EQ(v.valueAt(0, 0, 0), -1024);
  EXPECT_EQ(v.valueAt(1, 2, 3), 23 - 1024);
  h.slope = 0.5f;  // fractional: float32
  h.inter = 0.25f;
  v = readBytes(h.bytes() + int16Ramp(24, false));
  EXPECT_EQ(v.scalarType(), ScalarType::Float32);
  EXPECT_FLOAT_EQ(static_cast<float>(v.valueAt(1, 2, 3)), 11.75f);
  h.slope = 0;  // no scaling
  h.inter = 100;
  v = readBytes(h.bytes() + int16Ramp(24, false));
  EXPECT_EQ(v.scalarType(), ScalarType::UInt16);
  EXPECT_EQ(v.valueAt(1, 2, 3), 23);
}

TEST(Nifti, FourthDimensionOfOneAndTwoDimensions) {
  Nifti1 h;
  h.dim = {4, 2, 3, 4, 1, 1, 1, 1};
  EXPECT_EQ(readBytes(h.bytes() + int16Ramp(24, false)).geometry().dimensions,
            (std::array<std::int64_t, 3>{2, 3, 4}));
  h.dim = {4, 2, 3, 4, 5, 1, 1, 1};
  EXPECT_NE(errorOf(h.bytes() + int16Ramp(120, false)).find("time points"), std::string::npos);
  h.dim = {2, 4, 6, 9, 9, 9, 9, 9};  // fields beyond dim[0] are ignored
  EXPECT_EQ(readBytes(h.bytes() + int16Ramp(24, false)).geometry().dimensions,
            (std::array<std::int64_t, 3>{4, 6, 1}));
}

TEST(Nifti, VoxOffsetZeroInASingleFileMeans352) {
  Nifti1 h;
  h.voxOffset = 0;
  EXPECT_EQ(readBytes(h.bytes() + int16Ramp(24, false)).valueAt(1, 2, 3), 23);
  h.voxOffset = 400;  // extension bytes before the data
  EXPECT_EQ(readBytes(h.bytes() + std::string(48, 'e') + int16Ramp(24, false)).valueAt(1, 0, 0), 1);
}

TEST(Nifti, SpatialUnits) {
  Nifti1 h;
  h.xyzt = 1;  // metres
  h.sform = 1;
  h.srow = {0.001f, 0, 0, 0.1f, 0, 0.001f, 0, 0, 0, 0, 0.002f, 0};
  const ImageGeometry g = readBytes(h.bytes() + int16Ramp(24, false)).geometry();
  EXPECT_NEAR(g.spacing[0], 1.0, 1e-6);
  EXPECT_NEAR(g.spacing[2], 2.0, 1e-6);
  EXPECT_NEAR(g.origin[0], -100.0, 1e-4);
}

TEST(Nifti, UnusableSformFallsBackToQform) {
  Nifti1 h;
  h.sform = 1;  // all-zero srow
  h.qform = 1;
  h.qoff = {1, 2, 3};
  h.pixdim = {1, 2, 2, 2, 0, 0, 0, 0};
  const Volume v = readBytes(h.bytes() + int16Ramp(24, false));
  EXPECT_EQ(v.metadata().extra.at("geometry from"), "qform");
  EXPECT_NE(v.metadata().extra.at("warning").find("sform unusable"), std::string::npos);
  test::expectWorld(v.geometry(), {0, 0, 0}, {-1, -2, 3});
  // NaN in everything: pixdim scaling (or 1) remains.
  h.qoff = {NAN, 0, 0};
  h.pixdim = {1, NAN, -3, 0, 0, 0, 0, 0};
  const ImageGeometry g = readBytes(h.bytes() + int16Ramp(24, false)).geometry();
  EXPECT_EQ(g.spacing, (Vec3{1, 3, 1}));
}

TEST(Nifti, Nifti2Header) {
  Writer w(544, false);
  w.put<std::int32_t>(0, 540);
  w.raw(4, std::string("n+2\0\r\n\032\n", 8));
  w.put<std::int16_t>(12, 64);  // float64
  w.put<std::int16_t>(14, 64);
  const std::int64_t dim[8] = {3, 2, 3, 4, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) w.put<std::int64_t>(16 + 8 * i, dim[i]);
  const double pixdim[8] = {1, 0.7, 0.7, 1.25, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) w.put<double>(104 + 8 * i, pixdim[i]);
  w.put<std::int64_t>(168, 544);
  w.put<double>(176, 1.0);
  w.put<std::int32_t>(348, 1);  // sform_code
  const double srow[12] = {-0.7, 0, 0, 11.5, 0, -0.7, 0, -22.25, 0, 0, 1.25, 33.125};
  for (int i = 0; i < 12; ++i) w.put<double>(400 + 8 * i, srow[i]);
  std::string data;
  for (int i = 0; i < 24; ++i) {
    const double d = i * 0.5 - 3;
    data.append(reinterpret_cast<const char*>(&d), 8);
  }
  const Volume v = readBytes(w.bytes() + data);
  EXPECT_EQ(v.scalarType(), ScalarType::Float64);
  EXPECT_EQ(v.valueAt(1, 2, 3), 23 * 0.5 - 3);
  EXPECT_EQ(v.metadata().extra.at("NIfTI version"), "2");
  EXPECT_EQ(v.geometry().spacing, (Vec3{0.7, 0.7, 1.25}));
  EXPECT_EQ(v.geometry().direction, (Mat3{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  test::expectWorld(v.geometry(), {1, 2, 3}, {-11.5 + 0.7, 22.25 + 1.4, 33.125 + 3.75}, 1e-9);
}

TEST(Nifti, HeaderImagePair) {
  const auto dir = test::scratchDir("nifti_pair");
  Nifti1 h;
  h.magic = std::string("ni1\0", 4);
  h.voxOffset = 0;
  h.sform = 1;
  h.srow = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0};
  test::writeAll(dir / "p.hdr", h.bytes().substr(0, 348));
  test::writeAll(dir / "p.img", int16Ramp(24, false));
  const Volume v = readPath(dir / "p.hdr");
  EXPECT_EQ(v.valueAt(1, 2, 3), 23);
  EXPECT_EQ(v.geometry().spacing, (Vec3{2, 2, 2}));
  // From memory the image file must be named.
  EXPECT_NE(errorOf(h.bytes()).find("pair"), std::string::npos);
  EXPECT_EQ(NiftiReader::readFromBuffer(h.bytes(), (dir / "p.img").string()).valueAt(1, 0, 0), 1);
  // A gzipped image file.
  fs::remove(dir / "p.img");
  test::writeAll(dir / "p.img.gz", gzipCompress(int16Ramp(24, false)));
  EXPECT_EQ(readPath(dir / "p.hdr").valueAt(1, 2, 3), 23);
}

TEST(Nifti, WriterRefusesDimensionsNiftiOneCannotHold) {
  ImageGeometry g;
  g.dimensions = {40000, 1, 1};
  EXPECT_THROW(NiftiWriter::encode(Volume(g, ScalarType::UInt8)), IoError);
}

TEST(Nifti, CanRead) {
  const auto dir = test::scratchDir("nifti_canread");
  const std::string nii =
      NiftiWriter::encode(test::makePatternVolume(test::anisotropicGeometry(), ScalarType::Int16));
  test::writeAll(dir / "a.bin", nii);
  test::writeAll(dir / "b.bin", gzipCompress(nii));
  test::writeAll(dir / "c.nii.gz", "junk");
  test::writeAll(dir / "d.txt", "junk");
  NiftiReader r;
  EXPECT_EQ(r.canRead((dir / "a.bin").string()), 2);
  EXPECT_EQ(r.canRead((dir / "b.bin").string()), 2);
  EXPECT_EQ(r.canRead((dir / "c.nii.gz").string()), 1);
  EXPECT_EQ(r.canRead((dir / "d.txt").string()), 0);
}

// ---- the real data -------------------------------------------------------------------------
// Expected geometry from the raw header bytes, read once with python3's stdlib:
//   b = gzip.open(f).read(352); struct.unpack('<hh', b[252:256])  -> qform_code, sform_code
//   struct.unpack('<4f', b[280:296]) ... b[312:328]                -> srow_x, srow_y, srow_z
// chest_ct:   sform_code 2, srow_x (-1.5,0,0,71.658203125), srow_y (0,-1.5,0,255.658203125),
//             srow_z (0,0,1.5,576.2000122070312); int16 (datatype 4).
// abdomen_ct: sform_code 2, srow_x (3,0,0,-177.95632934570312), srow_y (0,3,0,11.319000244140625),
//             srow_z (0,0,3,94.3017578125); int32 (datatype 8). Masks: same affine.
// LPS = (-x, -y, z) of RAS. Voxel values below come from the same decompressed bytes.

TEST(NiftiRealData, ChestCt) {
  VIREN_REQUIRE_SHARED_DATA(p, "chest_airway_ct/chest_ct.nii.gz");
  const Volume v = readPath(p);
  const ImageGeometry& g = v.geometry();
  EXPECT_EQ(g.dimensions, (std::array<std::int64_t, 3>{122, 102, 112}));
  EXPECT_EQ(v.scalarType(), ScalarType::Int16);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(g.spacing[a], 1.5, 1e-9);
  EXPECT_EQ(g.direction, (Mat3{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  test::expectWorld(g, {0, 0, 0}, {-71.658203125, -255.658203125, 576.2000122070312}, 1e-6);
  test::expectWorld(g, {1, 2, 3},
                    {-71.658203125 + 1.5, -255.658203125 + 3, 576.2000122070312 + 4.5}, 1e-6);
  const auto [lo, hi] = v.range();
  EXPECT_EQ(lo, -1064);
  EXPECT_EQ(hi, 3343);
  EXPECT_EQ(v.valueAt(1, 2, 3), 73);
  EXPECT_EQ(v.valueAt(61, 51, 56), 434);
  EXPECT_EQ(v.metadata().sourceFormat, "NIfTI");
  EXPECT_EQ(v.metadata().sourcePath, p.string());
}

TEST(NiftiRealData, AbdomenCtAndMasks) {
  VIREN_REQUIRE_SHARED_DATA(p, "abdomen_ct/abdomen_ct.nii.gz");
  const Volume v = readPath(p);
  const ImageGeometry& g = v.geometry();
  EXPECT_EQ(g.dimensions, (std::array<std::int64_t, 3>{122, 101, 112}));
  EXPECT_EQ(v.scalarType(), ScalarType::Int32);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(g.spacing[a], 3.0, 1e-9);
  EXPECT_EQ(g.direction, (Mat3{-1, 0, 0, 0, -1, 0, 0, 0, 1}));
  test::expectWorld(g, {0, 0, 0}, {177.95632934570312, -11.319000244140625, 94.3017578125}, 1e-6);
  test::expectWorld(g, {1, 2, 3},
                    {177.95632934570312 - 3, -11.319000244140625 - 6, 94.3017578125 + 9}, 1e-6);
  const auto [lo, hi] = v.range();
  EXPECT_EQ(lo, -1207);
  EXPECT_EQ(hi, 3382);
  EXPECT_EQ(v.valueAt(0, 0, 0), -1023);
  EXPECT_EQ(v.valueAt(61, 51, 56), 34);

  for (const char* mask :
       {"abdomen_ct/mask_aorta.nii.gz", "abdomen_ct/mask_colon.nii.gz",
        "abdomen_ct/mask_lung_trachea_bronchia.nii.gz", "abdomen_ct/mask_small_bowel.nii.gz"}) {
    VIREN_REQUIRE_SHARED_DATA(m, mask);
    const Volume mv = readPath(m);
    EXPECT_TRUE(mv.geometry().approxEquals(g, 1e-9)) << mask;
    const auto [mlo, mhi] = mv.range();
    EXPECT_EQ(mlo, 0) << mask;
    EXPECT_EQ(mhi, 1) << mask;
  }
}

// ---- bad input ----------------------------------------------------------------------------

TEST(NiftiBadInput, TruncatedData) {
  Nifti1 h;
  const std::string msg = errorOf(h.bytes() + int16Ramp(10, false));
  EXPECT_NE(msg.find("file is truncated: header declares 48 bytes of voxel data"),
            std::string::npos)
      << msg;
  EXPECT_NE(errorOf(h.bytes().substr(0, 200)).find("truncated"), std::string::npos);
  // gzipped and cut short.
  const std::string gz = gzipCompress(h.bytes() + test::randomBytes(48, 1));
  EXPECT_NE(errorOf(gz.substr(0, gz.size() - 30)).find("truncated"), std::string::npos);
}

TEST(NiftiBadInput, CorruptGzip) {
  std::string gz = gzipCompress(Nifti1().bytes() + test::randomBytes(48, 2));
  for (std::size_t i = 15; i < gz.size(); i += 4) gz[i] = static_cast<char>(~gz[i]);
  EXPECT_THROW(readBytes(gz), IoError);
  EXPECT_THROW(readBytes(std::string("\x1f\x8b\x08\x00garbage", 11)), IoError);
}

TEST(NiftiBadInput, AbsurdDimensionsFailFast) {
  Nifti1 h;
  h.dim = {3, 32767, 32767, 32767, 1, 1, 1, 1};
  h.datatype = 64;
  std::string msg;
  const double ms = test::millisecondsOf([&] { msg = errorOf(h.bytes()); });
  EXPECT_LT(ms, 1000);
  EXPECT_NE(msg.find("32767 x 32767 x 32767"), std::string::npos) << msg;
  EXPECT_NE(msg.find("refusing"), std::string::npos) << msg;
  // Allowed size, missing data, gzipped: fails without allocating the declared size.
  h.dim = {3, 2000, 1000, 1000, 1, 1, 1, 1};
  h.datatype = 2;
  const double ms2 =
      test::millisecondsOf([&] { EXPECT_THROW(readBytes(gzipCompress(h.bytes())), IoError); });
  EXPECT_LT(ms2, 1000);
  h.dim = {3, -5, 2, 2, 1, 1, 1, 1};
  EXPECT_THROW(readBytes(h.bytes()), IoError);
  h.dim = {9, 2, 2, 2, 1, 1, 1, 1};
  EXPECT_THROW(readBytes(h.bytes()), IoError);
}

TEST(NiftiBadInput, UnknownTypeAndMissingMagic) {
  Nifti1 h;
  h.datatype = 128;
  EXPECT_NE(errorOf(h.bytes() + std::string(72, '\0')).find("RGB24"), std::string::npos);
  h.datatype = 3;
  EXPECT_THROW(readBytes(h.bytes() + std::string(72, '\0')), IoError);
  Nifti1 a;
  a.magic = std::string(4, '\0');
  EXPECT_NE(errorOf(a.bytes() + int16Ramp(24, false)).find("Analyze"), std::string::npos);
  a.magic = "n+2";
  EXPECT_THROW(readBytes(a.bytes() + int16Ramp(24, false)), IoError);
  Nifti1 v;
  v.voxOffset = NAN;
  EXPECT_THROW(readBytes(v.bytes() + int16Ramp(24, false)), IoError);
  v.voxOffset = 1e30f;
  EXPECT_THROW(readBytes(v.bytes() + int16Ramp(24, false)), IoError);
}

TEST(NiftiBadInput, EmptyAndGarbage) {
  EXPECT_NE(errorOf("").find("not a NIfTI file"), std::string::npos);
  EXPECT_THROW(readBytes(std::string("\x5c\x01\x00\x00", 4)), IoError);
  for (unsigned seed = 0; seed < 200; ++seed) {
    std::string junk = test::randomBytes(20 + seed * 5, seed);
    EXPECT_THROW(readBytes(junk), IoError);
    // A valid start followed by junk.
    std::string nii = std::string("\x5c\x01\x00\x00", 4) + junk;
    EXPECT_THROW(readBytes(nii), IoError);
    EXPECT_THROW(readBytes(gzipCompress(nii)), IoError);
  }
  EXPECT_THROW(readPath("/nonexistent/x.nii.gz"), IoError);
}
