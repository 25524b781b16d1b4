// Enhancement filters: noise reduction with edges kept, exact medians, millimetre sigmas on
// anisotropic grids, geometry and type kept, parameter checks, cancel and the slice preview.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <limits>
#include <set>
#include <thread>
#include <type_traits>

#include "EnhanceTestUtil.h"
#include "viren/core/Error.h"
#include "viren/enhance/Filters.h"

using namespace viren;
using namespace viren::test;
namespace en = viren::enhance;

namespace {

std::vector<std::string> allFilterNames() {
  std::vector<std::string> names;
  for (const auto& s : en::filterSpecs()) names.push_back(s.name);
  return names;
}

/// Parameters that keep each filter quick on test volumes.
en::FilterParams quickParams(const std::string& name) {
  if (name == "diffusion3d") return {{"iterations", 3}};
  if (name == "nlmeans") return {{"search_size", 11}};
  return {};
}

/// Brute-force median with replicated borders over a (2r+1) x (2r+1) x (2rz+1) window.
Volume bruteMedian(const Volume& in, int r, int rz) {
  Volume out(in.geometry(), ScalarType::Float64);
  const auto& d = in.geometry().dimensions;
  auto cl = [](std::int64_t i, std::int64_t n) { return std::clamp<std::int64_t>(i, 0, n - 1); };
  std::vector<double> w;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        w.clear();
        for (int c = -rz; c <= rz; ++c)
          for (int b = -r; b <= r; ++b)
            for (int a = -r; a <= r; ++a)
              w.push_back(in.valueAt(cl(i + a, d[0]), cl(j + b, d[1]), cl(k + c, d[2])));
        std::nth_element(w.begin(), w.begin() + w.size() / 2, w.end());
        out.dataAs<double>()[i + d[0] * (j + d[1] * k)] = w[w.size() / 2];
      }
  return out;
}

/// Largest absolute voxel difference of two volumes of the same grid.
double maxAbsDiff(const Volume& a, const Volume& b) {
  const auto& d = a.geometry().dimensions;
  double m = 0;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        m = std::max(m, std::abs(a.valueAt(i, j, k) - b.valueAt(i, j, k)));
  return m;
}

/// Profile of a volume along one grid axis through voxel `at`, positions in mm.
void profile(const Volume& v, int axis, Index3 at, std::vector<double>& pos,
             std::vector<double>& val) {
  pos.clear();
  val.clear();
  for (std::int64_t t = 0; t < v.geometry().dimensions[axis]; ++t) {
    Index3 p = at;
    p[axis] = t;
    pos.push_back(t * v.geometry().spacing[axis]);
    val.push_back(v.valueAt(p[0], p[1], p[2]));
  }
}

}  // namespace

TEST(EnhanceSpecs, EveryFilterIsDescribedWithValidDefaults) {
  const std::set<std::string> expected{"median", "gaussian",   "bilateral", "nlmeans",
                                       "clahe",  "gaussian3d", "median3d",  "diffusion3d"};
  const auto names = allFilterNames();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()), expected);
  EXPECT_EQ(names.size(), expected.size());
  for (const auto& s : en::filterSpecs()) {
    EXPECT_FALSE(s.title.empty());
    EXPECT_FALSE(s.help.empty());
    EXPECT_FALSE(s.params.empty()) << s.name;
    for (const auto& p : s.params) {
      EXPECT_LE(p.min, p.value) << s.name << "." << p.name;
      EXPECT_LE(p.value, p.max) << s.name << "." << p.name;
      EXPECT_FALSE(p.help.empty());
    }
    EXPECT_NO_THROW(en::resolveParams(s.name, {})) << s.name;
  }
  EXPECT_TRUE(en::filterSpec("median").perSlice);
  EXPECT_FALSE(en::filterSpec("diffusion3d").perSlice);
}

