#pragma once
/// \file Surface.h
/// The organ's surface from a mask: flying edges at the 0.5 level of the 0/1 mask (one label or
/// every nonzero voxel), an optional resolution reduction (every n-th voxel per axis, after a
/// box average so thin parts are kept), windowed-sinc smoothing (takes the voxel steps off without
/// shrinking), decimation (quadric, a target reduction of the triangles), consistent normals.
/// The points are in world LPS mm (origin, spacing, direction matrix) unless indexSpace is asked
/// for (then a renderer places them with the geometry's matrix, which keeps the image shared).

#include <cstdint>
#include <optional>
#include <string>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"

namespace viren::surface {

struct SurfaceOptions {
  int label = 0;                 ///< the voxel value of the organ; 0 = every nonzero voxel
  int reduction = 1;             ///< 1 = full resolution, n = every n-th voxel per axis
  int smoothingIterations = 15;  ///< windowed sinc (0 = off)
  double passBand = 0.1;         ///< windowed sinc pass band (smaller = smoother)
  double decimation = 0.0;       ///< target fraction of triangles removed, [0, 0.95]
  bool indexSpace = false;       ///< points in voxel index space instead of world mm
};

struct SurfaceResult {
  vtkSmartPointer<vtkPolyData> mesh;
  double areaMm2 = 0;   ///< surface area (world mm^2, also for indexSpace meshes)
  double volumeMl = 0;  ///< enclosed volume (ml) of the closed surface
  std::int64_t triangles = 0;
};

/// Whether two option sets make the same mesh of the same 0/1 image (reduction, smoothing, pass
/// band, decimation; not the label, which picks the image, nor indexSpace, which only places it).
bool sameMeshOptions(const SurfaceOptions& a, const SurfaceOptions& b);
/// The options as the provenance parameters of a SurfaceItem: JSON {"label", "reduction",
/// "smoothing_iterations", "pass_band", "decimation"}.
std::string surfaceOptionsJson(const SurfaceOptions& options);
/// Reads what surfaceOptionsJson wrote; nullopt for other text (a surface of other origin).
std::optional<SurfaceOptions> parseSurfaceOptionsJson(const std::string& json);

/// A fingerprint of a mask's object (`label`, or every nonzero voxel when 0) as 0/1 voxels with
/// its dimensions (FNV-1a, 64 bits): a SurfaceItem's provenance records the one of the mask it was
/// made from, so that a mask edited since is not taken for the same.
std::uint64_t maskFingerprint(const Volume& mask, int label = 0);

/// Throws viren::Error for an empty mask, a label absent from it, or bad options.
SurfaceResult extractSurface(const Volume& mask, const SurfaceOptions& options = {},
                             const Progress::Range& progress = nullProgress().range());

/// Writes the mesh by the file's extension: .stl (binary), .obj, .ply (binary), .vtp. Throws
/// viren::Error for another extension or a write failure.
void writeSurface(vtkPolyData* mesh, const std::string& path);
/// Reads a mesh written by writeSurface (for tests and tools).
vtkSmartPointer<vtkPolyData> readSurface(const std::string& path);

}  // namespace viren::surface
