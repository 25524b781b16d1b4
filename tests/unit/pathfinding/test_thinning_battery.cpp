/// \file test_thinning_battery.cpp
/// Battery of synthetic shapes for the 3D thinnings (modules/pathfinding/logic): the reference
/// sequential thinning, the VirEn parallel thinning (default) and Ma-Sonka as published.
///
/// ThinningBattery: for every shape x thinning, the topology of the skeleton (26-components,
/// cavities, Euler characteristic) against the object's; asserted for reference and viren,
/// recorded (RecordProperty and one "ma-sonka <shape>: ..." line) for ma-sonka. For all three:
/// the skeleton lies inside the object and is thin (no 2x2x2 block of object voxels). End points:
/// a skeleton end point near each free tube end (reference and viren), exactly two on a straight
/// tube (viren; before pruning).
///
/// ThinningOrientation: a shape (helix, Y, random blobs, and the oblique tube, torus, trefoil and
/// 4-way bifurcation) is thinned as is and mirrored / axis-permuted, the transform is undone on
/// the second skeleton and the symmetric Hausdorff distance (voxels) between the two is asserted
/// <= 1.74 (sqrt(3), issue 4) for viren and printed for the others.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "viren/path/Neighbourhood.h"
#include "viren/path/ParallelThinning.h"
#include "viren/path/ReferenceThinning.h"
#include "viren/path/Topology.h"

using namespace viren;
using namespace viren::path;

namespace {

using P3 = std::array<double, 3>;

// ----- Grids and shapes ---------------------------------------------------------------------

struct VoxelGrid {
  Dims3 dims;
  std::vector<std::uint8_t> v;
  explicit VoxelGrid(Dims3 d) : dims(d), v(static_cast<std::size_t>(d[0] * d[1] * d[2]), 0) {}
  std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i + dims[0] * (j + dims[1] * k);
  }
  std::uint8_t& at(std::int64_t i, std::int64_t j, std::int64_t k) {
    return v[static_cast<std::size_t>(index(i, j, k))];
  }
  std::uint8_t get(std::int64_t i, std::int64_t j, std::int64_t k) const {
    if (i < 0 || j < 0 || k < 0 || i >= dims[0] || j >= dims[1] || k >= dims[2]) return 0;
    return v[static_cast<std::size_t>(index(i, j, k))];
  }
  /// Sets (or clears) every voxel whose centre satisfies `inside`.
  void fill(const std::function<bool(double, double, double)>& inside, std::uint8_t value = 1) {
    for (std::int64_t k = 0; k < dims[2]; ++k)
      for (std::int64_t j = 0; j < dims[1]; ++j)
        for (std::int64_t i = 0; i < dims[0]; ++i)
          if (inside(double(i), double(j), double(k))) at(i, j, k) = value;
  }
  /// Voxels within distance r of the segment a-b (a capsule).
  void capsule(const P3& a, const P3& b, double r) {
    const P3 d{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    std::int64_t lo[3], hi[3];
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::max<std::int64_t>(0, std::int64_t(std::floor(std::min(a[c], b[c]) - r)));
      hi[c] =
          std::min<std::int64_t>(dims[c] - 1, std::int64_t(std::ceil(std::max(a[c], b[c]) + r)));
    }
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
          const P3 q{i - a[0], j - a[1], k - a[2]};
          const double t =
              dd > 0 ? std::clamp((q[0] * d[0] + q[1] * d[1] + q[2] * d[2]) / dd, 0.0, 1.0) : 0.0;
          const double x = q[0] - t * d[0], y = q[1] - t * d[1], z = q[2] - t * d[2];
          if (x * x + y * y + z * z <= r * r) at(i, j, k) = 1;
        }
  }
  /// Union of capsules along a curve sampled at `samples` segments.
  void tube(const std::function<P3(double)>& curve, double t0, double t1, int samples, double r) {
    P3 prev = curve(t0);
    for (int s = 1; s <= samples; ++s) {
      const P3 c = curve(t0 + (t1 - t0) * s / samples);
      capsule(prev, c, r);
      prev = c;
    }
  }
  std::int64_t count() const {
    return std::count_if(v.begin(), v.end(), [](auto x) { return x; });
  }
};

