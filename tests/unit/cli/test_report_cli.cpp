// The contract of `viren-cli report SESSION.viren [--anonymize] [--impression TEXT] -o OUT`
// (issue 14): a session built with `viren-cli session` from a tube with a known stenosis and
// three findings, reported as HTML, PDF and DICOM (the key images rendered: run under a display
// or xvfb-run, else the rendering cases skip); a file that is not a session exits 2; a failed
// write exits non-zero and leaves the old OUT.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "CliRunner.h"
#include "SmallDisk.h"
#include "StenosisTube.h"
#include "TestData.h"
#include "viren/io/NrrdFormat.h"

using viren::test::runCli;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

bool haveDisplay() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

class ReportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = viren::test::scratchDir("cli_report");
    const viren::test::StenosisTube tube;
    viren::io::NrrdWriter w;
    w.write(*tube.ct, file("ct.nrrd"), viren::nullProgress().range());
    w.write(*tube.lumen, file("lumen.nrrd"), viren::nullProgress().range());
    std::ofstream(file("path.json"))
        << "{\"points_mm\": [[0, 0, -40], [0, 0, -20], [0, 0, 0], [0, 0, 20], [0, 0, 40]]}\n";
  }
  /// The session of the tube with three findings out of path order on its wall (radius 6 mm).
  void makeSession() {
    const auto r = runCli("session " + file("ct.nrrd") + " --labelmap " + file("lumen.nrrd") +
                          " --path " + file("path.json") +
                          " --finding 5.5,0,20:polyp:'sessile, 6 mm' --finding 0,5.5,-30:mass" +
                          " --finding -5.5,0,0:other -o " + file("s.viren"));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

}  // namespace

TEST_F(ReportCli, HtmlPdfAndDicomFromASession) {
  if (!haveDisplay()) GTEST_SKIP() << "no display (DISPLAY unset): run under xvfb-run";
  ASSERT_NO_FATAL_FAILURE(makeSession());
  const auto t0 = std::chrono::steady_clock::now();
  auto r =
      runCli("report " + file("s.viren") + " --impression 'Polyp at 60 mm.' -o " + file("r.html"));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.code, 0) << r.err;
  std::printf("viren-cli report, 3 findings (key images rendered), HTML: %.2f s\n", seconds);
  const QJsonObject j = QJsonDocument::fromJson(QByteArray::fromStdString(r.out)).object();
  EXPECT_EQ(j["findings"].toInt(), 3);
  EXPECT_EQ(j["key_images_rendered"].toInt(), 15);  // endoscopic, 3 slices, overview each
  EXPECT_EQ(j["stenoses"].toInt(), 1);
  const std::string html = slurp(file("r.html"));
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // In path order: the mass (s = 10), the other (s = 40), the polyp (s = 60).
  const auto a = html.find("<td>1</td><td>mass</td><td>10.0</td>");
  const auto b = html.find("<td>2</td><td>other</td><td>40.0</td>");
  const auto c = html.find("<td>3</td><td>polyp</td><td>60.0</td>");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(c, std::string::npos);
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_NE(html.find("sessile, 6 mm"), std::string::npos);
  EXPECT_NE(html.find("Polyp at 60 mm."), std::string::npos);
  EXPECT_NE(html.find("80.0 mm"), std::string::npos);  // the path's length
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  std::size_t images = 0;
  for (std::size_t at = html.find("data:image/png;base64,"); at != std::string::npos;
       at = html.find("data:image/png;base64,", at + 1))
    ++images;
  EXPECT_EQ(images, 3u * 5 + 2);  // the key images, the profile plot, the overview

  r = runCli("report " + file("s.viren") + " --anonymize -o " + file("r.pdf"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(file("r.pdf")).rfind("%PDF-", 0), 0u);

  r = runCli("report " + file("s.viren") + " -o " + file("r.dcm"));
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject d = QJsonDocument::fromJson(QByteArray::fromStdString(r.out)).object();
  ASSERT_EQ(d["files"].toArray().size(), 1 + 15 + 1);
  for (const auto& f : d["files"].toArray())
    EXPECT_TRUE(std::filesystem::exists(f.toString().toStdString())) << f.toString().toStdString();
  EXPECT_TRUE(std::filesystem::exists(file("r_key16.dcm")));
  const std::string dcm = slurp(file("r.dcm"));
  EXPECT_EQ(dcm.substr(128, 4), "DICM");
  EXPECT_NE(dcm.find("application/pdf"), std::string::npos);
  EXPECT_NE(dcm.find("%PDF-"), std::string::npos);
}

TEST_F(ReportCli, NotASessionExitsTwo) {
  std::ofstream(file("not.viren")) << "hello";
  for (const std::string& in : {file("not.viren"), file("ct.nrrd"), file("missing.viren")}) {
    const auto r = runCli("report " + in + " -o " + file("x.html"));
    EXPECT_EQ(r.code, 2) << in << ": " << r.err;
    EXPECT_NE(r.err.find("session"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(file("x.html")));
  }
  auto r = runCli("report " + file("s.viren") + " -o " + file("x.txt"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(".pdf, .html or .dcm"), std::string::npos) << r.err;
  r = runCli("report " + file("s.viren"));
  EXPECT_EQ(r.code, 2);
}

TEST_F(ReportCli, AFailedWriteLeavesTheOldReport) {
  if (!haveDisplay()) GTEST_SKIP() << "no display (DISPLAY unset): run under xvfb-run";
  ASSERT_NO_FATAL_FAILURE(makeSession());
  viren::test::SmallDisk ro("report_cli_ro", 1 << 20, true, "r.html", "old report");
  if (!ro.ok()) GTEST_SKIP() << ro.reason();
  auto r = runCli("report " + file("s.viren") + " -o " + ro.path("r.html").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("Read-only"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(ro.path("r.html")), "old report");
  viren::test::SmallDisk full("report_cli_full", 16 * 1024, false, "r.pdf", "old");
  if (!full.ok()) GTEST_SKIP() << full.reason();
  r = runCli("report " + file("s.viren") + " -o " + full.path("r.pdf").string());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(slurp(full.path("r.pdf")), "old");
  EXPECT_EQ(full.fileCount(), 1u);
}
