#pragma once
/// \file Unfold.h
/// The unfolded views of the wall along a path (issue 16): the cylindrical unfolding ("virtual
/// dissection": rows along the path, columns around it) and the unfolded cube (six 90 degree views
/// at one path position). Both are CPU ray casts of the CT: rays start on the path, march
/// (trilinear samples, world LPS mm with the grid's origin, spacing and direction) until the value
/// crosses the preset's wall level (LumenPreset.h, the endoscopic view's numbers), the crossing is
/// refined by bisection, and the hit is shaded as the endoscopic view shades it (gradient normal,
/// a headlight at the ray's origin: ambient, diffuse and specular). Every pixel keeps its world
/// hit point (NaN where the ray found no wall), so a click can be turned into a camera.
///
/// The frames are the navigation's rotation-minimising ones (nav::PathFrames), so the unfolded
/// image does not twist where the path bends and turns. Rows are cast on two threads; progress and
/// cancel through viren::Progress (Canceled is thrown when canceled).

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "viren/core/LumenPreset.h"
#include "viren/core/Progress.h"
#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"
#include "viren/nav/PathFrames.h"

namespace viren::coverage {

struct UnfoldOptions {
  LumenPreset preset = LumenPreset::Air;
  double maxRayMm = 60;  ///< a ray that meets no wall within this distance is left empty
  double stepMm = 0;     ///< march step; 0 = half the smallest voxel spacing
  int threads = 2;       ///< rows are shared among this many std::threads (1 .. 16)
};

/// An RGB image (8 bit, row-major, row 0 at the top) and the world point each pixel shows.
struct UnfoldImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per pixel
  std::vector<Vec3> hitMm;        ///< the wall point (world mm); NaN components where none
  /// Cylindrical: the arc length (mm) of each row. Cube: empty.
  std::vector<double> rowS;

  bool hasHit(int x, int y) const { return !std::isnan(hit(x, y)[0]); }
  const Vec3& hit(int x, int y) const {
    return hitMm[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                 static_cast<std::size_t>(x)];
  }
  /// The fraction of pixels that show the wall.
  double hitFraction() const;
};

/// The cylindrical unfolding of `path` through `ct`: `width` columns around the path, `height`
/// rows along it. Row r lies at arc length s = r L / (height - 1) (L the path's length; row 0 at
/// the path's start, the top of the image); column c casts the ray at theta = 2 pi c / width from
/// the frame's normal towards its binormal (tangent x normal), in the plane normal to the tangent:
/// direction = cos(theta) normal + sin(theta) binormal. Throws viren::Error for sizes outside 4 ..
/// 8192 (width) or 2 .. 32768 (height) or more than 64 million pixels.
UnfoldImage unfoldCylindrical(const Volume& ct, const nav::PathFrames& path, int width, int height,
                              const UnfoldOptions& options = {},
                              Progress::Range progress = nullProgress().range());

/// The six faces of the unfolded cube, in the path frame at s (tangent t, normal n, binormal
/// b = t x n).
enum class CubeFace { Front, Back, Left, Right, Up, Down };
/// The view direction and the image's up of a face: front (t, n), right (b, n), back (-t, n),
/// left (-b, n), up (n, -t), down (-n, t). Each face's image right is forward x up.
struct FaceAxes {
  Vec3 forward{0, 0, 0}, up{0, 0, 0}, right{0, 0, 0};
};
FaceAxes cubeFaceAxes(const nav::PathFrame& frame, CubeFace face);
/// Where each face lies in the cross, in face cells (column, row) of the 4 x 3 layout:
///            [up]
///     [left][front][right][back]
///            [down]
/// so neighbouring faces share their edges (up's bottom edge is front's top edge, and so on).
std::array<int, 2> cubeFaceCell(CubeFace face);

/// The unfolded cube at arc length `sMm` (clamped to the path): six 90 degree perspective views
/// of `faceSize` x `faceSize` pixels from the path point, laid out as the cross above in an
/// image of 4 faceSize x 3 faceSize; the six unused cells are black without hits. Throws
/// viren::Error for a face size outside 4 .. 4096.
UnfoldImage unfoldCube(const Volume& ct, const nav::PathFrames& path, double sMm, int faceSize,
                       const UnfoldOptions& options = {},
                       Progress::Range progress = nullProgress().range());
/// The face and the direction of the ray through pixel (x, y) of such an image (false for the
/// unused cells or outside).
bool cubeRay(const nav::PathFrame& frame, int faceSize, int x, int y, CubeFace& face,
             Vec3& direction);

}  // namespace viren::coverage
