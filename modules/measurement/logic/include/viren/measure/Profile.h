#pragma once
/// \file Profile.h
/// The lumen profile along a path: cross-sections (CrossSection.h) at regular arc-length steps
/// in the planes normal to the path's rotation-minimising frames (nav::PathFrames, the frames
/// the endoscope flies on, so the profile's planes are the ones the cross-section view shows at
/// the camera), and the stenoses found on it. `viren-cli profile` writes it as JSON or CSV; the
/// Lumen profile pane plots it.

#include <string>
#include <utility>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"
#include "viren/measure/CrossSection.h"

namespace viren::measure {

struct ProfileSample {
  double sMm = 0;  ///< arc length from the path's start
  CrossSection section;
};

/// A narrowing: a local minimum of the equivalent diameter at least `minStenosisPercent`
/// narrower than its reference.
struct Stenosis {
  double sMm = 0;
  Vec3 pointMm{0, 0, 0};
  double minDiameterMm = 0;        ///< equivalent diameter at the minimum
  double referenceDiameterMm = 0;  ///< median equivalent diameter of the healthy references
  double minAreaMm2 = 0;
  double referenceAreaMm2 = 0;
  double diameterStenosisPercent = 0;  ///< 100 (1 - d / d_ref)
  double areaStenosisPercent = 0;      ///< 100 (1 - A / A_ref)
  double startMm = 0;                  ///< extent of the narrowing along the path
  double endMm = 0;
};

struct StenosisOptions {
  double minStenosisPercent = 20;  ///< report narrowings at least this much (diameter)
  /// Length of each healthy reference segment before and after the narrowing; 0 = twice the
  /// path's median equivalent diameter (at least 5 mm).
  double referenceWindowMm = 0;
  /// Two arc lengths the user picked as references: the reference is their mean diameter and
  /// the one stenosis reported is the narrowest point between them. Unused when first > second.
  std::pair<double, double> referenceS{1, 0};
};

struct ProfileOptions {
  double stepMm = 1;  ///< sample spacing along the path (mm)
  CrossSectionOptions section;
  StenosisOptions stenosis;
};

struct LumenProfile {
  double lengthMm = 0;
  double stepMm = 0;
  std::vector<ProfileSample> samples;
  std::vector<Stenosis> stenoses;
};

/// The profile of `lumen` (object = voxels >= 0.5 after interpolation: a 0/1 mask) along
/// `pathMm`. Throws viren::Error for a path of fewer than two distinct points, a step that is
/// not positive or would give more than 100000 samples, and a path that leaves the object
/// (a sample whose point lies more than one voxel diagonal outside it: not this mask's path).
/// Reports progress per sample and honours cancel (viren::Canceled).
LumenProfile computeProfile(const Volume& lumen, const std::vector<Vec3>& pathMm,
                            const ProfileOptions& options = {},
                            const Progress::Range& progress = nullProgress().range());

/// The stenoses of a profile's samples (equivalent diameters against arc length).
std::vector<Stenosis> findStenoses(const std::vector<ProfileSample>& samples,
                                   const StenosisOptions& options = {});

/// The JSON `viren-cli profile` writes: length_mm, step_mm, samples (s_mm, point_mm, tangent,
/// area_mm2, perimeter_mm, equivalent_diameter_mm, min_diameter_mm, max_diameter_mm,
/// inscribed_diameter_mm, and the calipers' end points), stenoses.
std::string profileToJson(const LumenProfile& profile);
/// One header row (point_mm and tangent as three columns each: point_mm_x ...) and one row
/// per sample.
std::string profileToCsv(const LumenProfile& profile);

/// A 0/1 uint8 copy of `mask` (same geometry): voxels equal to `label`, or every nonzero voxel
/// for label 0 (NaN is background). Throws viren::Error when no voxel is selected.
Volume selectLabel(const Volume& mask, int label);

}  // namespace viren::measure
