// The analytic flights of issue 16: a straight tube is fully seen; an annular fold hides its far
// side from a forward flight and shows it backward; the patch list of a forward flight finds a
// polyp hidden behind a fold, and that patch's view shows it.

#include <gtest/gtest.h>

#include <cmath>

#include "CoveragePhantoms.h"
#include "viren/core/Error.h"
#include "viren/nav/PathFrames.h"

using namespace viren;
using namespace viren::coverage;
using namespace viren::coverage::test;

namespace {

FlightOptions flight(Directions d, int size = 96) {
  FlightOptions o;
  o.directions = d;
  o.size = size;
  o.stepMm = 1;
  o.fieldOfViewDeg = 90;
  o.maxPatchViews = 0;  // the coverage only
  return o;
}

}  // namespace

// Both directions of a straight tube show every triangle but those no pixel centre of any frame
// falls on (slivers of the smoothed marching-cubes mesh): at 96 px and a frame every mm these
// are well under 0.5 % of the area. One direction leaves the wall beside and behind its first
// camera unseen (the cap and the wall within a radius of the start): clearly less.
TEST(CoverageFlight, StraightTubeIsFullySeenFromBothDirections) {
  const TubeSpec spec;
  for (const Grid grid : {Grid::Isotropic, Grid::ObliqueMirrored}) {
    SCOPED_TRACE(measure::test::gridName(grid));
    const Wall w = tubeWall(spec, grid, 0.5);
    const CoverageResult both = simulateFlight(*w.renderer, axisPath(spec),
                                               flight(Directions::Both), nullProgress().range());
    EXPECT_GE(both.seenPercent, 99.5);
    EXPECT_NEAR(both.seenAreaMm2, seenAreaMm2(*w.wall, both.seen), 1e-6);
    EXPECT_EQ(both.frames, 2 * static_cast<int>(axisPath(spec).size()));
    const CoverageResult forward = simulateFlight(
        *w.renderer, axisPath(spec), flight(Directions::Forward), nullProgress().range());
    EXPECT_LT(forward.seenPercent, 95.0);
    EXPECT_GT(forward.seenPercent, 70.0);
    // Forward misses the start cap (z = -30), sees the end cap (z = +30).
    const WallMesh& m = *w.wall;
    auto cap = [&](double z) {
      return [&m, z](std::size_t t) {
        return std::abs(m.centroids[t][2] - z) < 0.8 &&
               std::hypot(m.centroids[t][0], m.centroids[t][1]) < 8;
      };
    };
    EXPECT_GE(seenFraction(m, forward.seen, cap(-30)), 0);  // -1: no such triangles
    EXPECT_LT(seenFraction(m, forward.seen, cap(-30)), 0.01);
    EXPECT_GT(seenFraction(m, forward.seen, cap(30)), 0.99);
  }
}

// The fold's far side: the face of the ridge towards +z (|z - 1.5| small, radius 6 to 9, a
// normal along z). A forward flight never has it in view (the ridge itself is in front of it);
// a backward flight looks straight at it.
TEST(CoverageFlight, AnnularFoldHidesItsFarSideFromAForwardFlight) {
  TubeSpec spec;
  spec.fold = true;
  const Wall w = tubeWall(spec);
  const WallMesh& m = *w.wall;
  auto farSide = [&](std::size_t t) {
    const Vec3& c = m.centroids[t];
    const double r = std::hypot(c[0], c[1]);
    return c[2] > 0.8 && c[2] < 2.2 && r > 6 && r < 9 && std::abs(m.normals[t][2]) > 0.8;
  };
  auto nearSide = [&](std::size_t t) {
    const Vec3& c = m.centroids[t];
    const double r = std::hypot(c[0], c[1]);
    return c[2] < -0.8 && c[2] > -2.2 && r > 6 && r < 9 && std::abs(m.normals[t][2]) > 0.8;
  };
  double farArea = 0;
  for (std::size_t t = 0; t < m.size(); ++t)
    if (farSide(t)) farArea += m.areaMm2[t];
  ASSERT_GT(farArea, 100);  // pi (9^2 - 6^2) = 141 mm2 of flat face
  const auto path = axisPath(spec);
  const CoverageResult fwd =
      simulateFlight(*w.renderer, path, flight(Directions::Forward), nullProgress().range());
  const CoverageResult bwd =
      simulateFlight(*w.renderer, path, flight(Directions::Backward), nullProgress().range());
  const CoverageResult both =
      simulateFlight(*w.renderer, path, flight(Directions::Both), nullProgress().range());
  EXPECT_LT(seenFraction(m, fwd.seen, farSide), 0.01);
  EXPECT_GT(seenFraction(m, bwd.seen, farSide), 0.99);
  EXPECT_GT(seenFraction(m, fwd.seen, nearSide), 0.99);
  EXPECT_LT(seenFraction(m, bwd.seen, nearSide), 0.01);
  EXPECT_GT(both.seenPercent, std::max(fwd.seenPercent, bwd.seenPercent));
  EXPECT_GE(both.seenPercent, 99.0);
  // The unseen far side is a patch: the forward flight's patches hold it.
  const std::vector<Patch> patches = unseenPatches(m, fwd.seen);
  double inPatches = 0;
  for (const Patch& p : patches)
    for (const std::int32_t t : p.triangles)
      if (farSide(static_cast<std::size_t>(t))) inPatches += m.areaMm2[static_cast<std::size_t>(t)];
  EXPECT_NEAR(inPatches, farArea * (1 - seenFraction(m, fwd.seen, farSide)), 1e-6);
}