TEST(EnhanceParams, UnknownFilterParameterAndRangeAreRefusedWithTheValidOnes) {
  const Volume v =
      makeVolume({8, 8, 3}, {1, 1, 1}, ScalarType::Int16, [](auto, auto, auto) { return 0.0; });
  auto message = [&](const std::string& name, const en::FilterParams& p) -> std::string {
    try {
      en::applyFilter(v, name, p);
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  std::string m = message("sharpen", {});
  EXPECT_NE(m.find("unknown filter 'sharpen'"), std::string::npos) << m;
  for (const auto& n : allFilterNames()) EXPECT_NE(m.find(n), std::string::npos) << m;
  m = message("median", {{"sigma_mm", 1}});
  EXPECT_NE(m.find("unknown parameter 'sigma_mm'"), std::string::npos) << m;
  EXPECT_NE(m.find("radius"), std::string::npos) << m;
  m = message("median", {{"radius", 11}});
  EXPECT_NE(m.find("1..10"), std::string::npos) << m;
  m = message("median", {{"radius", 1.5}});
  EXPECT_NE(m.find("whole number"), std::string::npos) << m;
  m = message("nlmeans", {{"template_size", 8}});
  EXPECT_NE(m.find("odd"), std::string::npos) << m;
  m = message("gaussian3d", {{"sigma_mm", -1}});
  EXPECT_NE(m.find("0.1..10"), std::string::npos) << m;
  m = message("bilateral", {{"sigma_hu", std::nan("")}});
  EXPECT_NE(m.find("sigma_hu"), std::string::npos) << m;
  // The stable time step depends on the spacing: 1 mm isotropic gives 1/6 mm^2.
  EXPECT_NEAR(en::diffusionStableTimeStep(v.geometry()), 1.0 / 6, 1e-12);
  m = message("diffusion3d", {{"time_step", 0.2}});
  EXPECT_NE(m.find("stable"), std::string::npos) << m;
  EXPECT_NO_THROW(en::applyFilter(v, "diffusion3d", {{"time_step", 1.0 / 6}, {"iterations", 1}}));
  EXPECT_THROW(en::applyFilters(v, {}), Error);
}

TEST(EnhanceParams, ParseAndDescribeFilterSteps) {
  en::FilterStep s = en::parseFilterStep("gaussian3d:sigma_mm=2.5");
  EXPECT_EQ(s.name, "gaussian3d");
  EXPECT_EQ(s.params, (en::FilterParams{{"sigma_mm", 2.5}}));
  s = en::parseFilterStep(" nlmeans : h=12 , search_size=15 ");
  EXPECT_EQ(s.name, "nlmeans");
  EXPECT_EQ(s.params, (en::FilterParams{{"h", 12}, {"search_size", 15}}));
  EXPECT_EQ(en::parseFilterStep("median").params.size(), 0u);
  EXPECT_EQ(en::describeStep(en::parseFilterStep("median")), "median radius=1");
  EXPECT_EQ(en::describeStep(s), "nlmeans h=12 template_size=7 search_size=15");
  for (const char* bad : {"", ":radius=1", "median:", "median:radius", "median:radius=abc",
                          "median:radius=1,radius=2", "median:=3", "blur:sigma=1",
                          "median:radius=0", "median:size=3"})
    EXPECT_THROW(en::parseFilterStep(bad), Error) << bad;
}

TEST(EnhanceNoise, EveryDenoisingFilterReducesNoiseAndKeepsTheContrast) {
  const Volume head = noisyHead();
  const Stats brain0 = statsInBox(head, kBrainLo, kBrainHi);
  const Stats sinus0 = statsInBox(head, kSinusLo, kSinusHi);
  ASSERT_GT(brain0.count, 1000);
  ASSERT_GT(sinus0.count, 100);
  ASSERT_NEAR(brain0.sd, 20, 1.5);
  ASSERT_NEAR(brain0.mean, 30, 1.5);
  ASSERT_NEAR(sinus0.mean, -1000, 3);
  for (const std::string name :
       {"median", "gaussian", "bilateral", "nlmeans", "gaussian3d", "median3d", "diffusion3d"}) {
    const Volume out = en::applyFilter(head, name, {});
    const Stats brain = statsInBox(out, kBrainLo, kBrainHi);
    const Stats sinus = statsInBox(out, kSinusLo, kSinusHi);
    EXPECT_LT(brain.sd, 0.6 * brain0.sd) << name;
    EXPECT_NEAR(brain.mean, brain0.mean, 2.5) << name;
    // The air-tissue contrast stays: the sinus is still air.
    EXPECT_NEAR(sinus.mean, sinus0.mean, 10) << name;
    std::cout << name << ": brain sd " << brain0.sd << " -> " << brain.sd << " HU\n";
  }
}

TEST(EnhanceNoise, EdgePreservingFiltersKeepAStepSharpGaussianWidensIt) {
  // A noisy 0 | 1000 HU step along x between voxels 23 and 24 (1 mm voxels).
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 20);
  const Volume step =
      makeVolume({48, 24, 9}, {1, 1, 1}, ScalarType::Int16,
                 [&](std::int64_t i, auto, auto) { return (i >= 24 ? 1000.0 : 0.0) + noise(rng); });
  auto width = [](const Volume& v) {
    // 10-90 % width of the mean profile over the central rows.
    std::vector<double> pos, mean(48, 0.0), val;
    for (std::int64_t k = 2; k < 7; ++k)
      for (std::int64_t j = 4; j < 20; ++j) {
        profile(v, 0, {0, j, k}, pos, val);
        for (int i = 0; i < 48; ++i) mean[i] += val[i] / 80;
      }
    return riseWidth(pos, mean);
  };
  EXPECT_LT(width(step), 1.0);
  for (const std::string name : {"median", "bilateral", "nlmeans", "median3d", "diffusion3d"}) {
    const double w = width(en::applyFilter(step, name, {}));
    EXPECT_LT(w, 1.3) << name;
  }
  // Gaussian sigma 2 mm: 10-90 % = 2.563 sigma.
  EXPECT_NEAR(width(en::applyFilter(step, "gaussian", {{"sigma_mm", 2}})), 2.563 * 2, 0.3);
  EXPECT_NEAR(width(en::applyFilter(step, "gaussian3d", {{"sigma_mm", 2}})), 2.563 * 2, 0.3);
}

TEST(EnhanceGaussian, Sigma3dIsInMillimetresAlongAnisotropicAxes) {
  // 0.5 x 0.5 x 2 mm voxels: sigma 3 mm is 6 voxels along x but 1.5 along z.
  const Vec3 sp{0.5, 0.5, 2.0};
  const Volume alongX = makeVolume({160, 3, 40}, sp, ScalarType::Int16,
                                   [](auto i, auto, auto) { return i >= 80 ? 1000.0 : 0.0; });
  const Volume alongZ = makeVolume({160, 3, 40}, sp, ScalarType::Int16,
                                   [](auto, auto, auto k) { return k >= 20 ? 1000.0 : 0.0; });
  std::vector<double> pos, val;
  double wx[2], wz[2];
  const double sigmas[2] = {3.0, 6.0};
  for (int s = 0; s < 2; ++s) {
    const en::FilterParams p{{"sigma_mm", sigmas[s]}};
    profile(en::applyFilter(alongX, "gaussian3d", p), 0, {0, 1, 20}, pos, val);
    wx[s] = riseWidth(pos, val);
    profile(en::applyFilter(alongZ, "gaussian3d", p), 2, {80, 1, 0}, pos, val);
    wz[s] = riseWidth(pos, val);
    // 10-90 % of a Gaussian-blurred step is 2.563 sigma; sampling every 2 mm along z adds up
    // to 4 % to the interpolated width.
    const double expected = 2.5631 * sigmas[s];
    EXPECT_NEAR(wx[s], expected, 0.02 * expected) << "sigma " << sigmas[s];
    EXPECT_NEAR(wz[s], expected, 0.05 * expected) << "sigma " << sigmas[s];
  }
  // The width doubles with sigma, and is the same in mm along x and z.
  EXPECT_NEAR(wx[1] / wx[0], 2.0, 0.04);
  EXPECT_NEAR(wz[1] / wz[0], 2.0, 0.1);
  EXPECT_NEAR(wz[0] / wx[0], 1.0, 0.05);
  EXPECT_NEAR(wz[1] / wx[1], 1.0, 0.05);
}

TEST(EnhanceGaussian, PerSliceSigmaIsInMillimetresAndStaysInTheSlice) {
  const Vec3 sp{0.5, 1.0, 3.0};
  const Volume alongX = makeVolume({60, 30, 6}, sp, ScalarType::Int16,
                                   [](auto i, auto, auto) { return i >= 30 ? 1000.0 : 0.0; });
  const Volume alongY = makeVolume({60, 30, 6}, sp, ScalarType::Int16,
                                   [](auto, auto j, auto) { return j >= 15 ? 1000.0 : 0.0; });
  const Volume alongZ = makeVolume({60, 30, 6}, sp, ScalarType::Int16,
                                   [](auto, auto, auto k) { return k >= 3 ? 1000.0 : 0.0; });
  const en::FilterParams p{{"sigma_mm", 2.0}};
  std::vector<double> pos, val;
  profile(en::applyFilter(alongX, "gaussian", p), 0, {0, 15, 2}, pos, val);
  const double wx = riseWidth(pos, val);
  profile(en::applyFilter(alongY, "gaussian", p), 1, {30, 0, 2}, pos, val);
  const double wy = riseWidth(pos, val);
  EXPECT_NEAR(wx, 2.5631 * 2, 0.15);
  EXPECT_NEAR(wy, 2.5631 * 2, 0.3);
  // No smoothing across slices: a step between slices stays exactly as it was.
  EXPECT_EQ(maxAbsDiff(en::applyFilter(alongZ, "gaussian", p), alongZ), 0.0);
}

TEST(EnhanceMedian, RemovesSaltAndPepper) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const Volume v =
      makeVolume({64, 64, 10}, {0.8, 0.8, 1.5}, ScalarType::Int16, [&](auto, auto, auto) {
        const double r = u(rng);
        return r < 0.025 ? 3000.0 : (r < 0.05 ? -1024.0 : 40.0);
      });
  auto fractionOff = [](const Volume& x) {
    const std::int64_t n = x.geometry().voxelCount();
    std::int64_t off = 0;
    for (std::int64_t i = 0; i < n; ++i) off += x.dataAs<std::int16_t>()[i] != 40;
    return static_cast<double>(off) / n;
  };
  EXPECT_GT(fractionOff(v), 0.04);
  for (const std::string name : {"median", "median3d"}) {
    const Volume out = en::applyFilter(v, name, {});
    EXPECT_LT(fractionOff(out), 0.001) << name;
  }
  EXPECT_EQ(fractionOff(en::applyFilter(v, "median", {{"radius", 3}})), 0.0);
}

