// Tests of the 26-neighbourhood packing, the exact (26, 6) simple-point test and the reference
// sequential thinning (modules/pathfinding/logic).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <random>
#include <vector>

#include "ShapeGrid.h"
#include "viren/core/Error.h"
#include "viren/path/Neighbourhood.h"
#include "viren/path/ReferenceThinning.h"
#include "viren/path/Topology.h"

using namespace viren;
using namespace viren::path;
using namespace viren::path::test;

namespace {

// ----- Brute-force reference: components counted by BFS over an explicit 3x3x3 grid. --------

struct Cube {
  int v[3][3][3];  // [z][y][x], 1 = object
};

Cube toCube(Mask27 m) {
  Cube c{};
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) c.v[z][y][x] = (m >> (x + 3 * y + 9 * z)) & 1u;
  return c;
}

bool adjacent(int ax, int ay, int az, int bx, int by, int bz, int conn) {
  const int dx = std::abs(ax - bx), dy = std::abs(ay - by), dz = std::abs(az - bz);
  if (dx + dy + dz == 0 || dx > 1 || dy > 1 || dz > 1) return false;
  if (conn == 6) return dx + dy + dz == 1;
  return true;  // 26
}

/// Components of the cells where `in(x, y, z)` holds, with adjacency `conn`; returns for each cell
/// its component id (-1 outside) and the number of components.
int components(const std::function<bool(int, int, int)>& in, int conn, int label[3][3][3]) {
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) label[z][y][x] = -1;
  int n = 0;
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) {
        if (!in(x, y, z) || label[z][y][x] >= 0) continue;
        std::deque<std::array<int, 3>> q{{x, y, z}};
        label[z][y][x] = n;
        while (!q.empty()) {
          auto [cx, cy, cz] = q.front();
          q.pop_front();
          for (int bz = 0; bz < 3; ++bz)
            for (int by = 0; by < 3; ++by)
              for (int bx = 0; bx < 3; ++bx)
                if (in(bx, by, bz) && label[bz][by][bx] < 0 &&
                    adjacent(cx, cy, cz, bx, by, bz, conn)) {
                  label[bz][by][bx] = n;
                  q.push_back({bx, by, bz});
                }
        }
        ++n;
      }
  return n;
}

int bruteT26(Mask27 m) {
  const Cube c = toCube(m);
  int label[3][3][3];
  return components(
      [&](int x, int y, int z) { return !(x == 1 && y == 1 && z == 1) && c.v[z][y][x]; }, 26,
      label);
}

int bruteT6Bar(Mask27 m) {
  const Cube c = toCube(m);
  auto inN18 = [](int x, int y, int z) {
    const int l1 = std::abs(x - 1) + std::abs(y - 1) + std::abs(z - 1);
    return l1 >= 1 && l1 <= 2;
  };
  int label[3][3][3];
  const int n =
      components([&](int x, int y, int z) { return inN18(x, y, z) && !c.v[z][y][x]; }, 6, label);
  // Count the components that contain a face neighbour of the centre.
  std::vector<bool> touches(static_cast<std::size_t>(n), false);
  const int faces[6][3] = {{0, 1, 1}, {2, 1, 1}, {1, 0, 1}, {1, 2, 1}, {1, 1, 0}, {1, 1, 2}};
  for (auto& f : faces)
    if (label[f[2]][f[1]][f[0]] >= 0)
      touches[static_cast<std::size_t>(label[f[2]][f[1]][f[0]])] = true;
  return static_cast<int>(std::count(touches.begin(), touches.end(), true));
}

bool bruteSimple(Mask27 m) { return bruteT26(m) == 1 && bruteT6Bar(m) == 1; }

Grid thin(const Grid& g, ThinningStats* stats = nullptr) {
  Grid s = g;
  const ThinningStats st = referenceThinning(s.v, s.dims);
  if (stats) *stats = st;
  return s;
}

void printSummary(const char* name, const TopologySummary& o, const TopologySummary& s,
                  const ThinningStats& st) {
  std::printf(
      "[ %s ] object: %lld voxels, b0=%lld b2=%lld chi=%lld; skeleton: %lld voxels, b0=%lld "
      "b2=%lld chi=%lld b1=%lld; %d iterations\n",
      name, (long long)o.voxels, (long long)o.components, (long long)o.cavities, (long long)o.euler,
      (long long)s.voxels, (long long)s.components, (long long)s.cavities, (long long)s.euler,
      (long long)s.tunnels(), st.iterations);
}

}  // namespace

