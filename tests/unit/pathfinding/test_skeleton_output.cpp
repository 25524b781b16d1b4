// The skeleton as computeSkeleton returns it and `viren-cli skeleton` writes it: the rasterized
// pruned graph must look to a user the way the graph describes it. A user counts end points as
// skeleton voxels with exactly one 26-neighbour, so the written grid must have exactly the graph's
// end points (no stubs left where a spur was pruned), and the written skeleton keeps the object's
// loops unless loop breaking is asked for.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "GridCurve.h"
#include "TubePhantom.h"
#include "viren/path/Centerline.h"
#include "viren/path/SkeletonGraph.h"
#include "viren/path/Topology.h"

using namespace viren;
using namespace viren::path;
using namespace viren::path::test;

namespace {

/// What a user sees in the written 0/1 grid (GridCurve.h), and its tunnels: loops of the curve.
struct GridCurve : viren::test::GridCurveCounts {
  TopologySummary topology;
};

GridCurve measureGrid(const std::vector<std::uint8_t>& s, const Dims3& d) {
  GridCurve c;
  static_cast<viren::test::GridCurveCounts&>(c) = viren::test::countGridCurve(s.data(), d);
  c.topology = analyseTopology(s.data(), d);
  return c;
}

GridCurve writtenCurve(const SkeletonGraph& g) {
  return measureGrid(rasterizeSkeleton(g), g.geometry.dimensions);
}

/// A helical tube (radius 11.2 mm, pitch 14 mm, 2.5 turns, tube radius 2.8 mm) on an oblique
/// anisotropic grid with `bumps` balls (radius 2.2 mm, centred 3.15 mm off the axis) on its wall,
/// spread along the helix at azimuths turning round the tube's axis: each bump gives the thinning
/// a short spur for pruning to remove (40 bumps: 50 end points before pruning).
Volume bumpyHelix(int bumps) {
  const ImageGeometry g = obliqueGeometry({80, 80, 60});
  Volume mask(g, ScalarType::UInt8);
  const double t1 = 5 * std::numbers::pi, pitch = 14 / (2 * std::numbers::pi);
  // In mm in the grid's frame.
  auto centre = [&](double t) {
    return Vec3{21 + 11.2 * std::cos(t), 21 + 11.2 * std::sin(t), 5.6 + pitch * t};
  };
  stampTube(mask,
            SampledCurve([&](double t) { return gridFrameToWorld(g, centre(t)); }, 0, t1, 6000),
            2.8);
  for (int b = 0; b < bumps; ++b) {
    // Away from the tube's ends (the ends are tips of their own).
    const double t = t1 * (0.05 + 0.9 * (b + 0.5) / bumps);
    const Vec3 c = centre(t);
    // Two unit normals of the tangent (-11.2 sin t, 11.2 cos t, pitch): the radial direction and
    // tangent x radial.
    const double tl = std::hypot(11.2, pitch);
    const Vec3 n1{std::cos(t), std::sin(t), 0};
    const Vec3 n2{-pitch * std::sin(t) / tl, pitch * std::cos(t) / tl, -11.2 / tl};
    const double a = 2.4 * b;  // azimuth of the bump round the tube's axis
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = c[k] + 3.15 * (std::cos(a) * n1[k] + std::sin(a) * n2[k]);
    const Vec3 w = gridFrameToWorld(g, p);
    stampTube(mask, segment(w, w, 1), 2.2);
  }
  return mask;
}

/// A solid torus (ring radius 14 mm, tube radius 4.5 mm) on an oblique anisotropic grid: its
/// skeleton is one closed ring.
Volume torus() {
  const ImageGeometry g = obliqueGeometry({66, 66, 22});
  Volume mask(g, ScalarType::UInt8);
  const SampledCurve ring(
      [&](double t) {
        return gridFrameToWorld(g, {23 + 14 * std::cos(t), 23 + 14 * std::sin(t), 13});
      },
      0, 2 * std::numbers::pi, 4000);
  stampTube(mask, ring, 4.5);
  return mask;
}

/// A Y: a stem and two arms from one fork, tube radius 4 mm, isotropic 1 mm grid.
Volume yBifurcation() {
  ImageGeometry g;
  g.dimensions = {50, 50, 64};
  Volume mask(g, ScalarType::UInt8);
  const Vec3 fork{25, 25, 30};
  stampTube(mask, segment({25, 25, 4}, fork), 4.0);
  stampTube(mask, segment(fork, {10, 25, 58}), 4.0);
  stampTube(mask, segment(fork, {40, 25, 58}), 4.0);
  return mask;
}

/// The options of `viren-cli skeleton`: pruned, loops broken only with --break-loops.
CenterlineOptions skeletonOptions(bool breakLoops = false) {
  CenterlineOptions o;
  o.breakLoops = breakLoops;
  return o;
}

void print(const char* name, const SkeletonGraph& g, const GridCurve& c) {
  std::printf(
      "[ %s ] graph: %d ends %d junctions, %lld voxels; grid: %lld voxels, %d with one "
      "neighbour, %d with two, %d components, %lld tunnels\n",
      name, g.endPointCount(), g.junctionCount(), static_cast<long long>(g.voxelCount()),
      static_cast<long long>(c.voxels), c.oneNeighbour, c.twoNeighbours, c.components,
      static_cast<long long>(c.topology.tunnels()));
}

}  // namespace

