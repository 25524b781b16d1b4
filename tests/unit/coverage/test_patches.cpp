// The unseen patches (edge-connected, largest first, areas adding up to the unseen area), the
// review in rounds, the JSON's keys and the mesh with its "seen" array.

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <numeric>

#include <vtkCellData.h>
#include <vtkDataArray.h>

#include "CoveragePhantoms.h"
#include "viren/core/Error.h"

using namespace viren;
using namespace viren::coverage;
using namespace viren::coverage::test;

namespace {

struct FoldFlight {
  TubeSpec spec;
  Wall w;
  FlightOptions options;
  CoverageResult result;
  FoldFlight() {
    spec.fold = true;
    w = tubeWall(spec, Grid::Isotropic, 0.8);
    options.directions = Directions::Forward;
    options.size = 64;
    options.maxPatchViews = 1;
    result = simulateFlight(*w.renderer, axisPath(spec), options, nullProgress().range());
  }
};

const FoldFlight& foldFlight() {
  static const FoldFlight f;
  return f;
}

}  // namespace

TEST(CoveragePatches, AreasAddUpToTheUnseenAreaLargestFirst) {
  const FoldFlight& f = foldFlight();
  const WallMesh& m = *f.w.wall;
  const auto& patches = f.result.patches;
  ASSERT_GE(patches.size(), 2U);
  double sum = 0;
  std::vector<std::uint8_t> member(m.size(), 0);
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const Patch& p = patches[i];
    if (i > 0) {
      EXPECT_GE(patches[i - 1].areaMm2, p.areaMm2);
    }
    EXPECT_TRUE(std::is_sorted(p.triangles.begin(), p.triangles.end()));
    double area = 0;
    for (const std::int32_t t : p.triangles) {
      EXPECT_EQ(f.result.seen[static_cast<std::size_t>(t)], 0);
      EXPECT_EQ(member[static_cast<std::size_t>(t)], 0) << "triangle in two patches";
      member[static_cast<std::size_t>(t)] = 1;
      area += m.areaMm2[static_cast<std::size_t>(t)];
    }
    EXPECT_NEAR(p.areaMm2, area, 1e-9 * (1 + area));
    sum += p.areaMm2;
  }
  EXPECT_NEAR(sum, f.result.wallAreaMm2 - f.result.seenAreaMm2, 1e-6 * f.result.wallAreaMm2);
  // A view for the largest only (maxPatchViews), each looking at its patch from the path.
  for (std::size_t i = 0; i < patches.size(); ++i) {
    EXPECT_EQ(patches[i].hasView, i < 1) << i;
    if (!patches[i].hasView) continue;
    EXPECT_GE(patches[i].viewArcMm, 0);
    EXPECT_LE(patches[i].viewSeenAreaMm2, patches[i].areaMm2 + 1e-9);
    EXPECT_TRUE(std::is_sorted(patches[i].viewVisible.begin(), patches[i].viewVisible.end()));
  }
  // Everything seen: no patch; a seen map of another size is refused.
  std::vector<std::uint8_t> allSeen(m.size(), 1);
  EXPECT_TRUE(unseenPatches(m, allSeen).empty());
  EXPECT_THROW(unseenPatches(m, std::vector<std::uint8_t>(3, 0)), Error);
}

TEST(CoveragePatches, ReviewRoundsOnlyAdd) {
  const FoldFlight& f = foldFlight();
  ReviewOptions o;
  o.rounds = 3;
  const ReviewResult r = reviewInRounds(*f.w.renderer, axisPath(f.spec), f.result, f.options, o,
                                        nullProgress().range());
  ASSERT_GE(r.rounds.size(), 1U);
  double previous = f.result.seenPercent;
  int visits = 0;
  for (const ReviewRound& round : r.rounds) {
    EXPECT_GE(round.seenPercent, previous - 1e-12);
    previous = round.seenPercent;
    visits += round.patchesVisited;
  }
  EXPECT_EQ(visits, r.patchesVisited);
  EXPECT_DOUBLE_EQ(r.seenPercent, r.rounds.back().seenPercent);
  // The backward flight shows the fold's far side; the review from forward patches finds it.
  EXPECT_GT(r.seenPercent, f.result.seenPercent + 1);
  EXPECT_NEAR(r.readingTimeS, (axisPath(f.spec).size() - 1) / 15.0 + 3.0 * r.patchesVisited, 1e-9);
  const ReviewResult one = reviewPatches(*f.w.wall, f.result.seen, f.result.patches,
                                         flownLengthMm(f.result, Directions::Forward));
  EXPECT_DOUBLE_EQ(one.seenPercent, r.rounds.front().seenPercent);
  ReviewOptions bad;
  bad.readingSpeedMmPerS = 0;
  EXPECT_THROW(reviewPatches(*f.w.wall, f.result.seen, f.result.patches, 10, bad), Error);
  bad = {};
  bad.rounds = 0;
  EXPECT_THROW(reviewInRounds(*f.w.renderer, axisPath(f.spec), f.result, f.options, bad,
                              nullProgress().range()),
               Error);
}

TEST(CoveragePatches, JsonAndSeenMesh) {
  const FoldFlight& f = foldFlight();
  const ReviewResult review = reviewPatches(*f.w.wall, f.result.seen, f.result.patches,
                                            flownLengthMm(f.result, Directions::Forward));
  const QJsonObject j = QJsonDocument::fromJson(
                            QByteArray::fromStdString(coverageToJson(f.result, f.options, review)))
                            .object();
  for (const char* key :
       {"wall_area_mm2", "seen_area_mm2", "seen_percent", "frames", "patches", "options", "review"})
    EXPECT_TRUE(j.contains(key)) << key;
  const QJsonArray patches = j["patches"].toArray();
  ASSERT_EQ(patches.size(), static_cast<int>(f.result.patches.size()));
  const QJsonObject first = patches[0].toObject();
  EXPECT_TRUE(first.contains("area_mm2"));
  EXPECT_EQ(first["centroid_mm"].toArray().size(), 3);
  EXPECT_EQ(first["view"].toObject()["position_mm"].toArray().size(), 3);
  EXPECT_EQ(first["view"].toObject()["direction"].toArray().size(), 3);
  EXPECT_TRUE(patches.last().toObject()["view"].isNull());  // beyond maxPatchViews
  EXPECT_EQ(j["options"].toObject()["directions"].toString(), "forward");
  EXPECT_EQ(j["review"].toObject()["rounds"].toArray().size(), 1);
  EXPECT_FALSE(
      QJsonDocument::fromJson(QByteArray::fromStdString(coverageToJson(f.result, f.options)))
          .object()
          .contains("review"));

  const auto mesh = meshWithSeen(f.w.mesh, f.result.seen);
  vtkDataArray* seen = mesh->GetCellData()->GetArray("seen");
  ASSERT_NE(seen, nullptr);
  ASSERT_EQ(seen->GetNumberOfTuples(), f.w.mesh->GetNumberOfCells());
  for (vtkIdType c = 0; c < seen->GetNumberOfTuples(); ++c)
    ASSERT_EQ(seen->GetTuple1(c), f.result.seen[static_cast<std::size_t>(c)]);
  EXPECT_EQ(f.w.mesh->GetCellData()->GetArray("seen"), nullptr);  // the input is untouched
  EXPECT_THROW(meshWithSeen(f.w.mesh, std::vector<std::uint8_t>(5, 0)), Error);
}
