// Issue 10, non-finite values and degenerate requests at the command line: NaN and infinite
// voxels (info, segment, enhance), a header spacing of nan (a warning on stderr from every
// command that reads the volume), phantom geometry the readers would refuse, strict sizes, and
// every JSON output parsing as JSON.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "CliRunner.h"
#include "TestData.h"

namespace {
using viren::test::runCli;

/// Parses `text` as one JSON object; fails the test when it is not JSON.
QJsonObject parsed(const std::string& text) {
  QJsonParseError error;
  const QJsonDocument d = QJsonDocument::fromJson(QByteArray::fromStdString(text), &error);
  EXPECT_EQ(error.error, QJsonParseError::NoError) << error.errorString().toStdString() << "\n"
                                                   << text;
  EXPECT_TRUE(d.isObject()) << text;
  return d.object();
}

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

/// 8 x 8 x 8 float32 voxels of 100 with the plane k = 4 NaN and voxel (2, 2, 2) +infinity, in a
/// legacy NRRD whose `spacings` give axis 0 as nan (unknown).
std::string writeNanVolume(const std::filesystem::path& dir) {
  const std::string path = (dir / "nan.nrrd").string();
  std::vector<float> v(512, 100.0f);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) v[i + 8 * (j + 8 * 4)] = std::numeric_limits<float>::quiet_NaN();
  v[2 + 8 * (2 + 8 * 2)] = std::numeric_limits<float>::infinity();
  std::ofstream f(path, std::ios::binary);
  f << "NRRD0004\ntype: float\ndimension: 3\nsizes: 8 8 8\nspacings: nan 1 1\n"
       "endian: little\nencoding: raw\n\n";
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * 4));
  return path;
}

bool has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

}  // namespace

TEST(NonFiniteCli, InfoReportsFiniteRangeNonFiniteCountAndTheNanSpacingWarning) {
  const auto dir = viren::test::scratchDir("nonfinite_info");
  const std::string in = writeNanVolume(dir);
  const auto r = runCli("info " + in);
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject j = parsed(r.out);
  EXPECT_EQ(j["range"].toArray(), (QJsonArray{100, 100}));
  EXPECT_EQ(j["non_finite_voxels"].toInt(), 65);
  EXPECT_DOUBLE_EQ(j["spacing"].toArray()[0].toDouble(), 1.0);
  const std::string warning = "spacing of axis 0 unknown (nan): taken as 1 mm";
  EXPECT_TRUE(has(j["metadata"].toObject()["warning"].toString().toStdString(), warning)) << r.out;
  EXPECT_TRUE(has(r.err, "viren-cli info: warning: " + warning)) << r.err;
  // Integer volumes say nothing about non-finite voxels (they cannot have any).
  const std::string ct = (dir / "ct.nrrd").string();
  ASSERT_EQ(runCli("phantom tube --size 16,16,16 -o " + ct).code, 0);
  const auto ri = runCli("info " + ct);
  EXPECT_FALSE(parsed(ri.out).contains("non_finite_voxels")) << ri.out;
  EXPECT_FALSE(has(ri.err, "warning")) << ri.err;
}

