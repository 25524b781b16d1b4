// Polygon and brush editing with change lists that undo exactly.
#include <gtest/gtest.h>

#include <cstring>

#include "SegTestHelpers.h"
#include "viren/core/Error.h"
#include "viren/seg/Contour.h"
#include "viren/seg/Morphology.h"

using namespace viren;
using namespace viren::seg;
using namespace viren::segtest;

namespace {
std::vector<std::uint8_t> bytes(const Volume& v) {
  const auto* p = v.dataAs<std::uint8_t>();
  return {p, p + v.geometry().voxelCount()};
}
}  // namespace

TEST(Contour, SquareTriangleAndSelfIntersectingPolygon) {
  Volume m(testGrid(20, 16, 6), ScalarType::UInt8);
  // A square with corners on voxel centres covers its area: 4 x 4 voxels (half-open edges).
  EXPECT_EQ(fillPolygon(m, 2, 3, {{2, 2}, {6, 2}, {6, 6}, {2, 6}}, 1, nullptr), 16);
  EXPECT_TRUE(at(m, 2, 2, 3));
  EXPECT_TRUE(at(m, 5, 5, 3));
  EXPECT_FALSE(at(m, 6, 5, 3));
  EXPECT_FALSE(at(m, 5, 6, 3));
  EXPECT_EQ(countVoxels(m), 16);  // only slice 3
  // A neighbouring square sharing an edge claims no voxel twice.
  EXPECT_EQ(fillPolygon(m, 2, 3, {{6, 2}, {10, 2}, {10, 6}, {6, 6}}, 2, nullptr), 16);
  EXPECT_EQ(countVoxels(m, 1), 16);
  // Orientation does not matter.
  Volume m2(testGrid(20, 16, 6), ScalarType::UInt8);
  EXPECT_EQ(fillPolygon(m2, 2, 3, {{2, 6}, {6, 6}, {6, 2}, {2, 2}}, 1, nullptr), 16);
  // A pentagram: even-odd leaves the central pentagon empty.
  Volume star(testGrid(41, 41, 1), ScalarType::UInt8);
  std::vector<std::array<double, 2>> pts;
  for (int n = 0; n < 5; ++n) {
    const double a = M_PI / 2 + n * 4 * M_PI / 5;
    pts.push_back({20 + 18 * std::cos(a), 20 + 18 * std::sin(a)});
  }
  fillPolygon(star, 2, 0, pts, 1, nullptr);
  EXPECT_FALSE(at(star, 20, 20, 0));
  EXPECT_TRUE(at(star, 20, 34, 0));  // inside the tip at the top (+v)
  // Other axes: (u, v) = (i, k) for axis 1, (j, k) for axis 0.
  Volume m3(testGrid(10, 12, 14), ScalarType::UInt8);
  fillPolygon(m3, 1, 7, {{1, 2}, {4, 2}, {4, 5}, {1, 5}}, 5, nullptr);
  EXPECT_EQ(at(m3, 1, 7, 2), 5);
  EXPECT_EQ(countVoxels(m3, 5), 9);
  fillPolygon(m3, 0, 9, {{0, 0}, {2, 0}, {2, 2}, {0, 2}}, 6, nullptr);
  EXPECT_EQ(at(m3, 9, 1, 1), 6);
  EXPECT_EQ(countVoxels(m3, 6), 4);
  // Outside the grid: nothing.
  EXPECT_EQ(fillPolygon(m3, 2, 99, {{0, 0}, {2, 0}, {2, 2}}, 1, nullptr), 0);
  EXPECT_EQ(fillPolygon(m3, 2, 3, {{-50, -50}, {-40, -50}, {-40, -40}}, 1, nullptr), 0);
}

TEST(Contour, ChangeListsUndoAndRedoExactly) {
  Volume m =
      makeMask(testGrid(30, 30, 5), [](auto i, auto j, auto) { return (i + j) % 3 == 0 ? 2 : 0; });
  const auto original = bytes(m);
  std::vector<ChangedVoxel> changes;
  const std::int64_t n = fillPolygon(m, 2, 2, {{3, 3}, {20, 5}, {12, 25}}, 2, &changes);
  EXPECT_EQ(n, static_cast<std::int64_t>(changes.size()));
  for (const auto& c : changes) {
    EXPECT_NE(c.before, c.after);
    EXPECT_EQ(c.after, 2);
  }
  const auto afterPolygon = bytes(m);
  std::vector<ChangedVoxel> brush;
  paintBrush(m, m.geometry().indexToWorld({10, 10, 2}), 4.0, 2, 0, &brush);  // erase
  ASSERT_FALSE(brush.empty());
  undoChanges(m, brush);
  EXPECT_EQ(bytes(m), afterPolygon);
  undoChanges(m, changes);
  EXPECT_EQ(bytes(m), original);
  redoChanges(m, changes);
  EXPECT_EQ(bytes(m), afterPolygon);
  // Painting what is already there records nothing.
  std::vector<ChangedVoxel> again;
  EXPECT_EQ(fillPolygon(m, 2, 2, {{3, 3}, {20, 5}, {12, 25}}, 2, &again), 0);
  EXPECT_TRUE(again.empty());
  // A list from a bigger mask is refused.
  Volume small(testGrid(2, 2, 2), ScalarType::UInt8);
  EXPECT_THROW(undoChanges(small, changes), Error);
}

TEST(Contour, BrushIsADiscInMillimetresOnTheSliceThroughTheCentre) {
  ImageGeometry g = testGrid(60, 40, 10, {0.5, 1.0, 3.0}, {-10, 5, 20});
  g.direction = obliqueDirection(20);
  Volume m(g, ScalarType::UInt8);
  const Vec3 centreIndex{30.2, 19.6, 4.3};
  const Vec3 centre = g.indexToWorld(centreIndex);
  std::vector<ChangedVoxel> changes;
  const std::int64_t n = paintBrush(m, centre, 5.0, 2, 4, &changes);
  std::int64_t expected = 0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 60; ++i) {
      const double du = (i - centreIndex[0]) * 0.5, dv = (j - centreIndex[1]) * 1.0;
      const bool in = du * du + dv * dv <= 25;
      expected += in;
      EXPECT_EQ(at(m, i, j, 4) == 4, in) << i << " " << j;
    }
  EXPECT_EQ(n, expected);
  EXPECT_EQ(countVoxels(m), expected);  // only slice 4
  // Across axis 0 the disc spans j and k (1 mm and 3 mm).
  Volume m0(g, ScalarType::UInt8);
  paintBrush(m0, centre, 3.5, 0, 1, nullptr);
  EXPECT_TRUE(at(m0, 30, 20, 4));
  EXPECT_TRUE(at(m0, 30, 20, 5));   // 2.1 mm from the centre along k
  EXPECT_FALSE(at(m0, 30, 20, 6));  // 5.1 mm
  EXPECT_EQ(countVoxels(m0), countVoxels(m0, 1));
  // A tiny brush still paints the nearest voxel; a centre off the grid paints nothing.
  Volume t(g, ScalarType::UInt8);
  EXPECT_EQ(paintBrush(t, centre, 0.01, 2, 1, nullptr), 1);
  EXPECT_TRUE(at(t, 30, 20, 4));
  EXPECT_EQ(paintBrush(t, g.indexToWorld({30, 20, 40}), 5, 2, 1, nullptr), 0);
}
