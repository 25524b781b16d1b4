// The endoscopic view (modules/rendering/logic) rendered offscreen under Xvfb: a synthetic air
// tube in tissue seen from its axis (the wall ring around, the far end in the middle), against a
// stored baseline; the presets and bad options; the fly-through's overlay (the projection against
// VTK's camera, the marker ring at the projected point, the arc length and the "ahead" line) and
// its frame source (asked once per frame in path order, cancel leaves no file).

#include <gtest/gtest.h>

#include <QImage>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <vtkCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkSmartPointer.h>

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

namespace {

// Pixels that differ between two frames of one size, with their bounding box.
struct Changed {
  int count = 0, x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
Changed changedPixels(const render::Frame& a, const render::Frame& b) {
  Changed c;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * a.width + x) * 3;
      if (std::memcmp(&a.rgb[i], &b.rgb[i], 3) == 0) continue;
      ++c.count;
      c.x0 = std::min(c.x0, x), c.y0 = std::min(c.y0, y);
      c.x1 = std::max(c.x1, x), c.y1 = std::max(c.y1, y);
    }
  return c;
}

// The overlay's marker colour (255, 190, 0), within the anti-aliasing's spread.
bool markerColourAt(const render::Frame& f, int x, int y) {
  const std::uint8_t* p = &f.rgb[(static_cast<std::size_t>(y) * f.width + x) * 3];
  return p[0] > 220 && p[1] > 150 && p[1] < 230 && p[2] < 60;
}

}  // namespace

// projectToFrame is the renderer's perspective: the same pixel as VTK's camera placed by
// placeCamera (composite projection, normalized device coordinates to pixels), for an oblique
// camera and points all over the view; behind the camera and outside the frame give nothing.
TEST(FlyThroughOverlay, ProjectionIsTheRenderersCamera) {
  const auto cam = nav::Camera::looking({3, -2, 10}, {0.3, 0.2, 1}, {0, 1, 0.1});
  const int w = 320, h = 200;
  const double fov = 75;
  auto vc = vtkSmartPointer<vtkCamera>::New();
  render::placeCamera(vc, cam, fov);
  vtkMatrix4x4* m = vc->GetCompositeProjectionTransformMatrix(double(w) / h, -1, 1);
  int inside = 0;
  for (double a : {-0.5, -0.2, 0.0, 0.3, 0.6})
    for (double b : {-0.4, 0.0, 0.35})
      for (double d : {5.0, 20.0}) {
        const nav::dvec3 p =
            cam.position + d * cam.forward() + a * d * cam.right() + b * d * cam.up();
        double in[4] = {p.x, p.y, p.z, 1}, out[4];
        m->MultiplyPoint(in, out);
        const double x = 0.5 * (out[0] / out[3] + 1) * w, y = 0.5 * (1 - out[1] / out[3]) * h;
        const auto fp = render::projectToFrame(cam, fov, w, h, p);
        if (x < 0 || x >= w || y < 0 || y >= h) {
          EXPECT_FALSE(fp) << a << " " << b;
          continue;
        }
        ASSERT_TRUE(fp) << a << " " << b;
        ++inside;
        EXPECT_NEAR(fp->x, x, 1e-6);
        EXPECT_NEAR(fp->y, y, 1e-6);
        EXPECT_NEAR(fp->depthMm, d, 1e-9);
      }
  EXPECT_GE(inside, 20);
  // A point on the camera's right and above shows right of and above the frame's centre.
  const auto r = render::projectToFrame(
      cam, fov, w, h, cam.position + 10.0 * cam.forward() + 2.0 * cam.right() + 1.0 * cam.up());
  ASSERT_TRUE(r);
  EXPECT_GT(r->x, w / 2.0);
  EXPECT_LT(r->y, h / 2.0);
  EXPECT_FALSE(render::projectToFrame(cam, fov, w, h, cam.position - 5.0 * cam.forward()));
  EXPECT_FALSE(render::projectToFrame(cam, fov, w, h, cam.position + 0.05 * cam.forward()));
}

