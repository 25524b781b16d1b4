// Tests of the DICOM series reader: synthetic series written with gdcm::ImageWriter (oblique,
// anisotropic, shuffled, random names, nested folders, garbage beside them), grouping, sorting,
// spacing checks, broken files, and the real JPEG-2000 series of ../shared/data.
//
// Decision on broken files (documented in DicomSeriesReader.h):
// - a file truncated before or inside its header is skipped while scanning (counted in
//   metadata().extra["skipped_files"]); if nothing else is left: "no DICOM files found".
// - a file whose header is complete but whose pixel data is cut short makes the read of its
//   series fail with an IoError naming the file ("truncated"), as does pixel data that cannot be
//   decoded ("corrupt").

#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmImageChangeTransferSyntax.h>
#include <gdcmImageWriter.h>
#include <gdcmPixelFormat.h>
#include <gdcmTransferSyntax.h>
#include <gdcmVR.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "DicomSeriesWriter.h"
#include "IoTestHelpers.h"
#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/io/DicomSeriesReader.h"

namespace fs = std::filesystem;
using viren::Vec3;
using viren::io::DicomSeriesInfo;
using viren::io::DicomSeriesReader;
using viren::test::ioErrorOf;
using viren::test::readAll;
using viren::test::setDicomString;
using viren::test::writeAll;

namespace {

Vec3 rotate(const Vec3& v, double azDeg, double axDeg) {
  // R = Rz(az) * Rx(ax)
  const double a = azDeg * std::numbers::pi / 180.0, b = axDeg * std::numbers::pi / 180.0;
  const Vec3 x{v[0], v[1] * std::cos(b) - v[2] * std::sin(b),
               v[1] * std::sin(b) + v[2] * std::cos(b)};
  return {x[0] * std::cos(a) - x[1] * std::sin(a), x[0] * std::sin(a) + x[1] * std::cos(a), x[2]};
}

/// What a synthetic series looks like. Default: the oblique CT of the brief.
struct SeriesSpec {
  int cols = 64, rows = 48, slices = 30;
  Vec3 origin{-20.5, 13.25, -100.0};
  double azimuth = 20.0, tilt = 15.0;  // orientation: Rz(azimuth) * Rx(tilt)
  double colSpacing = 0.7;             // PixelSpacing[1]: along a row (i)
  double rowSpacing = 0.8;             // PixelSpacing[0]: between rows (j)
  double sliceSpacing = 1.25;
  double slope = 1.0, intercept = -1024.0;
  std::string seriesUid = "1.2.826.0.1.3680043.9.7777.1.1";
  std::string studyUid = "1.2.826.0.1.3680043.9.7777.1";
  std::string frameOfReference = "1.2.826.0.1.3680043.9.7777.1.9";
  std::string description = "synthetic CT";
  std::string seriesNumber = "3";
  std::string modality = "CT";
  gdcm::PixelFormat::ScalarType pixelType = gdcm::PixelFormat::INT16;
  bool monochrome1 = false;
  bool jpeg2000 = false;
  /// Stored pixel value of voxel (i, j, k) (k in sorted order).
  std::function<double(int, int, int)> stored = [](int i, int j, int k) {
    return static_cast<double>(i + 2 * j + 3 * k);
  };
  /// Position of slice k (default: origin + k * sliceSpacing * normal).
  std::function<Vec3(const SeriesSpec&, int)> position;

