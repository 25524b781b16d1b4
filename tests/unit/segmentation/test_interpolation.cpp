// Shape-based interpolation between drawn slices.
#include <gtest/gtest.h>

#include "SegTestHelpers.h"
#include "viren/core/Error.h"
#include "viren/seg/Interpolation.h"
#include "viren/seg/Morphology.h"

using namespace viren;
using namespace viren::seg;
using namespace viren::segtest;

namespace {
/// Count and centroid (i, j) of `label` in axial slice k.
struct SliceStats {
  std::int64_t count = 0;
  double ci = 0, cj = 0;
};
SliceStats sliceStats(const Volume& m, std::int64_t k, std::uint8_t label) {
  SliceStats s;
  const auto& d = m.geometry().dimensions;
  for (std::int64_t j = 0; j < d[1]; ++j)
    for (std::int64_t i = 0; i < d[0]; ++i)
      if (at(m, i, j, k) == label) {
        ++s.count;
        s.ci += i;
        s.cj += j;
      }
  if (s.count) {
    s.ci /= s.count;
    s.cj /= s.count;
  }
  return s;
}
}  // namespace

TEST(Interpolation, DiscsBetweenTwoDrawnDiscs) {
  const ImageGeometry g = testGrid(80, 80, 30, {0.5, 0.5, 2.0});
  // Slice 5: disc of radius 5 mm at (10, 10) mm; slice 15: radius 10 mm at (13, 12) mm.
  Volume m = makeMask(g, [](auto i, auto j, auto k) {
    const double x = i * 0.5, y = j * 0.5;
    if (k == 5) return (x - 10) * (x - 10) + (y - 10) * (y - 10) <= 25 ? 3 : 0;
    if (k == 15) return (x - 13) * (x - 13) + (y - 12) * (y - 12) <= 100 ? 3 : 0;
    if (k == 10 && i < 3) return 9;  // another label on an undrawn slice: kept
    return 0;
  });
  const std::int64_t a = sliceStats(m, 5, 3).count, b = sliceStats(m, 15, 3).count;
  const std::int64_t set = interpolateSlices(m, 3, 2);
  EXPECT_GT(set, 0);
  for (int k = 6; k < 15; ++k) {
    const double w = (k - 5) / 10.0;
    const double r = 5 + 5 * w;  // radius and centre move linearly (nearly: the centres are close)
    const SliceStats s = sliceStats(m, k, 3);
    const double area = M_PI * r * r / 0.25;  // voxels of 0.25 mm^2
    EXPECT_NEAR(static_cast<double>(s.count), area, 0.12 * area) << "slice " << k;
    EXPECT_NEAR(s.ci * 0.5, 10 + 3 * w, 0.6) << "slice " << k;
    EXPECT_NEAR(s.cj * 0.5, 10 + 2 * w, 0.6) << "slice " << k;
  }
  // Drawn slices unchanged, outside [5, 15] untouched, other label kept.
  EXPECT_EQ(sliceStats(m, 5, 3).count, a);
  EXPECT_EQ(sliceStats(m, 15, 3).count, b);
  EXPECT_EQ(sliceStats(m, 4, 3).count, 0);
  EXPECT_EQ(sliceStats(m, 16, 3).count, 0);
  EXPECT_EQ(sliceStats(m, 10, 9).count, 3 * 80);
  // Running it again changes nothing: every slice in between is now drawn.
  EXPECT_EQ(interpolateSlices(m, 3, 2), 0);
}

TEST(Interpolation, SeveralDrawnSlicesAndOtherAxes) {
  const ImageGeometry g = testGrid(20, 30, 40);
  // Squares drawn in slices j = 2, 10, 20 across axis 1 (coronal-like): sizes 4, 8, 4.
  Volume m = makeMask(g, [](auto i, auto j, auto k) {
    auto sq = [&](int half) {
      return std::abs(int(i) - 10) <= half && std::abs(int(k) - 20) <= half;
    };
    if (j == 2) return sq(2) ? 1 : 0;
    if (j == 10) return sq(6) ? 1 : 0;
    if (j == 20) return sq(2) ? 1 : 0;
    return 0;
  });
  interpolateSlices(m, 1, 1);
  auto countJ = [&](int j) {
    std::int64_t c = 0;
    for (int k = 0; k < 40; ++k)
      for (int i = 0; i < 20; ++i) c += at(m, i, j, k);
    return c;
  };
  EXPECT_EQ(countJ(6), 81);  // halfway between half-width 2 and 6: half-width 4 -> 9 x 9
  EXPECT_EQ(countJ(15), 81);
  EXPECT_EQ(countJ(1), 0);
  EXPECT_EQ(countJ(21), 0);
  for (int j = 3; j < 20; ++j) EXPECT_GT(countJ(j), 0) << j;
  // One drawn slice: nothing to interpolate. Bad arguments throw.
  Volume one = makeMask(g, [](auto, auto, auto k) { return k == 3; });
  EXPECT_EQ(interpolateSlices(one, 1, 2), 0);
  EXPECT_THROW(interpolateSlices(one, 0, 2), Error);
  EXPECT_THROW(interpolateSlices(one, 1, 3), Error);
}