/// The object topology a shape is built to have (checks the shape itself); -1 = not fixed.
struct ExpectedTopology {
  std::int64_t components = -1, cavities = -1, tunnels = -1;
};

struct Shape {
  Shape(std::string n, const Dims3& d) : name(std::move(n)), grid(d) {}
  std::string name;
  VoxelGrid grid;
  ExpectedTopology expected;
  std::vector<P3> tips;     ///< free tube ends: a skeleton end point is expected near each
  double tipTolerance = 0;  ///< voxels from a tip to the nearest end point
  int exactEndPoints = -1;  ///< viren must give exactly this many end points (-1 = no check)
};

/// Centre of a grid axis plus a small offset, so no shape is symmetric about a voxel plane.
double mid(std::int64_t n, double off = 0.3) { return (n - 1) / 2.0 + off; }

Shape straightTube() {
  Shape s("straight-tube", {32, 32, 64});
  const double cx = mid(32, 0.2), cy = mid(32, -0.1), r = 6;
  s.grid.fill([&](double x, double y, double z) {
    return z >= 4 && z <= 59 && (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r;
  });
  s.expected = {1, 0, 0};
  s.tips = {{cx, cy, 4}, {cx, cy, 59}};
  s.tipTolerance = r + 2;
  s.exactEndPoints = 2;
  return s;
}

Shape obliqueTube() {
  Shape s("oblique-tube", {80, 60, 44});
  const P3 a{8, 8, 8}, b{71.4, 51.2, 35.3};
  const double r = 4.5;
  s.grid.capsule(a, b, r);
  s.expected = {1, 0, 0};
  s.tips = {a, b};
  s.tipTolerance = r + 2;
  return s;
}

P3 helixPoint(double t) { return {27.8 + 16 * std::cos(t), 27.3 + 16 * std::sin(t), 6 + 3.2 * t}; }

Shape helixTube() {
  Shape s("helix-tube", {56, 56, 64});
  const double t1 = 5 * std::numbers::pi, r = 4;  // 2.5 turns, 20 voxels pitch
  s.grid.tube(helixPoint, 0, t1, 400, r);
  s.expected = {1, 0, 0};
  s.tips = {helixPoint(0), helixPoint(t1)};
  s.tipTolerance = r + 2;
  return s;
}

Shape torus() {
  Shape s("torus", {64, 64, 22});
  const double cx = mid(64, 0.2), cy = mid(64, 0.7), cz = mid(22, 0.1);
  s.grid.fill([&](double x, double y, double z) {
    const double q = std::hypot(x - cx, y - cy) - 20;
    return q * q + (z - cz) * (z - cz) <= 5.5 * 5.5;
  });
  s.expected = {1, 0, 1};
  return s;
}

Shape trefoilKnot() {
  // x = sin t + 2 sin 2t, y = cos t - 2 cos 2t, z = -sin 3t, scaled by 9: parts of the curve
  // that are not neighbours along it stay >= 10.9 voxels apart, so a radius 3.5 tube is a knotted
  // solid torus (one tunnel).
  Shape s("trefoil-knot", {64, 58, 28});
  auto c = [](double t) {
    return P3{32.2 + 9 * (std::sin(t) + 2 * std::sin(2 * t)),
              33.1 + 9 * (std::cos(t) - 2 * std::cos(2 * t)), 13.6 - 9 * std::sin(3 * t)};
  };
  s.grid.tube(c, 0, 2 * std::numbers::pi, 600, 3.5);
  s.expected = {1, 0, 1};
  return s;
}

Shape yBifurcation() {
  Shape s("y-bifurcation", {64, 44, 66});
  const P3 root{32.3, 21.6, 4}, fork{32.3, 21.6, 30}, left{9.5, 14.2, 60}, right{54.7, 29.4, 60.5};
  const double r = 4.5;
  s.grid.capsule(root, fork, r);
  s.grid.capsule(fork, left, r);
  s.grid.capsule(fork, right, r);
  s.expected = {1, 0, 0};
  s.tips = {root, left, right};
  s.tipTolerance = r + 2;
  return s;
}

Shape fourWayBifurcation() {
  // A trunk and three children meeting at one point: a junction of degree 4.
  Shape s("4-way-bifurcation", {72, 72, 62});
  const P3 root{36.2, 35.7, 4}, fork{36.2, 35.7, 28};
  const std::vector<P3> ends{{7.6, 36.4, 56}, {63.4, 22.1, 57}, {40.3, 66.2, 55.5}};
  const double r = 4.2;
  s.grid.capsule(root, fork, r);
  for (const P3& e : ends) s.grid.capsule(fork, e, r);
  s.expected = {1, 0, 0};
  s.tips = {root};
  s.tips.insert(s.tips.end(), ends.begin(), ends.end());
  s.tipTolerance = r + 2;
  return s;
}

/// Union of random balls with random voxels flipped (fixed seed): many components, small
/// cavities and handles.
Shape randomBlob(unsigned seed, bool noise) {
  Shape s("random-blob-" + std::to_string(seed) + (noise ? "-noise" : ""), {40, 40, 40});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(6, 33), rad(2.0, 6.5);
  for (int b = 0; b < 22; ++b) {
    const double cx = pos(rng), cy = pos(rng), cz = pos(rng), r = rad(rng);
    s.grid.fill([&](double x, double y, double z) {
      return (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz) <= r * r;
    });
  }
  if (noise)
    for (int n = 0; n < 700; ++n) s.grid.v[rng() % s.grid.v.size()] ^= 1;
  return s;
}

Shape hollowBall() {
  Shape s("hollow-ball", {44, 44, 44});
  const double c[3] = {mid(44, 0.2), mid(44, -0.2), mid(44, 0.0)};
  s.grid.fill([&](double x, double y, double z) {
    const double r2 = (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]);
    return r2 <= 18.0 * 18.0 && r2 > 10.0 * 10.0;
  });
  s.expected = {1, 1, 0};
  return s;
}