  Vec3 row() const { return rotate({1, 0, 0}, azimuth, tilt); }
  Vec3 col() const { return rotate({0, 1, 0}, azimuth, tilt); }
  Vec3 normal() const { return rotate({0, 0, 1}, azimuth, tilt); }
  /// origin + slot * sliceSpacing * normal.
  Vec3 onNormal(int slot) const {
    const Vec3 n = normal();
    return {origin[0] + slot * sliceSpacing * n[0], origin[1] + slot * sliceSpacing * n[1],
            origin[2] + slot * sliceSpacing * n[2]};
  }
  Vec3 ipp(int k) const { return position ? position(*this, k) : onNormal(k); }
};

template <typename T>
std::vector<char> pixelBytes(const SeriesSpec& s, int k) {
  std::vector<char> bytes(static_cast<std::size_t>(s.cols) * s.rows * sizeof(T));
  T* p = reinterpret_cast<T*>(bytes.data());
  for (int j = 0; j < s.rows; ++j)
    for (int i = 0; i < s.cols; ++i) p[j * s.cols + i] = static_cast<T>(s.stored(i, j, k));
  return bytes;
}

/// Writes slice k of a series to `file`.
void writeSlice(const SeriesSpec& s, int k, const fs::path& file, int instanceNumber) {
  std::vector<char> bytes;
  switch (s.pixelType) {
    case gdcm::PixelFormat::UINT8:
      bytes = pixelBytes<std::uint8_t>(s, k);
      break;
    case gdcm::PixelFormat::UINT16:
      bytes = pixelBytes<std::uint16_t>(s, k);
      break;
    case gdcm::PixelFormat::INT32:
      bytes = pixelBytes<std::int32_t>(s, k);
      break;
    default:
      bytes = pixelBytes<std::int16_t>(s, k);
      break;
  }
  viren::test::DicomSlice slice;
  slice.cols = static_cast<unsigned>(s.cols);
  slice.rows = static_cast<unsigned>(s.rows);
  slice.pixelType = s.pixelType;
  slice.monochrome1 = s.monochrome1;
  slice.position = s.ipp(k);
  const Vec3 r = s.row(), c = s.col();
  slice.orientation = {r[0], r[1], r[2], c[0], c[1], c[2]};
  slice.colSpacing = s.colSpacing;
  slice.rowSpacing = s.rowSpacing;
  slice.sliceSpacing = s.sliceSpacing;
  slice.slope = s.slope;
  slice.intercept = s.intercept;
  slice.pixels = {bytes.data(), bytes.size()};
  gdcm::ImageWriter writer;
  viren::test::setDicomImage(writer.GetImage(), slice);
  if (s.jpeg2000) {
    gdcm::ImageChangeTransferSyntax change;
    change.SetTransferSyntax(gdcm::TransferSyntax::JPEG2000Lossless);
    change.SetInput(writer.GetImage());
    ASSERT_TRUE(change.Change());
    writer.SetImage(change.GetOutput());
  }
  gdcm::DataSet& ds = writer.GetFile().GetDataSet();
  setDicomString(ds, 0x0008, 0x0016, gdcm::VR::UI, viren::test::kCtImageStorage);
  setDicomString(ds, 0x0008, 0x0020, gdcm::VR::DA, "20240102");
  setDicomString(ds, 0x0008, 0x0060, gdcm::VR::CS, s.modality);
  setDicomString(ds, 0x0008, 0x103E, gdcm::VR::LO, s.description);
  setDicomString(ds, 0x0010, 0x0010, gdcm::VR::PN, "Test^Patient");
  setDicomString(ds, 0x0018, 0x0050, gdcm::VR::DS, "1.25");
  setDicomString(ds, 0x0020, 0x000D, gdcm::VR::UI, s.studyUid);
  setDicomString(ds, 0x0020, 0x000E, gdcm::VR::UI, s.seriesUid);  // may be empty: stays empty
  setDicomString(ds, 0x0020, 0x0011, gdcm::VR::IS, s.seriesNumber);
  setDicomString(ds, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(instanceNumber));
  setDicomString(ds, 0x0020, 0x0052, gdcm::VR::UI, s.frameOfReference);
  writer.SetFileName(file.string().c_str());
  ASSERT_TRUE(writer.Write()) << file;
}

std::string randomName(std::mt19937& rng) {
  static const char kChars[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::uniform_int_distribution<int> d(0, 35);
  std::string n;
  for (int q = 0; q < 12; ++q) n.push_back(kChars[d(rng)]);
  return n;
}

/// Writes a series with random file names (no extension) in shuffled order; `nestedEvery` > 0
/// puts every n-th file into sub/deeper/. Returns the paths by slice index.
std::vector<fs::path> writeSeries(const SeriesSpec& s, const fs::path& dir, std::mt19937& rng,
                                  int nestedEvery = 0) {
  std::vector<int> order(s.slices);
  for (int k = 0; k < s.slices; ++k) order[k] = k;
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<fs::path> paths(s.slices);
  const fs::path nested = dir / "sub" / "deeper";
  for (int q = 0; q < s.slices; ++q) {
    const int k = order[q];
    fs::path folder = (nestedEvery > 0 && k % nestedEvery == 0) ? nested : dir;
    fs::create_directories(folder);
    paths[k] = folder / randomName(rng);
    // Instance numbers deliberately scrambled: sorting must use positions.
    writeSlice(s, k, paths[k], 1000 - 7 * q);
  }
  return paths;
}

/// Reads `path` (folder or file) with a default reader.
viren::Volume readVolume(const fs::path& path) {
  return DicomSeriesReader().read(path.string(), viren::nullProgress().range());
}

/// Reads `path` with a default reader and returns the IoError message (fails when none is
/// thrown).
std::string readErrorOf(const fs::path& path) {
  return ioErrorOf([&] { readVolume(path); });
}

void expectNear(const Vec3& a, const Vec3& b, double tol, const char* what) {
  for (int q = 0; q < 3; ++q) EXPECT_NEAR(a[q], b[q], tol) << what << " component " << q;
}

}  // namespace

// (1) The oblique synthetic CT: every voxel and the world position of the corners.
TEST(DicomSeriesReader, SyntheticObliqueSeriesShuffledWithGarbage) {
  const fs::path dir = viren::test::scratchDir("dicom_oblique");
  std::mt19937 rng(1234);
  SeriesSpec s;
  writeSeries(s, dir, rng, /*nestedEvery=*/4);
  writeAll(dir / "notes.txt", "this folder holds a synthetic CT series\n");
  writeAll(dir / "sub" / "README", "not DICOM either");
  {
    std::string junk(3000, '\0');
    for (auto& c : junk) c = static_cast<char>(rng());
    writeAll(dir / "sub" / "junk.bin", junk);
  }
  writeAll(dir / "DICOMDIR", std::string(128, '\0') + "DICM" + std::string(40, 'x'));

  DicomSeriesReader reader;
  EXPECT_EQ(reader.canRead(dir.string()), 2);
  viren::Progress progress;
  viren::Volume v = reader.read(dir.string(), progress.range());
  EXPECT_DOUBLE_EQ(progress.fraction(), 1.0);

  const auto& g = v.geometry();
  ASSERT_EQ(g.dimensions, (std::array<std::int64_t, 3>{64, 48, 30}));
  EXPECT_EQ(v.scalarType(), viren::ScalarType::Int16);
  EXPECT_NEAR(g.spacing[0], 0.7, 1e-9);
  EXPECT_NEAR(g.spacing[1], 0.8, 1e-9);
  EXPECT_NEAR(g.spacing[2], 1.25, 1e-6);
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 64; ++i)
        ASSERT_EQ(v.valueAt(i, j, k), i + 2 * j + 3 * k - 1024) << i << "," << j << "," << k;

