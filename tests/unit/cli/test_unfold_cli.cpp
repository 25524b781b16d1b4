// The contract of `viren-cli unfold` (issue 16): the PNG's size in both modes, the JSON line's
// fields, and exit code 2 with a reason for a missing or malformed path, bad options and an
// output that is an input. The volume is the tube phantom (an air tube of radius 6 mm along an S
// curve); the path follows the phantom's own centre curve, so every cylindrical ray meets the wall.
#include <gtest/gtest.h>

#include <QImage>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "CliRunner.h"
#include "TestData.h"

namespace {
using viren::test::runCli;

QJsonObject json(const std::string& text) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
}

class UnfoldCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = viren::test::scratchDir("cli_unfold");
    ct_ = (dir_ / "tube.nrrd").string();
    // 64 x 48 x 40 voxels of 1 x 1 x 1.5 mm centred on 0: the tube's curve is
    // x = 18 sin(pi z / h), y = 10 sin(pi z / 2h), h = 29.25 mm (Phantoms.cpp, tubeValue).
    const auto r = runCli("phantom tube --size 64,48,40 --noise 0 -o " + ct_);
    ASSERT_EQ(r.code, 0) << r.err;
    std::ostringstream s;
    s.precision(12);
    s << "{\"points_mm\": [";
    const double h = 39 * 1.5 / 2;
    for (int k = 0; k <= 40; ++k) {
      const double z = -20 + k;
      s << (k ? "," : "") << "[" << 18 * std::sin(M_PI * z / h) << ","
        << 10 * std::sin(M_PI * z / (2 * h)) << "," << z << "]";
    }
    s << "]}";
    path_ = (dir_ / "tube.path.json").string();
    std::ofstream(path_) << s.str();
  }
  static std::string file(const std::string& name) { return (dir_ / name).string(); }
  static std::string base() { return "unfold " + ct_ + " --path " + path_; }

  static std::filesystem::path dir_;
  static std::string ct_, path_;
};

std::filesystem::path UnfoldCli::dir_;
std::string UnfoldCli::ct_, UnfoldCli::path_;

}  // namespace

TEST_F(UnfoldCli, CylindricalPngHasTheSizeAskedFor) {
  const std::string out = file("cyl.png");
  const auto r = runCli(base() + " --size 120x50 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject line = json(r.out);
  EXPECT_EQ(line["output"].toString().toStdString(), out);
  EXPECT_EQ(line["mode"].toString(), "cylindrical");
  EXPECT_EQ(line["width"].toInt(), 120);
  EXPECT_EQ(line["height"].toInt(), 50);
  EXPECT_GT(line["length_mm"].toDouble(), 40);
  // The path runs inside the tube: every ray meets its wall.
  EXPECT_DOUBLE_EQ(line["wall_fraction"].toDouble(), 1.0);
  EXPECT_TRUE(line.contains("seconds"));
  EXPECT_FALSE(line.contains("at_mm"));
  const QImage img(QString::fromStdString(out));
  ASSERT_FALSE(img.isNull());
  EXPECT_EQ(img.width(), 120);
  EXPECT_EQ(img.height(), 50);
  // Shaded tissue, not black: the wall faces the rays.
  const QColor c = img.pixelColor(60, 25);
  EXPECT_GT(c.red(), 150);
  EXPECT_GT(c.red(), c.blue());
}

TEST_F(UnfoldCli, DefaultsAndCube) {
  const std::string cyl = file("default.png");
  auto r = runCli(base() + " -o " + cyl);
  ASSERT_EQ(r.code, 0) << r.err;
  QJsonObject line = json(r.out);
  // 360 columns, one row per 0.5 mm of path.
  EXPECT_EQ(line["width"].toInt(), 360);
  EXPECT_EQ(line["height"].toInt(),
            static_cast<int>(std::lround(line["length_mm"].toDouble() / 0.5)) + 1);
  EXPECT_EQ(QImage(QString::fromStdString(cyl)).width(), 360);

  const std::string cube = file("cube.png");
  r = runCli(base() + " --mode cube -o " + cube);
  ASSERT_EQ(r.code, 0) << r.err;
  line = json(r.out);
  EXPECT_EQ(line["mode"].toString(), "cube");
  EXPECT_EQ(line["width"].toInt(), 512);
  EXPECT_EQ(line["height"].toInt(), 384);
  EXPECT_NEAR(line["at_mm"].toDouble(), line["length_mm"].toDouble() / 2, 1e-9);
  // Six of the cross's twelve cells; the tube's ends lie beyond the front and back views'
  // reach or open into the grid's edge, the four side views all meet the wall.
  EXPECT_GT(line["wall_fraction"].toDouble(), 4.0 / 12);
  EXPECT_LE(line["wall_fraction"].toDouble(), 0.5);
  QImage img(QString::fromStdString(cube));
  EXPECT_EQ(img.size(), QSize(512, 384));
  // The unused corner cells are black.
  EXPECT_EQ(img.pixelColor(10, 10), QColor(Qt::black));

  const std::string small = file("cube_small.png");
  r = runCli(base() + " --mode cube --size 64x48 --at-mm 5 --preset air -o " + small);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(json(r.out)["at_mm"].toDouble(), 5, 1e-9);
  EXPECT_EQ(QImage(QString::fromStdString(small)).size(), QSize(64, 48));
}

TEST_F(UnfoldCli, BadInputExits2WithAReason) {
  const std::string out = file("bad.png");
  std::ofstream(file("malformed.json")) << "{\"points_mm\": [[0, 0, 0]";
  std::ofstream(file("one_point.json")) << "{\"points_mm\": [[0, 0, 0]]}";
  // A path of another study: far outside the volume.
  std::ofstream(file("elsewhere.json")) << "{\"points_mm\": [[9000, 0, 0], [9010, 0, 0]]}";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"unfold " + ct_ + " --path " + file("missing.json") + " -o " + out, "missing.json"},
      {"unfold " + ct_ + " --path " + file("malformed.json") + " -o " + out, "malformed"},
      {"unfold " + ct_ + " --path " + file("one_point.json") + " -o " + out, "point"},
      {"unfold " + ct_ + " --path " + file("elsewhere.json") + " -o " + out, "outside the volume"},
      {"unfold " + ct_ + " -o " + out, "--path"},
      {base(), "--out"},
      {base() + " --mode spiral -o " + out, "--mode"},
      {base() + " --preset bone -o " + out, "preset"},
      {base() + " --size 100 -o " + out, "--size"},
      {base() + " --size 3x10 -o " + out, "--size"},
      {base() + " --size 0x-5 -o " + out, "--size"},
      {base() + " --mode cube --size 100x100 -o " + out, "4N x 3N"},
      {base() + " --mode cube --at-mm 1000 -o " + out, "--at-mm"},
      {base() + " --at-mm 3 -o " + out, "--at-mm"},
      {base() + " --max-ray-mm 0 -o " + out, "--max-ray-mm"},
      {base() + " -o " + file("bad.jpg"), ".png"},
      {"unfold " + file("nothing.nrrd") + " --path " + path_ + " -o " + out, "nothing.nrrd"},
      {base() + " -o " + path_, ""},
  };
  for (const auto& [args, reason] : cases) {
    const auto r = runCli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
    if (!reason.empty()) {
      EXPECT_NE(r.err.find(reason), std::string::npos) << args << "\n" << r.err;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  // The path is still the path.
  std::ifstream in(path_);
  EXPECT_EQ(in.get(), '{');
}