TEST(EnhanceMedian, ExactForAnyRadiusTypeAndRange) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> wide(-3000, 3000);
  std::uniform_real_distribution<double> real(-5, 5);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::array<std::int64_t, 3> dims{23, 17, 5};
  const Volume i16 =
      makeVolume(dims, {1, 1, 1}, ScalarType::Int16, [&](auto, auto, auto) { return wide(rng); });
  const Volume f32 =
      makeVolume(dims, {1, 1, 1}, ScalarType::Float32, [&](auto, auto, auto) { return real(rng); });
  const Volume u8 =
      makeVolume(dims, {1, 1, 1}, ScalarType::UInt8, [&](auto, auto, auto) { return byte(rng); });
  const Volume i32 = makeVolume(dims, {1, 1, 1}, ScalarType::Int32,
                                [&](auto, auto, auto) { return wide(rng) * 1000; });
  for (const Volume* v : {&i16, &f32, &u8, &i32}) {
    const std::string type = scalarTypeName(v->scalarType());
    for (int r : {1, 2, 3, 4})  // 1, 2: OpenCV's medianBlur; 3, 4: histogram or selection
      EXPECT_EQ(maxAbsDiff(en::applyFilter(*v, "median", {{"radius", r}}), bruteMedian(*v, r, 0)),
                0.0)
          << type << " radius " << r;
    for (int r : {1, 2})
      EXPECT_EQ(maxAbsDiff(en::applyFilter(*v, "median3d", {{"radius", r}}), bruteMedian(*v, r, r)),
                0.0)
          << type << " 3D radius " << r;
  }
}

