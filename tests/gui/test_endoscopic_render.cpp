// The endoscopic view (modules/rendering/logic) rendered offscreen under Xvfb: a synthetic air
// tube in tissue seen from its axis (the wall ring around, the far end in the middle), against a
// stored baseline; the presets and bad options.

#include <gtest/gtest.h>

#include <QImage>
#include <cmath>
#include <cstring>

#include "ImageCompare.h"
#include "TestData.h"
#include "viren/io/Phantoms.h"
#include "viren/nav/PathFrames.h"
#include "viren/render/EndoscopicRenderer.h"
#include "viren/render/FlyThrough.h"

#include <opencv2/videoio.hpp>
#include "viren/core/Error.h"

using namespace viren;

namespace {

/// 48 x 48 x 60 voxels of 0.8 x 0.8 x 1.2 mm: tissue (40 HU) with an air tube (-1000 HU) of
/// radius 8 mm along z, closed at both ends; a fold (a tissue ring) halfway.
Volume tubeCt() {
  ImageGeometry g;
  g.dimensions = {48, 48, 60};
  g.spacing = {0.8, 0.8, 1.2};
  g.origin = {-18.8, -18.8, 0};
  Volume v(g, ScalarType::Int16);
  auto* p = v.dataAs<std::int16_t>();
  for (std::int64_t k = 0; k < 60; ++k)
    for (std::int64_t j = 0; j < 48; ++j)
      for (std::int64_t i = 0; i < 48; ++i) {
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        const double r = std::hypot(w[0], w[1]);
        const bool fold = std::abs(w[2] - 36) < 1.5 && r > 5.5;
        const bool air = r < 8 && w[2] > 4 && w[2] < 66 && !fold;
        p[i + 48 * (j + 48 * k)] = static_cast<std::int16_t>(air ? -1000 : 40);
      }
  return v;
}

QImage toImage(const render::Frame& f) {
  QImage img(f.width, f.height, QImage::Format_RGB888);
  for (int y = 0; y < f.height; ++y)
    std::memcpy(img.scanLine(y), f.rgb.data() + static_cast<std::size_t>(y) * f.width * 3,
                static_cast<std::size_t>(f.width) * 3);
  return img;
}

}  // namespace

TEST(EndoscopicRender, TubeFromInsideMatchesBaseline) {
  const Volume ct = tubeCt();
  render::EndoscopicRenderer r(ct);
  render::FrameOptions o;
  o.width = o.height = 200;
  o.fieldOfViewDeg = 100;
  const auto cam = nav::Camera::looking({0, 0, 10}, {0, 0, 1}, {0, 1, 0});
  const render::Frame f = r.render(cam, o);
  ASSERT_EQ(f.width, 200);
  const QImage img = toImage(f);
  std::printf("frame %dx%d in %.3f s\n", f.width, f.height, r.lastSeconds());
  // The wall fills the border (tissue colour: red above blue), the fold and the far end the
  // middle; nothing is black except where the view leaves the volume (it cannot here).
  const QColor corner = img.pixelColor(5, 5), centre = img.pixelColor(100, 100);
  EXPECT_GT(corner.red(), 40);
  EXPECT_GT(corner.red(), corner.blue());
  EXPECT_GT(centre.red(), 10);
  EXPECT_NE(corner.rgb(), centre.rgb());
  const std::string msg = test::checkBaseline(img, "endoscopic_tube", 24, 0.02);
  EXPECT_TRUE(msg.empty()) << msg;
  // The same view from the other end looks back along the tube.
  const render::Frame back = r.render(nav::Camera::looking({0, 0, 60}, {0, 0, -1}, {0, 1, 0}), o);
  EXPECT_EQ(back.rgb.size(), f.rgb.size());
}

TEST(EndoscopicRender, OptionsAreChecked) {
  const Volume ct = tubeCt();
  render::EndoscopicRenderer r(ct);
  render::FrameOptions o;
  o.fieldOfViewDeg = 20;
  const auto cam = nav::Camera::looking({0, 0, 10}, {0, 0, 1}, {0, 1, 0});
  EXPECT_THROW(r.render(cam, o), Error);
  o.fieldOfViewDeg = 100;
  o.width = 4;
  EXPECT_THROW(r.render(cam, o), Error);
  EXPECT_EQ(render::parseLumenPreset("contrast"), render::LumenPreset::Contrast);
  EXPECT_THROW(render::parseLumenPreset("bone"), Error);
  // The contrast preset renders too (the tissue opaque, nothing transparent but > 180 HU).
  o.width = o.height = 64;
  o.preset = render::LumenPreset::Contrast;
  const render::Frame f = r.render(cam, o);
  EXPECT_EQ(f.width, 64);
}

// A video of N frames has N frames (read back with OpenCV).
TEST(EndoscopicRender, FlyThroughVideoHasItsFrames) {
  const Volume ct = tubeCt();
  render::EndoscopicRenderer r(ct);
  const nav::PathFrames path({{0, 0, 8}, {0, 0, 30}, {0, 0, 56}});  // 48 mm
  render::FlyThroughOptions o;
  o.frame.width = o.frame.height = 64;
  o.fps = 10;
  o.speedMmPerS = 16;  // 1.6 mm per frame: 31 frames
  const int expected = render::flyThroughFrameCount(path.length(), o);
  EXPECT_EQ(expected, 31);
  const auto dir = test::scratchDir("flythrough");
  for (const char* ext : {"mp4", "avi"}) {
    const std::string file = (dir / (std::string("fly.") + ext)).string();
    EXPECT_EQ(render::writeFlyThrough(r, path, o, file), expected);
    cv::VideoCapture cap(file);
    ASSERT_TRUE(cap.isOpened()) << file;
    int n = 0;
    cv::Mat frame;
    while (cap.read(frame)) {
      EXPECT_EQ(frame.cols, 64);
      ++n;
    }
    EXPECT_EQ(n, expected) << file;
  }
  EXPECT_THROW(render::writeFlyThrough(r, path, o, (dir / "fly.gif").string()), Error);
  o.fps = 0;
  EXPECT_THROW(render::writeFlyThrough(r, path, o, (dir / "fly.mp4").string()), Error);
}

TEST(EndoscopicRender, ColonPhantomFromInsideMatchesBaseline) {
  // The synthetic colon (default grid, oblique direction matrix) seen from its centre curve at
  // 35 % of its length looking along it: folds and the first polyp ahead; the frame is lit
  // tissue, not black, and matches the stored baseline.
  PhantomOptions o;
  o.kind = "colon";
  o.oblique = true;
  const Volume ct = makePhantom(o);
  const std::vector<Vec3> curve = colonCentreCurve(o);
  ASSERT_GT(curve.size(), 100u);
  std::vector<std::array<double, 3>> pts(curve.begin(), curve.end());
  const nav::PathFrames frames(pts);
  render::EndoscopicRenderer r(ct);
  render::FrameOptions fo;
  fo.width = fo.height = 256;
  const render::Frame f = r.render(frames.cameraAt(0.30 * frames.length()), fo);
  QImage img(f.rgb.data(), f.width, f.height, 3 * f.width, QImage::Format_RGB888);
  double mean = 0;
  for (std::uint8_t c : f.rgb) mean += c;
  EXPECT_GT(mean / f.rgb.size(), 40.0);
  const std::string msg = test::checkBaseline(img.copy(), "endoscopic_colon", 24, 0.02);
  EXPECT_TRUE(msg.empty()) << msg;
}
