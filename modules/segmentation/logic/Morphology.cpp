#include "viren/seg/Morphology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "viren/core/ByteScan.h"
#include "viren/core/Error.h"
#include "viren/grid/BinaryMorphology.h"
#include "viren/grid/FloodFill.h"

namespace viren::seg {

using grid::voxelCount;

namespace {

/// Labels components of `state` (foreground = 2) by turning each into 1; returns (seed, size).
// One pass over the grid: memchr jumps to the next voxel still marked 2 (not yet in a component),
// and each fill relabels its whole component, so every voxel is visited by one fill only. The
// seed of each component is kept so that keepComponents can refill exactly the chosen ones.
std::vector<std::pair<std::int64_t, std::int64_t>> findComponents(std::vector<std::uint8_t>& state,
                                                                  const Dims3& d, int connectivity,
                                                                  const Progress::Range& progress) {
  std::vector<std::pair<std::int64_t, std::int64_t>> comps;
  const std::int64_t n = voxelCount(d);
  std::uint8_t* base = state.data();
  std::int64_t pos = 0;
  while (pos < n) {
    const void* hit = std::memchr(base + pos, 2, static_cast<std::size_t>(n - pos));
    if (!hit) break;
    const std::int64_t idx = static_cast<const std::uint8_t*>(hit) - base;
    const std::int64_t size = floodFill(base, d, {idx}, 2, 1, connectivity);
    comps.emplace_back(idx, size);
    pos = idx + 1;
    // The scan position is an honest fraction: components are found in index order.
    progress.setFraction(static_cast<double>(pos) / static_cast<double>(n));
    progress.throwIfCanceled();
  }
  return comps;
}

// Work labels: 0 background, 2 foreground not yet labelled (then 1 in a component, 3 kept).
std::vector<std::uint8_t> maskState(const Volume& mask) {
  const std::int64_t n = mask.geometry().voxelCount();
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  std::vector<std::uint8_t> state(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) state[i] = m[i] ? 2 : 0;
  return state;
}

Volume keepComponents(const Volume& mask, std::vector<std::uint8_t>& state,
                      const std::vector<std::int64_t>& seeds, int connectivity) {
  const Dims3& d = mask.geometry().dimensions;
  // Refilling from the kept seeds (1 -> 3) rather than storing a label per voxel: the components
  // only need to be told apart once, and a byte per voxel is all the state there is.
  floodFill(state.data(), d, seeds, 1, 3, connectivity);
  Volume out = emptyMaskLike(mask);
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  const std::int64_t n = voxelCount(d);
  for (std::int64_t i = 0; i < n; ++i) o[i] = state[i] == 3;
  return out;
}

}  // namespace

Volume threshold(const Volume& image, double lower, double upper) {
  if (!image.data()) throw Error("threshold: the image is empty");
  Volume out = emptyMaskLike(image);
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  const std::int64_t n = image.geometry().voxelCount();
  // The bounds are compared in double so any voxel type works with HU thresholds given as doubles;
  // NaN voxels fail both comparisons and stay 0. The bitwise & keeps the loop branch-free.
  dispatchScalar(image.scalarType(), const_cast<void*>(image.data()), [&](auto* p) {
    for (std::int64_t i = 0; i < n; ++i) {
      const double v = static_cast<double>(p[i]);
      o[i] = static_cast<std::uint8_t>((v >= lower) & (v <= upper));
    }
  });
  return out;
}

std::int64_t countVoxels(const Volume& mask) {
  requireMask(mask);
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  const std::int64_t n = mask.geometry().voxelCount();
  // Word-at-a-time count: label maps are mostly zero.
  return countNonZeroBytes(m, n);
}

std::int64_t countVoxels(const Volume& mask, std::uint8_t label) {
  requireMask(mask);
  const std::uint8_t* m = mask.dataAs<std::uint8_t>();
  const std::int64_t n = mask.geometry().voxelCount();
  std::int64_t c = 0;
  for (std::int64_t i = 0; i < n; ++i) c += m[i] == label;
  return c;
}

double voxelVolumeMm3(const ImageGeometry& g) {
  // The determinant is 1 for an orthonormal direction matrix; it only matters for a sheared grid,
  // where the voxel is a parallelepiped.
  return g.spacing[0] * g.spacing[1] * g.spacing[2] * std::abs(determinant(g.direction));
}

double volumeMl(const Volume& mask) {
  return static_cast<double>(countVoxels(mask)) * voxelVolumeMm3(mask.geometry()) / 1000.0;
}

double dice(const Volume& a, const Volume& b) {
  requireMask(a, "first mask");
  requireMask(b, "second mask");
  if (a.geometry().dimensions != b.geometry().dimensions)
    throw Error("dice: the masks have different grid sizes");
  const std::uint8_t* pa = a.dataAs<std::uint8_t>();
  const std::uint8_t* pb = b.dataAs<std::uint8_t>();
  const std::int64_t n = a.geometry().voxelCount();
  std::int64_t na = 0, nb = 0, both = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    const bool x = pa[i] != 0, y = pb[i] != 0;
    na += x;
    nb += y;
    both += x && y;
  }
  // Two empty masks agree completely; without this the ratio would be 0/0.
  if (na + nb == 0) return 1.0;
  return 2.0 * static_cast<double>(both) / static_cast<double>(na + nb);
}

