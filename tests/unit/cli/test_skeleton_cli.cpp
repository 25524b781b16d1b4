// `viren-cli skeleton` as a user checks it: the written SKEL file is read back and its end points
// counted the way a user counts them (voxels with exactly one 26-neighbour), which must be the
// summary's end_points; pruning leaves no stubs where the wall has bumps; the object's loops stay
// closed unless --break-loops asks for them to be opened.
#include <gtest/gtest.h>

#include <QJsonDocument>
#include <QJsonObject>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "CliRunner.h"
#include "GridCurve.h"
#include "RawNrrd.h"
#include "TestData.h"
#include "viren/io/NrrdFormat.h"

namespace {
using viren::test::runCli;
using P3 = std::array<double, 3>;

QJsonObject json(const std::string& text) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
}

/// A 0/1 mask on an isotropic 1 mm grid (identity direction), in index coordinates.
struct Mask : viren::test::TestGrid {
  std::vector<unsigned char> v;
  Mask(int x, int y, int z) {
    nx = x, ny = y, nz = z;
    v.assign(static_cast<std::size_t>(nx) * ny * nz, 0);
  }
  /// Every voxel within r of the point.
  void ball(const P3& c, double r) {
    for (int k = std::max(0, int(c[2] - r - 1)); k <= std::min(nz - 1, int(c[2] + r + 1)); ++k)
      for (int j = std::max(0, int(c[1] - r - 1)); j <= std::min(ny - 1, int(c[1] + r + 1)); ++j)
        for (int i = std::max(0, int(c[0] - r - 1)); i <= std::min(nx - 1, int(c[0] + r + 1));
             ++i) {
          const double dx = i - c[0], dy = j - c[1], dz = k - c[2];
          if (dx * dx + dy * dy + dz * dz <= r * r)
            v[i + nx * (j + static_cast<std::size_t>(ny) * k)] = 1;
        }
  }
  /// Union of balls of radius r along a curve sampled finely (t in [t0, t1]).
  void tube(const std::function<P3(double)>& c, double t0, double t1, int samples, double r) {
    for (int s = 0; s <= samples; ++s) ball(c(t0 + (t1 - t0) * s / samples), r);
  }
};

/// The written skeleton as a user counts it (GridCurve.h).
using Written = viren::test::GridCurveCounts;

Written readSkeleton(const std::string& path) {
  const viren::Volume vol = viren::io::NrrdReader().read(path, viren::nullProgress().range());
  return viren::test::countGridCurve(vol.dataAs<std::uint8_t>(), vol.geometry().dimensions);
}

/// A helical tube (radius 16 mm, pitch 20 mm, 2.5 turns, tube radius 4 mm) with 40 balls of
/// radius 3 mm centred 4.5 mm off its axis: bumps on the wall, each a short spur of the thinning
/// for pruning to remove.
Mask bumpyHelix() {
  Mask m(60, 60, 70);
  const double pi = std::acos(-1.0), t1 = 5 * pi, pitch = 20 / (2 * pi);
  auto centre = [&](double t) {
    return P3{30 + 16 * std::cos(t), 30 + 16 * std::sin(t), 8 + pitch * t};
  };
  m.tube(centre, 0, t1, 6000, 4.0);
  const int bumps = 40;
  for (int b = 0; b < bumps; ++b) {
    const double t = t1 * (0.05 + 0.9 * (b + 0.5) / bumps);  // away from the tube's ends
    const P3 c = centre(t);
    // Two unit normals of the tangent (-16 sin t, 16 cos t, pitch): radial, tangent x radial.
    const double tl = std::hypot(16.0, pitch);
    const P3 n1{std::cos(t), std::sin(t), 0};
    const P3 n2{-pitch * std::sin(t) / tl, pitch * std::cos(t) / tl, -16 / tl};
    const double a = 2.4 * b;  // the bumps' azimuths turn round the tube's axis
    P3 p;
    for (int k = 0; k < 3; ++k) p[k] = c[k] + 4.5 * (std::cos(a) * n1[k] + std::sin(a) * n2[k]);
    m.ball(p, 3.0);
  }
  return m;
}

