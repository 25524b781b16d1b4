// `viren-cli render` contract: a frame of the requested size on a phantom and its centerline,
// and exit 2 with the reason for bad input (checked before any rendering).

#include <gtest/gtest.h>

#include <QImage>
#include <fstream>

#include "CliRunner.h"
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
  struct Case {
    std::string args, reason;
  };
  const Case cases[] = {
      {"render " + ct + " --path " + path + " --at 70 -o " + png, "outside the path"},
      {"render " + ct + " --path " + path + " --at 5 --fov 10 -o " + png, "--fov"},
      {"flythrough " + ct + " --path " + path + " --fps 0 -o " + (dir / "f.mp4").string(), "--fps"},
      {"flythrough " + ct + " --path " + path + " --speed -3 -o " + (dir / "f.mp4").string(), "--speed"},
      {"render " + ct + " --path " + path + " --at 5 --preset bone -o " + png, "preset"},
      {"render " + ct + " --path " + (dir / "none.json").string() + " --at 5 -o " + png,
       "cannot open"},
      {"render " + ct + " --path " + path + " -o " + png, "--at"},
      {"render " + ct + " --path " + path + " --at 5 --size big -o " + png, "--size"},
  };
  for (const Case& c : cases) {
    const auto r = runCli(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.reason), std::string::npos) << c.args << "\n" << r.err;
  }
}

TEST(RenderCli, WritesAFrameOfTheRequestedSize) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no display: the endoscopic view needs OpenGL";
  const auto dir = viren::test::scratchDir("render_cli_ok");
  const std::string ct = (dir / "tube.nrrd").string();
  ASSERT_EQ(runCli("phantom tube -o " + ct).code, 0);
  const std::string png = (dir / "f.png").string();
  const auto r = runCli("render " + ct + " --path " + writePath(dir) + " --at 20 --size 96x64 -o " + png);
  ASSERT_EQ(r.code, 0) << r.err;
  const QImage img(QString::fromStdString(png));
  EXPECT_EQ(img.width(), 96);
  EXPECT_EQ(img.height(), 64);
  EXPECT_NE(r.out.find("frame_seconds"), std::string::npos);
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
  EXPECT_NE(r.out.find("\"frames\": 11"), std::string::npos) << r.out;
  EXPECT_GT(std::filesystem::file_size(mp4), 1000u);
}
