#include "viren/enhance/Filters.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <mutex>
#include <sstream>
#include <tuple>

#include "FilterImpl.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"

namespace viren::enhance {

namespace {

// The one table of filters: name, title, whether it runs per axial slice, and each parameter
// with its default, range, help text, kind and unit. The GUI builds its controls and the CLI
// its help from it, and resolveParams checks against it, so a parameter is declared once.
// The ranges also bound run time and memory (window sizes, iterations).
std::vector<FilterSpec> makeSpecs() {
  using K = ParamKind;
  return {
      {"median",
       "Median (per slice)",
       true,
       {{"radius", 1, 1, 10, "window half-width: the window is (2r+1) x (2r+1) voxels", K::Integer,
         "voxels"}},
       "Median of each voxel's square neighbourhood in its axial slice. Removes impulse noise "
       "(salt and pepper) and keeps edges. Exact for any value range."},
      {"gaussian",
       "Gaussian (per slice)",
       true,
       {{"sigma_mm", 1, 0.1, 10, "standard deviation in mm (converted per axis with the spacing)",
         K::Real, "mm"}},
       "Gaussian smoothing within each axial slice; no smoothing across slices."},
      {"bilateral",
       "Bilateral (per slice)",
       true,
       {{"sigma_mm", 1, 0.1, 5,
         "spatial standard deviation in mm (in-plane pixels are taken as square: the geometric "
         "mean of the x and y spacing)",
         K::Real, "mm"},
        {"sigma_hu", 50, 1, 1000,
         "range standard deviation: voxels that differ by much more do not mix", K::Real, "HU"}},
       "Edge-preserving smoothing within each axial slice (OpenCV bilateralFilter)."},
      {"nlmeans",
       "Non-local means (per slice)",
       true,
       {{"h", 15, 0.5, 500,
         "filter strength in HU: patches whose mean absolute difference is about h get weight "
         "1/e; about the noise standard deviation",
         K::Real, "HU"},
        {"template_size", 7, 3, 15, "patch size in pixels (odd)", K::OddInteger, "voxels"},
        {"search_size", 21, 5, 41, "search window size in pixels (odd); time grows with its square",
         K::OddInteger, "voxels"}},
       "Non-local means denoising of each axial slice (OpenCV fastNlMeansDenoising, L1 norm on "
       "16 bits: 8/16-bit volumes are shifted by a constant, so h is exactly in HU; wider types "
       "are scaled from their value range onto 16 bits)."},
      {"clahe",
       "CLAHE (per slice)",
       true,
       {{"clip_limit", 2, 0, 100,
         "contrast limit: the highest histogram bin height as a multiple of the mean (one bin per "
         "HU for integer volumes, 4096 bins over the window for float volumes); 0 = no limit",
         K::Real, ""},
        {"tiles", 8, 1, 64, "tiles per axis of the slice", K::Integer, ""},
        {"window_center", 0, -32768, 65535, "centre of the HU window that is equalized", K::Real,
         "HU"},
        {"window_width", 2000, 1, 65535, "width of the HU window that is equalized", K::Real,
         "HU"}},
       "Contrast-limited adaptive histogram equalization of each axial slice (OpenCV CLAHE on "
       "16 bits). Values inside the window are equalized and stay inside it; values outside the "
       "window are kept as they are."},
      {"gaussian3d",
       "Gaussian 3D",
       false,
       {{"sigma_mm", 1, 0.1, 10, "standard deviation in mm (converted per axis with the spacing)",
         K::Real, "mm"}},
       "Separable 3D Gaussian smoothing with the same sigma in mm along every axis."},
      {"median3d",
       "Median 3D",
       false,
       {{"radius", 1, 1, 5, "window half-width: the window is (2r+1)^3 voxels", K::Integer,
         "voxels"}},
       "Median of each voxel's cubic 3D neighbourhood. Exact for any value range."},
      {"diffusion3d",
       "Anisotropic diffusion 3D",
       false,
       {{"iterations", 10, 1, 200, "number of explicit time steps", K::Integer, ""},
        {"kappa_hu", 50, 1, 4000,
         "edge threshold in HU: neighbour differences well above kappa stop diffusing", K::Real,
         "HU"},
        {"time_step", 0, 0, 10,
         "time step in mm^2 (the linear-diffusion time; 0 = the largest stable step for the "
         "spacing, 1/(2*sum(1/s^2)); larger values are refused)",
         K::Real, "mm^2"}},
       "Perona-Malik anisotropic diffusion (conductance 1/(1+(d/kappa)^2) of the HU difference d "
       "to each of the 6 neighbours, distances in mm): smooths regions, keeps edges."},
  };
}

// "a, b, c" for messages that list the valid names.
std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// 10 significant digits: enough to show a parameter as typed, without the noise of a full
// round-trip representation.
std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// Only spaces and tabs: filter steps come from one command-line or settings line.
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// Parameters are resolved before a step runs (resolveParams fills every one), so at() cannot
// miss here.
double paramValue(const FilterParams& p, const char* name) { return p.at(name); }

// Lazy: the range costs a pass over the voxels and only one filter needs it.
using RangeOf = std::function<std::pair<double, double>()>;

/// Minimum and maximum voxel value, computed here rather than through Volume::range(), whose
/// cache is not meant to be filled from worker threads while the GUI reads it.
std::pair<double, double> valueRange(const Volume& v) {
  const std::int64_t n = v.geometry().voxelCount();
  // dispatchScalar takes a mutable pointer; the lambda only reads.
  return dispatchScalar(v.scalarType(), const_cast<void*>(v.data()), [n](auto* p) {
    const auto [mn, mx] = std::minmax_element(p, p + n);
    return std::pair<double, double>(static_cast<double>(*mn), static_cast<double>(*mx));
  });
}

/// Applies one validated step. `rangeOf` gives the value range of the volume `in` stands for
/// (only nlmeans on 32-bit and float volumes needs it: a full pass over the voxels).
Volume applyResolved(const Volume& in, const std::string& name, const FilterParams& p,
                     const RangeOf& rangeOf, const Progress::Range& progress) {
  progress.throwIfCanceled();
  const FilterSpec& spec = filterSpec(name);
  progress.setMessage(spec.title);
  Volume out;
  // Per-slice filters get a slice function built once with everything it needs about the input
  // (spacing for mm parameters, type for the 16-bit mapping, value range for nlmeans), then
  // applied to each axial slice in parallel.
  if (spec.perSlice) {
    detail::InputInfo info;
    info.spacing = in.geometry().spacing;
    info.type = in.scalarType();
    if (name == "nlmeans" && !detail::isSmallIntegerType(in.scalarType()))
      std::tie(info.lo, info.hi) = rangeOf();
    const detail::SliceFunction f = detail::makeSliceFunction(name, p, info);
    out = detail::applyPerSlice(in, f, progress);
  } else if (name == "gaussian3d") {
    out = detail::gaussian3d(in, paramValue(p, "sigma_mm"), progress);
  } else if (name == "median3d") {
    out = detail::median3d(in, static_cast<int>(paramValue(p, "radius")), progress);
  } else if (name == "diffusion3d") {
    // The explicit scheme diverges above the stability limit, so a larger step is refused rather
    // than clamped: the user asked for a diffusion time the filter cannot deliver. The 1e-9
    // tolerance lets the limit itself, printed and typed back, pass.
    const double limit = diffusionStableTimeStep(in.geometry());
    double dt = paramValue(p, "time_step");
    if (dt > limit * (1 + 1e-9))
      throw Error("diffusion3d: time_step " + formatNumber(dt) +
                  " mm^2 is above the stable limit " + formatNumber(limit) +
                  " mm^2 for this spacing (use 0 for the limit)");
    if (dt <= 0) dt = limit;
    out = detail::diffusion3d(in, static_cast<int>(paramValue(p, "iterations")),
                              paramValue(p, "kappa_hu"), dt, progress);
  } else {
    throw Error("filter '" + name + "' is not implemented");
  }
  // A filtered volume describes the same acquisition: keep patient, series and source fields.
  out.metadata() = in.metadata();
  progress.setFraction(1.0);
  return out;
}

/// Copies slices [k0, k1] of `in` into a new volume whose geometry places them where they lie.
/// Slices are contiguous in memory (k is the slowest index), so a slab is one memcpy.
Volume extractSlab(const Volume& in, std::int64_t k0, std::int64_t k1) {
  ImageGeometry g = in.geometry();
  g.origin = g.indexToWorld({0.0, 0.0, static_cast<double>(k0)});
  g.dimensions[2] = k1 - k0 + 1;
  Volume slab(g, in.scalarType());
  const std::size_t sliceBytes =
      static_cast<std::size_t>(g.dimensions[0] * g.dimensions[1]) * scalarTypeSize(in.scalarType());
  std::memcpy(slab.data(), static_cast<const char*>(in.data()) + sliceBytes * k0,
              sliceBytes * static_cast<std::size_t>(k1 - k0 + 1));
  slab.metadata() = in.metadata();
  return slab;
}

}  // namespace

// Built on first use; thread-safe static initialisation (C++11).
const std::vector<FilterSpec>& filterSpecs() {
  static const std::vector<FilterSpec> specs = makeSpecs();
  return specs;
}

const FilterSpec& filterSpec(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& s : filterSpecs()) {
    if (s.name == name) return s;
    names.push_back(s.name);
  }
  throw Error("unknown filter '" + name + "' (filters: " + joinNames(names) + ")");
}

