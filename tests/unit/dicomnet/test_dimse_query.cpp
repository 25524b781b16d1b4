// C-ECHO and C-FIND (viren/dicomnet/Dimse.h) against a real Orthanc (PacsTestEnv.h): every
// filter at study level, the series of a study, values in UTF-8, and the refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <set>

#include "PacsTestEnv.h"

namespace viren::test {
namespace {

using namespace dicomnet;

std::set<std::string> studies(const std::vector<FindMatch>& matches) {
  std::set<std::string> out;
  for (const auto& m : matches) out.insert(m.at("StudyInstanceUID"));
  return out;
}

TEST(DimseEcho, AnswersAndRefusesAWrongCalledAet) {
  VIREN_START_PACS(env, false);
  EXPECT_NO_THROW(echo(env.node(), env.local()));
  PacsNode wrong = env.node();
  wrong.calledAet = "NOTORTHANC";
  try {
    echo(wrong, env.local());
    FAIL() << "a wrong called AE title was accepted";
  } catch (const DimseError& e) {
    EXPECT_NE(std::string(e.what()).find("association rejected by NOTORTHANC"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("called AE title NOTORTHANC not recognized"),
              std::string::npos)
        << e.what();
  }
}

TEST(DimseEcho, BadNodeSettingsAreRefusedBeforeConnecting) {
  PacsNode node{"x", "ORTHANC", "127.0.0.1", 0};
  EXPECT_THROW(echo(node, {}), DimseError);
  node.port = 104;
  node.calledAet = "WAY_TOO_LONG_AE_TITLE";
  EXPECT_THROW(echo(node, {}), DimseError);
  node.calledAet = "A\\B";
  EXPECT_THROW(echo(node, {}), DimseError);
  node.calledAet = "ORTHANC";
  EXPECT_THROW(echo(node, {""}), DimseError);
  node.host = "";
  EXPECT_THROW(echo(node, {}), DimseError);
}

TEST(DimseFind, StudyLevelFilters) {
  VIREN_START_PACS(env);
  const auto node = env.node();
  const auto local = env.local();
  FindQuery q;
  const auto all = find(node, local, q);
  EXPECT_EQ(all.size(), env.jpeg2000Files ? 4u : 3u);

  q.patientId = "PA";
  EXPECT_EQ(studies(find(node, local, q)),
            (std::set<std::string>{PacsTestEnv::kStudyA1, PacsTestEnv::kStudyA2}));
  q = {};
  q.patientName = "DOE*";
  EXPECT_EQ(find(node, local, q).size(), 2u);
  q.patientName = "D?E^JANE";
  EXPECT_EQ(find(node, local, q).size(), 2u);
  q.patientName = "SMITH*";
  EXPECT_TRUE(find(node, local, q).empty());

  q = {};
  q.studyDateFrom = "20240101";
  q.studyDateTo = "20241231";
  EXPECT_EQ(studies(find(node, local, q)),
            (std::set<std::string>{PacsTestEnv::kStudyA1, PacsTestEnv::kStudyA2}));
  q.studyDateFrom = "20240301";
  q.studyDateTo = "";
  EXPECT_EQ(studies(find(node, local, q)), (std::set<std::string>{PacsTestEnv::kStudyA2}));
  q.studyDateFrom = "";
  q.studyDateTo = "20231231";
  std::set<std::string> before{PacsTestEnv::kStudyB1};
  if (env.jpeg2000Files) before.insert(PacsTestEnv::kStudyJ);
  EXPECT_EQ(studies(find(node, local, q)), before);
  q.studyDateFrom = q.studyDateTo = "20240110";
  EXPECT_EQ(studies(find(node, local, q)), (std::set<std::string>{PacsTestEnv::kStudyA1}));

  q = {};
  q.modality = "MR";
  EXPECT_EQ(studies(find(node, local, q)), (std::set<std::string>{PacsTestEnv::kStudyA2}));
  q = {};
  q.accessionNumber = "ACC1";
  const auto a1 = find(node, local, q);
  ASSERT_EQ(a1.size(), 1u);
  const FindMatch& m = a1[0];
  EXPECT_EQ(m.at("StudyInstanceUID"), PacsTestEnv::kStudyA1);
  EXPECT_EQ(m.at("PatientName"), "DOE^JANE");
  EXPECT_EQ(m.at("PatientID"), "PA");
  EXPECT_EQ(m.at("StudyDate"), "20240110");
  EXPECT_EQ(m.at("StudyDescription"), "CT COLON");
  EXPECT_EQ(m.at("ModalitiesInStudy"), "CT");
  EXPECT_EQ(m.at("NumberOfStudyRelatedSeries"), "2");
  EXPECT_EQ(m.at("NumberOfStudyRelatedInstances"), "12");
  EXPECT_EQ(m.count("SeriesInstanceUID"), 0u);
}

TEST(DimseFind, ValuesInUtf8AndUtf8Queries) {
  VIREN_START_PACS(env);
  FindQuery q;
  q.patientId = "PB";
  const auto b = find(env.node(), env.local(), q);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].at("PatientName"), "M\xC3\x9CLLER^HANS");  // from ISO_IR 100
  q = {};
  q.patientName = "M\xC3\x9CLLER*";
  EXPECT_EQ(studies(find(env.node(), env.local(), q)),
            (std::set<std::string>{PacsTestEnv::kStudyB1}));
}

TEST(DimseFind, SeriesOfAStudy) {
  VIREN_START_PACS(env);
  FindQuery q;
  q.level = QueryLevel::Series;
  EXPECT_THROW(find(env.node(), env.local(), q), DimseError);  // no study given
  q.studyInstanceUid = PacsTestEnv::kStudyA1;
  auto series = find(env.node(), env.local(), q);
  ASSERT_EQ(series.size(), 2u);
  std::sort(series.begin(), series.end(), [](const FindMatch& a, const FindMatch& b) {
    return a.at("SeriesNumber") < b.at("SeriesNumber");
  });
  EXPECT_EQ(series[0].at("SeriesInstanceUID"), PacsTestEnv::kSeriesA1a);
  EXPECT_EQ(series[0].at("NumberOfSeriesRelatedInstances"), "10");
  EXPECT_EQ(series[0].at("Modality"), "CT");
  EXPECT_EQ(series[1].at("SeriesInstanceUID"), PacsTestEnv::kSeriesA1b);
  EXPECT_EQ(series[1].at("SeriesDescription"), "CORONAL");
  EXPECT_EQ(series[1].at("NumberOfSeriesRelatedInstances"), "2");
  for (const auto& s : series) EXPECT_EQ(s.at("StudyInstanceUID"), PacsTestEnv::kStudyA1);

  q.modality = "MR";
  EXPECT_TRUE(find(env.node(), env.local(), q).empty());
  q.studyInstanceUid = PacsTestEnv::kStudyA2;
  EXPECT_EQ(find(env.node(), env.local(), q).size(), 1u);
}

TEST(DimseFind, BadDatesAndAnUnknownCallingAet) {
  VIREN_START_PACS(env, false);
  FindQuery q;
  q.studyDateFrom = "2024011";
  EXPECT_THROW(find(env.node(), env.local(), q), DimseError);
  q.studyDateFrom = "20241301";
  EXPECT_THROW(find(env.node(), env.local(), q), DimseError);
  q.studyDateFrom = "20240201";
  q.studyDateTo = "20240101";
  EXPECT_THROW(find(env.node(), env.local(), q), DimseError);

  // Orthanc answers queries of the modalities it knows only.
  const auto t0 = std::chrono::steady_clock::now();
  try {
    find(env.node(), {"STRANGER", 11112}, FindQuery{});
    FAIL() << "an unknown calling AE title was answered";
  } catch (const DimseError& e) {
    EXPECT_NE(std::string(e.what()).find("STRANGER"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
}

TEST(DimseFind, CancelStopsTheQuery) {
  VIREN_START_PACS(env);
  Progress p;
  p.cancel();
  const auto range = p.range();
  EXPECT_THROW(find(env.node(), env.local(), FindQuery{}, {}, &range), Canceled);
}

}  // namespace
}  // namespace viren::test
