// `viren-cli render` contract: a frame of the requested size on a phantom and its centerline,
// and exit 2 with the reason for bad input (checked before any rendering).

#include <gtest/gtest.h>

#include <QImage>
#include <QJsonDocument>
#include <QJsonObject>
#include <fstream>

#include "CliRunner.h"
#include "SmallDisk.h"
#include "TestData.h"

using viren::test::runCli;

namespace {

std::string writePath(const std::filesystem::path& dir) {
  const std::string p = (dir / "path.json").string();
  std::ofstream(p) << "{\"points_mm\": [[0, 0, 10], [0, 0, 30], [0, 0, 50]], \"length_mm\": 40}\n";
  return p;
}

}  // namespace

TEST(RenderCli, BadInputExitsTwoWithReason) {
  const auto dir = viren::test::scratchDir("render_cli");
  const std::string ct = (dir / "tube.nrrd").string();
  ASSERT_EQ(runCli("phantom tube -o " + ct).code, 0);
  const std::string path = writePath(dir);
  const std::string png = (dir / "f.png").string();
  const std::string mp4 = (dir / "bad.mp4").string();
  struct Case {
    std::string args, reason;
  };
  const Case cases[] = {
      {"render " + ct + " --path " + path + " --at 70 -o " + png, "outside the path"},
      {"render " + ct + " --path " + path + " --at 5 --fov 10 -o " + png, "--fov"},
      {"flythrough " + ct + " --path " + path + " --fps 0 -o " + (dir / "f.mp4").string(), "--fps"},
      {"flythrough " + ct + " --path " + path + " --speed -3 -o " + (dir / "f.mp4").string(),
       "--speed"},
      {"render " + ct + " --path " + path + " --at 5 --preset bone -o " + png, "preset"},
      {"render " + ct + " --path " + (dir / "none.json").string() + " --at 5 -o " + png,
       "cannot open"},
      {"render " + ct + " --path " + path + " -o " + png, "--at"},
      {"render " + ct + " --path " + path + " --at 5 --size big -o " + png, "--size"},
      // Issue 10: strict sizes, finite numbers, a bounded frame count.
      {"render " + ct + " --path " + path + " --at 5 --size 64x64junk -o " + png,
       "--size: '64x64junk' is not 2 whole numbers joined by 'x'"},
      {"render " + ct + " --path " + path + " --at 5 --size 64x64x3 -o " + png, "--size"},
      {"render " + ct + " --path " + path + " --at 5 --size 64.5x64 -o " + png, "--size"},
      {"render " + ct + " --path " + path + " --at 5 --size 8x64 -o " + png, "16..8192"},
      {"render " + ct + " --path " + path + " --at nan -o " + png, "--at: 'nan' is not a number"},
      {"render " + ct + " --path " + path + " --at 5 --fov inf -o " + png,
       "--fov: 'inf' is not a finite number"},
      {"flythrough " + ct + " --path " + path + " --size 64x64junk -o " + mp4, "--size"},
      {"flythrough " + ct + " --path " + path + " --speed 1e-300 -o " + mp4,
       "would be 1e+303 frames; at most 100000"},
      {"flythrough " + ct + " --path " + path + " --speed 1e-3 --fps 120 -o " + mp4,
       "would be 4.8e+06 frames"},
      {"flythrough " + ct + " --path " + path + " --speed nan -o " + mp4, "--speed"},
      {"flythrough " + ct + " --path " + path + " --fps 1e999 -o " + mp4,
       "--fps: '1e999' is too large"},
      {"flythrough " + ct + " --path " + path + " --fov -inf -o " + mp4, "--fov"},
      // Issue 14: the overlay's markers are X,Y,Z:LABEL.
      {"render " + ct + " --path " + path + " --at 5 --marker 1,2:polyp -o " + png, "--marker"},
      {"render " + ct + " --path " + path + " --at 5 --marker 1,2,3 -o " + png,
       "--marker wants X,Y,Z:LABEL"},
      {"flythrough " + ct + " --path " + path + " --marker 1,2,3: -o " + mp4, "--marker wants"},
  };
  for (const Case& c : cases) {
    const auto r = runCli(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.reason), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(png));
  EXPECT_FALSE(std::filesystem::exists(mp4));
}

