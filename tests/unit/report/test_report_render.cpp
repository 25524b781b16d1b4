// The report's rendered images (they need an OpenGL context: run under a display or xvfb-run;
// skipped without one): the key images a finding lacks (the endoscopic view from its camera, the
// three slices through its point, the overview with its marker), the report's overview, and the
// export time of a study with ten findings (printed, never asserted).
#include <gtest/gtest.h>

#include <QImage>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "ReportFixture.h"
#include "TestData.h"
#include "viren/report/Report.h"

using namespace viren;
using namespace viren::report;

namespace {

bool haveDisplay() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

QImage decode(const std::string& png) {
  return QImage::fromData(reinterpret_cast<const uchar*>(png.data()), static_cast<int>(png.size()),
                          "PNG");
}

// Grey levels spread: the picture shows something (not one flat colour).
int distinctGreys(const QImage& img) {
  std::set<int> g;
  for (int y = 0; y < img.height(); y += 4)
    for (int x = 0; x < img.width(); x += 4) g.insert(qGray(img.pixel(x, y)) / 8);
  return static_cast<int>(g.size());
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(ReportRender, KeyImagesAFindingLacksAreRendered) {
  if (!haveDisplay()) GTEST_SKIP() << "no display (DISPLAY unset): run under xvfb-run";
  test::ensureGuiApp();
  test::ReportStudy s({20, 62}, false);
  ReportInput in = gatherInput(s.study);
  ReportOptions o;
  o.keyImageSize = 128;
  o.overviewSize = 300;
  EXPECT_EQ(renderMissingImages(in, o), 10);
  ASSERT_EQ(in.findings.size(), 2u);
  for (const FindingData& f : in.findings) {
    ASSERT_EQ(f.keyImages.size(), 5u);
    const char* views[] = {"endoscopic", "axial", "coronal", "sagittal", "overview"};
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(f.keyImages[i].view, views[i]);
      const QImage img = decode(f.keyImages[i].png);
      ASSERT_FALSE(img.isNull()) << views[i];
      EXPECT_EQ(img.size(), QSize(128, 128)) << views[i];
      EXPECT_GT(distinctGreys(img), 3) << views[i];
    }
  }
  const QImage overview = decode(in.overviewPng);
  EXPECT_EQ(overview.size(), QSize(300, 300));
  EXPECT_GT(distinctGreys(overview), 3);
  // The surface was extracted from the lumen prepared from the label map.
  ASSERT_TRUE(in.surface);
  EXPECT_GT(in.surface->GetNumberOfPolys(), 100);
  // A second call renders nothing new for the findings (they have key images now).
  EXPECT_EQ(renderMissingImages(in, o), 0);
}

TEST(ReportRender, ExportTimeOfTenFindings) {
  if (!haveDisplay()) GTEST_SKIP() << "no display (DISPLAY unset): run under xvfb-run";
  test::ensureGuiApp();
  std::vector<double> arcs;
  for (int i = 0; i < 10; ++i) arcs.push_back(4 + 7.5 * i);
  test::ReportStudy s(arcs, false);
  const auto dir = test::scratchDir("report_time");
  auto t0 = std::chrono::steady_clock::now();
  ReportInput in = gatherInput(s.study);
  ReportOptions o;
  EXPECT_EQ(renderMissingImages(in, o), 50);
  const double render = seconds(t0);
  t0 = std::chrono::steady_clock::now();
  const ReportContent c = buildContent(in, o);
  const double content = seconds(t0);
  double written[3];
  const char* names[] = {"report.html", "report.pdf", "report.dcm"};
  for (int i = 0; i < 3; ++i) {
    t0 = std::chrono::steady_clock::now();
    writeReport(c, (dir / names[i]).string());
    written[i] = seconds(t0);
    EXPECT_GT(std::filesystem::file_size(dir / names[i]), 10000u) << names[i];
  }
  std::printf(
      "report export, 10 findings (key images %d px, stenosis tube 88x88x96): render %.2f s, "
      "content (profile, plot) %.2f s, HTML %.2f s (%ju bytes), PDF %.2f s (%ju bytes), DICOM "
      "%.2f s (%zu files)\n",
      o.keyImageSize, render, content, written[0],
      static_cast<std::uintmax_t>(std::filesystem::file_size(dir / names[0])), written[1],
      static_cast<std::uintmax_t>(std::filesystem::file_size(dir / names[1])), written[2],
      reportOutputs(c, (dir / names[2]).string()).size());
}
