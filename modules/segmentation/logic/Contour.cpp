#include "viren/seg/Contour.h"

#include <algorithm>
#include <cmath>

#include "viren/core/Error.h"
#include "viren/seg/Morphology.h"

namespace viren::seg {

namespace {

void checkAxis(int axis) {
  if (axis < 0 || axis > 2)
    throw Error("slice axis must be 0, 1 or 2, not " + std::to_string(axis));
}

/// Writes `value` to voxel `index`, recording the change.
// Only real changes are recorded, so the undo step holds no voxel that kept its value and an
// edit that changes nothing can be recognised (and dropped) by its empty list.
inline bool setVoxel(std::uint8_t* m, std::int64_t index, std::uint8_t value,
                     std::vector<ChangedVoxel>* changes) {
  const std::uint8_t before = m[index];
  if (before == value) return false;
  m[index] = value;
  if (changes) changes->push_back({index, before, value});
  return true;
}

// A change list made for another mask (a different grid) must fail loudly instead of writing out
// of bounds.
void checkChanges(const Volume& mask, const std::vector<ChangedVoxel>& changes) {
  requireMask(mask);
  const std::int64_t n = mask.geometry().voxelCount();
  for (const auto& c : changes)
    if (c.index < 0 || c.index >= n)
      throw Error("change list does not fit this mask (voxel index " + std::to_string(c.index) +
                  ")");
}

}  // namespace

// The two grid axes spanning a slice across `axis`, in increasing order.
std::array<int, 2> sliceAxes(int axis) {
  checkAxis(axis);
  return {axis == 0 ? 1 : 0, axis == 2 ? 1 : 2};
}

std::int64_t fillPolygon(Volume& mask, int axis, std::int64_t sliceIndex,
                         const std::vector<std::array<double, 2>>& poly, std::uint8_t value,
                         std::vector<ChangedVoxel>* changes) {
  requireMask(mask);
  const auto [u, v] = sliceAxes(axis);
  const Dims3& d = mask.geometry().dimensions;
  if (sliceIndex < 0 || sliceIndex >= d[axis] || poly.size() < 3) return 0;
  for (const auto& p : poly)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
      throw Error("polygon vertex is not a finite point");
  const std::int64_t stride[3] = {1, d[0], d[0] * d[1]};
  std::uint8_t* m = mask.dataAs<std::uint8_t>();
  // Scanline fill in continuous voxel indices of the slice: for each row of voxel centres (v = b)
  // the crossings of the polygon's edges are sorted, and the centres between pairs of crossings
  // (even-odd rule) are inside. Self-intersecting outlines therefore fill the way SVG's even-odd
  // rule does.
  const std::int64_t base = sliceIndex * stride[axis];

  double vmin = poly[0][1], vmax = poly[0][1];
  for (const auto& p : poly) {
    vmin = std::min(vmin, p[1]);
    vmax = std::max(vmax, p[1]);
  }
  const std::int64_t b0 = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(vmin)));
  const std::int64_t b1 =
      std::min<std::int64_t>(d[v] - 1, static_cast<std::int64_t>(std::floor(vmax)));
  std::int64_t changed = 0;
  std::vector<double> xs;
  for (std::int64_t b = b0; b <= b1; ++b) {
    const double y = static_cast<double>(b);
    xs.clear();
    for (std::size_t e = 0; e < poly.size(); ++e) {
      const auto& p = poly[e];
      const auto& q = poly[(e + 1) % poly.size()];
      // Half-open in y: an edge covers y1 <= y < y2, so shared vertices count once.
      // Horizontal edges never pass this test, so the division below is never by zero.
      if ((p[1] <= y) != (q[1] <= y))
        xs.push_back(p[0] + (y - p[1]) * (q[0] - p[0]) / (q[1] - p[1]));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t c = 0; c + 1 < xs.size(); c += 2) {
      // Centres with xs[c] <= a < xs[c+1].
      const std::int64_t a0 =
          std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(xs[c])));
      std::int64_t a1 = static_cast<std::int64_t>(std::ceil(xs[c + 1])) - 1;
      a1 = std::min<std::int64_t>(a1, d[u] - 1);
      for (std::int64_t a = a0; a <= a1; ++a)
        changed += setVoxel(m, base + a * stride[u] + b * stride[v], value, changes);
    }
  }
  if (changed) mask.invalidateRange();
  return changed;
}

std::int64_t paintBrush(Volume& mask, const Vec3& centerWorld, double radiusMm, int axis,
                        std::uint8_t value, std::vector<ChangedVoxel>* changes) {
  requireMask(mask);
  const auto [u, v] = sliceAxes(axis);
  const ImageGeometry& g = mask.geometry();
  const Dims3& d = g.dimensions;
  // The brush is a disc of radius radiusMm in world mm, in the grid slice nearest the centre; with
  // anisotropic spacing it covers an ellipse of voxels. Rows are solved for their span instead of
  // testing every voxel of the bounding square.
  const Vec3 c = g.worldToIndex(centerWorld);
  const std::int64_t t = std::llround(c[axis]);
  if (t < 0 || t >= d[axis]) return 0;
  const std::int64_t stride[3] = {1, d[0], d[0] * d[1]};
  std::uint8_t* m = mask.dataAs<std::uint8_t>();
  const std::int64_t base = t * stride[axis];
  const double r = std::max(0.0, radiusMm);
  const double su = g.spacing[u], sv = g.spacing[v];
  // A relative 1e-9 so that voxel centres exactly on the rim are painted despite rounding.
  const double r2 = r * r * (1 + 1e-9);
  std::int64_t changed = 0;
  const std::int64_t b0 =
      std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(c[v] - r / sv)));
  const std::int64_t b1 =
      std::min<std::int64_t>(d[v] - 1, static_cast<std::int64_t>(std::floor(c[v] + r / sv)));
  for (std::int64_t b = b0; b <= b1; ++b) {
    const double dv = (b - c[v]) * sv;
    const double rest = r2 - dv * dv;
    if (rest < 0) continue;
    const double half = std::sqrt(rest) / su;
    const std::int64_t a0 =
        std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(c[u] - half)));
    const std::int64_t a1 =
        std::min<std::int64_t>(d[u] - 1, static_cast<std::int64_t>(std::floor(c[u] + half)));
    for (std::int64_t a = a0; a <= a1; ++a)
      changed += setVoxel(m, base + a * stride[u] + b * stride[v], value, changes);
  }
  // The voxel under the centre is always painted, so a brush smaller than a voxel still paints.
  const std::int64_t nu = std::llround(c[u]), nv = std::llround(c[v]);
  if (nu >= 0 && nu < d[u] && nv >= 0 && nv < d[v])
    changed += setVoxel(m, base + nu * stride[u] + nv * stride[v], value, changes);
  if (changed) mask.invalidateRange();
  return changed;
}

void undoChanges(Volume& mask, const std::vector<ChangedVoxel>& changes) {
  checkChanges(mask, changes);
  std::uint8_t* m = mask.dataAs<std::uint8_t>();
  // Backwards: if a voxel appears twice, its first "before" is the value it had before the edit.
  for (auto it = changes.rbegin(); it != changes.rend(); ++it) m[it->index] = it->before;
  mask.invalidateRange();
}

void redoChanges(Volume& mask, const std::vector<ChangedVoxel>& changes) {
  checkChanges(mask, changes);
  std::uint8_t* m = mask.dataAs<std::uint8_t>();
  // Forwards, for the same reason: the last "after" of a voxel wins.
  for (const auto& c : changes) m[c.index] = c.after;
  mask.invalidateRange();
}

}  // namespace viren::seg
