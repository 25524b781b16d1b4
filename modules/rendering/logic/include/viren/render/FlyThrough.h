#pragma once
/// \file FlyThrough.h
/// A fly-through video: the endoscopic view along the path at a speed in mm/s, one frame every
/// 1/fps seconds (frame i at arc length i x speed / fps, to the path's end), written with
/// OpenCV's VideoWriter (.mp4: MPEG-4 part 2, .avi: Motion JPEG).

#include <string>

#include "viren/core/Progress.h"
#include "viren/nav/PathFrames.h"
#include "viren/render/EndoscopicRenderer.h"

namespace viren::render {

struct FlyThroughOptions {
  FrameOptions frame;
  double fps = 25;
  double speedMmPerS = 10;
  int direction = 1;  ///< +1 from the path's start, -1 from its end backwards
};

/// The most frames a fly-through writes (an hour at 25 fps is 90,000).
constexpr int kMaxFlyThroughFrames = 100000;

/// Number of frames for a path of `lengthMm` (at least 1), computed in double. Throws
/// viren::Error saying how many it would be when that is above kMaxFlyThroughFrames (a tiny
/// speed), and for a speed or frame rate that is not a positive finite number.
int flyThroughFrameCount(double lengthMm, const FlyThroughOptions& o);

/// Frames in a video file as its container reports them (-1 when it cannot be opened).
int videoFrameCount(const std::string& path);

/// Renders and writes the video; returns the frames written. Throws viren::Error for bad options,
/// an unknown extension or a writer that cannot open the file; viren::Canceled on cancel. The
/// video is written to a temporary file, re-opened and checked to hold every frame, then renamed
/// over `outPath` (AtomicFile's writeThroughTemporary): a full disk is an IoError, never a
/// short video with success.
int writeFlyThrough(EndoscopicRenderer& renderer, const nav::PathFrames& path,
                    const FlyThroughOptions& options, const std::string& outPath,
                    const Progress::Range& progress = nullProgress().range());

}  // namespace viren::render
