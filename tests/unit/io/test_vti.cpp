// Tests of the VTK XML image (.vti) reader and writer: round trip with an oblique direction and
// anisotropic spacing, world positions of known voxels, and broken files -> IoError.

#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>

#include "IoTestHelpers.h"
#include "TestData.h"
#include "VtkMessageCheck.h"
#include "viren/core/Error.h"
#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/io/VtiFormat.h"

namespace fs = std::filesystem;
using viren::ImageGeometry;
using viren::Vec3;
using viren::Volume;
using viren::io::VtiReader;
using viren::io::VtiWriter;
using viren::test::ioErrorOf;
using viren::test::readAll;
using viren::test::writeAll;

namespace {

/// An oblique, mirrored, anisotropic geometry (rotation about an oblique axis, then a mirrored
/// first axis).
ImageGeometry obliqueGeometry() {
  ImageGeometry g;
  g.dimensions = {17, 11, 7};
  g.origin = {-12.5, 40.25, 3.0};
  g.spacing = {0.7, 0.8, 1.25};
  const double a = 20 * std::numbers::pi / 180, b = 15 * std::numbers::pi / 180;
  // Rz(a) * Rx(b), then column 0 negated.
  const viren::Mat3 rz{std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
  const viren::Mat3 rx{1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b)};
  g.direction = viren::matMul(rz, rx);
  for (int r = 0; r < 3; ++r) g.direction[r * 3] = -g.direction[r * 3];
  return g;
}

Volume patternVolume(viren::ScalarType type) {
  Volume v(obliqueGeometry(), type);
  const auto& d = v.geometry().dimensions;
  viren::dispatchScalar(type, v.data(), [&](auto* p) {
    using T = std::remove_pointer_t<decltype(p)>;
    for (std::int64_t k = 0; k < d[2]; ++k)
      for (std::int64_t j = 0; j < d[1]; ++j)
        for (std::int64_t i = 0; i < d[0]; ++i)
          p[i + d[0] * (j + d[1] * k)] = static_cast<T>(i + 3 * j - 5 * k);
  });
  return v;
}

}  // namespace

TEST(VtiFormat, RoundTripObliqueAnisotropic) {
  const fs::path dir = viren::test::scratchDir("vti_roundtrip");
  for (auto type :
       {viren::ScalarType::Int16, viren::ScalarType::Float32, viren::ScalarType::Int32}) {
    Volume v = patternVolume(type);
    const fs::path file = dir / ("v_" + viren::scalarTypeName(type) + ".vti");
    VtiWriter().write(v, file.string(), viren::nullProgress().range());

    VtiReader reader;
    EXPECT_EQ(reader.canRead(file.string()), 2);
    Volume w = reader.read(file.string(), viren::nullProgress().range());
    EXPECT_EQ(w.scalarType(), type);
    EXPECT_TRUE(w.geometry().approxEquals(v.geometry(), 1e-9));
    ASSERT_EQ(w.byteSize(), v.byteSize());
    EXPECT_EQ(std::memcmp(w.data(), v.data(), v.byteSize()), 0);
    // World positions of known voxels.
    for (Vec3 idx :
         {Vec3{0, 0, 0}, Vec3{16, 0, 0}, Vec3{0, 10, 0}, Vec3{0, 0, 6}, Vec3{16, 10, 6}}) {
      const Vec3 a = v.geometry().indexToWorld(idx), b = w.geometry().indexToWorld(idx);
      for (int q = 0; q < 3; ++q) EXPECT_NEAR(a[q], b[q], 1e-9);
    }
    EXPECT_EQ(w.metadata().sourceFormat, "VTI");
  }
}

TEST(VtiFormat, ExtentStartAndNegativeSpacingAreFolded) {
  const fs::path dir = viren::test::scratchDir("vti_extent");
  vtkNew<vtkImageData> img;
  img->SetExtent(2, 5, 10, 12, -1, 0);
  img->SetOrigin(1, 2, 3);
  img->SetSpacing(-0.5, 2, 1);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(img->GetScalarPointer());
  for (int q = 0; q < 4 * 3 * 2; ++q) p[q] = static_cast<unsigned char>(q);
  const fs::path file = dir / "extent.vti";
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(img);
  writer->SetFileName(file.string().c_str());
  ASSERT_EQ(writer->Write(), 1);

  Volume v = VtiReader().read(file.string(), viren::nullProgress().range());
  const auto& g = v.geometry();
  EXPECT_EQ(g.dimensions, (std::array<std::int64_t, 3>{4, 3, 2}));
  EXPECT_EQ(v.scalarType(), viren::ScalarType::UInt8);
  EXPECT_GT(g.spacing[0], 0);
  // VTK's world position of point (i, j, k) of the extent = origin + spacing * (i, j, k).
  for (int k = -1; k <= 0; ++k)
    for (int j = 10; j <= 12; ++j)
      for (int i = 2; i <= 5; ++i) {
        const Vec3 w = g.indexToWorld({double(i - 2), double(j - 10), double(k + 1)});
        EXPECT_NEAR(w[0], 1 - 0.5 * i, 1e-12);
        EXPECT_NEAR(w[1], 2 + 2.0 * j, 1e-12);
        EXPECT_NEAR(w[2], 3 + 1.0 * k, 1e-12);
        EXPECT_EQ(v.valueAt(i - 2, j - 10, k + 1), (i - 2) + 4 * ((j - 10) + 3 * (k + 1)));
      }
}

