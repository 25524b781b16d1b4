// The fly-through's overlay: the arc length and the findings' markers drawn into a rendered frame
// with OpenCV (FlyThrough.h). The projection is EndoscopicRenderer's: VTK's perspective with a
// vertical view angle, the camera's right = forward x up, the frame's rows from the top.
#include "viren/render/FlyThrough.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace viren::render {

std::optional<FramePoint> projectToFrame(const nav::Camera& camera, double fieldOfViewDeg,
                                         int width, int height, const nav::dvec3& pointMm) {
  if (width <= 0 || height <= 0) return std::nullopt;
  const nav::dvec3 v = pointMm - camera.position;
  const double depth = glm::dot(v, camera.forward());
  // 0.1 mm is the renderer's near plane: nothing nearer is drawn.
  if (!(depth > 0.1)) return std::nullopt;
  const double t = std::tan(0.5 * fieldOfViewDeg * M_PI / 180.0);
  const double aspect = static_cast<double>(width) / height;
  const double ndcX = glm::dot(v, camera.right()) / (depth * t * aspect);
  const double ndcY = glm::dot(v, camera.up()) / (depth * t);
  FramePoint p;
  p.x = 0.5 * (ndcX + 1) * width;
  p.y = 0.5 * (1 - ndcY) * height;
  p.depthMm = depth;
  if (!(p.x >= 0 && p.x < width && p.y >= 0 && p.y < height)) return std::nullopt;
  return p;
}

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Text readable on the wall's colours and on the black of the far lumen: a dark outline under
// the text.
void outlinedText(cv::Mat& img, const std::string& text, cv::Point origin, double scale,
                  int thickness, const cv::Scalar& colour) {
  cv::putText(img, text, origin, kFont, scale, cv::Scalar(0, 0, 0), thickness + 2, cv::LINE_AA);
  cv::putText(img, text, origin, kFont, scale, colour, thickness, cv::LINE_AA);
}

std::string oneDecimal(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

}  // namespace

void drawOverlay(Frame& frame, const nav::Camera& camera, double fieldOfViewDeg, double arcLengthMm,
                 double pathLengthMm, const FlyThroughOverlay& overlay) {
  if (frame.width <= 0 || frame.height <= 0 ||
      frame.rgb.size() != static_cast<std::size_t>(frame.width) * frame.height * 3)
    return;
  // A view of the frame's bytes: the drawing goes straight into it (the colours below are RGB).
  cv::Mat img(frame.height, frame.width, CV_8UC3, frame.rgb.data());
  // Sizes follow the frame's height, so a 1080-line video and a 240-line preview look alike.
  const double scale = std::max(0.3, frame.height / 640.0);
  const int thickness = std::max(1, static_cast<int>(std::lround(frame.height / 480.0)));
  int baseline = 0;
  const cv::Size glyph = cv::getTextSize("Ag", kFont, scale, thickness + 2, &baseline);
  const int lineHeight = glyph.height + baseline + 4;
  const cv::Scalar white(255, 255, 255), marker(255, 190, 0);

  struct Near {
    double distanceMm;
    const OverlayMarker* marker;
  };
  std::vector<Near> near;
  const int radius = std::max(5, frame.height / 28);
  const int ring = std::max(2, thickness + 1);
  for (const OverlayMarker& m : overlay.markers) {
    const auto p = projectToFrame(camera, fieldOfViewDeg, frame.width, frame.height, m.pointMm);
    if (!p) continue;
    const cv::Point c(static_cast<int>(std::floor(p->x)), static_cast<int>(std::floor(p->y)));
    cv::circle(img, c, radius, cv::Scalar(0, 0, 0), ring + 2, cv::LINE_AA);
    cv::circle(img, c, radius, marker, ring, cv::LINE_AA);
    outlinedText(img, m.label, c + cv::Point(radius + 3, -radius), scale, thickness, marker);
    const double d = glm::length(m.pointMm - camera.position);
    if (d <= overlay.nearMm) near.push_back({d, &m});
  }
  std::sort(near.begin(), near.end(),
            [](const Near& a, const Near& b) { return a.distanceMm < b.distanceMm; });
  int y = lineHeight;
  for (const Near& n : near) {
    outlinedText(img, "Finding " + n.marker->label + " " + oneDecimal(n.distanceMm) + " mm ahead",
                 cv::Point(6, y), scale, thickness, white);
    y += lineHeight;
  }
  if (overlay.arcLength)
    outlinedText(img, oneDecimal(arcLengthMm) + " / " + oneDecimal(pathLengthMm) + " mm",
                 cv::Point(6, frame.height - 4 - baseline), scale, thickness, white);
}

}  // namespace viren::render
