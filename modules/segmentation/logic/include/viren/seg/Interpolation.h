#pragma once
/// \file Interpolation.h
/// Shape-based interpolation of a label between contoured slices (Raya & Udupa 1990; what
/// 3D Slicer's "Fill between slices" and ITK-SNAP's interpolation do in spirit): the user draws
/// a structure on some slices, the slices in between are filled from a linear blend of the
/// signed distance transforms of the two nearest drawn slices.

#include <cstdint>

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"

namespace viren::seg {

/// Fills the undrawn slices of `label` between the first and the last drawn slice across grid
/// axis `axis` (0 = i, 1 = j, 2 = k: axial slices of an axial scan). A slice is drawn when it
/// holds at least one voxel of `label`. For each pair of consecutive drawn slices a < b and each
/// slice t between them: d = (1 - w) * dA + w * dB with w = (t - a) / (b - a), where dA, dB are
/// the 2D signed distances in mm (in-plane spacing, negative inside) to the label's boundary in
/// slices a and b; voxels with d <= 0 get `label`. Only voxels that are 0 change (other labels
/// are kept); drawn slices and slices outside [first, last] are not touched. `mask` must be
/// uint8; `label` must not be 0. Returns the number of voxels set.
std::int64_t interpolateSlices(Volume& mask, std::uint8_t label, int axis = 2,
                               const Progress::Range& progress = nullProgress().range());

}  // namespace viren::seg