TEST(EnhanceVolume, GeometryTypeAndMetadataAreKept) {
  PhantomOptions o;
  o.kind = "tube";
  o.dimensions = {26, 21, 9};
  o.spacing = {0.7, 0.8, 1.25};
  o.oblique = true;
  const Volume tube = makePhantom(o);
  for (ScalarType t : {ScalarType::Int16, ScalarType::UInt8, ScalarType::UInt16, ScalarType::Int32,
                       ScalarType::Float32, ScalarType::Float64}) {
    const Volume v = t == ScalarType::Int16 ? tube : convertVolume(tube, t);
    ASSERT_EQ(v.scalarType(), t);
    for (const auto& name : allFilterNames()) {
      const Volume out = en::applyFilter(v, name, quickParams(name));
      EXPECT_EQ(out.geometry(), v.geometry()) << name << " " << scalarTypeName(t);
      EXPECT_EQ(out.scalarType(), t) << name;
      EXPECT_EQ(out.metadata().modality, "CT") << name;
      EXPECT_NE(out.data(), v.data()) << name << ": the input must be left alone";
    }
  }
}

TEST(EnhanceVolume, ConstantVolumesStayConstantAndIntegersStayInRange) {
  const Volume c = makeVolume({20, 16, 6}, {0.6, 0.6, 2}, ScalarType::Int16,
                              [](auto, auto, auto) { return -731.0; });
  for (const auto& name : allFilterNames()) {
    if (name == "clahe") continue;  // equalization maps a flat tile elsewhere by design
    EXPECT_EQ(en::applyFilter(c, name, quickParams(name)).range(), std::make_pair(-731.0, -731.0))
        << name;
  }
  // Values at the ends of the type's range do not wrap around when rounded back.
  const Volume u8 = makeVolume({20, 16, 6}, {1, 1, 1}, ScalarType::UInt8,
                               [](auto i, auto, auto) { return i % 2 ? 255.0 : 0.0; });
  for (const auto& name : allFilterNames()) {
    const auto [lo, hi] = en::applyFilter(u8, name, quickParams(name)).range();
    EXPECT_GE(lo, 0) << name;
    EXPECT_LE(hi, 255) << name;
  }
}

