// The contracts of `viren-cli profile` and `viren-cli cpr` (issue 13): the JSON and CSV fields,
// the stenosis of a tube with a known Gaussian narrowing on an oblique, mirrored, anisotropic
// grid, --label, the CPR's NRRD header and PNG, and exit code 2 with a reason for a missing or
// malformed path, a path outside the object, bad options and an output that is an input.
#include <gtest/gtest.h>

#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "CliRunner.h"
#include "RawNrrd.h"
#include "TestData.h"
#include "viren/core/Volume.h"
#include "viren/io/NiftiFormat.h"

namespace {
using viren::test::runCli;
using P3 = std::array<double, 3>;

QJsonObject json(const std::string& text) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
}

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

/// A grid rotated about a tilted axis and mirrored, anisotropic, holding a tube along the world
/// direction `axis` through `centre` (the tube runs obliquely through the grid).
struct TubeGrid : viren::test::TestGrid {
  P3 centre{4.0, -7.0, 12.0};
  P3 axis{0.3, 0.2, 0.9327379053};  // unit
  TubeGrid() {
    nx = 56, ny = 60, nz = 50;
    spacing = {0.8, 0.7, 1.3};
    const double ax = 0.2, ay = -0.4, az = 0.5, th = std::sqrt(ax * ax + ay * ay + az * az);
    const double x = ax / th, y = ay / th, z = az / th, c = std::cos(th), s = std::sin(th),
                 t = 1 - c;
    dir = {t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
           t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
           t * x * z - s * y, t * y * z + s * x, t * z * z + c};
    for (int row = 0; row < 3; ++row) dir[row * 3 + 2] = -dir[row * 3 + 2];  // mirror axis k
    // Origin so that the grid's centre voxel is `centre`.
    const P3 mid = world((nx - 1) / 2.0, (ny - 1) / 2.0, (nz - 1) / 2.0);
    for (int a = 0; a < 3; ++a) origin[a] += centre[a] - mid[a];
  }
  P3 along(double t) const {
    return {centre[0] + t * axis[0], centre[1] + t * axis[1], centre[2] + t * axis[2]};
  }
};

constexpr double kRadius = 8.3, kDepth = 0.5, kSigma = 3.0;

class ProfileCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = viren::test::scratchDir("cli_profile");
    mask_ = file("tube.nrrd");
    // Label 2: the tube with a 50 % Gaussian narrowing at t = 0 (no label 1: --label 1 is
    // refused).
    std::vector<unsigned char> v(static_cast<std::size_t>(g_.nx) * g_.ny * g_.nz, 0);
    for (int k = 0; k < g_.nz; ++k)
      for (int j = 0; j < g_.ny; ++j)
        for (int i = 0; i < g_.nx; ++i) {
          const P3 w = g_.world(i, j, k);
          P3 d{w[0] - g_.centre[0], w[1] - g_.centre[1], w[2] - g_.centre[2]};
          const double t = d[0] * g_.axis[0] + d[1] * g_.axis[1] + d[2] * g_.axis[2];
          for (int a = 0; a < 3; ++a) d[a] -= t * g_.axis[a];
          const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          const double radius = kRadius * (1 - kDepth * std::exp(-t * t / (2 * kSigma * kSigma)));
          unsigned char value = 0;
          if (r <= radius && std::abs(t) <= 28) value = 2;
          v[i + g_.nx * (j + static_cast<std::size_t>(g_.ny) * k)] = value;
        }
    viren::test::writeRawNrrdU8(mask_, g_, v);
    path_ = writePath("tube.path.json", {g_.along(-22), g_.along(22)});
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string writePath(const std::string& name, const std::vector<P3>& points) const {
    std::ostringstream s;
    s.precision(12);
    s << "{\"points_mm\": [";
    for (std::size_t k = 0; k < points.size(); ++k)
      s << (k ? "," : "") << "[" << points[k][0] << "," << points[k][1] << "," << points[k][2]
        << "]";
    s << "]}";
    std::ofstream(file(name)) << s.str();
    return file(name);
  }

  std::filesystem::path dir_;
  TubeGrid g_;
  std::string mask_, path_;
};

}  // namespace

