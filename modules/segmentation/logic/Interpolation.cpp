#include "viren/seg/Interpolation.h"

#include <cmath>
#include <vector>

#include "viren/core/Error.h"
#include "viren/seg/Morphology.h"

namespace viren::seg {

namespace {

/// Signed distance (mm, negative inside) of the label's region in one slice.
// Two exact distance transforms of one slice (a grid of depth 1, in-plane spacing in mm): to the
// nearest inside centre and to the nearest outside centre. Their difference is negative inside,
// positive outside, and changes sign between the boundary voxels.
void signedDistance(const std::vector<std::uint8_t>& inside, std::int64_t nu, std::int64_t nv,
                    double su, double sv, std::vector<float>& out) {
  const std::size_t n = inside.size();
  std::vector<std::uint8_t> outside(n);
  for (std::size_t i = 0; i < n; ++i) outside[i] = !inside[i];
  std::vector<float> toInside(n), toOutside(n);
  const Dims3 dims{nu, nv, 1};
  squaredDistanceTransform(inside.data(), dims, {su, sv, 1.0}, toInside.data());
  squaredDistanceTransform(outside.data(), dims, {su, sv, 1.0}, toOutside.data());
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = std::sqrt(toInside[i]) - std::sqrt(toOutside[i]);  // one of the two is 0
}

}  // namespace

std::int64_t interpolateSlices(Volume& mask, std::uint8_t label, int axis,
                               const Progress::Range& progress) {
  requireMask(mask);
  if (axis < 0 || axis > 2) throw Error("slice interpolation: axis must be 0, 1 or 2");
  if (label == 0) throw Error("slice interpolation: label 0 is the background");
  const ImageGeometry& g = mask.geometry();
  const Dims3& d = g.dimensions;
  const int u = axis == 0 ? 1 : 0, v = axis == 2 ? 1 : 2;
  const Dims3 stride{1, d[0], d[0] * d[1]};
  const std::int64_t nu = d[u], nv = d[v], nt = d[axis];
  std::uint8_t* m = mask.dataAs<std::uint8_t>();
  auto at = [&](std::int64_t t, std::int64_t a, std::int64_t b) -> std::uint8_t& {
    return m[t * stride[axis] + a * stride[u] + b * stride[v]];
  };

  // Slices that hold the label are the keys drawn by the user (typically every few slices with the
  // contour tool); the slices between consecutive keys are filled by interpolation.
  std::vector<std::int64_t> drawn;
  for (std::int64_t t = 0; t < nt; ++t) {
    bool any = false;
    for (std::int64_t b = 0; b < nv && !any; ++b)
      for (std::int64_t a = 0; a < nu; ++a)
        if (at(t, a, b) == label) {
          any = true;
          break;
        }
    if (any) drawn.push_back(t);
  }
  std::int64_t set = 0;
  // With fewer than two key slices there is nothing to interpolate between.
  if (drawn.size() < 2) return 0;
  progress.setMessage("Interpolating between slices");

  auto sliceDistance = [&](std::int64_t t, std::vector<float>& out) {
    std::vector<std::uint8_t> inside(static_cast<std::size_t>(nu * nv));
    for (std::int64_t b = 0; b < nv; ++b)
      for (std::int64_t a = 0; a < nu; ++a) inside[a + nu * b] = at(t, a, b) == label;
    signedDistance(inside, nu, nv, g.spacing[u], g.spacing[v], out);
  };
  std::vector<float> da, db;
  // Shape-based interpolation: the signed distance maps of two key slices are blended linearly by
  // the position between them, and the zero level set of the blend is the interpolated outline.
  // Unlike blending the masks themselves, this moves the outline smoothly from one shape to the
  // other, also when the two regions do not overlap much. Each key slice's map is computed once
  // and reused for the next pair (the swap).
  sliceDistance(drawn[0], db);
  for (std::size_t p = 0; p + 1 < drawn.size(); ++p) {
    const std::int64_t ta = drawn[p], tb = drawn[p + 1];
    std::swap(da, db);
    sliceDistance(tb, db);
    for (std::int64_t t = ta + 1; t < tb; ++t) {
      const float w = static_cast<float>(t - ta) / static_cast<float>(tb - ta);
      for (std::int64_t b = 0; b < nv; ++b)
        for (std::int64_t a = 0; a < nu; ++a) {
          const std::size_t i = static_cast<std::size_t>(a + nu * b);
          // Only background is filled: voxels of other labels and the key slices are never
          // overwritten.
          if ((1 - w) * da[i] + w * db[i] <= 0) {
            std::uint8_t& vox = at(t, a, b);
            if (vox == 0) {
              vox = label;
              ++set;
            }
          }
        }
    }
    progress.setFraction(static_cast<double>(p + 1) / static_cast<double>(drawn.size() - 1));
    progress.throwIfCanceled();
  }
  // The voxels were written through the raw pointer, so the cached value range is stale.
  mask.invalidateRange();
  return set;
}

}  // namespace viren::seg