  // World positions against the IPPs that were written.
  expectNear(g.indexToWorld({0, 0, 0}), s.ipp(0), 1e-4, "voxel (0,0,0)");
  const Vec3 r = s.row(), c = s.col();
  const Vec3 p0 = s.ipp(0);
  expectNear(g.indexToWorld({63, 0, 0}),
             {p0[0] + 63 * 0.7 * r[0], p0[1] + 63 * 0.7 * r[1], p0[2] + 63 * 0.7 * r[2]}, 1e-4,
             "voxel (nx-1,0,0)");
  expectNear(g.indexToWorld({0, 47, 0}),
             {p0[0] + 47 * 0.8 * c[0], p0[1] + 47 * 0.8 * c[1], p0[2] + 47 * 0.8 * c[2]}, 1e-4,
             "voxel (0,ny-1,0)");
  expectNear(g.indexToWorld({0, 0, 29}), s.ipp(29), 1e-4, "voxel (0,0,nz-1)");
  expectNear(g.axisDirection(2), s.normal(), 1e-6, "slice normal");

  const auto& md = v.metadata();
  EXPECT_EQ(md.modality, "CT");
  EXPECT_EQ(md.seriesDescription, "synthetic CT");
  EXPECT_EQ(md.patientName, "Test^Patient");  // as stored: the overlays format its parts
  EXPECT_EQ(md.studyDate, "20240102");
  EXPECT_EQ(md.sourceFormat, "DICOM");
  EXPECT_EQ(md.sourcePath, dir.string());
  EXPECT_EQ(md.extra.count("other_series"), 0u);
  EXPECT_EQ(md.extra.count("warning"), 0u);
}

TEST(DicomSeriesReader, SingleThreadGivesTheSameVolume) {
  const fs::path dir = viren::test::scratchDir("dicom_threads");
  std::mt19937 rng(7);
  SeriesSpec s;
  s.slices = 9;
  writeSeries(s, dir, rng);
  DicomSeriesReader multi, single;
  multi.setMaxThreads(4);
  single.setMaxThreads(1);
  viren::Volume a = multi.read(dir.string(), viren::nullProgress().range());
  viren::Volume b = single.read(dir.string(), viren::nullProgress().range());
  ASSERT_EQ(a.byteSize(), b.byteSize());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.byteSize()), 0);
  EXPECT_TRUE(a.geometry().approxEquals(b.geometry()));
}

// Patient and study identity for the corner overlays: every tag, trimmed of its padding (odd
// lengths are padded with a space by the writer), the name as stored with its '^'.
TEST(DicomSeriesReader, PatientAndStudyIdentityFromTheTags) {
  const fs::path dir = viren::test::scratchDir("dicom_identity");
  viren::test::DicomIdentity id;
  id.patientName = "DOE^JAN";  // 7 characters: stored as "DOE^JAN "
  id.patientId = "P123456";
  id.patientBirthDate = "19700131";
  id.patientSex = "F";
  id.studyDate = "20250317";
  id.studyDescription = "CT colonography";
  id.seriesNumber = "7";
  id.institutionName = "St Elsewhere Hospital";
  for (int k = 0; k < 3; ++k)
    ASSERT_TRUE(viren::test::writeSmallCtSlice((dir / ("s" + std::to_string(k))).string(), k, 8, 6,
                                               "identity", "1.2.3.4.5", id));
  const viren::Volume v = DicomSeriesReader().read(dir.string(), viren::nullProgress().range());
  const auto& md = v.metadata();
  EXPECT_EQ(md.patientName, "DOE^JAN");
  EXPECT_EQ(md.patientId, "P123456");
  EXPECT_EQ(md.patientBirthDate, "19700131");
  EXPECT_EQ(md.patientSex, "F");
  EXPECT_EQ(md.studyDate, "20250317");
  EXPECT_EQ(md.studyDescription, "CT colonography");
  EXPECT_EQ(md.seriesNumber, "7");
  EXPECT_EQ(md.institutionName, "St Elsewhere Hospital");
  EXPECT_EQ(md.modality, "CT");
  EXPECT_EQ(md.seriesDescription, "identity");

  // The scan lists the same identity per series.
  const auto series = DicomSeriesReader().scanFolder(dir.string(), viren::nullProgress().range());
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(series[0].patientName, "DOE^JAN");
  EXPECT_EQ(series[0].patientSex, "F");
  EXPECT_EQ(series[0].institutionName, "St Elsewhere Hospital");
}

