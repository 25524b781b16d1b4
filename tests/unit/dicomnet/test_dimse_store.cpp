// C-STORE and collectDicomFiles (viren/dicomnet/Dimse.h) against a real Orthanc: a series and
// an Encapsulated PDF arrive (counted through Orthanc's REST API), files that are not DICOM are
// left out or counted as failed.
#include <gtest/gtest.h>

#include <fstream>

#include "PacsTestEnv.h"

namespace viren::test {
namespace {

using namespace dicomnet;
namespace fs = std::filesystem;

TEST(DimseStore, SeriesAndEncapsulatedPdf) {
  VIREN_START_PACS(env, false);
  ASSERT_EQ(env.server->countInstances(), 0);
  SyntheticSeries s;
  s.studyUid = "1.2.826.0.1.3680043.10.543.9";
  s.seriesUid = "1.2.826.0.1.3680043.10.543.9.1";
  s.slices = 4;
  const auto files = writeSyntheticSeries((env.dir / "send" / "series").string(), s);
  ASSERT_EQ(files.size(), 4u);
  ASSERT_TRUE(writeEncapsulatedPdf((env.dir / "send" / "report.dcm").string(), s,
                                   "1.2.826.0.1.3680043.10.543.9.2.1",
                                   "%PDF-1.4\n1 0 obj << >> endobj\n%%EOF\n"));
  { std::ofstream(env.dir / "send" / "notes.txt") << "not DICOM"; }

  const auto found = collectDicomFiles({(env.dir / "send").string()});
  ASSERT_EQ(found.size(), 5u);  // the text file is left out
  EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));

  Progress p;
  const auto r = store(env.node(), env.local(), found, p.range());
  EXPECT_EQ(r.sent, 5);
  EXPECT_EQ(r.failed, 0);
  EXPECT_TRUE(r.errors.empty());
  EXPECT_DOUBLE_EQ(p.fraction(), 1.0);
  EXPECT_EQ(env.server->countInstances(), 5);

  // The PDF is there as an Encapsulated PDF instance.
  std::string body;
  ASSERT_EQ(env.server->http("GET", "/instances?expand", "", &body), 200);
  EXPECT_NE(body.find("1.2.826.0.1.3680043.10.543.9.2.1"), std::string::npos);

  // Sending the same files again is fine (Orthanc keeps one copy).
  EXPECT_EQ(store(env.node(), env.local(), found, nullProgress().range()).sent, 5);
  EXPECT_EQ(env.server->countInstances(), 5);
}

TEST(DimseStore, UnreadableFilesAreCountedAsFailed) {
  VIREN_START_PACS(env, false);
  const fs::path bad = env.dir / "bad.dcm";
  { std::ofstream(bad) << "this is not DICOM at all"; }
  const auto r = store(env.node(), env.local(), {bad.string()}, nullProgress().range());
  EXPECT_EQ(r.sent, 0);
  EXPECT_EQ(r.failed, 1);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].find("bad.dcm"), std::string::npos);
}

TEST(DimseStore, MissingPathIsAnError) {
  EXPECT_THROW(collectDicomFiles({"/nonexistent/viren/path"}), DimseError);
}

}  // namespace
}  // namespace viren::test