// ----- Neighbourhood ------------------------------------------------------------------------

TEST(Neighbourhood, BitOrderMatchesMemoryOrder) {
  EXPECT_EQ(neighbourBit(-1, -1, -1), 0);
  EXPECT_EQ(neighbourBit(0, 0, 0), kCentreBit);
  EXPECT_EQ(neighbourBit(1, 1, 1), 26);
  for (int b = 0; b < 27; ++b) {
    const auto o = bitOffset(b);
    EXPECT_EQ(neighbourBit(o[0], o[1], o[2]), b);
  }
  EXPECT_EQ(std::popcount(kN6Mask), 6);
  EXPECT_EQ(std::popcount(kN18Mask), 18);
  EXPECT_EQ(std::popcount(kN26Mask), 26);
  // Bounds-checked packing and offset packing on a padded grid agree with the bit order.
  std::mt19937 rng(7);
  const Dims3 d{5, 4, 6};
  std::vector<std::uint8_t> g(5 * 4 * 6);
  for (auto& x : g) x = (rng() & 1) ? 200 : 0;
  const auto off = neighbourOffsets(d);
  for (std::int64_t k = 1; k < 5; ++k)
    for (std::int64_t j = 1; j < 3; ++j)
      for (std::int64_t i = 1; i < 4; ++i) {
        const Mask27 a = packNeighbourhood(g.data(), d, i, j, k);
        const Mask27 b = packNeighbourhood(g.data() + i + 5 * (j + 4 * k), off);
        EXPECT_EQ(a, b);
        for (int bit = 0; bit < 27; ++bit) {
          const auto o = bitOffset(bit);
          EXPECT_EQ(((a >> bit) & 1u) != 0, g[(i + o[0]) + 5 * ((j + o[1]) + 4 * (k + o[2]))] != 0);
        }
      }
  // Outside the grid is background.
  EXPECT_EQ(packNeighbourhood(g.data(), d, 0, 0, 0) & (Mask27{1} << neighbourBit(-1, 0, 0)), 0u);
}

TEST(Neighbourhood, BorderDirections) {
  const Mask27 all = kAll27;
  for (BorderDirection dir : kBorderDirections) {
    EXPECT_FALSE(isBorderPoint(all, dir));
    EXPECT_TRUE(isBorderPoint(all & ~(Mask27{1} << borderNeighbourBit(dir)), dir));
  }
  EXPECT_EQ(borderNeighbourBit(BorderDirection::Up), neighbourBit(0, 0, 1));
  EXPECT_EQ(borderNeighbourBit(BorderDirection::West), neighbourBit(-1, 0, 0));
  EXPECT_STREQ(borderDirectionName(BorderDirection::South), "S");
}

TEST(SimplePoint, KnownCases) {
  const Mask27 c = kCentreMask;
  EXPECT_FALSE(isSimplePoint(c));       // isolated point: T26 = 0
  EXPECT_FALSE(isSimplePoint(kAll27));  // interior point: T6bar = 0
  const Mask27 e = Mask27{1} << neighbourBit(1, 0, 0), w = Mask27{1} << neighbourBit(-1, 0, 0);
  EXPECT_TRUE(isSimplePoint(c | e));  // end of a line
  EXPECT_TRUE(isEndPoint(c | e));
  EXPECT_FALSE(isSimplePoint(c | e | w));  // middle of a line: T26 = 2
  EXPECT_EQ(topologicalNumber26(c | e | w), 2);
  // Middle of a plane z = 0: two background sides, T6bar = 2.
  Mask27 plane = 0;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) plane |= Mask27{1} << neighbourBit(x, y, 0);
  EXPECT_EQ(topologicalNumber26(plane), 1);
  EXPECT_EQ(topologicalNumber6Bar(plane), 2);
  EXPECT_FALSE(isSimplePoint(plane));
  // Half space z <= 0: simple.
  Mask27 half = plane;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) half |= Mask27{1} << neighbourBit(x, y, -1);
  EXPECT_TRUE(isSimplePoint(half));
  EXPECT_FALSE(isEndPoint(half));
}

