#include "viren/render/FlyThrough.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"

namespace viren::render {

// The count is computed in double and checked before the cast: a tiny speed would otherwise
// overflow int (or be infinite) and the loop would run for hours instead of failing at once.
int flyThroughFrameCount(double lengthMm, const FlyThroughOptions& o) {
  if (!(std::isfinite(o.speedMmPerS) && o.speedMmPerS > 0 && std::isfinite(o.fps) && o.fps > 0))
    throw Error("fly-through: the speed and the frame rate must be positive finite numbers");
  if (!std::isfinite(lengthMm)) throw Error("fly-through: the path's length is not finite");
  const double step = o.speedMmPerS / o.fps;
  // The 1e-9 keeps a path whose length is an exact multiple of the step from losing its last frame
  // to rounding; the first frame (at s = 0) is the "1 +".
  const double frames = 1 + std::floor(std::max(0.0, lengthMm) / step + 1e-9);  // inf if step = 0
  if (!(frames <= kMaxFlyThroughFrames)) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "fly-through: %.4g mm at %.4g mm/s and %.4g fps would be %.4g frames; at most "
                  "%d are written (raise the speed or lower the frame rate)",
                  lengthMm, o.speedMmPerS, o.fps, frames, kMaxFlyThroughFrames);
    throw Error(buf);
  }
  return static_cast<int>(frames);
}

// The container's count, read back through the same backend that wrote the file; the writer
// itself cannot be asked.
int videoFrameCount(const std::string& path) {
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (!cap.isOpened()) return -1;
  return static_cast<int>(std::lround(cap.get(cv::CAP_PROP_FRAME_COUNT)));
}

namespace {

// The extension, lower case ("" when there is none).
std::string extensionOf(const std::string& path) {
  const auto dot = path.find_last_of("./");
  if (dot == std::string::npos || path[dot] != '.') return {};
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

int checkFlyThrough(const FlyThroughOptions& o, const std::string& outPath, double lengthMm) {
  // Stricter than flyThroughFrameCount: these are the ranges a video player and the CLI accept,
  // checked before any encoder is opened.
  if (!(o.fps >= 1 && o.fps <= 120)) throw Error("fly-through: fps must be 1 to 120");
  if (!(o.speedMmPerS > 0 && o.speedMmPerS <= 1000))
    throw Error("fly-through: the speed must be above 0 and at most 1000 mm/s");
  // The renderer's own limits, so a bad size fails here and not at the first frame.
  if (o.frame.width < 16 || o.frame.height < 16 || o.frame.width > 8192 || o.frame.height > 8192)
    throw Error("fly-through: the frame size must be 16 to 8192 pixels per side");
  if (!(o.frame.fieldOfViewDeg >= 30 && o.frame.fieldOfViewDeg <= 140))
    throw Error("fly-through: the field of view must be 30 to 140 degrees");
  const std::string ext = extensionOf(outPath);
  if (ext != "mp4" && ext != "avi")
    throw Error("fly-through: write .mp4 or .avi, not '" + outPath + "'");
  return flyThroughFrameCount(lengthMm, o);
}

int writeFlyThrough(EndoscopicRenderer& renderer, const nav::PathFrames& path,
                    const FlyThroughOptions& o, const std::string& outPath,
                    const Progress::Range& progress) {
  return writeFlyThrough(
      [&renderer](const nav::Camera& c, const FrameOptions& f) { return renderer.render(c, f); },
      path, o, outPath, progress);
}

int writeFlyThrough(const FrameSource& source, const nav::PathFrames& path,
                    const FlyThroughOptions& o, const std::string& outPath,
                    const Progress::Range& progress) {
  const int frames = checkFlyThrough(o, outPath, path.length());
  // The codec follows the extension, case-insensitively; MPEG-4 part 2 and Motion JPEG are
  // FFmpeg's own encoders, whereas H.264 would need an FFmpeg built with libx264.
  const int fourcc = extensionOf(outPath) == "mp4" ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                                                   : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  // OpenCV's writer reports no write errors (a full disk gave "364 frames" in 64 KB): the video
  // goes to a temporary file, is opened again and must hold every frame, and only then is
  // renamed over the target.
  writeThroughTemporary(outPath, "video", [&](const std::string& temp) {
    cv::VideoWriter writer(temp, cv::CAP_FFMPEG, fourcc, o.fps,
                           cv::Size(o.frame.width, o.frame.height), true);
    if (!writer.isOpened()) throw Error("the video encoder cannot open the file");
    // Frame i at arc length i * speed / fps: the video's clock, not the render time, sets the pace,
    // so the video plays at the requested speed however slow the rendering is.
    const double step = o.speedMmPerS / o.fps;
    const int dir = o.direction >= 0 ? 1 : -1;
    cv::Mat bgr;
    for (int i = 0; i < frames; ++i) {
      progress.throwIfCanceled();
      const double s = dir > 0 ? i * step : path.length() - i * step;
      const nav::Camera camera = path.cameraAt(s, dir);
      Frame f = source(camera, o.frame);
      if (f.width != o.frame.width || f.height != o.frame.height ||
          f.rgb.size() != static_cast<std::size_t>(f.width) * f.height * 3)
        throw Error("fly-through: a frame did not come back at " + std::to_string(o.frame.width) +
                    " x " + std::to_string(o.frame.height));
      if (!o.overlay.empty())
        drawOverlay(f, camera, o.frame.fieldOfViewDeg, std::clamp(s, 0.0, path.length()),
                    path.length(), o.overlay);
      // A view of the frame's bytes, no copy; OpenCV expects BGR, hence the conversion.
      const cv::Mat rgb(f.height, f.width, CV_8UC3, f.rgb.data());
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      writer.write(bgr);
      // The last 2 % is left for the re-opening check and the rename.
      progress.setFraction(0.98 * static_cast<double>(i + 1) / frames);
      progress.setMessage("frame " + std::to_string(i + 1) + " of " + std::to_string(frames));
    }
    writer.release();
    const int written = videoFrameCount(temp);
    if (written != frames)
      throw Error("the video holds " + std::to_string(std::max(written, 0)) + " of " +
                  std::to_string(frames) + " frames (disk full?)");
    return true;
  });
  progress.setFraction(1.0);
  return frames;
}

}  // namespace viren::render