namespace {
/// Non-finite voxels (NaN, infinity) have no defined result in any filter (a median or a
/// Gaussian would spread or reorder them, the 16-bit filters cannot hold them): refused.
void requireFiniteVoxels(const Volume& v, const std::string& what) {
  if (const std::int64_t bad = v.nonFiniteCount(); bad > 0)
    throw Error(what + " has " + std::to_string(bad) +
                " voxels that are not finite numbers (NaN or infinity); the enhancement filters "
                "need finite values and refuse such volumes");
}
}  // namespace

// Unknown names are errors rather than ignored: a typo in a parameter name would otherwise
// silently run the filter with its default.
FilterParams resolveParams(const std::string& name, const FilterParams& given) {
  const FilterSpec& spec = filterSpec(name);
  std::vector<std::string> names;
  for (const auto& p : spec.params) names.push_back(p.name);
  for (const auto& [key, value] : given) {
    if (std::find(names.begin(), names.end(), key) == names.end())
      throw Error("unknown parameter '" + key + "' for filter " + name +
                  " (parameters: " + joinNames(names) + ")");
  }
  FilterParams out;
  for (const auto& p : spec.params) {
    const auto it = given.find(p.name);
    const double v = it == given.end() ? p.value : it->second;
    const std::string what = name + ": " + p.name + " = " + formatNumber(v);
    if (!std::isfinite(v) || v < p.min || v > p.max)
      throw Error(what + " is outside " + formatNumber(p.min) + ".." + formatNumber(p.max));
    if (p.kind != ParamKind::Real && v != std::floor(v))
      throw Error(what + " is not a whole number");
    if (p.kind == ParamKind::OddInteger && std::fmod(v, 2.0) == 0.0)
      throw Error(what + " must be odd");
    out[p.name] = v;
  }
  return out;
}