Shape blockWithTunnels() {
  // Two round holes along z and one square hole along y that crosses neither: three tunnels.
  Shape s("block-with-tunnels", {60, 44, 26});
  s.grid.fill([](double x, double y, double z) {
    return x >= 3 && x <= 56 && y >= 3 && y <= 40 && z >= 3 && z <= 22;
  });
  s.grid.fill([](double x, double y, double) { return std::hypot(x - 15.3, y - 14.6) <= 4.5; }, 0);
  s.grid.fill([](double x, double y, double) { return std::hypot(x - 42.2, y - 15.1) <= 5.5; }, 0);
  s.grid.fill([](double x, double, double z) { return x >= 24 && x <= 33 && z >= 9 && z <= 15; },
              0);
  s.expected = {1, 0, 3};
  return s;
}

Shape flatRibbon() {
  Shape s("ribbon-2-flat", {60, 30, 20});
  s.grid.fill([](double x, double y, double z) {
    return x >= 4 && x <= 55 && y >= 5 && y <= 24 && (z == 9 || z == 10);
  });
  s.expected = {1, 0, 0};
  return s;
}

Shape wavyRibbon() {
  // A two-voxel-thick sheet (in z) that undulates along x.
  Shape s("ribbon-2-wavy", {60, 30, 24});
  s.grid.fill([](double x, double y, double z) {
    const double z0 = std::round(11 + 4 * std::sin(x / 6.0));
    return x >= 4 && x <= 55 && y >= 5 && y <= 24 && (z == z0 || z == z0 + 1);
  });
  s.expected = {1, 0, 0};
  return s;
}

Shape bar2x2() {
  // Two voxels thick in y and z: must become a line with an end near each end of the bar.
  Shape s("bar-2x2", {60, 12, 12});
  s.grid.fill([](double x, double y, double z) {
    return x >= 4 && x <= 55 && (y == 5 || y == 6) && (z == 5 || z == 6);
  });
  s.expected = {1, 0, 0};
  s.tips = {{4, 5.5, 5.5}, {55, 5.5, 5.5}};
  s.tipTolerance = 2;
  return s;
}

