// Tests of the Ma-Sonka deletion templates and the fully parallel thinning (ma-sonka and viren
// variants), modules/pathfinding/logic/ParallelThinning.h. The shape battery, the orientation
// and the ma-sonka failure report are in test_thinning_battery.cpp.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "ShapeGrid.h"
#include "viren/core/Error.h"
#include "viren/path/ParallelThinning.h"
#include "viren/path/ThinningTemplates.h"

using namespace viren;
using namespace viren::path;
using namespace viren::path::test;

namespace {

Grid thinP(const Grid& g, ThinningVariant v, ParallelThinningStats* stats = nullptr) {
  Grid s = g;
  ParallelThinningOptions o;
  o.variant = v;
  const ParallelThinningStats st = parallelThinning(s.v, s.dims, o);
  if (stats) *stats = st;
  return s;
}

void report(const char* name, ThinningVariant v, const Grid& g, const Grid& s,
            const ParallelThinningStats& st) {
  const auto o = topo(g), k = topo(s);
  const CurveShape c = curveShape(s);
  std::printf(
      "[ %s / %s ] object %lld vox b0=%lld b2=%lld chi=%lld | skeleton %lld vox b0=%lld "
      "b2=%lld chi=%lld | ends %d maxnb %d simple-left %d blocks %d | it %d A%lld B%lld "
      "C%lld D%lld guard %lld\n",
      name, thinningVariantName(v), (long long)o.voxels, (long long)o.components,
      (long long)o.cavities, (long long)o.euler, (long long)k.voxels, (long long)k.components,
      (long long)k.cavities, (long long)k.euler, c.endPoints, c.maxNeighbours, c.deletable,
      c.blocks2x2x2, st.iterations, (long long)st.deletedByClass[0],
      (long long)st.deletedByClass[1], (long long)st.deletedByClass[2],
      (long long)st.deletedByClass[3], (long long)st.keptByTopologyGuard);
}

Grid obliqueTube() {
  Grid g({44, 34, 24});
  g.stampTube(
      [](double t) {
        return std::array<double, 3>{6 + 30 * t, 6 + 20 * t, 6 + 10 * t};
      },
      0, 1, 400, 3.5);
  return g;
}

Grid helixTube() {
  Grid g({40, 40, 56});
  g.stampTube(
      [](double t) {
        return std::array<double, 3>{19.5 + 11 * std::cos(t), 19.5 + 11 * std::sin(t),
                                     6 + 44 * t / (5 * std::numbers::pi)};
      },
      0, 5 * std::numbers::pi, 2000, 3.6);
  return g;
}

Grid torus() {
  Grid g({44, 44, 16});
  g.fill([](double x, double y, double z) {
    const double r = std::hypot(x - 21.5, y - 21.5) - 14;
    return r * r + (z - 7.5) * (z - 7.5) <= 4.5 * 4.5;
  });
  return g;
}

}  // namespace

TEST(ThinningTemplates, ThirtyEightTemplatesInFourClasses) {
  const auto& t = thinningTemplates();
  ASSERT_EQ(t.size(), 38u);
  int count[4] = {0, 0, 0, 0};
  for (const auto& x : t) {
    ++count[static_cast<int>(x.cls)];
    EXPECT_TRUE(x.object & kCentreMask);
    EXPECT_EQ(x.object & x.background, 0u);
  }
  EXPECT_EQ(count[0], 6);
  EXPECT_EQ(count[1], 12);
  EXPECT_EQ(count[2], 8);
  EXPECT_EQ(count[3], 12);
}

// Classes A, B and C delete without a simple-point test: every neighbourhood they match must be
// simple. Checked exhaustively over the template's don't-care points.
TEST(ThinningTemplates, ClassesABCMatchOnlySimplePoints) {
  std::int64_t checked = 0;
  for (const auto& t : thinningTemplates()) {
    if (t.needsSimpleTest()) continue;
    const Mask27 free = kAll27 & ~(t.object | t.background);
    const int n = std::popcount(free);
    ASSERT_LE(n, 20);
    for (std::uint32_t s = 0; s < (1u << n); ++s) {
      Mask27 m = t.object, rest = free;
      for (int b = 0; rest; ++b) {
        const int bit = std::countr_zero(rest);
        rest &= rest - 1;
        if ((s >> b) & 1u) m |= Mask27{1} << bit;
      }
      ASSERT_TRUE(t.matches(m));
      ASSERT_TRUE(isSimplePoint(m)) << "class " << static_cast<int>(t.cls) << " mask " << m;
      ++checked;
    }
  }
  std::printf("checked %lld matched neighbourhoods of classes A-C: all simple\n",
              (long long)checked);
  EXPECT_GT(checked, 6 * 65536);
}

