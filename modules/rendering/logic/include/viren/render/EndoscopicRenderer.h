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

#include <vtkSmartPointer.h>

#include "viren/core/LumenPreset.h"
#include "viren/core/Volume.h"
#include "viren/nav/Camera.h"

class vtkCamera;
class vtkGPUVolumeRayCastMapper;
class vtkImageData;
class vtkVolume;
class vtkVolumeProperty;

namespace viren::render {

// The presets and their names live in core (LumenPreset.h), shared with the unfolded views.
using viren::LumenPreset;
using viren::parseLumenPreset;

struct FrameOptions {
  int width = 512, height = 512;
  double fieldOfViewDeg = 100;  ///< vertical, 30 .. 140
  LumenPreset preset = LumenPreset::Air;
  double sampleDistanceMm = 0;     ///< ray step; 0 = half the smallest spacing
  double imageSampleDistance = 1;  ///< rays every n pixels (1 = full resolution; the pane's
                                   ///< coarse frames while moving use 2)
  double subvolumeMm = 0;          ///< edge of the cube around the camera sent to the GPU (0: all)
};

/// The endoscopic view's volume prop, shared by the offscreen renderer and the workstation's
/// pane: the CT's voxels (shared, not copied) with its spacing in a GPU ray-cast mapper, placed
/// in world mm by the prop's matrix, the lumen preset with shading, the ray step, and the
/// optional subvolume: only the voxels within a box around the camera go to the mapper (the
/// paper's navigation structure: what lies near the camera along the path), moved when the
/// camera comes near the box's edge.
class EndoscopicVolume {
 public:
  /// Throws viren::Error for an empty volume.
  explicit EndoscopicVolume(const Volume& ct);
  ~EndoscopicVolume();
  vtkVolume* prop() const;
  vtkGPUVolumeRayCastMapper* mapper() const;
  void setPreset(LumenPreset preset);
  LumenPreset preset() const { return preset_; }
  /// Ray step in mm (0: half the smallest spacing).
  void setSampleDistance(double mm);
  double fineSampleDistance() const { return 0.5 * minSpacing_; }
  /// Edge of the subvolume box in mm (0: the whole volume).
  void setSubvolumeSize(double edgeMm);
  double subvolumeSize() const { return subEdge_; }
  /// Recentres the subvolume on `worldMm` when the camera is nearer than a quarter edge to the
  /// box's side (or outside it). True when the mapper's input changed.
  bool followCamera(const nav::dvec3& worldMm);
  /// Voxels the mapper holds now.
  std::int64_t voxelsSent() const;

 private:
  vtkSmartPointer<vtkImageData> image_, sub_;
  vtkSmartPointer<vtkGPUVolumeRayCastMapper> mapper_;
  vtkSmartPointer<vtkVolume> volume_;
  vtkSmartPointer<vtkVolumeProperty> property_;
  ImageGeometry geometry_;
  double minSpacing_ = 1;
  LumenPreset preset_ = LumenPreset::Air;
  double subEdge_ = 0;
  nav::dvec3 subCentre_{0.0};
  bool subValid_ = false;
};

/// Puts the VTK camera at the endoscope camera: position, view direction, up, vertical field
/// of view, a focal point 20 mm ahead (the stereo eye separation follows from it) and the near
/// plane at 0.1 mm (VTK's automatic range puts it too far inside a volume).
void placeCamera(vtkCamera* c, const nav::Camera& camera, double fieldOfViewDeg);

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