Shape ribbonRing() {
  // A flat annulus two voxels thick: the loop must survive.
  Shape s("ribbon-2-ring", {44, 44, 12});
  const double cx = mid(44, 0.3), cy = mid(44, -0.4);
  s.grid.fill([&](double x, double y, double z) {
    const double r = std::hypot(x - cx, y - cy);
    return r >= 12 && r <= 17 && (z == 5 || z == 6);
  });
  s.expected = {1, 0, 1};
  return s;
}

Shape plate(int thickness) {
  Shape s("plate-" + std::to_string(thickness), {56, 48, 16});
  s.grid.fill([&](double x, double y, double z) {
    return x >= 4 && x <= 51 && y >= 4 && y <= 43 && z >= 6 && z < 6 + thickness;
  });
  s.expected = {1, 0, 0};
  return s;
}

Shape plateWithHole() {
  Shape s("plate-1-hole", {56, 48, 16});
  s.grid.fill([](double x, double y, double z) {
    return x >= 4 && x <= 51 && y >= 4 && y <= 43 && z == 7 && std::hypot(x - 27.4, y - 23.2) > 8;
  });
  s.expected = {1, 0, 1};
  return s;
}

const std::vector<Shape>& batteryShapes() {
  static const std::vector<Shape> shapes = [] {
    std::vector<Shape> v;
    v.push_back(straightTube());
    v.push_back(obliqueTube());
    v.push_back(helixTube());
    v.push_back(torus());
    v.push_back(trefoilKnot());
    v.push_back(yBifurcation());
    v.push_back(fourWayBifurcation());
    for (unsigned seed : {11u, 12u, 13u}) v.push_back(randomBlob(seed, true));
    v.push_back(hollowBall());
    v.push_back(blockWithTunnels());
    v.push_back(flatRibbon());
    v.push_back(wavyRibbon());
    v.push_back(bar2x2());
    v.push_back(ribbonRing());
    v.push_back(plate(1));
    v.push_back(plate(3));
    v.push_back(plateWithHole());
    return v;
  }();
  return shapes;
}

const Shape& findShape(const std::vector<Shape>& shapes, const std::string& name) {
  for (const Shape& s : shapes)
    if (s.name == name) return s;
  throw std::runtime_error("no shape " + name);
}

// ----- Thinnings ----------------------------------------------------------------------------

enum class Method { Reference, Viren, MaSonka };
const std::vector<Method> kMethods{Method::Reference, Method::Viren, Method::MaSonka};

const char* methodName(Method m) {
  switch (m) {
    case Method::Reference:
      return "reference";
    case Method::Viren:
      return thinningVariantName(ThinningVariant::Viren);
    case Method::MaSonka:
      return thinningVariantName(ThinningVariant::MaSonka);
  }
  return "?";
}
void PrintTo(Method m, std::ostream* os) { *os << methodName(m); }

VoxelGrid thin(const VoxelGrid& g, Method m) {
  VoxelGrid s = g;
  if (m == Method::Reference) {
    referenceThinning(s.v, s.dims);
  } else {
    ParallelThinningOptions o;
    o.variant = m == Method::Viren ? ThinningVariant::Viren : ThinningVariant::MaSonka;
    parallelThinning(s.v, s.dims, o);
  }
  return s;
}

// ----- Skeleton measures --------------------------------------------------------------------

struct SkeletonShape {
  std::vector<P3> endPoints;
  int blocks2x2x2 = 0;       ///< 2x2x2 cubes of object voxels (must be 0: thin)
  std::int64_t outside = 0;  ///< skeleton voxels that are not object voxels (must be 0)
  int simpleLeft = 0;        ///< simple non-end points left (reported)
};