TEST(NonFiniteCli, SegmentNeverGrowsIntoNonFiniteVoxelsAndRefusesASeedOnOne) {
  const auto dir = viren::test::scratchDir("nonfinite_segment");
  const std::string in = writeNanVolume(dir), out = (dir / "mask.nrrd").string();
  // Below the NaN plane: 8 x 8 x 4 voxels less the infinite one.
  auto r = runCli("segment " + in + " --seed 1,1,1 --lower 50 --upper 150 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(parsed(r.out)["voxels"].toInt(), 255) << r.out;
  // The reader's warning reaches every command that reads the volume.
  EXPECT_TRUE(has(r.err, "viren-cli segment: warning: spacing of axis 0 unknown (nan)")) << r.err;
  // Confidence connected next to the NaN plane: its statistics skip the NaN and infinite voxels.
  r = runCli("segment " + in + " --seed 1,1,3 --auto -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject a = parsed(r.out);
  EXPECT_EQ(a["voxels"].toInt(), 255) << r.out;
  EXPECT_DOUBLE_EQ(a["lower"].toDouble(), 100) << r.out;
  // A seed on a NaN voxel.
  std::filesystem::remove(out);
  r = runCli("segment " + in + " --seed 3,3,4 --lower 50 --upper 150 -o " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "not a finite number")) << r.err;
  r = runCli("segment " + in + " --seed 3,3,4 --auto -o " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "not a finite number")) << r.err;
  // Non-finite thresholds and seeds name the option.
  r = runCli("segment " + in + " --seed 1,1,1 --lower -inf --upper 150 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--lower: '-inf' is not a finite number")) << r.err;
  r = runCli("segment " + in + " --seed 1,nan,1 --lower 0 --upper 150 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--seed: 'nan' is not a number")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(NonFiniteCli, EnhanceRefusesNonFiniteVoxelsAndParameters) {
  const auto dir = viren::test::scratchDir("nonfinite_enhance");
  const std::string in = writeNanVolume(dir), out = (dir / "smooth.nrrd").string();
  auto r = runCli("enhance " + in + " --filter gaussian3d -o " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "65 voxels that are not finite numbers")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const std::string ct = (dir / "ct.nrrd").string();
  ASSERT_EQ(runCli("phantom tube --size 16,16,16 -o " + ct).code, 0);
  for (const char* bad : {"nan", "inf", "1e999"}) {
    r = runCli("enhance " + ct + " --filter gaussian3d:sigma_mm=" + bad + " -o " + out);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_TRUE(has(r.err, "gaussian3d: sigma_mm: '" + std::string(bad) + "'")) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(NonFiniteCli, PhantomRefusesGeometryTheReadersWouldRefuse) {
  const auto dir = viren::test::scratchDir("nonfinite_phantom");
  const std::string out = (dir / "p.nrrd").string();
  struct Case {
    std::string args, reason;
  };
  const Case cases[] = {
      {"--origin 1e13,0,0",
       "--origin 1e13,0,0 mm is outside the range readers accept (|x|, |y|, |z| <= 1e12 mm"},
      {"--origin 0,nan,0", "--origin: 'nan' is not a number"},
      {"--origin 0,0,inf", "--origin: 'inf' is not a finite number"},
      {"--size 64,64,64junk", "--size: '64,64,64junk' is not 3 whole numbers joined by ','"},
      {"--size 64.5,64,64", "is not 3 whole numbers"},
      {"--size 64x64x64", "is not 3 whole numbers"},
      {"--size 64,64", "is not 3 whole numbers"},
      {"--size 1,64,64", "outside 2..2048"},
      {"--size 1e3,64,64", "is not 3 whole numbers"},
      {"--size 99999999999999999999,2,2", "outside 2..2048"},
      {"--size 2048,2048,2048", "voxels; a phantom has at most 536870912"},
      {"--spacing 0,1,1", "--spacing 0,1,1: each spacing must be 0.01 to 100 mm"},
      {"--spacing 1,1,1e999", "--spacing: '1e999' is too large"},
      {"--noise -1", "the noise must be 0 to 1000 HU"},
      {"--noise nan", "--noise: 'nan' is not a number"},
      {"--seed -1", "the seed must be 0 to 4294967295"},
      {"--seed 5000000000", "the seed must be 0 to 4294967295"},
  };
  for (const Case& c : cases) {
    const auto r = runCli("phantom tube " + c.args + " -o " + out);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(has(r.err, c.reason)) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  // Far away but within the readers' range: written, and `info` reads it back.
  for (const char* ext : {".nrrd", ".nii.gz", ".mha"}) {
    const std::string far = (dir / (std::string("far") + ext)).string();
    const auto w = runCli("phantom tube --size 8,8,8 --origin 9e11,-9e11,0 -o " + far);
    ASSERT_EQ(w.code, 0) << w.err;
    const auto r = runCli("info " + far);
    ASSERT_EQ(r.code, 0) << ext << ": " << r.err;
    EXPECT_NEAR(parsed(r.out)["origin"].toArray()[0].toDouble(), 9e11, 1e6) << r.out;
  }
}

TEST(NonFiniteCli, EveryJsonOutputParses) {
  // The commands' stdout JSON and PATH.json on a tube phantom (render and flythrough, which
  // need OpenGL, are checked in test_render_cli.cpp). A quote and a space in the folder name
  // must come out escaped.
  const auto dir = viren::test::scratchDir("nonfinite_json") / "a \"b";
  std::filesystem::create_directories(dir);
  const auto q = [](const std::filesystem::path& p) { return "'" + p.string() + "'"; };
  const auto ct = dir / "tube.nrrd", mask = dir / "mask.nrrd", path = dir / "path.json",
             skel = dir / "skel.nrrd", mesh = dir / "mesh.stl";
  ASSERT_EQ(runCli("phantom tube --size 64,64,48 --spacing 2,2,3 --noise 0 -o " + q(ct)).code, 0);
  auto r = runCli("info " + q(ct));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(parsed(r.out)["path"].toString().toStdString(), ct.string());
  // Inside the tube (see Phantoms.cpp tubeValue): t = z / halfZ, centre (18 sin(t pi),
  // 10 sin(t pi / 2)); halfZ = 47 x 3 / 2 mm.
  const double halfZ = 47 * 3 / 2.0;
  const auto at = [&](double t) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f", 18 * std::sin(t * M_PI),
                  10 * std::sin(t * M_PI / 2), t * halfZ);
    return std::string(buf);
  };
  r = runCli("segment " + q(ct) + " --seed " + at(0) + " --lower -1100 --upper -500 -o " + q(mask));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(parsed(r.out)["voxels"].toInt(), 100) << r.out;
  r = runCli("centerline " + q(mask) + " --start " + at(-0.6) + " --end " + at(0.6) + " -o " +
             q(path));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(parsed(r.out)["output"].toString().toStdString(), path.string());
  EXPECT_GE(parsed(readFile(path.string()))["points_mm"].toArray().size(), 2);
  r = runCli("skeleton " + q(mask) + " -o " + q(skel));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(parsed(r.out)["skeleton_voxels"].toInt(), 0) << r.out;
  r = runCli("surface " + q(mask) + " -o " + q(mesh));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(parsed(r.out)["triangles"].toInt(), 0) << r.out;
  for (const std::string& text : {r.out, readFile(path.string())}) {
    EXPECT_FALSE(has(text, "inf")) << text;
    EXPECT_FALSE(has(text, "nan")) << text;
  }
}