TEST(ParallelThinning, VariantNames) {
  EXPECT_EQ(parseThinningVariant("viren"), ThinningVariant::Viren);
  EXPECT_EQ(parseThinningVariant("ma-sonka"), ThinningVariant::MaSonka);
  EXPECT_STREQ(thinningVariantName(ThinningVariant::MaSonka), "ma-sonka");
  EXPECT_THROW(parseThinningVariant("palagyi"), Error);
}

TEST(ParallelThinning, StraightCylinderGivesItsAxis) {
  const int L = 40;
  Grid g({16, 16, L + 4});
  g.fill([&](double x, double y, double z) {
    return z >= 2 && z < 2 + L && (x - 7.5) * (x - 7.5) + (y - 7.5) * (y - 7.5) <= 4.2 * 4.2;
  });
  for (ThinningVariant v : {ThinningVariant::Viren, ThinningVariant::MaSonka}) {
    ParallelThinningStats st;
    const Grid s = thinP(g, v, &st);
    report("cylinder", v, g, s, st);
    const CurveShape c = curveShape(s);
    EXPECT_EQ(topo(s).components, 1);
    EXPECT_EQ(c.endPoints, 2);
    EXPECT_LE(c.maxNeighbours, 2);
    EXPECT_EQ(c.blocks2x2x2, 0);
    // Centred: every skeleton voxel within one voxel of the axis (7.5, 7.5).
    for (std::int64_t k = 0; k < g.dims[2]; ++k)
      for (std::int64_t j = 0; j < g.dims[1]; ++j)
        for (std::int64_t i = 0; i < g.dims[0]; ++i)
          if (s.at(i, j, k)) {
            EXPECT_LE(std::hypot(i - 7.5, j - 7.5), 1.0);
          }
  }
}

TEST(ParallelThinning, VirenKeepsTopologyOfTubesAndLoops) {
  struct Case {
    const char* name;
    Grid g;
  };
  Case cases[] = {{"oblique tube", obliqueTube()}, {"helix", helixTube()}, {"torus", torus()}};
  for (auto& c : cases) {
    for (ThinningVariant v : {ThinningVariant::Viren, ThinningVariant::MaSonka}) {
      ParallelThinningStats st;
      const Grid s = thinP(c.g, v, &st);
      report(c.name, v, c.g, s, st);
      if (v == ThinningVariant::Viren) {
        EXPECT_EQ(topo(s), topo(c.g)) << c.name;
        const CurveShape cs = curveShape(s);
        EXPECT_EQ(cs.blocks2x2x2, 0) << c.name;
        for (std::size_t p = 0; p < s.v.size(); ++p) ASSERT_TRUE(!s.v[p] || c.g.v[p]);
      }
    }
  }
}

TEST(ParallelThinning, VolumeInterfaceKeepsGeometryAndCancels) {
  ImageGeometry geo;
  geo.dimensions = {16, 16, 30};
  geo.spacing = {0.7, 0.7, 1.3};
  geo.origin = {-10, 20, 5};
  Volume mask(geo, ScalarType::UInt8);
  auto* p = mask.dataAs<std::uint8_t>();
  for (int k = 2; k < 28; ++k)
    for (int j = 4; j < 12; ++j)
      for (int i = 4; i < 12; ++i) p[i + 16 * (j + 16 * k)] = 1;
  ParallelThinningStats st;
  const Volume s = parallelThinning(mask, {}, nullProgress().range(), &st);
  EXPECT_EQ(s.geometry().spacing, geo.spacing);
  EXPECT_EQ(s.geometry().origin, geo.origin);
  // An 8 x 8 x 26 bar: its axis and short branches towards the corners of its end faces.
  EXPECT_GE(st.skeletonVoxels, 20);
  EXPECT_LT(st.skeletonVoxels, st.objectVoxels / 20);

  Progress prog;
  prog.cancel();
  EXPECT_THROW(parallelThinning(mask, {}, prog.range()), Canceled);
  Volume wrong(geo, ScalarType::Int16);
  EXPECT_THROW(parallelThinning(wrong), Error);
}
