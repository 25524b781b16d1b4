#pragma once
/// \file Phantoms.h
/// Synthetic CT-like phantoms the project generates itself, with known geometry and a known true
/// lumen, for tests, demos and benchmarks.

#include <string>
#include <vector>

#include "viren/core/Volume.h"

namespace viren {

struct PhantomOptions {
  std::string kind = "head";  ///< "head", "tube" or "colon"
  std::array<std::int64_t, 3> dimensions{128, 128, 96};
  Vec3 spacing{1.0, 1.0, 1.5};
  Vec3 origin{0, 0, 0};  ///< 0,0,0 = centre the volume on the world origin
  bool oblique = false;  ///< rotate the grid 20 degrees about z and mirror x
  double noiseHu = 20;   ///< standard deviation of Gaussian noise (HU)
  unsigned seed = 1;
};

/// Names accepted by `kind`.
std::vector<std::string> phantomKinds();

/// Generates an int16 HU volume:
///  - "head": air outside, an ellipsoidal head (soft tissue 40 HU, brain 30 HU) in a 1000 HU
///    skull, two air-filled maxillary sinuses and a nasal airway of -1000 HU.
///  - "tube": a curved air-filled tube (radius 6 mm) in soft tissue, open at both ends.
///  - "colon": an air-filled colon segment for endoscopy (see colonLayout): a tortuous tube with
///    haustral folds and two polyps, a 40 HU wall in -100 HU fat, closed at both ends.
/// Throws viren::Error for an unknown kind or absurd sizes.
Volume makePhantom(const PhantomOptions& options);

/// The grid makePhantom fills: `dimensions` and `spacing`, rotated when `oblique`, centred on
/// `origin` (so its origin, voxel 0,0,0, lies half the extent away). Throws viren::Error for the
/// sizes makePhantom refuses.
ImageGeometry phantomGrid(const PhantomOptions& options);

/// A polyp of the colon phantom: a soft-tissue sphere sitting on the wall, protruding into the
/// lumen.
struct ColonPolyp {
  Vec3 centreMm{0, 0, 0};  ///< world LPS mm
  double radiusMm = 0;
  double arcMm = 0;         ///< arc length of the centre curve point it sits beside
  Vec3 direction{0, 0, 0};  ///< unit vector from that curve point towards the polyp
};

/// The geometry the "colon" phantom is drawn from, in world LPS mm, for tests and for picking
/// start and target points. Everything is scaled by s = min(X / 127, Y / 127, Z / 142.5) for the
/// grid's extent X, Y, Z in mm (s = 1 on the default 128 x 128 x 96 grid of 1 x 1 x 1.5 mm; the
/// lengths below are for s = 1):
///  - the centre curve: one turn of a helix with a slowly varying radius (26 +- 3 mm) about the
///    world z axis through `origin`, rising 2 x (Z / 2 - 27 s) mm; it is tilted
///    55-65 degrees from z everywhere (never parallel to a grid axis), about 190 mm long at s = 1,
///    with a curvature radius of about 30 mm or more;
///  - the lumen radius (no folds) 18.5 +- 3.5 mm (15 to 22 mm) along it; the lumen is closed at
///    both ends by half-balls around the curve's end points, and the whole organ (lumen and wall)
///    stays inside the grid, more than 4 s mm from every face: a lumen mask is one closed object;
///  - haustral folds every 22 mm of arc (from 14 mm to the end less 14 mm): semi-lunar ridges
///    that narrow the lumen by up to 5 mm in a band of 3 mm (full width at half depth, 6 mm
///    overall), each spanning 240 degrees around the curve, the next one turned by 120 degrees;
///  - a wall of 3 mm (40 HU) under a fat surround (-100 HU); the folds are wall tissue;
///  - two polyps (radius 5 and 4 mm) between folds at about 36 % and 71 % of the length, centred
///    0.3 radius inside the wall surface, so they protrude 1.3 radius into the lumen.
/// Voxels on the lumen and fat boundaries get the partial-volume mixture of one voxel (the finest
/// spacing) across them. The shape depends on the grid's extent and origin only, not on its
/// direction: on an oblique grid the colon is at the same world place as on a straight one.
struct ColonLayout {
  std::vector<Vec3> curveMm;         ///< centre curve, world mm, end to end, about 0.5 mm apart
  std::vector<double> arcMm;         ///< arc length (mm) of each curve point from the first
  std::vector<double> radiusMm;      ///< lumen radius without folds at each curve point
  std::vector<double> foldArcMm;     ///< arc lengths of the folds' crests
  std::vector<double> foldAngleRad;  ///< angle of each fold's deepest point (see frameNormal)
  /// Rotation-minimising frame at each curve point: tangent, normal and binormal (world). A
  /// direction at angle a around the curve is cos(a) normal + sin(a) binormal.
  std::vector<Vec3> tangent, frameNormal, frameBinormal;
  double scale = 1;        ///< s above
  double foldDepthMm = 0;  ///< 5 s
  double foldWidthMm = 0;  ///< full width at half depth, 3 s
  double wallMm = 0;       ///< 3 s
  std::vector<ColonPolyp> polyps;
};

/// The colon phantom's layout for these options (kind is ignored). Throws viren::Error for the
/// sizes makePhantom refuses.
ColonLayout colonLayout(const PhantomOptions& options);
/// Shorthand: colonLayout(options).curveMm.
std::vector<Vec3> colonCentreCurve(const PhantomOptions& options);
/// The lumen radius (mm, folds included, polyps not) at curve point `point` in the direction at
/// `angleRad` around the curve (cos normal + sin binormal).
double colonLumenRadius(const ColonLayout& layout, std::size_t point, double angleRad);

}  // namespace viren