// On a rendered frame of the tube: a finding on the wall ahead gets a ring of the marker colour
// around its projected point (the point itself keeps the rendered pixel); its "Finding ... mm
// ahead" line appears at the top left only while it is near; the arc length changes only the
// bottom left corner; a finding behind the camera changes nothing.
TEST(FlyThroughOverlay, MarkerAtTheProjectedPointAndArcLength) {
  const Volume ct = tubeCt();
  render::EndoscopicRenderer r(ct);
  render::FrameOptions o;
  o.width = 240;
  o.height = 180;
  o.fieldOfViewDeg = 90;
  const auto cam = nav::Camera::looking({0, 0, 10}, {0, 0, 1}, {0, 1, 0});
  const render::Frame plain = r.render(cam, o);
  // On the wall (radius 8 mm), 14 mm ahead, right of and above the view's axis.
  const nav::dvec3 wall = cam.position + 14.0 * cam.forward() + 6.0 * cam.right() + 5.0 * cam.up();
  const auto fp = render::projectToFrame(cam, o.fieldOfViewDeg, o.width, o.height, wall);
  ASSERT_TRUE(fp);
  render::FlyThroughOverlay ov;
  ov.markers.push_back({wall, "2 (polyp)"});
  ov.nearMm = 0;  // no "ahead" line: only the marker
  render::Frame marked = plain;
  render::drawOverlay(marked, cam, o.fieldOfViewDeg, 0, 50, ov);
  const int cx = static_cast<int>(std::floor(fp->x)), cy = static_cast<int>(std::floor(fp->y));
  const int radius = std::max(5, o.height / 28);
  EXPECT_TRUE(markerColourAt(marked, cx - radius, cy));
  EXPECT_TRUE(markerColourAt(marked, cx, cy + radius));
  EXPECT_TRUE(markerColourAt(marked, cx, cy - radius));
  EXPECT_FALSE(markerColourAt(plain, cx - radius, cy));
  EXPECT_EQ(
      std::memcmp(&marked.rgb[(cy * o.width + cx) * 3], &plain.rgb[(cy * o.width + cx) * 3], 3), 0);
  // Everything drawn lies around the point (the ring, and its label to the right).
  const Changed c = changedPixels(plain, marked);
  EXPECT_GT(c.count, 40);
  EXPECT_GE(c.x0, cx - radius - 4);
  EXPECT_LE(c.y0, cy - radius);
  EXPECT_GE(c.y0, cy - radius - 20);
  EXPECT_LE(c.y1, cy + radius + 4);
  // Near (about 16 mm away, within 30 mm): the line at the top left as well (the marker itself
  // is right of the middle).
  ov.nearMm = 30;
  render::Frame near = plain;
  render::drawOverlay(near, cam, o.fieldOfViewDeg, 0, 50, ov);
  bool topLeft = false;
  for (int y = 0; y < 16 && !topLeft; ++y)
    for (int x = 0; x < 60 && !topLeft; ++x)
      topLeft = std::memcmp(&near.rgb[(y * o.width + x) * 3], &plain.rgb[(y * o.width + x) * 3], 3);
  EXPECT_TRUE(topLeft);
  // The arc length alone: the bottom left corner and nothing else.
  render::FlyThroughOverlay arc;
  arc.arcLength = true;
  render::Frame withArc = plain;
  render::drawOverlay(withArc, cam, o.fieldOfViewDeg, 12.34, 68, arc);
  const Changed a = changedPixels(plain, withArc);
  EXPECT_GT(a.count, 30);
  EXPECT_GE(a.y0, o.height - 24);
  EXPECT_LT(a.x1, o.width * 3 / 4);
  EXPECT_LT(a.x0, 10);
  // Behind the camera: not drawn at all.
  render::FlyThroughOverlay behind;
  behind.markers.push_back({cam.position - 10.0 * cam.forward(), "1 (mass)"});
  render::Frame back = plain;
  render::drawOverlay(back, cam, o.fieldOfViewDeg, 0, 50, behind);
  EXPECT_EQ(changedPixels(plain, back).count, 0);
}

