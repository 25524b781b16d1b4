#pragma once
/// \file EndoscopicRenderer.h
/// The endoscopic view: perspective direct volume rendering of the CT from a camera inside the
/// lumen (VTK GPU ray casting, shading on), with transfer-function presets for an air-filled lumen
/// (colon, airway: air transparent, the wall opaque) and a contrast-filled one (aorta: the bright
/// blood transparent, the wall opaque). The volume is placed in world mm by the actor's matrix
/// (origin and direction; the image keeps its spacing), so oblique and mirrored grids are right.
/// The near clipping plane is set to 0.1 mm after every camera move (VTK's automatic range puts
/// it too far when the camera is inside the volume).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "viren/core/Volume.h"
#include "logic/Camera.h"

namespace viren::render {

enum class LumenPreset { Air, Contrast };
/// "air" / "contrast" (throws viren::Error with the names otherwise).
LumenPreset parseLumenPreset(const std::string& name);

struct FrameOptions {
  int width = 512, height = 512;
  double fieldOfViewDeg = 100;  ///< vertical, 30 .. 140
  LumenPreset preset = LumenPreset::Air;
  double sampleDistanceMm = 0;  ///< ray step; 0 = half the smallest spacing
};

/// An RGB frame, rows from the top.
struct Frame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

class EndoscopicRenderer {
 public:
  /// Throws viren::Error for an empty volume.
  explicit EndoscopicRenderer(const Volume& ct);
  ~EndoscopicRenderer();
  EndoscopicRenderer(const EndoscopicRenderer&) = delete;
  EndoscopicRenderer& operator=(const EndoscopicRenderer&) = delete;

  /// Renders offscreen. Throws viren::Error for bad options or when no OpenGL context can be had
  /// (no display).
  Frame render(const nav::Camera& camera, const FrameOptions& options);
  /// Seconds the last render took (the GPU's work included).
  double lastSeconds() const { return lastSeconds_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double lastSeconds_ = 0;
};

/// Writes an RGB frame as PNG. Throws viren::Error on failure.
void writePng(const Frame& frame, const std::string& path);

}  // namespace viren::render