// Parses "NAME[:PARAM=VALUE,...]", the syntax of the CLI's --filter. Numbers go through
// CliArgs::parseNumber (locale-independent, whole string).
FilterStep parseFilterStep(const std::string& text) {
  FilterStep step;
  const auto colon = text.find(':');
  step.name = trim(text.substr(0, colon));
  if (step.name.empty()) throw Error("bad filter '" + text + "': expected NAME[:PARAM=VALUE,...]");
  filterSpec(step.name);  // throws for unknown names
  if (colon != std::string::npos) {
    std::stringstream ss(text.substr(colon + 1));
    std::string item;
    bool any = false;
    while (std::getline(ss, item, ',')) {
      const auto eq = item.find('=');
      const std::string key = trim(item.substr(0, eq));
      if (eq == std::string::npos || key.empty())
        throw Error("bad filter '" + text + "': expected PARAM=VALUE but got '" + item + "'");
      if (step.params.count(key))
        throw Error("bad filter '" + text + "': parameter '" + key + "' given twice");
      step.params[key] = CliArgs::parseNumber(trim(item.substr(eq + 1)), step.name + ": " + key);
      any = true;
    }
    if (!any) throw Error("bad filter '" + text + "': no parameters after ':'");
  }
  resolveParams(step.name, step.params);
  return step;
}

// Every parameter, defaults included, so that a log or history entry reproduces the step
// even if a default changes later.
std::string describeStep(const FilterStep& step) {
  const FilterParams p = resolveParams(step.name, step.params);
  std::string s = step.name;
  for (const auto& spec : filterSpec(step.name).params)
    s += " " + spec.name + "=" + formatNumber(p.at(spec.name));
  return s;
}