// Latin-1 names (ISO_IR 100) come out in UTF-8; a series without identity tags leaves the
// fields empty.
TEST(DicomSeriesReader, IdentityTextInUtf8AndEmptyWhenAbsent) {
  const fs::path dir = viren::test::scratchDir("dicom_identity_latin1");
  viren::test::DicomIdentity id;
  id.characterSet = "ISO_IR 100";
  id.patientName = "M\xfcller^J\xfcrg";  // Müller^Jürg in Latin-1
  id.institutionName = "H\xf4pital";     // Hôpital
  for (int k = 0; k < 2; ++k)
    ASSERT_TRUE(viren::test::writeSmallCtSlice((dir / ("s" + std::to_string(k))).string(), k, 8, 6,
                                               "latin1", "1.2.3.4.6", id));
  const viren::Volume v = DicomSeriesReader().read(dir.string(), viren::nullProgress().range());
  EXPECT_EQ(v.metadata().patientName, "M\xc3\xbcller^J\xc3\xbcrg");
  EXPECT_EQ(v.metadata().institutionName, "H\xc3\xb4pital");

  const fs::path bare = viren::test::scratchDir("dicom_identity_none");
  for (int k = 0; k < 2; ++k)
    ASSERT_TRUE(viren::test::writeSmallCtSlice((bare / ("s" + std::to_string(k))).string(), k, 8, 6,
                                               "bare", "1.2.3.4.7"));
  const viren::Volume b = DicomSeriesReader().read(bare.string(), viren::nullProgress().range());
  const auto& md = b.metadata();
  EXPECT_EQ(md.patientName, "");
  EXPECT_EQ(md.patientId, "");
  EXPECT_EQ(md.patientBirthDate, "");
  EXPECT_EQ(md.patientSex, "");
  // (No check of the Study Date: GDCM's writer puts today's date there when it is missing.)
  EXPECT_EQ(md.studyDescription, "");
  EXPECT_EQ(md.seriesNumber, "");
  EXPECT_EQ(md.institutionName, "");
}

// (2) Two series in one folder: both listed, the larger one read, the other named.
TEST(DicomSeriesReader, TwoSeriesReadPicksTheLarger) {
  const fs::path dir = viren::test::scratchDir("dicom_two");
  std::mt19937 rng(99);
  SeriesSpec big;
  big.slices = 12;
  SeriesSpec small;
  small.slices = 5;
  small.cols = 32;
  small.rows = 32;
  small.seriesUid = "1.2.826.0.1.3680043.9.7777.1.2";
  small.description = "small localizer";
  small.seriesNumber = "7";
  small.azimuth = 0;
  small.tilt = 0;
  writeSeries(big, dir, rng);
  auto smallPaths = writeSeries(small, dir, rng);

  DicomSeriesReader reader;
  auto series = reader.scanFolder(dir.string(), viren::nullProgress().range());
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].fileCount(), 12u);
  EXPECT_EQ(series[0].uid, big.seriesUid);
  EXPECT_FALSE(series[0].uidSynthesized);
  EXPECT_EQ(series[0].dimensions, (std::array<std::int64_t, 3>{64, 48, 12}));
  EXPECT_EQ(series[1].fileCount(), 5u);
  EXPECT_EQ(series[1].description, "small localizer");
  EXPECT_EQ(series[1].modality, "CT");

  viren::Volume v = reader.read(dir.string(), viren::nullProgress().range());
  EXPECT_EQ(v.geometry().dimensions[2], 12);
  ASSERT_EQ(v.metadata().extra.count("other_series"), 1u);
  EXPECT_NE(v.metadata().extra.at("other_series").find("small localizer"), std::string::npos);

  // readSeries on the second entry.
  viren::Volume w = reader.readSeries(series[1], viren::nullProgress().range());
  EXPECT_EQ(w.geometry().dimensions, (std::array<std::int64_t, 3>{32, 32, 5}));

  // A single file reads the series it belongs to.
  EXPECT_EQ(reader.canRead(smallPaths[2].string()), 2);
  viren::Volume f = reader.read(smallPaths[2].string(), viren::nullProgress().range());
  EXPECT_EQ(f.geometry().dimensions, (std::array<std::int64_t, 3>{32, 32, 5}));
  EXPECT_NE(f.metadata().extra.at("other_series").find("synthetic CT"), std::string::npos);
}