TEST(SimplePoint, MatchesBruteForceOnRandomNeighbourhoods) {
  std::mt19937_64 rng(20240501);
  const int kCases = 200000;
  int mismatches = 0, simple = 0, t26Mismatch = 0, t6Mismatch = 0;
  for (int n = 0; n < kCases; ++n) {
    // Vary the density so both simple and non-simple configurations are common.
    const double p = 0.05 + 0.9 * ((n % 19) / 18.0);
    Mask27 m = 0;
    std::uniform_real_distribution<double> u(0, 1);
    for (int b = 0; b < 27; ++b)
      if (u(rng) < p) m |= Mask27{1} << b;
    if (n & 1)
      m |= kCentreMask;
    else
      m &= ~kCentreMask;  // the centre must not matter
    const bool s = isSimplePoint(m);
    if (s != bruteSimple(m)) ++mismatches;
    if (topologicalNumber26(m) != bruteT26(m)) ++t26Mismatch;
    if (topologicalNumber6Bar(m) != bruteT6Bar(m)) ++t6Mismatch;
    simple += s;
  }
  std::printf(
      "[ simple ] %d random neighbourhoods, %d simple, mismatches: simple %d, T26 %d, T6bar %d\n",
      kCases, simple, mismatches, t26Mismatch, t6Mismatch);
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(t26Mismatch, 0);
  EXPECT_EQ(t6Mismatch, 0);
  EXPECT_GT(simple, kCases / 10);
  EXPECT_LT(simple, kCases * 9 / 10);
}

// ----- Topology helper ----------------------------------------------------------------------

TEST(Topology, KnownShapes) {
  Grid cube({6, 6, 6});
  cube.fill([](double x, double y, double z) {
    return x >= 1 && x <= 4 && y >= 1 && y <= 4 && z >= 1 && z <= 4;
  });
  auto t = topo(cube);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.cavities, 0);
  EXPECT_EQ(t.euler, 1);
  Grid shell = cube;
  shell.at(2, 2, 2) = shell.at(3, 2, 2) = 0;
  t = topo(shell);
  EXPECT_EQ(t.cavities, 1);
  EXPECT_EQ(t.euler, 2);
  Grid ring({5, 5, 3});
  ring.fill([](double x, double y, double z) {
    return z == 1 && x >= 1 && x <= 3 && y >= 1 && y <= 3 && !(x == 2 && y == 2);
  });
  t = topo(ring);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.euler, 0);
  EXPECT_EQ(t.tunnels(), 1);
}

// ----- Reference thinning -------------------------------------------------------------------

TEST(ReferenceThinning, ObliqueTubeGivesThinCurve) {
  Grid g({44, 34, 24});
  g.stampTube(
      [](double t) {
        return std::array<double, 3>{6 + 30 * t, 6 + 20 * t, 6 + 10 * t};
      },
      0, 1, 400, 3.5);
  ThinningStats st;
  const Grid s = thin(g, &st);
  const auto o = topo(g), k = topo(s);
  printSummary("oblique tube", o, k, st);
  const CurveShape c = curveShape(s);
  std::printf("[ oblique tube ] max neighbours %d, end points %d, 2x2x2 blocks %d\n",
              c.maxNeighbours, c.endPoints, c.blocks2x2x2);
  EXPECT_EQ(k.components, 1);
  EXPECT_EQ(k.tunnels(), 0);
  EXPECT_EQ(k.cavities, 0);
  EXPECT_EQ(c.deletable, 0);
  EXPECT_EQ(c.blocks2x2x2, 0);
  // The reference is a topology reference only: it leaves short spurs on oblique and curved
  // tubes (14 end points here); the parallel thinnings' end points are checked in
  // test_parallel_thinning.cpp and test_thinning_battery.cpp.
  EXPECT_GE(c.endPoints, 2);
  for (std::size_t p = 0; p < g.v.size(); ++p) EXPECT_TRUE(!s.v[p] || g.v[p]);  // inside the object
}