TEST_F(ProfileCli, JsonHoldsTheSamplesAndTheKnownStenosis) {
  const std::string out = file("profile.json");
  const auto r =
      runCli("profile " + mask_ + " --path " + path_ + " --label 2 --step-mm 0.5 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject line = json(r.out);
  EXPECT_EQ(line["output"].toString().toStdString(), out);
  EXPECT_EQ(line["samples"].toInt(), 89);
  const QJsonObject p = json(readFile(out));
  EXPECT_NEAR(p["length_mm"].toDouble(), 44, 1e-6);
  const QJsonArray samples = p["samples"].toArray();
  ASSERT_EQ(samples.size(), 89);
  for (const QJsonValue& sv : samples) {
    const QJsonObject s = sv.toObject();
    for (const char* key :
         {"s_mm", "point_mm", "tangent", "area_mm2", "perimeter_mm", "equivalent_diameter_mm",
          "min_diameter_mm", "max_diameter_mm", "inscribed_diameter_mm"})
      ASSERT_TRUE(s.contains(key)) << key;
    EXPECT_EQ(s["point_mm"].toArray().size(), 3);
    const QJsonArray t = s["tangent"].toArray();
    EXPECT_NEAR(
        t[0].toDouble() * g_.axis[0] + t[1].toDouble() * g_.axis[1] + t[2].toDouble() * g_.axis[2],
        1, 1e-9);
  }
  // Far from the narrowing the tube's diameter: within a voxel and 5 %.
  const QJsonObject first = samples[0].toObject();
  for (const char* key :
       {"equivalent_diameter_mm", "min_diameter_mm", "max_diameter_mm", "inscribed_diameter_mm"})
    EXPECT_NEAR(first[key].toDouble(), 2 * kRadius, 0.05 * 2 * kRadius) << key;
  const QJsonArray stenoses = p["stenoses"].toArray();
  ASSERT_EQ(stenoses.size(), 1) << readFile(out);
  const QJsonObject st = stenoses[0].toObject();
  for (const char* key : {"s_mm", "point_mm", "min_diameter_mm", "reference_diameter_mm",
                          "diameter_stenosis_percent", "area_stenosis_percent"})
    ASSERT_TRUE(st.contains(key)) << key;
  EXPECT_NEAR(st["s_mm"].toDouble(), 22, 1.0);
  EXPECT_NEAR(st["diameter_stenosis_percent"].toDouble(), 50, 5);
  EXPECT_NEAR(st["area_stenosis_percent"].toDouble(), 75, 5);
  EXPECT_NEAR(st["reference_diameter_mm"].toDouble(), 2 * kRadius, 0.05 * 2 * kRadius);
  std::printf(
      "tube d=%.1f mm with a 50 %% narrowing (oblique mirrored grid): stenosis %.1f %% "
      "(area %.1f %%) at s=%.2f mm, reference %.2f mm\n",
      2 * kRadius, st["diameter_stenosis_percent"].toDouble(),
      st["area_stenosis_percent"].toDouble(), st["s_mm"].toDouble(),
      st["reference_diameter_mm"].toDouble());

  // --min-stenosis above the narrowing's degree reports none.
  ASSERT_EQ(runCli("profile " + mask_ + " --path " + path_ + " --min-stenosis 60 -o " + out).code,
            0);
  EXPECT_EQ(json(readFile(out))["stenoses"].toArray().size(), 0);
}

TEST_F(ProfileCli, CsvHasOneHeaderRowAndOneRowPerSample) {
  const std::string out = file("profile.csv");
  const auto r = runCli("profile " + mask_ + " --path " + path_ + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream csv(readFile(out));
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "s_mm,point_mm_x,point_mm_y,point_mm_z,tangent_x,tangent_y,tangent_z,area_mm2,"
            "perimeter_mm,equivalent_diameter_mm,min_diameter_mm,max_diameter_mm,"
            "inscribed_diameter_mm");
  int rows = 0;
  while (std::getline(csv, row)) {
    ++rows;
    EXPECT_EQ(std::count(row.begin(), row.end(), ','), 12) << row;
  }
  EXPECT_EQ(rows, 45);
}

TEST_F(ProfileCli, BadInputExitsTwoWithAReason) {
  const std::string out = file("bad.json");
  auto expectRefused = [&](const std::string& args, const std::string& reason) {
    std::filesystem::remove(out);
    const auto r = runCli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  };
  expectRefused("profile " + mask_ + " --path " + file("missing.json") + " -o " + out,
                "missing.json");
  std::ofstream(file("broken.json")) << "{\"points_mm\": [[1,2,3],";
  expectRefused("profile " + mask_ + " --path " + file("broken.json") + " -o " + out,
                "broken.json");
  std::ofstream(file("one.json")) << "{\"points_mm\": [[1,2,3]]}";
  expectRefused("profile " + mask_ + " --path " + file("one.json") + " -o " + out, "point");
  const std::string away =
      writePath("away.json", {g_.along(-5), {g_.centre[0] + 30, g_.centre[1], g_.centre[2]}});
  expectRefused("profile " + mask_ + " --path " + away + " -o " + out, "leaves the mask's object");
  expectRefused("profile " + mask_ + " --path " + path_ + " --label 1 -o " + out,
                "no voxel of label 1");
  expectRefused("profile " + mask_ + " --path " + path_ + " --step-mm 0 -o " + out, "--step-mm");
  expectRefused("profile " + mask_ + " --path " + path_ + " --min-stenosis 150 -o " + out,
                "--min-stenosis");
  expectRefused("profile " + mask_ + " --path " + path_ + " -o " + file("bad.txt"),
                ".json or .csv");
  expectRefused("profile " + mask_ + " --path " + path_ + " --reference-s 30,10 -o " + out,
                "--reference-s");
  // An output that is an input is refused and the input stays.
  const std::string before = readFile(path_);
  const auto same = runCli("profile " + mask_ + " --path " + path_ + " -o " + path_);
  EXPECT_EQ(same.code, 2);
  EXPECT_EQ(readFile(path_), before);
}

TEST_F(ProfileCli, CprWritesA2DNrrdAndAWindowedPng) {
  const std::string nrrd = file("cpr.nrrd"), png = file("cpr.png");
  auto r =
      runCli("cpr " + mask_ + " --path " + path_ + " --width-mm 30 --spacing-mm 0.5 -o " + nrrd);
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject line = json(r.out);
  EXPECT_EQ(line["columns"].toInt(), 61);
  EXPECT_EQ(line["rows"].toInt(), 89);
  const std::string bytes = readFile(nrrd);
  const std::size_t end = bytes.find("\n\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = bytes.substr(0, end);
  EXPECT_NE(header.find("dimension: 2"), std::string::npos) << header;
  EXPECT_NE(header.find("sizes: 61 89"), std::string::npos) << header;
  EXPECT_NE(header.find("spacings: 0.5 0.5"), std::string::npos) << header;
  ASSERT_EQ(bytes.size(), end + 2 + 61 * 89 * sizeof(float));
  // The centre column runs inside the tube (label 2), the border columns outside it.
  std::vector<float> v(61 * 89);
  std::memcpy(v.data(), bytes.data() + end + 2, v.size() * sizeof(float));
  EXPECT_NEAR(v[0 * 61 + 30], 2, 0.01);
  EXPECT_NEAR(v[88 * 61 + 30], 2, 0.01);
  EXPECT_NEAR(v[44 * 61 + 0], 0, 0.01);

  r = runCli("cpr " + mask_ + " --path " + path_ +
             " --mode stretched --angle 30 --window 2 --level 1 -o " + png);
  ASSERT_EQ(r.code, 0) << r.err;
  const QImage img(QString::fromStdString(png));
  ASSERT_FALSE(img.isNull());
  EXPECT_EQ(img.width(), json(r.out)["columns"].toInt());
  EXPECT_EQ(img.height(), json(r.out)["rows"].toInt());

  for (const std::string& bad :
       {std::string(" --mode curved -o ") + nrrd, std::string(" --width-mm 0 -o ") + nrrd,
        std::string(" --window 400 -o ") + nrrd, std::string(" -o ") + file("cpr.tif")}) {
    const auto b = runCli("cpr " + mask_ + " --path " + path_ + bad);
    EXPECT_EQ(b.code, 2) << bad << "\n" << b.err;
  }
}

// The abdominal aorta of ../shared/data (TotalSegmentator's example, 3 mm voxels): the profile
// along its centerline against an independent measure, the axial slices' component area at each
// sample (voxel count x 9 mm2) times the cosine of the path's tilt from the slice normal.
TEST(ProfileRealData, AbdominalAortaAgreesWithTheAxialSliceAreas) {
  VIREN_REQUIRE_SHARED_DATA(mask, "abdomen_ct/mask_aorta.nii.gz");
  const auto dir = viren::test::scratchDir("cli_profile_aorta");
  const std::string path = (dir / "aorta.path.json").string(), out = (dir / "aorta.json").string();
  auto r = runCli("centerline " + mask.string() +
                  " --start 16.6,-174.8,280.3 --end 15.3,-144.9,424.3 -o " + path);
  ASSERT_EQ(r.code, 0) << r.err;
  r = runCli("profile " + mask.string() + " --path " + path + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const viren::Volume m =
      viren::io::NiftiReader().read(mask.string(), viren::nullProgress().range());
  const auto& g = m.geometry();
  const auto nx = g.dimensions[0], ny = g.dimensions[1];
  const QJsonArray samples = json(readFile(out))["samples"].toArray();
  ASSERT_GT(samples.size(), 100);
  std::vector<double> ratio, diameters;
  for (const QJsonValue& sv : samples) {
    const QJsonObject s = sv.toObject();
    const QJsonArray p = s["point_mm"].toArray(), t = s["tangent"].toArray();
    const viren::Index3 c =
        g.worldToNearestIndex({p[0].toDouble(), p[1].toDouble(), p[2].toDouble()});
    // The 4-connected component of the sample's voxel in its axial slice.
    std::vector<char> seen(static_cast<std::size_t>(nx * ny), 0);
    std::vector<std::pair<std::int64_t, std::int64_t>> stack{{c[0], c[1]}};
    std::int64_t count = 0;
    while (!stack.empty()) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      if (i < 0 || j < 0 || i >= nx || j >= ny || seen[i + nx * j] || m.valueAt(i, j, c[2]) == 0)
        continue;
      seen[i + nx * j] = 1;
      ++count;
      stack.insert(stack.end(), {{i + 1, j}, {i - 1, j}, {i, j + 1}, {i, j - 1}});
    }
    if (count == 0) continue;
    const double axial = count * g.spacing[0] * g.spacing[1] * std::abs(t[2].toDouble());
    ratio.push_back(s["area_mm2"].toDouble() / axial);
    diameters.push_back(s["equivalent_diameter_mm"].toDouble());
  }
  ASSERT_GT(ratio.size(), 100u);
  std::sort(ratio.begin(), ratio.end());
  std::sort(diameters.begin(), diameters.end());
  const double median = ratio[ratio.size() / 2];
  std::printf(
      "aorta: %zu sections, equivalent diameter %.1f to %.1f mm (median %.1f), profile / "
      "axial-slice area median %.3f (p10 %.3f, p90 %.3f)\n",
      ratio.size(), diameters.front(), diameters.back(), diameters[diameters.size() / 2], median,
      ratio[ratio.size() / 10], ratio[ratio.size() * 9 / 10]);
  EXPECT_NEAR(median, 1.0, 0.1);
  // An adult abdominal and lower thoracic aorta: 15 to 30 mm.
  EXPECT_GT(diameters[diameters.size() / 2], 15);
  EXPECT_LT(diameters.back(), 30);
}