// writeFlyThrough with a frame source (the workstation renders on the GUI thread): asked once
// per frame, in path order (backward from the end), the overlay in the video's frames; a frame
// of the wrong size fails; a cancel mid-way leaves neither the video nor a temporary file.
TEST(FlyThroughOverlay, FrameSourceOverlayAndCancel) {
  const nav::PathFrames path({{0, 0, 0}, {0, 0, 40}});
  render::FlyThroughOptions o;
  o.frame.width = 96;
  o.frame.height = 64;
  o.fps = 10;
  o.speedMmPerS = 50;  // 5 mm per frame: 9 frames
  o.direction = -1;
  o.overlay.arcLength = true;
  std::vector<double> zs;
  const render::FrameSource grey = [&](const nav::Camera& c, const render::FrameOptions& f) {
    zs.push_back(c.position.z);
    render::Frame fr;
    fr.width = f.width;
    fr.height = f.height;
    fr.rgb.assign(static_cast<std::size_t>(f.width) * f.height * 3, 40);
    return fr;
  };
  const auto dir = test::scratchDir("flythrough_source");
  const std::string file = (dir / "fly.avi").string();
  EXPECT_EQ(render::writeFlyThrough(grey, path, o, file), 9);
  ASSERT_EQ(zs.size(), 9u);
  for (std::size_t i = 0; i < zs.size(); ++i) EXPECT_NEAR(zs[i], 40 - 5.0 * i, 1e-9);
  EXPECT_EQ(render::videoFrameCount(file), 9);
  // The first frame read back: the arc length's text bright in the bottom left, the rest grey.
  cv::VideoCapture cap(file);
  cv::Mat first;
  ASSERT_TRUE(cap.read(first));
  int bright = 0, brightElsewhere = 0;
  for (int y = 0; y < first.rows; ++y)
    for (int x = 0; x < first.cols; ++x)
      if (first.at<cv::Vec3b>(y, x)[1] > 150) ++(y > first.rows - 20 ? bright : brightElsewhere);
  EXPECT_GT(bright, 10);
  EXPECT_EQ(brightElsewhere, 0);
  // A wrong frame size from the source.
  const render::FrameSource small = [](const nav::Camera&, const render::FrameOptions&) {
    render::Frame f;
    f.width = f.height = 16;
    f.rgb.assign(16 * 16 * 3, 0);
    return f;
  };
  EXPECT_THROW(render::writeFlyThrough(small, path, o, (dir / "small.avi").string()), Error);
  // Cancel after the third frame: the old video stays as it was, nothing else is left.
  { std::ofstream(dir / "old.avi") << "old video"; }
  Progress progress;
  int calls = 0;
  const render::FrameSource canceling = [&](const nav::Camera& c, const render::FrameOptions& f) {
    if (++calls == 3) progress.cancel();
    return grey(c, f);
  };
  EXPECT_THROW(
      render::writeFlyThrough(canceling, path, o, (dir / "old.avi").string(), progress.range()),
      Canceled);
  EXPECT_EQ(calls, 3);
  std::ifstream old(dir / "old.avi");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(old), {}), "old video");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2u);  // fly.avi and old.avi: no temporary file, no small.avi
  // checkFlyThrough names what is wrong before anything is rendered.
  o.frame.width = 8;
  EXPECT_THROW(render::checkFlyThrough(o, file, path.length()), Error);
  o.frame.width = 96;
  EXPECT_EQ(render::checkFlyThrough(o, file, path.length()), 9);
  EXPECT_THROW(render::checkFlyThrough(o, (dir / "fly.gif").string(), path.length()), Error);
}