TEST(EnhanceVolume, TinyAndSingleSliceVolumesWork) {
  // Smaller than every kernel and window (defaults, nlmeans' 21-pixel search included).
  for (const std::array<std::int64_t, 3> dims :
       {std::array<std::int64_t, 3>{1, 1, 1}, {3, 2, 1}, {2, 5, 3}, {40, 30, 1}}) {
    const Volume v = makeVolume(dims, {0.5, 0.7, 3}, ScalarType::Int16,
                                [](auto i, auto j, auto k) { return 100.0 * (i + 2 * j + 3 * k); });
    for (const auto& name : allFilterNames()) {
      Volume out;
      ASSERT_NO_THROW(out = en::applyFilter(v, name, {}))
          << name << " " << dims[0] << "x" << dims[1] << "x" << dims[2];
      EXPECT_EQ(out.geometry(), v.geometry());
      const Volume pre = en::previewSlice(v, dims[2] - 1, name, {});
      EXPECT_EQ(
          std::memcmp(pre.data(), out.dataAs<std::int16_t>() + dims[0] * dims[1] * (dims[2] - 1),
                      static_cast<std::size_t>(dims[0] * dims[1]) * 2),
          0)
          << name;
    }
  }
}

TEST(EnhanceNlMeans, StrengthIsInHuAndIndependentOfTheOffset) {
  const Volume head = noisyHead();
  const Volume shifted =
      makeVolume(head.geometry().dimensions, head.geometry().spacing, ScalarType::UInt16,
                 [&](auto i, auto j, auto k) { return head.valueAt(i, j, k) + 1024; });
  const en::FilterParams p{{"h", 15}, {"search_size", 11}};
  const Volume a = en::applyFilter(head, "nlmeans", p);
  const Volume b = en::applyFilter(shifted, "nlmeans", p);
  const auto& d = head.geometry().dimensions;
  double worst = 0;
  for (std::int64_t k = 0; k < d[2]; k += 5)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        worst = std::max(worst, std::abs(b.valueAt(i, j, k) - 1024 - a.valueAt(i, j, k)));
  EXPECT_EQ(worst, 0.0);
  // A larger h (in HU) smooths more; float volumes are mapped through their value range.
  const double sd15 = statsInBox(a, kBrainLo, kBrainHi).sd;
  const double sd40 = statsInBox(en::applyFilter(head, "nlmeans", {{"h", 40}, {"search_size", 11}}),
                                 kBrainLo, kBrainHi)
                          .sd;
  EXPECT_LT(sd40, sd15);
  const Volume f = convertVolume(head, ScalarType::Float32);
  const double sdFloat = statsInBox(en::applyFilter(f, "nlmeans", p), kBrainLo, kBrainHi).sd;
  EXPECT_NEAR(sdFloat, sd15, 0.25 * sd15);
}