TEST(ReferenceThinning, StraightCylinderKeepsItsLength) {
  const int L = 40;
  Grid g({16, 16, L + 4});
  g.fill([&](double x, double y, double z) {
    return z >= 2 && z < 2 + L && (x - 7.5) * (x - 7.5) + (y - 7.5) * (y - 7.5) <= 4.2 * 4.2;
  });
  ThinningStats st;
  const Grid s = thin(g, &st);
  const auto k = topo(s);
  printSummary("cylinder", topo(g), k, st);
  std::int64_t zmin = 1 << 30, zmax = -1;
  for (std::int64_t z = 0; z < g.dims[2]; ++z)
    for (std::int64_t y = 0; y < g.dims[1]; ++y)
      for (std::int64_t x = 0; x < g.dims[0]; ++x)
        if (s.v[x + 16 * (y + 16 * z)]) zmin = std::min(zmin, z), zmax = std::max(zmax, z);
  const CurveShape c = curveShape(s);
  std::printf(
      "[ cylinder ] length %d, skeleton spans z %lld..%lld (%lld voxels), end points %d, max nb "
      "%d\n",
      L, (long long)zmin, (long long)zmax, (long long)(zmax - zmin + 1), c.endPoints,
      c.maxNeighbours);
  EXPECT_EQ(k.components, 1);
  EXPECT_EQ(k.tunnels(), 0);
  EXPECT_EQ(c.endPoints, 2);
  EXPECT_GE(zmax - zmin + 1, L - 2 * 5);  // the ends shrink by at most about the radius
}

TEST(ReferenceThinning, TorusKeepsOneLoop) {
  Grid g({40, 40, 14});
  g.fill([](double x, double y, double z) {
    const double dx = x - 19.5, dy = y - 19.5, dz = z - 6.5;
    const double q = std::sqrt(dx * dx + dy * dy) - 13;
    return q * q + dz * dz <= 4.5 * 4.5;
  });
  ThinningStats st;
  const Grid s = thin(g, &st);
  const auto o = topo(g), k = topo(s);
  printSummary("torus", o, k, st);
  const CurveShape c = curveShape(s);
  EXPECT_EQ(o.euler, 0);
  EXPECT_EQ(k.components, 1);
  EXPECT_EQ(k.euler, 0);
  EXPECT_EQ(k.tunnels(), 1);
  EXPECT_EQ(c.deletable, 0);
  EXPECT_EQ(c.blocks2x2x2, 0);
  std::printf("[ torus ] end points %d (spurs; 0 wanted)\n", c.endPoints);
}

TEST(ReferenceThinning, HelicalTubeStaysOnePiece) {
  Grid g({40, 40, 50});
  const double kPi = 3.14159265358979;
  g.stampTube(
      [&](double t) {
        return std::array<double, 3>{19.5 + 11 * std::cos(t), 19.5 + 11 * std::sin(t), 6 + 1.9 * t};
      },
      0, 2.5 * 2 * kPi, 3000, 3.2);
  ThinningStats st;
  const Grid s = thin(g, &st);
  const auto o = topo(g), k = topo(s);
  printSummary("helix", o, k, st);
  const CurveShape c = curveShape(s);
  std::printf("[ helix ] end points %d, max neighbours %d, 2x2x2 blocks %d\n", c.endPoints,
              c.maxNeighbours, c.blocks2x2x2);
  EXPECT_TRUE(o == k);
  EXPECT_EQ(k.components, 1);
  EXPECT_EQ(k.tunnels(), 0);
  EXPECT_GE(c.endPoints, 2);
  EXPECT_EQ(c.deletable, 0);
  EXPECT_EQ(c.blocks2x2x2, 0);
}

TEST(ReferenceThinning, HollowBallKeepsItsCavity) {
  Grid g({30, 30, 30});
  g.fill([](double x, double y, double z) {
    const double r2 = (x - 14.5) * (x - 14.5) + (y - 14.5) * (y - 14.5) + (z - 14.5) * (z - 14.5);
    return r2 <= 12.0 * 12.0 && r2 > 6.0 * 6.0;
  });
  ThinningStats st;
  const Grid s = thin(g, &st);
  const auto o = topo(g), k = topo(s);
  printSummary("hollow ball", o, k, st);
  EXPECT_EQ(o.cavities, 1);
  EXPECT_TRUE(o == k);
  EXPECT_EQ(k.components, 1);
  EXPECT_EQ(k.cavities, 1);
  EXPECT_EQ(k.euler, 2);
  EXPECT_LT(k.voxels, o.voxels / 3);  // a thin closed surface, not the shell
  EXPECT_EQ(curveShape(s).deletable, 0);
}