// (3) Empty Series Instance UIDs: grouped by the attributes that are present.
TEST(DicomSeriesReader, EmptySeriesUidStillGroups) {
  const fs::path dir = viren::test::scratchDir("dicom_nouid");
  std::mt19937 rng(5);
  SeriesSpec a;
  a.slices = 8;
  a.seriesUid = "";
  a.studyUid = "";
  SeriesSpec b = a;
  b.slices = 4;
  b.description = "other reconstruction";
  b.seriesNumber = "4";
  writeSeries(a, dir, rng);
  writeSeries(b, dir, rng);

  DicomSeriesReader reader;
  auto series = reader.scanFolder(dir.string(), viren::nullProgress().range());
  ASSERT_EQ(series.size(), 2u);
  EXPECT_TRUE(series[0].uidSynthesized);
  EXPECT_FALSE(series[0].uid.empty());
  EXPECT_EQ(series[0].fileCount(), 8u);
  EXPECT_EQ(series[1].fileCount(), 4u);
  viren::Volume v = reader.read(dir.string(), viren::nullProgress().range());
  EXPECT_EQ(v.geometry().dimensions[2], 8);
  EXPECT_EQ(v.valueAt(5, 6, 7), 5 + 12 + 21 - 1024);
  EXPECT_EQ(v.metadata().extra.count("series_instance_uid"), 0u);
}

// (4) A missing slice makes the spacing inconsistent.
TEST(DicomSeriesReader, InconsistentSpacingIsRefused) {
  const fs::path dir = viren::test::scratchDir("dicom_gap");
  std::mt19937 rng(11);
  SeriesSpec s;
  s.slices = 10;
  s.position = [](const SeriesSpec& sp, int k) {
    return sp.onNormal(k < 6 ? k : k + 1);  // slot 6 missing
  };
  writeSeries(s, dir, rng);
  std::string msg = readErrorOf(dir);
  EXPECT_NE(msg.find("spacing"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1.250"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2.500"), std::string::npos) << msg;
}