// Stability limit of the explicit 6-neighbour scheme for the heat equation with spacings in
// mm: dt <= 1 / (2 * sum(1 / s_a^2)). The Perona-Malik conductance is at most 1, so the limit
// of linear diffusion also holds for it.
double diffusionStableTimeStep(const ImageGeometry& g) {
  double sum = 0;
  for (int a = 0; a < 3; ++a) sum += 1.0 / (g.spacing[a] * g.spacing[a]);
  return 1.0 / (2.0 * sum);
}

Volume applyFilter(const Volume& in, const std::string& name, const FilterParams& params,
                   const Progress::Range& progress) {
  return applyFilters(in, {{name, params}}, progress);
}

// All parameters are checked before any work starts, so a bad last step fails at once and not
// after minutes of filtering. Each step gets an equal share of the progress bar. Runs on the
// caller's thread (a worker thread in the GUI); `in` is only read.
Volume applyFilters(const Volume& in, const std::vector<FilterStep>& steps,
                    const Progress::Range& progress) {
  std::vector<FilterParams> resolved;
  for (const auto& s : steps) resolved.push_back(resolveParams(s.name, s.params));
  if (steps.empty()) throw Error("no filter given");
  if (in.geometry().voxelCount() <= 0 || !in.data()) throw Error("the volume is empty");
  // Checked once, on the input, before any step runs.
  requireFiniteVoxels(in, "the volume");
  progress.throwIfCanceled();
  const double n = static_cast<double>(steps.size());
  Volume cur;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Volume& src = i == 0 ? in : cur;
    cur = applyResolved(
        src, steps[i].name, resolved[i], [&src] { return valueRange(src); },
        progress.sub(i / n, (i + 1) / n));
  }
  return cur;
}

// How many slices above and below a slice affect its result after all steps: the z radius of
// each 3D filter, summed because each step widens the reach of the next. Per-slice filters
// add nothing. One diffusion iteration reaches one neighbour further.
std::int64_t previewSlabRadius(const ImageGeometry& g, const std::vector<FilterStep>& steps) {
  std::int64_t r = 0;
  for (const auto& s : steps) {
    const FilterParams p = resolveParams(s.name, s.params);
    if (s.name == "gaussian3d")
      r += static_cast<std::int64_t>(
          (detail::gaussianKernel(p.at("sigma_mm") / g.spacing[2]).size() - 1) / 2);
    else if (s.name == "median3d")
      r += static_cast<std::int64_t>(p.at("radius"));
    else if (s.name == "diffusion3d")
      r += static_cast<std::int64_t>(p.at("iterations"));
  }
  return r;
}

Volume previewSlice(const Volume& in, std::int64_t k, const std::string& name,
                    const FilterParams& params, const Progress::Range& progress) {
  return previewSlice(in, k, std::vector<FilterStep>{{name, params}}, progress);
}

// Filters just the slab that can influence slice k and returns slice k alone: the preview is
// then the same as that slice of the full result (at the volume's ends the slab is clipped, as
// the full filter clamps there too), at a fraction of the cost.
Volume previewSlice(const Volume& in, std::int64_t k, const std::vector<FilterStep>& steps,
                    const Progress::Range& progress) {
  std::vector<FilterParams> resolved;
  for (const auto& s : steps) resolved.push_back(resolveParams(s.name, s.params));
  if (steps.empty()) throw Error("no filter given");
  const auto& d = in.geometry().dimensions;
  if (in.geometry().voxelCount() <= 0 || !in.data()) throw Error("the volume is empty");
  if (k < 0 || k >= d[2])
    throw Error("slice " + std::to_string(k) + " is outside the volume (0.." +
                std::to_string(d[2] - 1) + ")");
  progress.throwIfCanceled();
  const std::int64_t r = previewSlabRadius(in.geometry(), steps);
  const std::int64_t k0 = std::max<std::int64_t>(0, k - r),
                     k1 = std::min<std::int64_t>(d[2] - 1, k + r);
  Volume cur = extractSlab(in, k0, k1);
  requireFiniteVoxels(cur, "the slices around slice " + std::to_string(k));
  const double n = static_cast<double>(steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    // The first step sees the full volume's value range, as applyFilters does; later steps can
    // only know the slab's (this matters only for nlmeans on 32-bit and float volumes).
    const Volume& rangeSource = i == 0 ? in : cur;
    cur = applyResolved(
        cur, steps[i].name, resolved[i], [&rangeSource] { return valueRange(rangeSource); },
        progress.sub(i / n, (i + 1) / n));
  }
  return extractSlab(cur, k - k0, k - k0);
}