TEST(ReferenceThinning, BlockWithTunnelKeepsIt) {
  Grid g({20, 20, 14});
  g.fill([](double x, double y, double z) {
    const bool box = x >= 2 && x <= 17 && y >= 2 && y <= 17 && z >= 2 && z <= 11;
    const bool hole = x >= 7 && x <= 12 && y >= 7 && y <= 12;
    return box && !hole;
  });
  ThinningStats st;
  const Grid s = thin(g, &st);
  const auto o = topo(g), k = topo(s);
  printSummary("block with tunnel", o, k, st);
  EXPECT_EQ(o.tunnels(), 1);
  EXPECT_TRUE(o == k);
}

TEST(ReferenceThinning, RandomBlobsKeepTopology) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 6; ++trial) {
    Grid g({24, 24, 24});
    // Union of random balls: several components, tunnels and cavities possible.
    std::uniform_real_distribution<double> pos(3, 21), rad(1.5, 4.5);
    for (int b = 0; b < 14; ++b) {
      const double cx = pos(rng), cy = pos(rng), cz = pos(rng), r = rad(rng);
      g.fill([&](double x, double y, double z) {
        return (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz) <= r * r;
      });
    }
    // Random noise voxels add small handles and cavities.
    for (int n = 0; n < 300; ++n) g.v[rng() % g.v.size()] ^= 1;
    ThinningStats st;
    const Grid s = thin(g, &st);
    const auto o = topo(g), k = topo(s);
    printSummary("random blob", o, k, st);
    EXPECT_TRUE(o == k) << "trial " << trial;
    EXPECT_EQ(curveShape(s).deletable, 0);
  }
}

TEST(ReferenceThinning, WithoutEndPointsATubeShrinksToAPoint) {
  Grid g({12, 12, 30});
  g.fill([](double x, double y, double z) {
    return z >= 2 && z <= 27 && (x - 5.5) * (x - 5.5) + (y - 5.5) * (y - 5.5) <= 9;
  });
  ThinningOptions opt;
  opt.keepEndPoints = false;
  const ThinningStats st = referenceThinning(g.v, g.dims, opt);
  EXPECT_EQ(st.skeletonVoxels, 1);
  EXPECT_EQ(std::count(g.v.begin(), g.v.end(), 1), 1);
}

TEST(ReferenceThinning, VolumeInterfaceKeepsGeometryAndCancels) {
  ImageGeometry geo;
  geo.dimensions = {20, 20, 30};
  geo.spacing = {0.7, 0.7, 1.5};
  geo.origin = {-10, 5, 3};
  Volume mask(geo, ScalarType::UInt8);
  auto* m = mask.dataAs<std::uint8_t>();
  for (std::int64_t k = 3; k < 27; ++k)
    for (std::int64_t j = 5; j < 15; ++j)
      for (std::int64_t i = 5; i < 15; ++i) m[i + 20 * (j + 20 * k)] = 255;
  ThinningStats st;
  Progress progress;
  const Volume skel = referenceThinning(mask, {}, progress.range(), &st);
  EXPECT_TRUE(skel.geometry() == geo);
  EXPECT_EQ(skel.scalarType(), ScalarType::UInt8);
  EXPECT_DOUBLE_EQ(progress.fraction(), 1.0);
  const auto* s = skel.dataAs<std::uint8_t>();
  std::int64_t n = 0;
  for (std::int64_t p = 0; p < geo.voxelCount(); ++p) {
    EXPECT_LE(s[p], 1);
    if (s[p]) {
      EXPECT_NE(m[p], 0);
    }
    n += s[p];
  }
  EXPECT_EQ(n, st.skeletonVoxels);
  EXPECT_GT(n, 0);

  Progress canceled;
  canceled.cancel();
  EXPECT_THROW(referenceThinning(mask, {}, canceled.range()), Canceled);
  Volume wrongType(geo, ScalarType::Int16);
  EXPECT_THROW(referenceThinning(wrongType), Error);
}
