#pragma once
/// \file FlyThrough.h
/// A fly-through video: the endoscopic view along the path at a speed in mm/s, one frame every
/// 1/fps seconds (frame i at arc length i x speed / fps, to the path's end), written with
/// OpenCV's VideoWriter (.mp4: MPEG-4 part 2, .avi: Motion JPEG). An optional overlay draws
/// the arc length and markers at world points (a reading's findings) into each frame.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/nav/PathFrames.h"
#include "viren/render/EndoscopicRenderer.h"

namespace viren::render {

/// A point marked in the video as the camera passes it (a finding), as plain data.
struct OverlayMarker {
  nav::dvec3 pointMm{0.0};  ///< world LPS mm
  std::string label;        ///< "2 (polyp)": beside the marker, and in "Finding 2 (polyp) ..."
};

/// What drawOverlay draws into a frame (white text with a dark outline, OpenCV's Hershey font).
struct FlyThroughOverlay {
  bool arcLength = false;  ///< "12.3 / 68.0 mm" (the camera's arc length / the path's) bottom left
  /// Each marker in front of the camera and inside the frame: a ring at its projected point with
  /// its label; while it is within nearMm of the camera (straight line), also a line
  /// "Finding <label> 12.3 mm ahead" at the top left (the nearest first).
  std::vector<OverlayMarker> markers;
  double nearMm = 30;
  bool empty() const { return !arcLength && markers.empty(); }
};

struct FlyThroughOptions {
  FrameOptions frame;
  double fps = 25;
  double speedMmPerS = 10;
  int direction = 1;          ///< +1 from the path's start, -1 from its end backwards
  FlyThroughOverlay overlay;  ///< nothing drawn by default
};

/// A world point seen from a camera: pixel position (x right, y down, from the frame's top left
/// corner, pixel centres at .5) and depth along the view direction (mm).
struct FramePoint {
  double x = 0, y = 0, depthMm = 0;
};

/// Where `pointMm` lies in a `width` x `height` frame rendered from `camera` with a vertical field
/// of view of `fieldOfViewDeg` (EndoscopicRenderer's perspective); nullopt when it is behind the
/// camera (depth <= 0.1 mm, the near plane) or outside the frame.
std::optional<FramePoint> projectToFrame(const nav::Camera& camera, double fieldOfViewDeg,
                                         int width, int height, const nav::dvec3& pointMm);

/// Draws `overlay` into `frame` (rendered from `camera` with `fieldOfViewDeg`), the camera at
/// arc length `arcLengthMm` of a path of `pathLengthMm`.
void drawOverlay(Frame& frame, const nav::Camera& camera, double fieldOfViewDeg, double arcLengthMm,
                 double pathLengthMm, const FlyThroughOverlay& overlay);

/// The most frames a fly-through writes (an hour at 25 fps is 90,000).
constexpr int kMaxFlyThroughFrames = 100000;

/// Number of frames for a path of `lengthMm` (at least 1), computed in double. Throws
/// viren::Error saying how many it would be when that is above kMaxFlyThroughFrames (a tiny
/// speed), and for a speed or frame rate that is not a positive finite number.
int flyThroughFrameCount(double lengthMm, const FlyThroughOptions& o);

/// Frames in a video file as its container reports them (-1 when it cannot be opened).
int videoFrameCount(const std::string& path);

/// Why `o` and `outPath` cannot make a video (viren::Error with the reason: fps outside 1 to 120,
/// a speed outside (0, 1000] mm/s, a frame size outside 16 to 8192, a field of view outside 30
/// to 140 degrees, an extension other than .mp4 / .avi), or the frame count for a path of
/// `lengthMm` (flyThroughFrameCount's limit). Checked by writeFlyThrough before any encoder opens;
/// a dialog calls it to say what is wrong before it starts.
int checkFlyThrough(const FlyThroughOptions& o, const std::string& outPath, double lengthMm);

/// Renders the frame for a camera (EndoscopicRenderer::render, or a caller that renders on
/// another thread); it must return a frame of the options' size.
using FrameSource = std::function<Frame(const nav::Camera&, const FrameOptions&)>;

/// Renders and writes the video; returns the frames written. Throws viren::Error for bad options,
/// an unknown extension or a writer that cannot open the file; viren::Canceled on cancel. The
/// video is written to a temporary file, re-opened and checked to hold every frame, then renamed
/// over `outPath` (AtomicFile's writeThroughTemporary): a full disk is an IoError, never a
/// short video with success.
/// With a non-empty options.overlay each frame gets drawOverlay before it is encoded. Progress
/// reports "frame i of n" messages.
int writeFlyThrough(EndoscopicRenderer& renderer, const nav::PathFrames& path,
                    const FlyThroughOptions& options, const std::string& outPath,
                    const Progress::Range& progress = nullProgress().range());
/// The same with the frames from `source` (called on the calling thread, in order).
int writeFlyThrough(const FrameSource& source, const nav::PathFrames& path,
                    const FlyThroughOptions& options, const std::string& outPath,
                    const Progress::Range& progress = nullProgress().range());

}  // namespace viren::render
