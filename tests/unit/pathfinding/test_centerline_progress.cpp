// The centerline pipeline's progress as the workstation's status bar shows it (issue 10): the
// fraction never goes backwards and reaches 1 only when the work is done, and the stages that
// cannot report a fraction (skeleton graph, pruning, route, smoothing, the thinning's last
// passes) say so (Progress::isBusy, with their message) instead of leaving a full or frozen bar.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/io/Phantoms.h"
#include "viren/path/Centerline.h"

using namespace viren;
using namespace viren::path;

namespace {

/// One report of the work, as the observer saw it.
struct Report {
  double t = 0;  ///< seconds since the start
  double fraction = 0;
  bool busy = false;
  std::string message;
};

/// Runs `work` and returns every report it made, in order; `seconds` gets its duration.
template <typename F>
std::vector<Report> trace(Progress& p, F work, double& seconds) {
  std::mutex mutex;
  std::vector<Report> reports;
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [t0] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  p.setObserver([&](const Progress& q) {
    std::lock_guard<std::mutex> lock(mutex);
    reports.push_back({since(), q.fraction(), q.isBusy(), q.message()});
  });
  work();
  seconds = since();
  p.setObserver({});
  return reports;
}

/// The colon phantom's lumen as a 0/1 mask, start and target near its two ends.
struct ColonCase {
  Volume mask;
  Vec3 start, target;
};
ColonCase colon(std::array<std::int64_t, 3> dims, Vec3 spacing) {
  PhantomOptions o;
  o.kind = "colon";
  o.dimensions = dims;
  o.spacing = spacing;
  o.noiseHu = 0;
  const Volume ct = makePhantom(o);
  ColonCase c{Volume(ct.geometry(), ScalarType::UInt8), {}, {}};
  const std::int16_t* in = ct.dataAs<std::int16_t>();
  std::uint8_t* out = c.mask.dataAs<std::uint8_t>();
  for (std::int64_t i = 0; i < ct.geometry().voxelCount(); ++i) out[i] = in[i] < -500;
  const std::vector<Vec3> curve = colonCentreCurve(o);
  c.start = curve[40];
  c.target = curve[curve.size() - 41];
  return c;
}

void print(const std::vector<Report>& reports, double seconds) {
  std::string last;
  double lastFraction = -1;
  for (const Report& r : reports) {
    const std::string line = r.message + (r.busy ? " [busy]" : "");
    if (line != last || r.fraction - lastFraction >= 0.1) {
      std::printf("  %6.3f s  %5.1f %%  %s\n", r.t, 100 * r.fraction, line.c_str());
      lastFraction = r.fraction;
    }
    last = line;
  }
  std::printf("  %6.3f s  done\n", seconds);
}

/// 100 % only at the end: once the fraction is 1, no stage starts any more (no new message,
/// no busy stage), and the time from there to the end is small.
void expectFullOnlyAtTheEnd(const std::vector<Report>& reports, double seconds) {
  ASSERT_FALSE(reports.empty());
  double prev = 0;
  for (const Report& r : reports) {
    EXPECT_GE(r.fraction, prev);
    prev = r.fraction;
  }
  auto full = std::find_if(reports.begin(), reports.end(),
                           [](const Report& r) { return r.fraction >= 1.0; });
  ASSERT_NE(full, reports.end()) << "never reached 100 %";
  for (auto r = full; r != reports.end(); ++r) {
    EXPECT_FALSE(r->busy) << "a busy stage after 100 %: " << r->message;
    EXPECT_EQ(r->message, full->message) << "a stage after 100 %";
  }
  EXPECT_LT(seconds - full->t, std::max(0.05, 0.05 * seconds))
      << "100 % at " << full->t << " s of " << seconds << " s (" << full->message << ")";
}

/// The longest stretch in which the bar stood still (same fraction, not busy), in seconds.
double longestFrozen(const std::vector<Report>& reports, double seconds, std::string& where) {
  double longest = 0, since = 0, at = -1;
  bool frozen = false;
  std::string what;
  auto close = [&](double t) {
    if (frozen && t - since > longest) {
      longest = t - since;
      where = what;
    }
  };
  for (const Report& r : reports) {
    const bool nowFrozen = !r.busy;
    if (!nowFrozen || r.fraction != at || !frozen) {
      close(r.t);
      since = r.t;
      at = r.fraction;
      what = r.message;
      frozen = nowFrozen;
    }
  }
  close(seconds);
  return longest;
}

bool sawBusy(const std::vector<Report>& reports, const std::string& message) {
  return std::any_of(reports.begin(), reports.end(),
                     [&](const Report& r) { return r.busy && r.message == message; });
}

}  // namespace

TEST(CenterlineProgress, FullOnlyAtTheEndAndBusyWhereNoFractionIsKnown) {
  // VIREN_BIG_PROGRESS=1: a 320 x 320 x 240 grid (a few seconds), to watch the stages.
  const bool big = std::getenv("VIREN_BIG_PROGRESS") != nullptr;
  const ColonCase c =
      big ? colon({320, 320, 240}, {0.4, 0.4, 0.6}) : colon({128, 128, 96}, {1, 1, 1.5});
  for (auto method : {CenterlineMethod::Thinning, CenterlineMethod::Distance}) {
    SCOPED_TRACE(centerlineMethodName(method));
    CenterlineOptions o;
    o.method = method;
    Progress p;
    double seconds = 0;
    const auto reports = trace(
        p, [&] { computeCenterline(c.mask, c.start, c.target, o, p.range()); }, seconds);
    std::printf("%s:\n", centerlineMethodName(method));
    print(reports, seconds);
    expectFullOnlyAtTheEnd(reports, seconds);
    EXPECT_DOUBLE_EQ(p.fraction(), 1.0);
    EXPECT_FALSE(p.isBusy());
    std::string where;
    const double frozen = longestFrozen(reports, seconds, where);
    std::printf("  longest still bar: %.3f s (%s)\n", frozen, where.c_str());
    EXPECT_LT(frozen, std::max(0.2, 0.2 * seconds)) << where;
    if (method == CenterlineMethod::Thinning) {
      // The stages after the thinning report no fraction while they run: each shows a busy bar
      // with its name (before, the bar stood at 80 % and then 98 % without a word).
      for (const char* stage : {"Skeleton graph", "Pruning the skeleton",
                                "Route through the skeleton", "Smoothing and resampling the path"})
        EXPECT_TRUE(sawBusy(reports, stage)) << stage;
    }
  }
}

TEST(CenterlineProgress, SkeletonCommandStagesToo) {
  const ColonCase c = colon({128, 128, 96}, {1, 1, 1.5});
  Progress p;
  double seconds = 0;
  const auto reports = trace(
      p, [&] { computeSkeleton(c.mask, CenterlineOptions{}, p.range()); }, seconds);
  expectFullOnlyAtTheEnd(reports, seconds);
  EXPECT_TRUE(sawBusy(reports, "Skeleton graph"));
}