TEST(VtiFormat, MultiComponentIsRefused) {
  const fs::path dir = viren::test::scratchDir("vti_rgb");
  vtkNew<vtkImageData> img;
  img->SetDimensions(4, 4, 2);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  std::memset(img->GetScalarPointer(), 7, 4 * 4 * 2 * 3);
  const fs::path file = dir / "rgb.vti";
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(img);
  writer->SetFileName(file.string().c_str());
  ASSERT_EQ(writer->Write(), 1);
  std::string msg =
      ioErrorOf([&] { VtiReader().read(file.string(), viren::nullProgress().range()); });
  EXPECT_NE(msg.find("3 components"), std::string::npos) << msg;
}

TEST(VtiFormat, BrokenFilesGiveIoError) {
  const fs::path dir = viren::test::scratchDir("vti_broken");
  Volume v = patternVolume(viren::ScalarType::Int16);
  const fs::path good = dir / "good.vti";
  VtiWriter().write(v, good.string(), viren::nullProgress().range());
  const std::string bytes = readAll(good);
  VtiReader reader;

  // Truncated at several places: inside the XML, inside the appended data.
  for (double frac : {0.05, 0.3, 0.6, 0.9, 0.99}) {
    const fs::path f = dir / ("cut_" + std::to_string(int(frac * 100)) + ".vti");
    writeAll(f, bytes.substr(0, static_cast<std::size_t>(bytes.size() * frac)));
    std::string msg = ioErrorOf([&] { reader.read(f.string(), viren::nullProgress().range()); });
    EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
  }
  // Garbage with a .vti name, an empty file, XML of another type, a missing file.
  writeAll(dir / "garbage.vti", "this is not XML at all\n");
  writeAll(dir / "empty.vti", "");
  writeAll(dir / "poly.vti",
           "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\"><PolyData>"
           "</PolyData></VTKFile>\n");
  for (const char* name : {"garbage.vti", "empty.vti", "poly.vti", "missing.vti"}) {
    std::string msg =
        ioErrorOf([&] { reader.read((dir / name).string(), viren::nullProgress().range()); });
    EXPECT_FALSE(msg.empty()) << name;
  }
  // The appended data overwritten with noise (sizes intact): the zlib stream breaks.
  {
    std::string noisy = bytes;
    const auto start = noisy.find("<AppendedData");
    ASSERT_NE(start, std::string::npos);
    const auto data = noisy.find('_', start) + 1;
    for (std::size_t q = data + 40; q < noisy.size() - 40; ++q) noisy[q] = char(q * 7919);
    writeAll(dir / "noise.vti", noisy);
    // VTK's zlib decompressor, which the reader creates inside Update() and VtiFormat cannot
    // observe, reports it too; the reader's error is the IoError checked here.
    const viren::test::ExpectVtkMessage zlibError("Zlib error while uncompressing data");
    std::string msg = ioErrorOf(
        [&] { reader.read((dir / "noise.vti").string(), viren::nullProgress().range()); });
    EXPECT_FALSE(msg.empty());
  }
}

TEST(VtiFormat, CanRead) {
  const fs::path dir = viren::test::scratchDir("vti_canread");
  VtiReader reader;
  writeAll(dir / "a.vti", "junk");
  writeAll(dir / "b.xml", "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\">");
  writeAll(dir / "c.txt", "hello");
  EXPECT_EQ(reader.canRead((dir / "a.vti").string()), 1);
  EXPECT_EQ(reader.canRead((dir / "b.xml").string()), 2);
  EXPECT_EQ(reader.canRead((dir / "c.txt").string()), 0);
  EXPECT_EQ(reader.canRead((dir / "none.vti").string()), 0);
  EXPECT_EQ(reader.canRead(dir.string()), 0);
}

TEST(VtiFormat, WriteToAMissingFolderFails) {
  Volume v = patternVolume(viren::ScalarType::Int16);
  std::string msg = ioErrorOf(
      [&] { VtiWriter().write(v, "/nonexistent_dir_viren/x.vti", viren::nullProgress().range()); });
  EXPECT_NE(msg.find("/nonexistent_dir_viren/x.vti"), std::string::npos) << msg;
}
