// LumenRadius: the on-demand field gives the dense exact EDT's values (anisotropic spacing,
// outside the grid as background) at every object voxel.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "viren/path/LumenRadius.h"
#include "viren/path/SkeletonGraph.h"

using namespace viren;
using namespace viren::path;

TEST(LumenRadius, OnDemandEqualsTheDenseMap) {
  for (int trial = 0; trial < 3; ++trial) {
    ImageGeometry g;
    g.dimensions = {37, 29, 23};
    g.spacing = {0.7, 1.1, 1.6 + 0.3 * trial};
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(g.voxelCount()), 0);
    std::mt19937 rng(100 + trial);
    std::uniform_real_distribution<double> u(0, 1);
    // Union of random balls (some touch the grid border), with random noise voxels.
    for (int b = 0; b < 6; ++b) {
      const double cx = u(rng) * 37, cy = u(rng) * 29, cz = u(rng) * 23, r = 3 + 6 * u(rng);
      for (int k = 0; k < 23; ++k)
        for (int j = 0; j < 29; ++j)
          for (int i = 0; i < 37; ++i)
            if (std::hypot(i - cx, j - cy, k - cz) <= r) mask[i + 37 * (j + 29 * k)] = 1;
    }
    for (auto& v : mask)
      if (u(rng) < 0.02) v ^= 1;
    const std::vector<float> dense = lumenRadiusMm(mask.data(), g);
    const LumenRadius lazy = LumenRadius::onDemand(mask.data(), g);
    int checked = 0;
    for (std::int64_t v = 0; v < g.voxelCount(); ++v) {
      if (!mask[static_cast<std::size_t>(v)]) {
        EXPECT_EQ(lazy(v), 0.0f);
        continue;
      }
      ASSERT_NEAR(lazy(v), dense[static_cast<std::size_t>(v)], 1e-4) << "voxel " << v;
      ++checked;
    }
    EXPECT_GT(checked, 1000);
  }
}

TEST(LumenRadius, DenseViewAndZeroField) {
  const float map[3] = {0.5f, 2.0f, 0.0f};
  const LumenRadius view(map);
  EXPECT_EQ(view(1), 2.0f);
  const LumenRadius zero(nullptr);
  EXPECT_EQ(zero(1), 0.0f);
}

// A tube leaving the scanned volume: with the walls limited to the grid, the radius at its cut
// end is the tube's, not the distance to the volume's edge.
TEST(LumenRadius, VolumeEdgeIsNotAWallWhenWallsAreLimitedToTheGrid) {
  ImageGeometry g;
  g.dimensions = {21, 21, 30};
  g.spacing = {0.8, 0.8, 1.5};
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(g.voxelCount()), 0);
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 21; ++j)
      for (int i = 0; i < 21; ++i)
        if (std::hypot((i - 10) * 0.8, (j - 10) * 0.8) <= 6.0) mask[i + 21 * (j + 21 * k)] = 1;
  const std::int64_t endCentre = 10 + 21 * 10;  // k = 0, on the axis
  const LumenRadius walled = LumenRadius::onDemand(mask.data(), g);
  const LumenRadius open = LumenRadius::onDemand(mask.data(), g, {0, 0, 0}, {20, 20, 29});
  EXPECT_NEAR(walled(endCentre), 1.5, 1e-5);  // the virtual voxel below the grid
  EXPECT_GT(open(endCentre), 6.0);            // the tube wall (first background voxel at 6.4 mm)
  EXPECT_LT(open(endCentre), 7.3);
  EXPECT_NEAR(open(endCentre + 21 * 21 * 15), walled(endCentre + 21 * 21 * 15), 1e-5);
  // The dense map with the same wall region gives the same values everywhere.
  const std::vector<float> dense = lumenRadiusMm(mask.data(), g, {0, 0, 0}, {20, 20, 29});
  for (std::int64_t v = 0; v < g.voxelCount(); ++v)
    if (mask[static_cast<std::size_t>(v)]) {
      ASSERT_NEAR(dense[static_cast<std::size_t>(v)], open(v), 1e-4) << v;
    }
}