TEST(DicomSeriesReader, GantryTiltIsDetected) {
  const fs::path dir = viren::test::scratchDir("dicom_tilt");
  std::mt19937 rng(12);
  SeriesSpec s;
  s.slices = 6;
  s.azimuth = 0;
  s.tilt = 0;
  s.position = [](const SeriesSpec& sp, int k) {
    // Positions shear along y by tan(10 deg) per mm of z.
    const double z = k * sp.sliceSpacing;
    return Vec3{sp.origin[0], sp.origin[1] + z * std::tan(10 * std::numbers::pi / 180),
                sp.origin[2] + z};
  };
  writeSeries(s, dir, rng);
  std::string msg = readErrorOf(dir);
  EXPECT_NE(msg.find("tilt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("10.0 degrees"), std::string::npos) << msg;
}

TEST(DicomSeriesReader, DuplicatePositionKeepsFirstWithWarning) {
  const fs::path dir = viren::test::scratchDir("dicom_dup");
  std::mt19937 rng(13);
  SeriesSpec s;
  s.slices = 6;
  s.position = [](const SeriesSpec& sp, int k) {
    return sp.onNormal(k == 5 ? 2 : k);  // the last file repeats position 2
  };
  writeSeries(s, dir, rng);
  viren::Volume v = readVolume(dir);
  EXPECT_EQ(v.geometry().dimensions[2], 5);
  ASSERT_EQ(v.metadata().extra.count("warning"), 1u);
  EXPECT_NE(v.metadata().extra.at("warning").find("1 slice"), std::string::npos);
}

TEST(DicomSeriesReader, DifferentSizesInOneSeriesAreRefused) {
  const fs::path dir = viren::test::scratchDir("dicom_sizes");
  std::mt19937 rng(14);
  SeriesSpec s;
  s.slices = 4;
  writeSeries(s, dir, rng);
  SeriesSpec other = s;  // same Series UID, different size
  other.cols = 40;
  other.slices = 1;
  other.origin = s.ipp(4);
  writeSeries(other, dir, rng);
  std::string msg = readErrorOf(dir);
  EXPECT_NE(msg.find("different sizes"), std::string::npos) << msg;
}

TEST(DicomSeriesReader, SingleSliceUsesSliceThickness) {
  const fs::path dir = viren::test::scratchDir("dicom_single");
  std::mt19937 rng(15);
  SeriesSpec s;
  s.slices = 1;
  auto paths = writeSeries(s, dir, rng);
  viren::Volume v = readVolume(paths[0]);
  EXPECT_EQ(v.geometry().dimensions, (std::array<std::int64_t, 3>{64, 48, 1}));
  EXPECT_NEAR(v.geometry().spacing[2], 1.25, 1e-9);  // SliceThickness written as 1.25
  expectNear(v.geometry().origin, s.ipp(0), 1e-4, "origin");
}

TEST(DicomSeriesReader, NonIntegralRescaleGivesFloat) {
  const fs::path dir = viren::test::scratchDir("dicom_float");
  std::mt19937 rng(16);
  SeriesSpec s;
  s.slices = 3;
  s.modality = "PT";
  s.slope = 0.5;
  s.intercept = 0.25;
  writeSeries(s, dir, rng);
  viren::Volume v = readVolume(dir);
  EXPECT_EQ(v.scalarType(), viren::ScalarType::Float32);
  EXPECT_FLOAT_EQ(v.valueAt(3, 4, 2), (3 + 8 + 6) * 0.5 + 0.25);
}

TEST(DicomSeriesReader, ValuesBeyondInt16GiveFloat) {
  const fs::path dir = viren::test::scratchDir("dicom_u16");
  std::mt19937 rng(17);
  SeriesSpec s;
  s.slices = 4;
  s.modality = "MR";
  s.pixelType = gdcm::PixelFormat::UINT16;
  s.intercept = 0;
  s.stored = [](int i, int j, int k) { return k == 3 && i == 1 && j == 1 ? 40000.0 : i + j + k; };
  writeSeries(s, dir, rng);
  viren::Volume v = readVolume(dir);
  EXPECT_EQ(v.scalarType(), viren::ScalarType::Float32);
  EXPECT_EQ(v.valueAt(1, 1, 3), 40000.0);
  EXPECT_EQ(v.valueAt(2, 3, 1), 6.0);
}

TEST(DicomSeriesReader, Uint8AndMonochrome1) {
  const fs::path dir = viren::test::scratchDir("dicom_mono1");
  std::mt19937 rng(18);
  SeriesSpec s;
  s.slices = 3;
  s.modality = "OT";
  s.pixelType = gdcm::PixelFormat::UINT8;
  s.intercept = 0;
  s.monochrome1 = true;
  writeSeries(s, dir, rng);
  viren::Volume v = readVolume(dir);
  EXPECT_EQ(v.scalarType(), viren::ScalarType::Int16);
  // MONOCHROME1: inverted to MONOCHROME2 (255 - stored).
  EXPECT_EQ(v.valueAt(4, 5, 2), 255 - (4 + 10 + 6));
}

TEST(DicomSeriesReader, Jpeg2000SyntheticSeries) {
  const fs::path dir = viren::test::scratchDir("dicom_j2k");
  std::mt19937 rng(19);
  SeriesSpec s;
  s.slices = 4;
  s.jpeg2000 = true;
  writeSeries(s, dir, rng);
  viren::Volume v = readVolume(dir);
  ASSERT_EQ(v.geometry().dimensions, (std::array<std::int64_t, 3>{64, 48, 4}));
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 64; ++i) ASSERT_EQ(v.valueAt(i, j, k), i + 2 * j + 3 * k - 1024);
}

TEST(DicomSeriesReader, CancelStopsTheRead) {
  const fs::path dir = viren::test::scratchDir("dicom_cancel");
  std::mt19937 rng(20);
  SeriesSpec s;
  s.slices = 3;
  writeSeries(s, dir, rng);
  DicomSeriesReader reader;
  viren::Progress progress;
  progress.cancel();
  EXPECT_THROW(reader.read(dir.string(), progress.range()), viren::Canceled);
}

// (5) Empty folders, garbage, truncated and corrupt files: clear IoErrors, never a crash.
TEST(DicomSeriesReader, EmptyFolderAndGarbageOnly) {
  DicomSeriesReader reader;
  const fs::path empty = viren::test::scratchDir("dicom_empty");
  EXPECT_EQ(reader.canRead(empty.string()), 0);
  std::string msg = readErrorOf(empty);
  EXPECT_NE(msg.find("no DICOM files found in " + empty.string()), std::string::npos) << msg;

  const fs::path garbage = viren::test::scratchDir("dicom_garbage");
  writeAll(garbage / "a.txt", "hello\n");
  writeAll(garbage / "empty", "");
  writeAll(garbage / "zeros", std::string(4096, '\0'));
  writeAll(garbage / "fake_preamble", std::string(128, 'x') + "DICMgarbage-garbage-garbage");
  std::mt19937 rng(21);
  std::string junk(10000, '\0');
  for (auto& c : junk) c = static_cast<char>(rng());
  writeAll(garbage / "random.bin", junk);
  EXPECT_EQ(reader.canRead(garbage.string()), 0);
  EXPECT_EQ(reader.canRead((garbage / "a.txt").string()), 0);
  msg = readErrorOf(garbage);
  EXPECT_NE(msg.find("no DICOM files found"), std::string::npos) << msg;
  msg = readErrorOf(garbage / "a.txt");
  EXPECT_NE(msg.find("not a DICOM file"), std::string::npos) << msg;
  msg = readErrorOf(garbage / "does_not_exist");
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
  msg = ioErrorOf([&] {
    reader.scanFolder((garbage / "does_not_exist").string(), viren::nullProgress().range());
  });
  EXPECT_NE(msg.find("not a folder"), std::string::npos) << msg;
  EXPECT_EQ(reader.canRead((garbage / "does_not_exist").string()), 0);
}

TEST(DicomSeriesReader, FileTruncatedInItsHeaderIsSkipped) {
  const fs::path dir = viren::test::scratchDir("dicom_trunc_header");
  std::mt19937 rng(22);
  SeriesSpec s;
  s.slices = 5;
  auto paths = writeSeries(s, dir, rng);
  const std::string bytes = readAll(paths[0]);
  // Every cut inside the header: GDCM itself would abort on these (assertions).
  for (std::size_t cut : {10u, 131u, 140u, 200u, 300u, 400u, 600u}) {
    writeAll(dir / ("cut_" + std::to_string(cut)), bytes.substr(0, cut));
    EXPECT_FALSE(DicomSeriesReader::isDicomFile((dir / ("cut_" + std::to_string(cut))).string()));
  }
  viren::Volume v = readVolume(dir);
  EXPECT_EQ(v.geometry().dimensions[2], 5);
  ASSERT_EQ(v.metadata().extra.count("skipped_files"), 1u);

  // Only truncated files left: a clear message. The cuts are placed by the elements they cut,
  // not at fixed offsets: GDCM's generated UIDs vary in length from run to run.
  const auto tagAt = [&](std::uint16_t g, std::uint16_t e) {
    const char t[4] = {static_cast<char>(g & 0xFF), static_cast<char>(g >> 8),
                       static_cast<char>(e & 0xFF), static_cast<char>(e >> 8)};
    const std::size_t at = bytes.find(std::string(t, 4), 132);
    EXPECT_NE(at, std::string::npos);
    return at;
  };
  const std::size_t name = tagAt(0x0010, 0x0010);  // Patient's Name, explicit VR: value at +8
  const std::size_t rowsTag = tagAt(0x0028, 0x0010);
  // Inside Patient's Name's value; just after Rows (an element boundary: an image header with
  // no pixel data). A cut in the pixel data is the next test's.
  for (std::size_t cut : {name + 8 + 4, rowsTag + 10}) {
    const fs::path only = viren::test::scratchDir("dicom_trunc_only");
    writeAll(only / "cut", bytes.substr(0, cut));
    std::string msg = readErrorOf(only);
    EXPECT_NE(msg.find("no DICOM files found"), std::string::npos) << cut << ": " << msg;
    EXPECT_NE(msg.find("1 truncated or corrupt"), std::string::npos) << cut << ": " << msg;
  }
}

TEST(DicomSeriesReader, FileTruncatedInItsPixelDataFailsClearly) {
  const fs::path dir = viren::test::scratchDir("dicom_trunc_pixels");
  std::mt19937 rng(23);
  SeriesSpec s;
  s.slices = 5;
  auto paths = writeSeries(s, dir, rng);
  const std::string bytes = readAll(paths[2]);
  writeAll(paths[2], bytes.substr(0, bytes.size() - 1000));
  std::string msg = readErrorOf(dir);
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  EXPECT_NE(msg.find(paths[2].string()), std::string::npos) << msg;
}

TEST(DicomSeriesReader, FileTruncatedInCompressedPixelDataFailsClearly) {
  const fs::path dir = viren::test::scratchDir("dicom_trunc_j2k");
  std::mt19937 rng(24);
  SeriesSpec s;
  s.slices = 3;
  s.jpeg2000 = true;
  s.stored = [](int i, int j, int k) {  // noise: a codestream of several KB
    return static_cast<double>((i * 7919 + j * 104729 + k * 1299709 + i * j * 31) % 2000);
  };
  auto paths = writeSeries(s, dir, rng);
  const std::string bytes = readAll(paths[1]);
  const auto pixelTag = bytes.find(std::string("\xE0\x7F\x10\x00", 4));
  ASSERT_NE(pixelTag, std::string::npos);
  ASSERT_GT(bytes.size() - pixelTag, 2000u);
  // Cuts inside the pixel data element header, the fragment headers, the codestream, and the
  // sequence delimiter.
  for (std::size_t keep :
       {pixelTag + 6, pixelTag + 14, pixelTag + 30, pixelTag + 1000, bytes.size() - 4}) {
    SCOPED_TRACE("kept " + std::to_string(keep) + " of " + std::to_string(bytes.size()) +
                 " bytes, pixel data at " + std::to_string(pixelTag));
    writeAll(paths[1], bytes.substr(0, keep));
    std::string msg = readErrorOf(dir);
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  }
}

TEST(DicomSeriesReader, CorruptPixelDataFailsClearly) {
  // (a) native pixel data shorter than rows x columns: the element length is consistent with the
  // file, so only the size check catches it.
  {
    const fs::path dir = viren::test::scratchDir("dicom_short_pixels");
    std::mt19937 rng(25);
    SeriesSpec s;
    s.slices = 3;
    auto paths = writeSeries(s, dir, rng);
    SeriesSpec shortSlice = s;
    shortSlice.rows = 20;  // writes 64 x 20 pixels ...
    writeSlice(shortSlice, 1, paths[1], 1);
    // ... then claim 48 rows again in the header.
    std::string bytes = readAll(paths[1]);
    const char rowsTag[] = {0x28, 0x00, 0x10, 0x00, 'U', 'S', 0x02, 0x00};
    auto pos = bytes.find(std::string(rowsTag, 8));
    ASSERT_NE(pos, std::string::npos);
    bytes[pos + 8] = 48;
    writeAll(paths[1], bytes);
    std::string msg = readErrorOf(dir);
    EXPECT_NE(msg.find("corrupt"), std::string::npos) << msg;
    EXPECT_NE(msg.find(paths[1].string()), std::string::npos) << msg;
  }
  // (b) a JPEG-2000 codestream overwritten with noise (lengths intact).
  {
    const fs::path dir = viren::test::scratchDir("dicom_corrupt_j2k");
    std::mt19937 rng(26);
    SeriesSpec s;
    s.slices = 3;
    s.jpeg2000 = true;
    auto paths = writeSeries(s, dir, rng);
    std::string bytes = readAll(paths[0]);
    const std::string soc("\xFF\x4F\xFF\x51", 4);  // J2K start of codestream + SIZ marker
    auto pos = bytes.find(soc);
    ASSERT_NE(pos, std::string::npos);
    for (std::size_t q = pos; q < bytes.size() - 20; ++q) bytes[q] = static_cast<char>(rng());
    writeAll(paths[0], bytes);
    std::string msg = readErrorOf(dir);
    EXPECT_NE(msg.find(paths[0].string()), std::string::npos) << msg;
  }
}

TEST(DicomSeriesReader, RandomTruncationsNeverCrash) {
  const fs::path dir = viren::test::scratchDir("dicom_fuzz_cut");
  std::mt19937 rng(27);
  SeriesSpec s;
  s.slices = 1;
  auto paths = writeSeries(s, dir, rng);
  const std::string bytes = readAll(paths[0]);
  DicomSeriesReader reader;
  const fs::path file = dir / "f";
  fs::remove(paths[0]);
  for (std::size_t cut = 0; cut < bytes.size(); cut += 37) {
    writeAll(file, bytes.substr(0, cut));
    try {
      reader.read(dir.string(), viren::nullProgress().range());
      ADD_FAILURE() << "a file cut at " << cut << " of " << bytes.size() << " was read";
    } catch (const viren::IoError&) {
    }
  }
}

// (6) The real JPEG-2000 series.
TEST(DicomSeriesReader, RealJpeg2000Series) {
  VIREN_REQUIRE_SHARED_DATA(dir, "dicom_jpeg2000_series");
  DicomSeriesReader reader;
  EXPECT_EQ(reader.canRead(dir.string()), 2);
  auto series = reader.scanFolder(dir.string(), viren::nullProgress().range());
  ASSERT_EQ(series.size(), 1u);
  EXPECT_TRUE(series[0].uidSynthesized);
  EXPECT_EQ(series[0].fileCount(), 20u);

  viren::Volume v = reader.read(dir.string(), viren::nullProgress().range());
  const auto& g = v.geometry();
  ASSERT_EQ(g.dimensions, (std::array<std::int64_t, 3>{512, 512, 20}));
  EXPECT_NEAR(g.spacing[2], 2.0, 1e-6);
  EXPECT_NEAR(g.spacing[0], 0.9765625, 1e-9);
  EXPECT_NEAR(g.spacing[1], 0.9765625, 1e-9);
  EXPECT_EQ(v.scalarType(), viren::ScalarType::Int16);
  auto [lo, hi] = v.range();
  EXPECT_EQ(lo, -1024);
  EXPECT_EQ(hi, 1839);
  // The first sorted slice is the most inferior one (z = -804.5): k runs towards +z (superior).
  EXPECT_NEAR(g.origin[0], -249.51171875, 1e-6);
  EXPECT_NEAR(g.origin[1], -437.51171875, 1e-6);
  EXPECT_NEAR(g.origin[2], -804.5, 1e-6);
  expectNear(g.axisDirection(2), {0, 0, 1}, 1e-9, "slice normal");
  expectNear(g.indexToWorld({0, 0, 19}), {-249.51171875, -437.51171875, -766.5}, 1e-6,
             "last slice");
  EXPECT_EQ(v.metadata().modality, "CT");
  EXPECT_EQ(v.metadata().seriesDescription, "CT Body 3.0");
  EXPECT_EQ(v.metadata().studyDate, "20221208");
}