TEST(RenderCli, WritesAFrameOfTheRequestedSize) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no display: the endoscopic view needs OpenGL";
  const auto dir = viren::test::scratchDir("render_cli_ok");
  const std::string ct = (dir / "tube.nrrd").string();
  ASSERT_EQ(runCli("phantom tube -o " + ct).code, 0);
  // A quote and a backslash in the file name: the JSON line (QJsonDocument) escapes both, and
  // the name read back from it is the file's.
  const std::string png = (dir / "f\"q\\b.png").string();
  const auto r = runCli("render " + ct + " --path " + writePath(dir) +
                        " --at 20 --size 96x64 -o '" + png + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const QImage img(QString::fromStdString(png));
  EXPECT_EQ(img.width(), 96);
  EXPECT_EQ(img.height(), 64);
  QJsonParseError error;
  const QJsonObject j = QJsonDocument::fromJson(QByteArray::fromStdString(r.out), &error).object();
  ASSERT_EQ(error.error, QJsonParseError::NoError) << r.out;
  EXPECT_EQ(j["output"].toString().toStdString(), png);
  EXPECT_NE(r.out.find(R"(f\"q\\b.png")"), std::string::npos) << r.out;  // escaped as JSON
  EXPECT_EQ(j["width"].toInt(), 96);
  EXPECT_DOUBLE_EQ(j["at_mm"].toDouble(), 20);
  EXPECT_GT(j["frame_seconds"].toDouble(), 0);
}

// --overlay draws the arc length into the bottom left corner and nothing else; --marker rings a
// point on the path's axis 5 mm ahead, which lies at the frame's centre.
TEST(RenderCli, OverlayDrawsTheArcLengthAndTheMarkers) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no display: the endoscopic view needs OpenGL";
  const auto dir = viren::test::scratchDir("render_cli_overlay");
  const std::string ct = (dir / "tube.nrrd").string();
  ASSERT_EQ(runCli("phantom tube -o " + ct).code, 0);
  const std::string base = "render " + ct + " --path " + writePath(dir) + " --at 20 --size 96x64 ";
  const std::string plain = (dir / "plain.png").string(), arc = (dir / "arc.png").string(),
                    mark = (dir / "mark.png").string();
  ASSERT_EQ(runCli(base + "-o " + plain).code, 0);
  ASSERT_EQ(runCli(base + "--overlay -o " + arc).code, 0);
  ASSERT_EQ(runCli(base + "--marker 0,0,35:1 -o " + mark).code, 0);
  const QImage a(QString::fromStdString(plain)), b(QString::fromStdString(arc)),
      m(QString::fromStdString(mark));
  ASSERT_EQ(a.size(), b.size());
  int changed = 0, above = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (a.pixel(x, y) != b.pixel(x, y)) ++(y >= a.height() - 20 ? changed : above);
  EXPECT_GT(changed, 20);
  EXPECT_EQ(above, 0);
  // The ring (radius 5 px) around the centre (48, 32) in the marker colour (255, 190, 0).
  const QColor ring = m.pixelColor(48 + 5, 32);
  EXPECT_GT(ring.red(), 220);
  EXPECT_GT(ring.green(), 150);
  EXPECT_LT(ring.blue(), 60);
  EXPECT_EQ(m.pixel(48, 32), a.pixel(48, 32));
}

TEST(RenderCli, FlyThroughWritesTheFramesOfItsSpeed) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no display: the endoscopic view needs OpenGL";
  const auto dir = viren::test::scratchDir("flythrough_cli");
  const std::string ct = (dir / "tube.nrrd").string();
  ASSERT_EQ(runCli("phantom tube -o " + ct).code, 0);
  const std::string mp4 = (dir / "fly.mp4").string();
  // A 40 mm path at 20 mm/s and 5 fps: a frame every 4 mm, 11 frames.
  const auto r = runCli("flythrough " + ct + " --path " + writePath(dir) +
                        " --speed 20 --fps 5 --size 64x64 -o " + mp4);
  ASSERT_EQ(r.code, 0) << r.err;
  QJsonParseError error;
  const QJsonObject j = QJsonDocument::fromJson(QByteArray::fromStdString(r.out), &error).object();
  ASSERT_EQ(error.error, QJsonParseError::NoError) << r.out;
  EXPECT_EQ(j["frames"].toInt(), 11) << r.out;
  EXPECT_DOUBLE_EQ(j["fps"].toDouble(), 5);
  EXPECT_NEAR(j["path_mm"].toDouble(), 40, 1e-9);
  EXPECT_EQ(j["output"].toString().toStdString(), mp4);
  EXPECT_GT(std::filesystem::file_size(mp4), 1000u);
}

TEST(RenderCli, FullDiskFailsTheFrameAndTheVideoWithoutPartialFiles) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no display: the endoscopic view needs OpenGL";
  // 64 KB: the frame and the videos below need more (OpenCV's writer reports no error itself: a
  // full disk once gave "364 frames" in 64 KB with exit 0).
  viren::test::SmallDisk disk("render_full", 64 * 1024, false, "old.avi", "old video");
  VIREN_REQUIRE_DISK(disk);
  const auto dir = viren::test::scratchDir("render_full_in");
  const std::string ct = (dir / "tube.nrrd").string();
  ASSERT_EQ(runCli("phantom tube -o " + ct).code, 0);
  const std::string path = writePath(dir);
  for (const std::string& c :
       {"render " + ct + " --path " + path + " --at 20 --size 512x512 -o " +
            disk.path("f.png").string(),
        "flythrough " + ct + " --path " + path + " --speed 10 --fps 25 --size 160x160 -o " +
            disk.path("fly.mp4").string(),
        "flythrough " + ct + " --path " + path + " --speed 10 --fps 25 --size 160x160 -o " +
            disk.path("old.avi").string()}) {
    const auto r = runCli(c);
    EXPECT_EQ(r.code, 2) << c << "\n" << r.out << r.err;
    EXPECT_TRUE(r.err.find("No space left") != std::string::npos ||
                r.err.find("disk") != std::string::npos)
        << c << "\n"
        << r.err;
  }
  EXPECT_EQ(viren::test::slurp(disk.path("old.avi")), "old video");
  EXPECT_EQ(disk.fileCount(), 1u);
}
