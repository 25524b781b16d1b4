#pragma once
/// \file Cpr.h
/// Curved planar reformation along a path (Kanitsar et al., "CPR - Curved Planar
/// Reformation", IEEE Visualization 2002): one 2D image whose rows follow the path and whose
/// columns run across it, sampled from the volume by trilinear interpolation.
///
/// - Straightened: row r is the path point at arc length r * spacing and the row's samples lie
///   on the line through it along the frame's normal rotated by `angle` about the tangent
///   (rotation-minimising frames, nav::PathFrames: the image does not twist along the path).
///   The path is the image's centre column; lengths along it are true arc lengths.
/// - Stretched: the samples lie on lines along one fixed world direction (the "vector of
///   interest", across the path's overall direction, rotated by `angle` about it); rows are
///   spaced by the path's length measured across that direction and columns are the absolute
///   position along it, so the curve keeps its shape in the image and no length is distorted.

#include <string>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"

namespace viren::measure {

enum class CprMode { Straightened, Stretched };
const char* cprModeName(CprMode m);          ///< "straightened" / "stretched"
CprMode parseCprMode(const std::string& s);  ///< throws viren::Error

struct CprOptions {
  CprMode mode = CprMode::Straightened;
  double angleDeg = 0;   ///< rotation of the sampling direction about the path
  double widthMm = 60;   ///< extent across the path (stretched: beyond the path's own span)
  double spacingMm = 0;  ///< pixel size along and across; 0 = the volume's smallest spacing
};

struct CprImage {
  int columns = 0;
  int rows = 0;
  double spacingMm = 0;
  CprMode mode = CprMode::Straightened;
  double angleDeg = 0;
  std::vector<float> values;       ///< columns * rows, column fastest (row r = values[r * columns])
  std::vector<double> rowS;        ///< arc length of each row's path point (mm)
  std::vector<double> pathColumn;  ///< the path's column in each row (fractional)
  std::vector<Vec3> rowPointMm;    ///< each row's path point (world mm)
  std::vector<Vec3> rowDirection;  ///< each row's sampling direction (unit, world)
  std::vector<double> rowOffsetMm;  ///< world offset along rowDirection of column 0 from the
                                    ///< row's path point
  float at(int column, int row) const {
    return values[static_cast<std::size_t>(row) * columns + column];
  }
  /// The world point a pixel shows.
  Vec3 worldAt(double column, int row) const;
};

/// The CPR of `volume` along `pathMm`. Samples outside the volume get the volume's lowest value
/// (air for a CT). Throws viren::Error for a path of fewer than two distinct points, a width or
/// spacing that is not positive, or an image of more than 64 million pixels. Reports progress
/// per row and honours cancel.
CprImage curvedPlanarReformation(const Volume& volume, const std::vector<Vec3>& pathMm,
                                 const CprOptions& options = {},
                                 const Progress::Range& progress = nullProgress().range());

/// The CPR as a 2D NRRD (float, raw, `sizes: columns rows`, `spacings` in mm, the mode and
/// angle as key/value pairs), written through AtomicFile.
void writeCprNrrd(const CprImage& image, const std::string& file);

}  // namespace viren::measure