Volume fillHolesPerSlice(const Volume& mask, int axis, const Progress::Range& progress) {
  requireMask(mask);
  if (axis < 0 || axis > 2) throw Error("fillHolesPerSlice: axis must be 0, 1 or 2");
  const Dims3& d = mask.geometry().dimensions;
  // u, v: the two in-slice grid axes. Each slice is copied into a small 2D buffer with inverted
  // labels (background 2) so that the 3D flood fill can run on it as a grid of depth 1, where its
  // 6-connectivity is 2D 4-connectivity.
  const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
  const Dims3 stride{1, d[0], d[0] * d[1]};
  const std::int64_t nu = d[u], nv = d[v];
  Volume out = binaryCopy(mask);
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  std::vector<std::uint8_t> slice(static_cast<std::size_t>(nu * nv));
  std::vector<std::int64_t> seeds;
  for (std::int64_t t = 0; t < d[axis]; ++t) {
    const std::int64_t base = t * stride[axis];
    for (std::int64_t b = 0; b < nv; ++b)
      for (std::int64_t a = 0; a < nu; ++a)
        slice[a + nu * b] = o[base + a * stride[u] + b * stride[v]] ? 0 : 2;
    // Seeds: every voxel of the slice's border. Those that are foreground are not 2 and so start no
    // fill; what the fill does not reach is a hole of the slice.
    seeds.clear();
    for (std::int64_t a = 0; a < nu; ++a) {
      seeds.push_back(a);
      seeds.push_back(a + nu * (nv - 1));
    }
    for (std::int64_t b = 0; b < nv; ++b) {
      seeds.push_back(nu * b);
      seeds.push_back(nu - 1 + nu * b);
    }
    floodFill(slice.data(), {nu, nv, 1}, seeds, 2, 1, 6);
    for (std::int64_t b = 0; b < nv; ++b)
      for (std::int64_t a = 0; a < nu; ++a)
        if (slice[a + nu * b] == 2) o[base + a * stride[u] + b * stride[v]] = 1;
    progress.setFraction(static_cast<double>(t + 1) / static_cast<double>(d[axis]));
    progress.throwIfCanceled();
  }
  return out;
}

Volume keepLargestComponent(const Volume& mask, int connectivity, const Progress::Range& progress) {
  requireMask(mask);
  checkConnectivity(connectivity);
  std::vector<std::uint8_t> state = maskState(mask);
  const auto comps =
      findComponents(state, mask.geometry().dimensions, connectivity, progress.sub(0, 0.9));
  if (comps.empty()) return emptyMaskLike(mask);
  // Ties go to the first component in index order (max_element keeps the first maximum).
  const auto best = std::max_element(
      comps.begin(), comps.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
  Volume out = keepComponents(mask, state, {best->first}, connectivity);
  progress.setFraction(1.0);
  return out;
}

Volume removeIslandsSmallerThan(const Volume& mask, double minVolumeMm3, int connectivity,
                                const Progress::Range& progress) {
  requireMask(mask);
  checkConnectivity(connectivity);
  std::vector<std::uint8_t> state = maskState(mask);
  const auto comps =
      findComponents(state, mask.geometry().dimensions, connectivity, progress.sub(0, 0.9));
  const double vv = voxelVolumeMm3(mask.geometry());
  std::vector<std::int64_t> keep;
  for (const auto& [seed, size] : comps)
    // Compared as a volume in mm^3, not a voxel count, so the same setting removes the same islands
    // on a fine and on a coarse grid.
    if (static_cast<double>(size) * vv >= minVolumeMm3) keep.push_back(seed);
  Volume out = keepComponents(mask, state, keep, connectivity);
  progress.setFraction(1.0);
  return out;
}

std::vector<std::int64_t> componentSizes(const Volume& mask, int connectivity) {
  requireMask(mask);
  checkConnectivity(connectivity);
  std::vector<std::uint8_t> state = maskState(mask);
  const auto comps =
      findComponents(state, mask.geometry().dimensions, connectivity, nullProgress().range());
  std::vector<std::int64_t> sizes;
  for (const auto& c : comps) sizes.push_back(c.second);
  std::sort(sizes.rbegin(), sizes.rend());
  return sizes;
}

}  // namespace viren::seg