/// A solid torus: ring radius 14 mm, tube radius 4.5 mm.
Mask torus() {
  Mask m(44, 44, 16);
  m.tube(
      [](double t) {
        return P3{22 + 14 * std::cos(t), 22 + 14 * std::sin(t), 8};
      },
      0, 2 * std::acos(-1.0), 2000, 4.5);
  return m;
}

/// A Y: a stem and two arms from one fork, tube radius 4 mm.
Mask yBifurcation() {
  Mask m(50, 30, 64);
  auto seg = [&](P3 a, P3 b) {
    m.tube(
        [=](double t) {
          return P3{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
        },
        0, 1, 400, 4.0);
  };
  seg({25, 15, 4}, {25, 15, 30});
  seg({25, 15, 30}, {10, 15, 58});
  seg({25, 15, 30}, {40, 15, 58});
  return m;
}

class SkeletonCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = viren::test::scratchDir("cli_skeleton"); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  /// Runs `skeleton` on the mask; returns the summary and what the written file shows.
  std::pair<QJsonObject, Written> skeleton(const Mask& m, const std::string& name,
                                           const std::string& extra = "") {
    const std::string in = file(name + "_mask.nrrd"), out = file(name + "_skel.nrrd");
    viren::test::writeRawNrrdU8(in, m, m.v);
    const auto r = runCli("skeleton " + in + extra + " -o " + out);
    EXPECT_EQ(r.code, 0) << r.err;
    const Written w = readSkeleton(out);
    std::printf("[ %s%s ] summary %s file: %lld voxels, %d with one neighbour, %d components\n",
                name.c_str(), extra.c_str(), r.out.c_str(), static_cast<long long>(w.voxels),
                w.oneNeighbour, w.components);
    return {json(r.out), w};
  }
  std::filesystem::path dir_;
};

}  // namespace

TEST_F(SkeletonCli, BumpyHelixFileAndSummaryHaveTheTwoEndsOnly) {
  const auto [summary, w] = skeleton(bumpyHelix(), "bumpy_helix");
  EXPECT_EQ(w.oneNeighbour, 2);  // the tube's two ends; no stub where a bump was pruned
  EXPECT_EQ(summary["end_points"].toInt(), w.oneNeighbour);
  EXPECT_EQ(w.components, 1);
  EXPECT_EQ(summary["skeleton_voxels"].toInt(), w.voxels);
}

TEST_F(SkeletonCli, TorusStaysAClosedRingUnlessLoopsAreBroken) {
  {
    const auto [summary, w] = skeleton(torus(), "torus");
    // One component without any voxel of one or no neighbour: not a tree, so it has a cycle,
    // the torus' ring.
    EXPECT_EQ(w.oneNeighbour, 0);
    EXPECT_EQ(w.isolated, 0);
    EXPECT_EQ(w.components, 1);
    EXPECT_GT(w.voxels, 50);
    EXPECT_EQ(summary["end_points"].toInt(), 0);
    EXPECT_EQ(summary["junctions"].toInt(), 0);
  }
  {
    const auto [summary, w] = skeleton(torus(), "torus", " --break-loops");
    EXPECT_EQ(w.oneNeighbour, 2);  // an open curve
    EXPECT_EQ(summary["end_points"].toInt(), 2);
    EXPECT_EQ(w.components, 1);
    EXPECT_GT(w.voxels, 50);
  }
}

TEST_F(SkeletonCli, YBifurcationKeepsItsThreeEnds) {
  const auto [summary, w] = skeleton(yBifurcation(), "y");
  EXPECT_EQ(w.oneNeighbour, 3);
  EXPECT_EQ(summary["end_points"].toInt(), 3);
  EXPECT_EQ(summary["junctions"].toInt(), 1);
  EXPECT_EQ(w.components, 1);
}

TEST_F(SkeletonCli, BreakLoopsNeedsPruning) {
  const Mask m = torus();
  const std::string in = file("t_mask.nrrd");
  viren::test::writeRawNrrdU8(in, m, m.v);
  const auto r = runCli("skeleton " + in + " --no-prune --break-loops -o " + file("t.nrrd"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--break-loops"), std::string::npos) << r.err;
}