SkeletonShape measure(const VoxelGrid& object, const VoxelGrid& s) {
  SkeletonShape r;
  for (std::int64_t k = 0; k < s.dims[2]; ++k)
    for (std::int64_t j = 0; j < s.dims[1]; ++j)
      for (std::int64_t i = 0; i < s.dims[0]; ++i) {
        if (!s.get(i, j, k)) continue;
        if (!object.get(i, j, k)) ++r.outside;
        const Mask27 m = packNeighbourhood(s.v.data(), s.dims, i, j, k);
        if (isEndPoint(m))
          r.endPoints.push_back({double(i), double(j), double(k)});
        else if (isSimplePoint(m))
          ++r.simpleLeft;
        if (s.get(i + 1, j, k) && s.get(i, j + 1, k) && s.get(i + 1, j + 1, k) &&
            s.get(i, j, k + 1) && s.get(i + 1, j, k + 1) && s.get(i, j + 1, k + 1) &&
            s.get(i + 1, j + 1, k + 1))
          ++r.blocks2x2x2;
      }
  return r;
}

double distance(const P3& a, const P3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

std::string topologyText(const TopologySummary& t) {
  std::ostringstream o;
  o << "b0=" << t.components << " b2=" << t.cavities << " chi=" << t.euler;
  return o.str();
}

std::string testName(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

}  // namespace

// ----- Topology, thinness, end points -------------------------------------------------------

class ThinningBattery : public ::testing::TestWithParam<std::tuple<std::string, Method>> {};

TEST_P(ThinningBattery, TopologyThinnessEndPoints) {
  const auto& [shapeName, method] = GetParam();
  const Shape& shape = findShape(batteryShapes(), shapeName);
  const VoxelGrid skel = thin(shape.grid, method);
  const TopologySummary o = analyseTopology(shape.grid.v.data(), shape.grid.dims);
  const TopologySummary k = analyseTopology(skel.v.data(), skel.dims);
  const SkeletonShape m = measure(shape.grid, skel);

  // The shape is what it claims to be.
  if (shape.expected.components >= 0) {
    EXPECT_EQ(o.components, shape.expected.components) << shape.name;
  }
  if (shape.expected.cavities >= 0) {
    EXPECT_EQ(o.cavities, shape.expected.cavities) << shape.name;
  }
  if (shape.expected.tunnels >= 0) {
    EXPECT_EQ(o.tunnels(), shape.expected.tunnels) << shape.name;
  }

  std::cout << "[ " << methodName(method) << " " << shape.name << " ] object " << o.voxels
            << " voxels " << topologyText(o) << " | skeleton " << k.voxels << " voxels "
            << topologyText(k) << " | end points " << m.endPoints.size() << ", simple left "
            << m.simpleLeft << ", 2x2x2 blocks " << m.blocks2x2x2 << "\n";

  // Topology.
  if (method == Method::MaSonka) {
    RecordProperty("object_b0", std::to_string(o.components));
    RecordProperty("object_b2", std::to_string(o.cavities));
    RecordProperty("object_chi", std::to_string(o.euler));
    RecordProperty("skeleton_b0", std::to_string(k.components));
    RecordProperty("skeleton_b2", std::to_string(k.cavities));
    RecordProperty("skeleton_chi", std::to_string(k.euler));
    RecordProperty("topology_preserved", o == k ? "yes" : "no");
    if (!(o == k))
      std::cout << "ma-sonka " << shape.name << ": object " << topologyText(o) << " skeleton "
                << topologyText(k) << "\n";
  } else {
    EXPECT_TRUE(o == k) << methodName(method) << " " << shape.name << ": object " << topologyText(o)
                        << " skeleton " << topologyText(k);
  }

  // Inside the object and thin, for every thinning.
  EXPECT_EQ(m.outside, 0);
  EXPECT_EQ(m.blocks2x2x2, 0) << methodName(method) << " " << shape.name;
  EXPECT_GT(k.voxels, 0);

  // End points near the free tube ends.
  int tipsMissed = 0;
  double worstTip = 0;
  for (const P3& tip : shape.tips) {
    double best = std::numeric_limits<double>::infinity();
    for (const P3& e : m.endPoints) best = std::min(best, distance(tip, e));
    worstTip = std::max(worstTip, best);
    if (best > shape.tipTolerance) ++tipsMissed;
  }
  RecordProperty("end_points", std::to_string(m.endPoints.size()));
  if (!shape.tips.empty()) {
    std::cout << "[ " << methodName(method) << " " << shape.name << " ] " << shape.tips.size()
              << " tube ends, farthest from an end point " << worstTip << " voxels (tolerance "
              << shape.tipTolerance << "), missed " << tipsMissed << "\n";
    RecordProperty("tips_missed", std::to_string(tipsMissed));
    if (method != Method::MaSonka) {
      EXPECT_EQ(tipsMissed, 0) << methodName(method) << " " << shape.name << ": a tube end has no "
                               << "skeleton end point within " << shape.tipTolerance << " voxels";
    }
  }
  if (shape.exactEndPoints >= 0 && method == Method::Viren) {
    EXPECT_EQ(static_cast<int>(m.endPoints.size()), shape.exactEndPoints)
        << "viren " << shape.name << " (before pruning)";
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, ThinningBattery,
                         ::testing::Combine(::testing::ValuesIn([] {
                                              std::vector<std::string> names;
                                              for (const Shape& s : batteryShapes())
                                                names.push_back(s.name);
                                              return names;
                                            }()),
                                            ::testing::ValuesIn(kMethods)),
                         [](const auto& info) {
                           return testName(std::get<0>(info.param) + "_" +
                                           methodName(std::get<1>(info.param)));
                         });

// ----- Orientation --------------------------------------------------------------------------

namespace {

/// A transform of the grid: mirror of axes and permutation. Voxel (i, j, k) of the original
/// goes to t[perm[c]] = (mirror[c] ? n[c] - 1 - x[c] : x[c]) of the transformed grid, c = 0..2.
struct Transform {
  std::string name;
  std::array<int, 3> perm;     ///< original axis c becomes axis perm[c]
  std::array<bool, 3> mirror;  ///< original axis c is mirrored
};

const std::vector<Transform> kTransforms{
    {"mirror-x", {0, 1, 2}, {true, false, false}},   {"mirror-z", {0, 1, 2}, {false, false, true}},
    {"swap-xy", {1, 0, 2}, {false, false, false}},   {"swap-yz", {0, 2, 1}, {false, false, false}},
    {"cycle-xyz", {1, 2, 0}, {false, false, false}},
};

VoxelGrid apply(const VoxelGrid& g, const Transform& t) {
  Dims3 d{};
  for (int c = 0; c < 3; ++c)
    d[static_cast<std::size_t>(t.perm[c])] = g.dims[static_cast<std::size_t>(c)];
  VoxelGrid out(d);
  for (std::int64_t k = 0; k < g.dims[2]; ++k)
    for (std::int64_t j = 0; j < g.dims[1]; ++j)
      for (std::int64_t i = 0; i < g.dims[0]; ++i) {
        if (!g.get(i, j, k)) continue;
        const std::int64_t x[3] = {i, j, k};
        std::int64_t y[3];
        for (int c = 0; c < 3; ++c)
          y[t.perm[c]] = t.mirror[c] ? g.dims[static_cast<std::size_t>(c)] - 1 - x[c] : x[c];
        out.at(y[0], y[1], y[2]) = 1;
      }
  return out;
}

/// Voxel coordinates of the transformed grid's object, mapped back to the original frame.
std::vector<P3> undo(const VoxelGrid& t, const Transform& tr, const Dims3& original) {
  std::vector<P3> pts;
  for (std::int64_t k = 0; k < t.dims[2]; ++k)
    for (std::int64_t j = 0; j < t.dims[1]; ++j)
      for (std::int64_t i = 0; i < t.dims[0]; ++i) {
        if (!t.get(i, j, k)) continue;
        const std::int64_t y[3] = {i, j, k};
        P3 x{};
        for (int c = 0; c < 3; ++c) {
          const std::int64_t v = y[tr.perm[c]];
          x[static_cast<std::size_t>(c)] =
              double(tr.mirror[c] ? original[static_cast<std::size_t>(c)] - 1 - v : v);
        }
        pts.push_back(x);
      }
  return pts;
}

std::vector<P3> points(const VoxelGrid& g) {
  std::vector<P3> pts;
  for (std::int64_t k = 0; k < g.dims[2]; ++k)
    for (std::int64_t j = 0; j < g.dims[1]; ++j)
      for (std::int64_t i = 0; i < g.dims[0]; ++i)
        if (g.get(i, j, k)) pts.push_back({double(i), double(j), double(k)});
  return pts;
}

/// max over a of min over b of |a - b| (brute force with early exit; skeletons are small), and
/// the point of `a` where it is reached.
double directedHausdorff(const std::vector<P3>& a, const std::vector<P3>& b, P3* where = nullptr) {
  if (a.empty()) return 0;
  if (b.empty()) return std::numeric_limits<double>::infinity();
  double worst2 = -1;
  for (const P3& p : a) {
    double best2 = std::numeric_limits<double>::infinity();
    for (const P3& q : b) {
      const double d2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                        (p[2] - q[2]) * (p[2] - q[2]);
      if (d2 < best2) {
        best2 = d2;
        if (best2 <= worst2) break;  // cannot raise the maximum
      }
    }
    if (best2 > worst2) {
      worst2 = best2;
      if (where) *where = p;
    }
  }
  return std::sqrt(worst2);
}

/// Symmetric Hausdorff distance; `where` = the voxel (of a or b) farthest from the other set.
double hausdorff(const std::vector<P3>& a, const std::vector<P3>& b, P3* where = nullptr) {
  P3 wa{}, wb{};
  const double ab = directedHausdorff(a, b, &wa), ba = directedHausdorff(b, a, &wb);
  if (where) *where = ab >= ba ? wa : wb;
  return std::max(ab, ba);
}

const std::vector<Shape>& orientationShapes() {
  static const std::vector<Shape> shapes = [] {
    std::vector<Shape> v;
    v.push_back(helixTube());
    v.push_back(yBifurcation());
    v.push_back(obliqueTube());
    v.push_back(torus());
    v.push_back(trefoilKnot());
    v.push_back(fourWayBifurcation());
    for (unsigned seed : {7u, 8u, 9u}) v.push_back(randomBlob(seed, false));
    return v;
  }();
  return shapes;
}

}  // namespace

class ThinningOrientation : public ::testing::TestWithParam<std::tuple<std::string, Method>> {};

TEST_P(ThinningOrientation, TransformedSkeletonsAgree) {
  const auto& [shapeName, method] = GetParam();
  const Shape& shape = findShape(orientationShapes(), shapeName);
  const std::vector<P3> base = points(thin(shape.grid, method));
  ASSERT_FALSE(base.empty());
  double worst = 0;
  for (const Transform& t : kTransforms) {
    const VoxelGrid moved = apply(shape.grid, t);
    ASSERT_EQ(moved.count(), shape.grid.count());
    const std::vector<P3> back = undo(thin(moved, method), t, shape.grid.dims);
    P3 at{};
    const double h = hausdorff(base, back, &at);
    worst = std::max(worst, h);
    std::cout << "orientation " << methodName(method) << " " << shape.name << " " << t.name
              << ": hausdorff " << h << " voxels at (" << at[0] << ", " << at[1] << ", " << at[2]
              << ") (" << base.size() << " / " << back.size() << " skeleton voxels)\n";
    RecordProperty("hausdorff_" + testName(t.name), std::to_string(h));
    if (method == Method::Viren) {
      EXPECT_LE(h, 1.74) << "viren " << shape.name << " " << t.name
                         << ": skeleton depends on the orientation";
    }
  }
  RecordProperty("hausdorff_max", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, ThinningOrientation,
    ::testing::Combine(::testing::Values("helix-tube", "y-bifurcation", "random-blob-7",
                                         "oblique-tube", "torus", "trefoil-knot",
                                         "4-way-bifurcation", "random-blob-8", "random-blob-9"),
                       ::testing::ValuesIn(kMethods)),
    [](const auto& info) {
      return testName(std::get<0>(info.param) + "_" + methodName(std::get<1>(info.param)));
    });
