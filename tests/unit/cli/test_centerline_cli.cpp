// The contract of `viren-cli centerline` and `viren-cli skeleton`: PATH.json keys, a path from
// start to end through a phantom tube mask in an oblique anisotropic grid, the skeleton volume's
// grid and values, and exit code 2 with a reason for bad input.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "CliRunner.h"
#include "RawNrrd.h"
#include "TestData.h"

namespace {
using viren::test::runCli;

QJsonObject json(const std::string& text) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
}

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

using P3 = std::array<double, 3>;

/// The phantom's grid: 40 x 36 x 48 voxels of 0.9 x 1.0 x 1.2 mm, rotated 20 degrees about z,
/// origin off zero, so world and index differ in every way the pipeline must respect.
struct Grid : viren::test::TestGrid {
  Grid() {
    nx = 40, ny = 36, nz = 48;
    spacing = {0.9, 1.0, 1.2};
    origin = {-15.0, 8.0, -30.0};
    const double c = std::cos(20 * M_PI / 180), s = std::sin(20 * M_PI / 180);
    dir = {c, -s, 0, s, c, 0, 0, 0, 1};
  }
  /// Centre of the tube in slice k (index units).
  double tubeI(double k) const { return 20 + 6 * std::sin(M_PI * k / (nz - 1)); }
};

std::string xyz(const P3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f", p[0], p[1], p[2]);
  return buf;
}

double dist(const P3& a, const P3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// Writes a uint8 NRRD mask: a curved closed tube of radius 4.5 mm from slice 2 to 45 and, when
/// `island`, a separate ball of radius 3 mm that touches nothing.
void writeMask(const std::string& path, const Grid& g, bool island) {
  std::vector<unsigned char> v(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const double di = (i - g.tubeI(k)) * g.spacing[0], dj = (j - 18) * g.spacing[1];
        bool in = k >= 2 && k <= 45 && di * di + dj * dj <= 4.5 * 4.5;
        const double bi = (i - 6) * g.spacing[0], bj = (j - 31) * g.spacing[1],
                     bk = (k - 24) * g.spacing[2];
        if (island && bi * bi + bj * bj + bk * bk <= 3.0 * 3.0) in = true;
        v[i + g.nx * (j + static_cast<std::size_t>(g.ny) * k)] = in;
      }
  viren::test::writeRawNrrdU8(path, g, v);
}

P3 point(const QJsonValue& v) {
  const QJsonArray a = v.toArray();
  return {a[0].toDouble(), a[1].toDouble(), a[2].toDouble()};
}

/// Grid fields of `viren-cli info` must agree (dimensions exactly, the rest within 1e-4).
void expectSameGrid(const QJsonObject& a, const QJsonObject& b) {
  EXPECT_EQ(a["dimensions"], b["dimensions"]);
  for (const char* key : {"spacing", "origin", "direction"}) {
    ASSERT_EQ(a[key].toArray().size(), b[key].toArray().size()) << key;
    for (int i = 0; i < a[key].toArray().size(); ++i)
      EXPECT_NEAR(a[key].toArray()[i].toDouble(), b[key].toArray()[i].toDouble(), 1e-4)
          << key << "[" << i << "]";
  }
}

class CenterlineCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = viren::test::scratchDir("cli_centerline");
    mask_ = (dir_ / "tube_mask.nrrd").string();
    writeMask(mask_, grid_, true);
    start_ = grid_.world(grid_.tubeI(5), 18, 5);
    end_ = grid_.world(grid_.tubeI(42), 18, 42);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
  Grid grid_;
  std::string mask_;
  P3 start_, end_;
};