// A polyp (a 2.5 mm sphere on the wall at z = 5) behind a deep crescent fold (z = 0, reaching in
// to 2 mm of the axis on the +x side): the forward flight does not see it, its patch lies
// around it, and that patch's best view shows it.
TEST(CoverageFlight, PatchListFindsAPolypBehindAFold) {
  TubeSpec spec;
  spec.fold = true;
  spec.foldInnerRadius = 2;
  spec.foldHalfAngleDeg = 70;
  spec.polyp = true;
  const Wall w = tubeWall(spec);
  const WallMesh& m = *w.wall;
  auto polyp = [&](std::size_t t) {
    const Vec3& c = m.centroids[t];
    return distance(c, spec.polypCentre) < spec.polypRadius + 0.6 && std::hypot(c[0], c[1]) < 9.3;
  };
  double polypArea = 0;
  for (std::size_t t = 0; t < m.size(); ++t)
    if (polyp(t)) polypArea += m.areaMm2[t];
  ASSERT_GT(polypArea, 15);
  FlightOptions o = flight(Directions::Forward);
  o.maxPatchViews = 5;
  const CoverageResult fwd = simulateFlight(*w.renderer, axisPath(spec), o, nullProgress().range());
  EXPECT_LT(seenFraction(m, fwd.seen, polyp), 0.05);
  const Patch* found = nullptr;
  for (std::size_t i = 0; i < std::min<std::size_t>(5, fwd.patches.size()); ++i)
    if (distance(fwd.patches[i].centroidMm, spec.polypCentre) < 5) {
      found = &fwd.patches[i];
      break;
    }
  ASSERT_NE(found, nullptr) << "no patch among the five largest lies within 5 mm of the polyp";
  ASSERT_TRUE(found->hasView);
  EXPECT_GT(found->viewSeenAreaMm2, 0.3 * found->areaMm2);
  std::vector<std::uint8_t> byView(m.size(), 0);
  markSeen(m, found->viewVisible, byView);
  // One camera sees the side of a sphere on the wall that faces it: a good part of it.
  EXPECT_GT(seenFraction(m, byView, polyp), 0.3);
  // The view is a camera on the path looking at the patch.
  EXPECT_NEAR(std::hypot(found->view.positionMm[0], found->view.positionMm[1]), 0, 1e-6);
  const Vec3 toPatch = sub(found->centroidMm, found->view.positionMm);
  EXPECT_NEAR(dot(toPatch, found->view.forward) / norm(toPatch), 1, 1e-9);
  // Visiting it: the review adds what the view shows.
  const ReviewResult review =
      reviewPatches(m, fwd.seen, fwd.patches, flownLengthMm(fwd, o.directions));
  EXPECT_GT(review.seenPercent, fwd.seenPercent);
  int withView = 0;
  int shown = 0;
  for (const Patch& p : fwd.patches) {
    withView += p.hasView ? 1 : 0;
    shown += p.hasView && p.viewSeenAreaMm2 > 0 ? 1 : 0;
  }
  EXPECT_EQ(review.patchesVisited, shown);
  EXPECT_EQ(withView, static_cast<int>(std::min<std::size_t>(5, fwd.patches.size())));
  EXPECT_GE(seenFraction(m, review.seen, polyp), seenFraction(m, byView, polyp));
}

TEST(CoverageFlight, RejectsBadOptionsAndPaths) {
  const TubeSpec spec;
  const Wall w = tubeWall(spec, Grid::Isotropic, 1.0);
  FlightOptions o = flight(Directions::Both);
  EXPECT_THROW(simulateFlight(*w.renderer, {{0, 0, 0}, {0, 0, 0}}, o, nullProgress().range()),
               Error);
  o.stepMm = 0;
  EXPECT_THROW(simulateFlight(*w.renderer, axisPath(spec), o, nullProgress().range()), Error);
  EXPECT_THROW(parseDirections("sideways"), Error);
  EXPECT_EQ(parseDirections("both"), Directions::Both);
  EXPECT_EQ(directionsName(parseDirections("backward")), "backward");
}

TEST(CoverageFlight, CancelStopsTheFlight) {
  const TubeSpec spec;
  const Wall w = tubeWall(spec, Grid::Isotropic, 1.0);
  Progress p;
  p.cancel();
  EXPECT_THROW(simulateFlight(*w.renderer, axisPath(spec), flight(Directions::Both), p.range()),
               Canceled);
}