TEST(EnhanceClahe, RaisesLocalContrastInsideTheWindowKeepsOutside) {
  // Two noisy tissues 20 HU apart within one tile, and air outside the window [-60, 140].
  auto make = [](ScalarType type) {
    std::mt19937 rng(2);
    std::normal_distribution<double> noise(0, 5);
    return makeVolume({128, 128, 3}, {0.5, 0.5, 2}, type, [&](auto i, auto j, auto) {
      if (j < 16) return -1000.0;
      return (i < 64 ? 30.0 : 50.0) + noise(rng);
    });
  };
  const Volume v = make(ScalarType::Int16);
  const en::FilterParams p{
      {"window_center", 40}, {"window_width", 200}, {"tiles", 1}, {"clip_limit", 4}};
  auto contrast = [](const Volume& x) {
    return statsInBox(x, {40, 20, 0}, {60, 60, 10}).mean -
           statsInBox(x, {0, 20, 0}, {20, 60, 10}).mean;
  };
  const Volume out = en::applyFilter(v, "clahe", p);
  EXPECT_NEAR(contrast(v), 20, 1);
  EXPECT_GT(contrast(out), 1.5 * contrast(v));
  const auto& d = v.geometry().dimensions;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const double x = out.valueAt(i, j, k);
        if (j < 16)
          ASSERT_EQ(x, -1000.0);
        else
          ASSERT_TRUE(x >= -60 && x <= 140) << x;
      }
  // A float volume gives a similar picture (4096 levels over the window instead of one per HU).
  const Volume outF = en::applyFilter(make(ScalarType::Float32), "clahe", p);
  EXPECT_GT(contrast(outF), 1.5 * contrast(v));
  std::cout << "CLAHE contrast " << contrast(v) << " -> " << contrast(out) << " (int16), "
            << contrast(outF) << " (float32) HU\n";
  // A stricter clip limit enhances less.
  en::FilterParams strict = p;
  strict["clip_limit"] = 1;
  EXPECT_LT(contrast(en::applyFilter(v, "clahe", strict)), contrast(out));
}

TEST(EnhanceProgress, CanceledBeforehandThrowsForEveryFilter) {
  const Volume v = makeVolume({16, 16, 4}, {1, 1, 1}, ScalarType::Int16,
                              [](auto i, auto, auto) { return double(i); });
  for (const auto& name : allFilterNames()) {
    Progress p;
    p.cancel();
    EXPECT_THROW(en::applyFilter(v, name, {}, p.range()), Canceled) << name;
    EXPECT_THROW(en::previewSlice(v, 1, name, {}, p.range()), Canceled) << name;
  }
}

TEST(EnhanceProgress, CancelStopsALongRunAndProgressReachesOne) {
  const Volume v = makeVolume({96, 96, 64}, {1, 1, 1}, ScalarType::Int16,
                              [](auto i, auto j, auto k) { return double((i * j + k) % 100); });
  Progress p;
  std::atomic<bool> done{false};
  std::thread canceler([&] {
    while (!done.load() && p.fraction() < 0.05)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    p.cancel();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(en::applyFilter(v, "diffusion3d", {{"iterations", 200}}, p.range()), Canceled);
  done.store(true);
  canceler.join();
  EXPECT_LT(p.fraction(), 0.5);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));

  for (const auto& name : allFilterNames()) {
    Progress q;
    en::applyFilter(makeVolume({12, 10, 5}, {1, 1, 1}, ScalarType::Int16,
                               [](auto i, auto, auto) { return double(i); }),
                    name, quickParams(name), q.range());
    EXPECT_EQ(q.fraction(), 1.0) << name;
  }
}