TEST(SkeletonOutput, BumpyHelixHasOnlyItsTwoEndsInTheWrittenGrid) {
  const Volume mask = bumpyHelix(40);
  const SkeletonGraph g = computeSkeleton(mask, skeletonOptions());
  const GridCurve c = writtenCurve(g);
  print("bumpy helix", g, c);
  EXPECT_EQ(c.oneNeighbour, 2);
  EXPECT_EQ(g.endPointCount(), 2);
  EXPECT_EQ(c.components, 1);
  // Whatever handles the bumps give the object, the skeleton keeps (and no more).
  EXPECT_EQ(c.topology.tunnels(),
            analyseTopology(mask.dataAs<std::uint8_t>(), mask.geometry().dimensions).tunnels());
}

TEST(SkeletonOutput, TorusKeepsItsRingUnlessLoopsAreBroken) {
  const Volume mask = torus();
  const SkeletonGraph g = computeSkeleton(mask, skeletonOptions());
  const GridCurve c = writtenCurve(g);
  print("torus", g, c);
  EXPECT_EQ(c.oneNeighbour, 0);
  EXPECT_EQ(g.endPointCount(), 0);
  EXPECT_EQ(c.components, 1);
  // One closed ring: the torus' one tunnel. (The thinning leaves a few clumps of three or more
  // neighbours where the digital ring turns, so not every voxel has exactly two.)
  EXPECT_EQ(c.topology.tunnels(), 1);
  EXPECT_EQ(g.junctionCount(), 0);
}

TEST(SkeletonOutput, TorusIsOpenedWhenLoopsAreBroken) {
  const Volume mask = torus();
  const SkeletonGraph g = computeSkeleton(mask, skeletonOptions(true));
  const GridCurve c = writtenCurve(g);
  print("torus, loops broken", g, c);
  EXPECT_EQ(c.oneNeighbour, 2);
  EXPECT_EQ(g.endPointCount(), 2);
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.topology.tunnels(), 0);
}

TEST(SkeletonOutput, YBifurcationKeepsThreeEnds) {
  const Volume mask = yBifurcation();
  const SkeletonGraph g = computeSkeleton(mask, skeletonOptions());
  const GridCurve c = writtenCurve(g);
  print("Y", g, c);
  EXPECT_EQ(c.oneNeighbour, 3);
  EXPECT_EQ(g.endPointCount(), 3);
  EXPECT_EQ(g.junctionCount(), 1);
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.topology.tunnels(), 0);
}