namespace detail {

// The types whose values map onto OpenCV's 16-bit filters by a constant shift alone.
bool isSmallIntegerType(ScalarType t) {
  return t == ScalarType::UInt8 || t == ScalarType::Int8 || t == ScalarType::UInt16 ||
         t == ScalarType::Int16;
}

// Adding it maps the signed 8/16-bit ranges onto the unsigned ones (Int16 -32768 -> 0).
int smallIntegerOffset(ScalarType t) {
  switch (t) {
    case ScalarType::Int8:
      return 128;
    case ScalarType::Int16:
      return 32768;
    default:
      return 0;
  }
}

void parallelFor(std::int64_t n, const std::function<void(std::int64_t)>& body,
                 const Progress::Range& progress) {
  progress.throwIfCanceled();
  if (n == 1) {
    // One item (a one-slice preview): run it here, so that the OpenCV functions it calls can
    // use the thread pool themselves (OpenCV runs nested parallel loops serially).
    body(0);
    progress.setFraction(1.0);
    return;
  }
  // Exceptions are not left to cv::parallel_for_ (how they propagate depends on OpenCV's
  // threading backend): the first one is kept under the mutex and rethrown on the caller's thread,
  // and `stop` makes the other workers skip their remaining items.
  std::atomic<std::int64_t> done{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::exception_ptr error;
  cv::parallel_for_(cv::Range(0, static_cast<int>(n)), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) {
      if (stop.load() || progress.isCanceled()) {
        stop.store(true);
        return;
      }
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop.store(true);
        return;
      }
      progress.setFraction(static_cast<double>(++done) / static_cast<double>(n));
    }
  });
  if (error) std::rethrow_exception(error);
  progress.throwIfCanceled();
}

namespace {
/// OpenCV depth of a scalar type, or -1 where OpenCV has none (uint32).
/// uint32 has no OpenCV depth, so it is converted by a plain loop in the functions below.
int cvDepth(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
      return CV_8U;
    case ScalarType::Int8:
      return CV_8S;
    case ScalarType::UInt16:
      return CV_16U;
    case ScalarType::Int16:
      return CV_16S;
    case ScalarType::Int32:
      return CV_32S;
    case ScalarType::Float32:
      return CV_32F;
    case ScalarType::Float64:
      return CV_64F;
    case ScalarType::UInt32:
      break;
  }
  return -1;
}
constexpr std::int64_t kChunk = std::int64_t(1) << 24;  // cv::Mat sizes are int
}  // namespace

// The filters compute in float; the result goes back into the input's type, rounded and
// saturated. Chunks of 2^24 values keep the cv::Mat column count within int.
void storeConverted(const float* src, ScalarType type, void* dst, std::int64_t count) {
  const int depth = cvDepth(type);
  if (depth < 0) {
    auto* p = static_cast<std::uint32_t*>(dst);
    for (std::int64_t i = 0; i < count; ++i) p[i] = roundTo<std::uint32_t>(src[i]);
    return;
  }
  // convertTo rounds to nearest (ties to even, like roundTo) and saturates, with SIMD.
  const int size = scalarTypeSize(type);
  for (std::int64_t at = 0; at < count; at += kChunk) {
    const int n = static_cast<int>(std::min(kChunk, count - at));
    cv::Mat out(1, n, depth, static_cast<char*>(dst) + at * size);
    cv::Mat(1, n, CV_32F, const_cast<float*>(src + at)).convertTo(out, depth);
  }
}

// The inverse, into float for filtering. int32 values beyond 2^24 are rounded to float
// precision here.
void loadConverted(ScalarType type, const void* src, float* dst, std::int64_t count) {
  const int depth = cvDepth(type);
  if (depth < 0) {
    const auto* p = static_cast<const std::uint32_t*>(src);
    for (std::int64_t i = 0; i < count; ++i) dst[i] = static_cast<float>(p[i]);
    return;
  }
  const int size = scalarTypeSize(type);
  for (std::int64_t at = 0; at < count; at += kChunk) {
    const int n = static_cast<int>(std::min(kChunk, count - at));
    cv::Mat out(1, n, CV_32F, dst + at);
    cv::Mat(1, n, depth, const_cast<char*>(static_cast<const char*>(src)) + at * size)
        .convertTo(out, CV_32F);
  }
}

}  // namespace detail

}  // namespace viren::enhance