TEST(EnhancePreview, OneSliceEqualsTheFullResultForEveryFilter) {
  PhantomOptions o;
  o.kind = "head";
  o.dimensions = {40, 48, 17};
  o.spacing = {3.5, 3.5, 4};
  o.oblique = true;
  const Volume head = makePhantom(o);
  const auto& d = head.geometry().dimensions;
  const std::size_t sliceBytes = static_cast<std::size_t>(d[0] * d[1]) * sizeof(std::int16_t);
  auto check = [&](const std::vector<en::FilterStep>& steps, const std::string& what) {
    const Volume full = en::applyFilters(head, steps);
    for (std::int64_t k : {std::int64_t(0), std::int64_t(1), d[2] / 2, d[2] - 2, d[2] - 1}) {
      const Volume pre = en::previewSlice(head, k, steps);
      ASSERT_EQ(pre.geometry().dimensions, (std::array<std::int64_t, 3>{d[0], d[1], 1})) << what;
      EXPECT_EQ(pre.scalarType(), head.scalarType());
      EXPECT_EQ(pre.geometry().spacing, head.geometry().spacing);
      EXPECT_EQ(pre.geometry().direction, head.geometry().direction);
      const Vec3 o = head.geometry().indexToWorld({0, 0, double(k)});
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(pre.geometry().origin[a], o[a], 1e-9) << what;
      EXPECT_EQ(std::memcmp(pre.data(), full.dataAs<std::int16_t>() + d[0] * d[1] * k, sliceBytes),
                0)
          << what << " slice " << k;
    }
  };
  for (const auto& name : allFilterNames()) check({{name, quickParams(name)}}, name);
  check({{"gaussian3d", {{"sigma_mm", 9}}}}, "gaussian3d wide");  // 7 slices each side
  check({{"median", {}},
         {"gaussian3d", {{"sigma_mm", 5}}},
         {"diffusion3d", {{"iterations", 2}}},
         {"median3d", {}}},
        "chain");
  EXPECT_EQ(en::previewSlabRadius(head.geometry(), {{"gaussian3d", {{"sigma_mm", 9}}}}), 7);
  EXPECT_EQ(en::previewSlabRadius(head.geometry(), {{"median", {}},
                                                    {"median3d", {{"radius", 2}}},
                                                    {"diffusion3d", {{"iterations", 4}}}}),
            6);
  EXPECT_THROW(en::previewSlice(head, d[2], "median", {}), Error);
  EXPECT_THROW(en::previewSlice(head, -1, "median", {}), Error);
}

TEST(EnhanceNonFinite, VolumesWithNanOrInfinityAreRefusedWithTheirCount) {
  ImageGeometry g;
  g.dimensions = {12, 12, 6};
  for (ScalarType t : {ScalarType::Float32, ScalarType::Float64}) {
    Volume v(g, t);
    dispatchScalar(t, v.data(), [](auto* p) {
      // Instantiated for every voxel type, called for the float ones only.
      using T = std::remove_pointer_t<decltype(p)>;
      for (int n = 0; n < 12 * 12 * 6; ++n) p[n] = 10;
      p[5] = std::numeric_limits<T>::quiet_NaN();               // slice 0
      p[12 * 12 * 5 + 7] = std::numeric_limits<T>::infinity();  // slice 5
    });
    for (const std::string& name : allFilterNames()) {
      try {
        en::applyFilter(v, name, quickParams(name));
        ADD_FAILURE() << name << " filtered NaN voxels";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("has 2 voxels that are not finite numbers"),
                  std::string::npos)
            << name << ": " << e.what();
      }
    }
    // The preview refuses the slices it would filter, and filters finite ones.
    EXPECT_THROW(en::previewSlice(v, 0, "median", {}), Error);
    EXPECT_NO_THROW(en::previewSlice(v, 2, "median", {}));
  }
}
