#pragma once
/// \file Filters.h
/// Image enhancement filters for CT/MR volumes: a registry that describes each filter and its
/// parameters (for the CLI and the GUI), validation, application to a whole volume and a live
/// preview of one axial slice.
///
/// Conventions shared by every filter:
///  - The result is a NEW volume with the geometry, scalar type and metadata of the input. Integer
///    volumes stay integer: filters compute in float32 and round back to the input type with
///    clamping to its range (CT int16 stays int16 HU; the rounding is below 0.5 HU). Float volumes
///    are filtered in float32 (float64 volumes keep their type, at float32 precision).
///  - "Per slice" filters work on each axial slice (grid index k, the i-j plane) on its own with
///    OpenCV; 3D filters use the 3D neighbourhood. Distances given in mm are converted to voxels
///    per axis with the volume's (possibly anisotropic) spacing. Borders replicate the edge voxel.
///  - Long work runs on OpenCV's thread pool (one slice or row per task), reports progress and
///    stops with viren::Canceled when the progress is canceled.
///  - Bad names or parameters throw viren::Error with a message that names the valid ones.
///  - Float volumes with NaN or infinite voxels are refused (viren::Error with their count):
///    no filter has a defined result for them. previewSlice checks the slices it filters.
///  - Every function may run on any thread, several at once (a preview beside a full run): the
///    input is only read (not even Volume::range()'s cache is filled).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"

namespace viren::enhance {

/// How a parameter's value is constrained besides its range.
enum class ParamKind {
  Real,       ///< any number in [min, max]
  Integer,    ///< a whole number in [min, max]
  OddInteger  ///< an odd whole number in [min, max] (OpenCV window sizes)
};

/// One parameter of a filter. `value` is the default.
struct FilterParam {
  std::string name;  ///< as used on the command line: `--filter median:radius=2`
  double value = 0;
  double min = 0;
  double max = 0;
  std::string help;
  ParamKind kind = ParamKind::Real;
  std::string unit;  ///< "mm", "HU", "voxels", "" (for labels)
};

/// A filter the module offers.
struct FilterSpec {
  std::string name;   ///< "median", "gaussian3d", ...
  std::string title;  ///< for menus: "Median (per slice)"
  bool perSlice = true;
  std::vector<FilterParam> params;
  std::string help;
};

/// Parameter values by name. Missing parameters take their default.
using FilterParams = std::map<std::string, double>;

/// One step of a filter chain: a filter name and its parameters.
struct FilterStep {
  std::string name;
  FilterParams params;
};

/// Every filter, in the order menus and `viren-cli enhance --list` show them.
const std::vector<FilterSpec>& filterSpecs();
/// The filter called `name`; throws viren::Error naming the valid filters otherwise.
const FilterSpec& filterSpec(const std::string& name);

/// Checks `given` against the filter's parameters (unknown name, out of range, not an integer,
/// not odd: viren::Error naming the valid parameters or range) and returns every parameter with
/// the defaults filled in.
FilterParams resolveParams(const std::string& name, const FilterParams& given);

/// Parses "NAME" or "NAME:PARAM=VALUE,PARAM=VALUE" (the CLI's --filter syntax) and validates it
/// like resolveParams; the returned step holds only the parameters that were given.
FilterStep parseFilterStep(const std::string& text);
/// "median radius=2": the name and every resolved parameter (for provenance and logs).
std::string describeStep(const FilterStep& step);

/// Applies one filter to the whole volume. Throws viren::Error for bad names or parameters,
/// viren::Canceled when `progress` is canceled (also when canceled beforehand).
Volume applyFilter(const Volume& in, const std::string& name, const FilterParams& params,
                   const Progress::Range& progress = nullProgress().range());
/// Applies the steps in order (each reports into its share of `progress`).
Volume applyFilters(const Volume& in, const std::vector<FilterStep>& steps,
                    const Progress::Range& progress = nullProgress().range());

/// Live preview for the GUI: the result of the filter(s) on axial slice `k` only, returned as a
/// one-slice volume (nz = 1) whose geometry puts it where slice k lies (origin = world position
/// of voxel (0, 0, k)). Per-slice filters filter just that slice; 3D filters filter a slab of
/// previewSlabRadius() slices on either side, which makes the preview equal to slice k of
/// applyFilters() (bit for bit). Throws viren::Error when k is outside the volume.
Volume previewSlice(const Volume& in, std::int64_t k, const std::vector<FilterStep>& steps,
                    const Progress::Range& progress = nullProgress().range());
Volume previewSlice(const Volume& in, std::int64_t k, const std::string& name,
                    const FilterParams& params,
                    const Progress::Range& progress = nullProgress().range());
/// Number of neighbouring slices on each side that influence one output slice (0 for per-slice
/// filters; a chain adds up). The preview's cost grows with it (diffusion3d: its iterations).
std::int64_t previewSlabRadius(const ImageGeometry& geometry, const std::vector<FilterStep>& steps);

/// The largest time step (mm^2) for which diffusion3d's explicit 6-neighbour scheme is stable
/// on this voxel spacing: 1 / (2 * (1/sx^2 + 1/sy^2 + 1/sz^2)).
double diffusionStableTimeStep(const ImageGeometry& geometry);

}  // namespace viren::enhance