TEST_F(CenterlineCli, PathFromStartToEndThroughTheTube) {
  const std::string out = file("path.json"), skel = file("skel.nrrd");
  const auto r = runCli("centerline " + mask_ + " --start " + xyz(start_) + " --end " + xyz(end_) +
                        " --skeleton " + skel + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;

  // One summary line on stdout.
  const QJsonObject summary = json(r.out);
  for (const char* key :
       {"length_mm", "points", "skeleton_voxels", "end_points", "junctions", "seconds"})
    EXPECT_TRUE(summary.contains(key)) << key << " missing in " << r.out;

  const QJsonObject j = json(readFile(out));
  for (const char* key : {"points_mm", "radius_mm", "length_mm", "method", "variant", "preparation",
                          "skeleton", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key << " missing in PATH.json";
  for (const char* key : {"voxels", "end_points", "junctions", "branches"})
    EXPECT_TRUE(j["skeleton"].toObject().contains(key)) << "skeleton." << key;
  EXPECT_EQ(j["method"].toString(), "thinning");
  EXPECT_EQ(j["variant"].toString(), "viren");
  EXPECT_TRUE(j["preparation"].toObject()["fill_cavities"].toBool());
  EXPECT_EQ(j["preparation"].toObject()["close_mm"].toDouble(), 0.0);

  const QJsonArray pts = j["points_mm"].toArray();
  ASSERT_GE(pts.size(), 10);
  EXPECT_EQ(j["radius_mm"].toArray().size(), pts.size());
  EXPECT_LT(dist(point(pts.first()), start_), 3.0);
  EXPECT_LT(dist(point(pts.last()), end_), 3.0);
  // Slices 5 to 42 are 44.4 mm apart; the tube bends 5.4 mm sideways on the way.
  const double length = j["length_mm"].toDouble();
  EXPECT_GT(length, 42.0);
  EXPECT_LT(length, 60.0);
  EXPECT_NEAR(summary["length_mm"].toDouble(), length, 1e-3);
  EXPECT_EQ(summary["points"].toInt(), pts.size());
  // Steps of about 1 mm (the default --step-mm).
  EXPECT_NEAR(length / (pts.size() - 1), 1.0, 0.25);
  // Radii inside the tube (4.5 mm).
  for (const QJsonValue& rad : j["radius_mm"].toArray()) {
    EXPECT_GT(rad.toDouble(), 0.5);
    EXPECT_LT(rad.toDouble(), 6.0);
  }

  // The skeleton: the mask's grid, 0/1 only, not empty.
  const QJsonObject maskInfo = json(runCli("info " + mask_).out);
  const QJsonObject skelInfo = json(runCli("info " + skel).out);
  expectSameGrid(maskInfo, skelInfo);
  EXPECT_EQ(skelInfo["scalar_type"].toString(), "uint8");
  EXPECT_EQ(skelInfo["range"].toArray(), (QJsonArray{0, 1}));

  // The distance method and the published variant honour the same contract.
  const auto d = runCli("centerline " + mask_ + " --start " + xyz(start_) + " --end " + xyz(end_) +
                        " --method distance --step-mm 2 -o " + file("d.json"));
  ASSERT_EQ(d.code, 0) << d.err;
  const QJsonObject jd = json(readFile(file("d.json")));
  EXPECT_EQ(jd["method"].toString(), "distance");
  EXPECT_GT(jd["length_mm"].toDouble(), 42.0);
  EXPECT_LT(jd["length_mm"].toDouble(), 60.0);
  EXPECT_NEAR(jd["length_mm"].toDouble() / (jd["points_mm"].toArray().size() - 1), 2.0, 0.5);
  const auto m = runCli("centerline " + mask_ + " --start " + xyz(start_) + " --end " + xyz(end_) +
                        " --variant ma-sonka --prune-factor 3 --prune-min-mm 4" +
                        " --no-fill-cavities --close-mm 1 -o " + file("m.json"));
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(json(readFile(file("m.json")))["variant"].toString(), "ma-sonka");
  // The preparation the path was computed with (the navigation prepares its lumen the same way).
  const QJsonObject prep = json(readFile(file("m.json")))["preparation"].toObject();
  EXPECT_FALSE(prep["fill_cavities"].toBool(true));
  EXPECT_DOUBLE_EQ(prep["close_mm"].toDouble(), 1.0);
}

TEST_F(CenterlineCli, SkeletonVolumeKeepsTheMasksGrid) {
  for (const std::string& extra : {std::string(), std::string(" --no-prune")}) {
    const std::string out = file("skeleton.nrrd");
    const auto r = runCli("skeleton " + mask_ + extra + " -o " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const QJsonObject summary = json(r.out);
    EXPECT_GT(summary["skeleton_voxels"].toInt(), 20) << r.out;
    // The tube and the ball: at least the tube's two ends.
    EXPECT_GE(summary["end_points"].toInt(), 2) << r.out;
    const QJsonObject maskInfo = json(runCli("info " + mask_).out);
    const QJsonObject skelInfo = json(runCli("info " + out).out);
    expectSameGrid(maskInfo, skelInfo);
    EXPECT_EQ(skelInfo["scalar_type"].toString(), "uint8");
    EXPECT_EQ(skelInfo["range"].toArray(), (QJsonArray{0, 1}));
  }
}

TEST_F(CenterlineCli, BadInputExitsTwoWithReason) {
  const std::string out = file("bad.json");
  // Start in the tissue beside the tube.
  auto r = runCli("centerline " + mask_ + " --start " + xyz(grid_.world(2, 2, 5)) + " --end " +
                  xyz(end_) + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("outside"), std::string::npos) << r.err;
  // Target in the ball, which the tube does not touch.
  r = runCli("centerline " + mask_ + " --start " + xyz(start_) + " --end " +
             xyz(grid_.world(6, 31, 24)) + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not connected"), std::string::npos) << r.err;
  // No output path.
  r = runCli("centerline " + mask_ + " --start " + xyz(start_) + " --end " + xyz(end_));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("out"), std::string::npos) << r.err;
  // A corrupt mask: the header promises more voxels than the file holds.
  {
    std::ofstream f(file("corrupt.nrrd"), std::ios::binary);
    f << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 40 36 48\nencoding: raw\n\n\x01\x01\x01";
  }
  r = runCli("centerline " + file("corrupt.nrrd") + " --start 0,0,0 --end 1,1,1 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(r.err.empty());
  r = runCli("skeleton " + file("corrupt.nrrd") + " -o " + file("s.nrrd"));
  EXPECT_EQ(r.code, 2);
  // Unparseable arguments.
  r = runCli("centerline " + mask_ + " --start 1,2 --end " + xyz(end_) + " -o " + out);
  EXPECT_EQ(r.code, 2);
  r = runCli("centerline " + mask_ + " --start " + xyz(start_) + " --end " + xyz(end_) +
             " --method magic -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("magic"), std::string::npos) << r.err;
  r = runCli("skeleton " + mask_ + " --variant nope -o " + file("s.nrrd"));
  EXPECT_EQ(r.code, 2);
  r = runCli("centerline " + mask_ + " --start " + xyz(start_) + " --end " + xyz(end_) +
             " --fill-cavities --no-fill-cavities -o " + out);
  EXPECT_EQ(r.code, 2);
  // The centring rounds: the table's range (kCentringIterations) and whole numbers only.
  r = runCli("centerline " + mask_ + " --start " + xyz(start_) + " --end " + xyz(end_) +
             " --centring-iterations 21 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--centring-iterations must be 0 to 20"), std::string::npos) << r.err;
  r = runCli("centerline " + mask_ + " --start " + xyz(start_) + " --end " + xyz(end_) +
             " --centring-iterations 1.5 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("whole number"), std::string::npos) << r.err;
  r = runCli("centerline " + file("missing.nrrd") + " --start " + xyz(start_) + " --end " +
             xyz(end_) + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(CenterlineCli, StartAndEndOnTheSamePointExitTwo) {
  // Issue 10: a one-point path was written with exit 0 (render and the workstation refuse it).
  const std::string out = file("same.json");
  const P3 nearStart = grid_.world(grid_.tubeI(5) + 0.2, 18.1, 5);  // snaps to the same voxel
  for (const char* method : {"thinning", "distance"})
    for (const P3& target : {start_, nearStart}) {
      const auto r = runCli("centerline " + mask_ + " --start " + xyz(start_) + " --end " +
                            xyz(target) + " --method " + method + " -o " + out);
      EXPECT_EQ(r.code, 2) << method << "\n" << r.err;
      EXPECT_NE(r.err.find("start and target are the same point"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("no path to compute"), std::string::npos) << r.err;
      EXPECT_FALSE(std::filesystem::exists(out));
    }
  // Non-finite coordinates name the option.
  const auto r =
      runCli("centerline " + mask_ + " --start nan,0,0 --end " + xyz(end_) + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--start: 'nan' is not a number"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
