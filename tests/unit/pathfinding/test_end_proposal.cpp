// Proposed path ends (farthestEndPoints): the two skeleton end points farthest apart along the
// skeleton, on a Y (three arms of different lengths) and a U (ends close in space, far along the
// organ) rasterised on an oblique, anisotropic grid.
#include <gtest/gtest.h>

#include <cstdio>

#include "TubePhantom.h"
#include "viren/path/Centerline.h"
#include "viren/path/EndProposal.h"

namespace viren::path {
namespace {

using test::dist;
using test::gridFrameToWorld;

ImageGeometry phantomGrid() { return test::obliqueGeometry({60, 30, 80}); }

TEST(EndProposal, YShapeProposesTheStemAndTheLongArm) {
  const ImageGeometry g = phantomGrid();
  Volume mask(g, ScalarType::UInt8);
  // Grid-frame mm: the stem (wide) from the bottom up to the fork, a long and a short arm.
  const Vec3 bottom = gridFrameToWorld(g, {21, 10.5, 6});
  const Vec3 fork = gridFrameToWorld(g, {21, 10.5, 40});
  const Vec3 longTip = gridFrameToWorld(g, {35, 10.5, 88});
  const Vec3 shortTip = gridFrameToWorld(g, {8, 10.5, 56});
  test::stampTube(mask, test::segment(bottom, fork), 4.0);
  test::stampTube(mask, test::segment(fork, longTip), 2.5);
  test::stampTube(mask, test::segment(fork, shortTip), 2.5);
  const SkeletonGraph sk = computeSkeleton(mask);
  ASSERT_EQ(sk.endPointCount(), 3);
  const auto ends = farthestEndPoints(sk);
  ASSERT_TRUE(ends);
  std::printf(
      "Y: start %.1f mm from the stem's end, target %.1f mm from the long arm's tip, "
      "%.1f mm along the skeleton\n",
      dist(ends->startMm, bottom), dist(ends->targetMm, longTip), ends->lengthMm);
  // The skeleton's ends stop short of the tube's ends by about a radius; the wide stem is the
  // start.
  EXPECT_LT(dist(ends->startMm, bottom), 6.0);
  EXPECT_LT(dist(ends->targetMm, longTip), 5.0);
  // Not the short arm: its tip is far from both proposals.
  EXPECT_GT(dist(ends->targetMm, shortTip), 20.0);
  const double analytic = dist(bottom, fork) + dist(fork, longTip);
  EXPECT_GT(ends->lengthMm, analytic - 12.0);
  EXPECT_LT(ends->lengthMm, analytic + 3.0);
}

TEST(EndProposal, UShapeMeasuresAlongTheSkeletonNotAcross) {
  const ImageGeometry g = phantomGrid();
  Volume mask(g, ScalarType::UInt8);
  const double pi = 3.14159265358979;
  // Two legs 22 mm apart joined by a half circle at the bottom.
  const test::SampledCurve u(
      [&](double t) -> Vec3 {
        if (t < 1) return gridFrameToWorld(g, {10, 10.5, 85 - 60 * t});  // left leg down
        if (t < 2) {                                                     // the bend
          const double a = pi * (t - 1);
          return gridFrameToWorld(g, {21 - 11 * std::cos(a), 10.5, 25 - 11 * std::sin(a)});
        }
        return gridFrameToWorld(g, {32, 10.5, 25 + 60 * (t - 2)});  // right leg up
      },
      0, 3, 30000);
  test::stampTube(mask, u, 3.0);
  const Vec3 tipA = gridFrameToWorld(g, {10, 10.5, 85}), tipB = gridFrameToWorld(g, {32, 10.5, 85});
  const SkeletonGraph sk = computeSkeleton(mask);
  const auto ends = farthestEndPoints(sk);
  ASSERT_TRUE(ends);
  const double a = std::min(dist(ends->startMm, tipA), dist(ends->startMm, tipB));
  const double b = std::min(dist(ends->targetMm, tipA), dist(ends->targetMm, tipB));
  std::printf(
      "U: ends %.1f and %.1f mm from the tips, %.1f mm along (%.1f mm analytic), %.1f mm "
      "apart\n",
      a, b, ends->lengthMm, u.length(0, 3), dist(ends->startMm, ends->targetMm));
  EXPECT_LT(a, 5.0);
  EXPECT_LT(b, 5.0);
  EXPECT_GT(dist(ends->startMm, ends->targetMm), 15.0);  // one at each leg
  EXPECT_GT(ends->lengthMm, u.length(0, 3) - 10.0);
  EXPECT_LT(ends->lengthMm, u.length(0, 3) + 3.0);
}

TEST(EndProposal, NothingToProposeWithoutTwoEnds) {
  EXPECT_FALSE(farthestEndPoints(SkeletonGraph{}));
  // A closed ring has no end points.
  const ImageGeometry g = phantomGrid();
  Volume mask(g, ScalarType::UInt8);
  const test::SampledCurve ring(
      [&](double t) {
        return gridFrameToWorld(g, {21 + 13 * std::cos(t), 10.5, 45 + 30 * std::sin(t)});
      },
      0, 2 * 3.14159265358979, 20000);
  test::stampTube(mask, ring, 3.0);
  CenterlineOptions o;
  o.breakLoops = false;  // keep the ring closed
  EXPECT_FALSE(farthestEndPoints(computeSkeleton(mask, o)));
}

}  // namespace
}  // namespace viren::path
