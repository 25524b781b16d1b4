// The `viren-cli pacs` contract (issue 15) against a real Orthanc (PacsTestEnv.h): echo, find at
// both levels with each filter, get by C-GET and by C-MOVE into a folder that `viren-cli info`
// reads, store, and exit 2 with a message for bad arguments, an unreachable node, a refused
// association, a node that never answers and one that drops the connection.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <chrono>
#include <set>

#include "CliRunner.h"
#include "PacsTestEnv.h"
#include "TcpStub.h"

namespace viren::test {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

QJsonDocument json(const CliResult& r) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(r.out));
}

std::set<std::string> studyUids(const CliResult& r) {
  std::set<std::string> out;
  for (const auto& v : json(r).array())
    out.insert(v.toObject().value("StudyInstanceUID").toString().toStdString());
  return out;
}

TEST(PacsCli, Echo) {
  VIREN_START_PACS(env, false);
  const CliResult r = runCli("pacs echo " + env.cliNode());
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject o = json(r).object();
  EXPECT_TRUE(o.value("ok").toBool());
  EXPECT_GT(o.value("milliseconds").toDouble(), 0.0);
  EXPECT_LT(o.value("milliseconds").toDouble(), 5000.0);
}

TEST(PacsCli, FindAtBothLevels) {
  VIREN_START_PACS(env);
  const std::string find = "pacs find " + env.cliNode() + " ";
  CliResult r = runCli(find + "--patient-name 'DOE*'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(studyUids(r), (std::set<std::string>{PacsTestEnv::kStudyA1, PacsTestEnv::kStudyA2}));
  const QJsonObject first = json(r).array().at(0).toObject();
  for (const char* key : {"PatientName", "PatientID", "StudyInstanceUID", "StudyDate",
                          "ModalitiesInStudy", "NumberOfStudyRelatedInstances"})
    EXPECT_TRUE(first.contains(key)) << key;

  EXPECT_EQ(studyUids(runCli(find + "--patient-id PB")),
            (std::set<std::string>{PacsTestEnv::kStudyB1}));
  EXPECT_EQ(studyUids(runCli(find + "--study-date 20240101-20241231")),
            (std::set<std::string>{PacsTestEnv::kStudyA1, PacsTestEnv::kStudyA2}));
  EXPECT_EQ(studyUids(runCli(find + "--study-date 20240301-")),
            (std::set<std::string>{PacsTestEnv::kStudyA2}));
  std::set<std::string> before{PacsTestEnv::kStudyB1};
  if (env.jpeg2000Files) before.insert(PacsTestEnv::kStudyJ);
  EXPECT_EQ(studyUids(runCli(find + "--study-date -20231231")), before);
  EXPECT_EQ(studyUids(runCli(find + "--study-date 20240110")),
            (std::set<std::string>{PacsTestEnv::kStudyA1}));
  EXPECT_EQ(studyUids(runCli(find + "--modality MR")),
            (std::set<std::string>{PacsTestEnv::kStudyA2}));
  EXPECT_EQ(studyUids(runCli(find + "--accession ACC1")),
            (std::set<std::string>{PacsTestEnv::kStudyA1}));
  r = runCli(find + "--patient-name 'NOBODY*'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(json(r).isArray());
  EXPECT_TRUE(json(r).array().isEmpty());

  r = runCli(find + "--level series --study " + PacsTestEnv::kStudyA1);
  ASSERT_EQ(r.code, 0) << r.err;
  std::set<std::string> series;
  for (const auto& v : json(r).array()) {
    const QJsonObject o = v.toObject();
    series.insert(o.value("SeriesInstanceUID").toString().toStdString());
    EXPECT_EQ(o.value("StudyInstanceUID").toString().toStdString(), PacsTestEnv::kStudyA1);
    EXPECT_EQ(o.value("Modality").toString(), "CT");
  }
  EXPECT_EQ(series, (std::set<std::string>{PacsTestEnv::kSeriesA1a, PacsTestEnv::kSeriesA1b}));
  r = runCli(find + "--level series --modality MR --study " + PacsTestEnv::kStudyA2);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json(r).array().size(), 1);
}

TEST(PacsCli, GetByCGetAndByCMoveIntoAFolderInfoReads) {
  VIREN_START_PACS(env);
  const fs::path out = env.dir / "cli_get";
  CliResult r = runCli("pacs get " + env.cliNode() + " --study " + PacsTestEnv::kStudyA1 +
                       " --series " + PacsTestEnv::kSeriesA1a + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  QJsonObject o = json(r).object();
  EXPECT_EQ(o.value("method").toString(), "C-GET");
  EXPECT_EQ(o.value("completed").toInt(), 10);
  EXPECT_EQ(o.value("failed").toInt(), 0);
  // (The progress lines depend on how long it takes; DimseGet.StudyAndSeries checks the
  // reports per instance.)
  EXPECT_NE(r.err.find("retrieved 10 instances into"), std::string::npos) << r.err;
  CliResult info = runCli("info " + out.string());
  ASSERT_EQ(info.code, 0) << info.err;
  QJsonArray dims = json(info).object().value("dimensions").toArray();
  ASSERT_EQ(dims.size(), 3);
  EXPECT_EQ(dims.at(0).toInt(), 16);
  EXPECT_EQ(dims.at(2).toInt(), 10);

  const fs::path moved = env.dir / "cli_move";
  r = runCli("pacs get " + env.cliNode() + " --study " + PacsTestEnv::kStudyA2 +
             " --move --port-in " + std::to_string(env.movePort) + " -o " + moved.string());
  ASSERT_EQ(r.code, 0) << r.err;
  o = json(r).object();
  EXPECT_EQ(o.value("method").toString(), "C-MOVE");
  EXPECT_EQ(o.value("completed").toInt(), 2);
  info = runCli("info " + moved.string());
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_EQ(json(info).object().value("dimensions").toArray().at(2).toInt(), 2);

  // An unknown study: exit 2, said so.
  r = runCli("pacs get " + env.cliNode() + " --study 1.2.3.999 -o " +
             (env.dir / "cli_none").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("1.2.3.999"), std::string::npos) << r.err;
}

TEST(PacsCli, StoreFilesAndFolders) {
  VIREN_START_PACS(env, false);
  SyntheticSeries s;
  s.studyUid = "1.2.826.0.1.3680043.10.543.8";
  s.seriesUid = "1.2.826.0.1.3680043.10.543.8.1";
  const auto files = writeSyntheticSeries((env.dir / "out" / "series").string(), s);
  ASSERT_TRUE(writeEncapsulatedPdf((env.dir / "report.dcm").string(), s,
                                   "1.2.826.0.1.3680043.10.543.8.2.1", "%PDF-1.4\n%%EOF\n"));
  CliResult r = runCli("pacs store " + env.cliNode() + " " + (env.dir / "out").string() + " " +
                       (env.dir / "report.dcm").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject o = json(r).object();
  EXPECT_EQ(o.value("files").toInt(), 4);
  EXPECT_EQ(o.value("sent").toInt(), 4);
  EXPECT_EQ(o.value("failed").toInt(), 0);
  EXPECT_EQ(env.server->countInstances(), 4);

  { std::ofstream(env.dir / "text.txt") << "not DICOM"; }
  r = runCli("pacs store " + env.cliNode() + " " + (env.dir / "text.txt").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no DICOM files"), std::string::npos) << r.err;
}

TEST(PacsCli, BadArgumentsExit2) {
  const std::string node = "--host 127.0.0.1 --port 104 --called-aet PACS ";
  const std::vector<std::string> bad = {
      "pacs",
      "pacs ping " + node,
      "pacs echo --port 104 --called-aet PACS",
      "pacs echo --host 127.0.0.1 --port 0 --called-aet PACS",
      "pacs echo --host 127.0.0.1 --port 70000 --called-aet PACS",
      "pacs echo --host 127.0.0.1 --port 104",
      "pacs echo " + node + "--timeout 0",
      "pacs echo " + node + "--calling-aet ''",
      "pacs echo " + node + "--patient-id X",
      "pacs find " + node + "--study-date 2024-01-01",
      "pacs find " + node + "--study-date 2024011",
      "pacs find " + node + "--study-date 20240230x",
      "pacs find " + node + "--study-date -",
      "pacs find " + node + "--level series",
      "pacs find " + node + "--level patient",
      "pacs get " + node + "-o /tmp/x",
      "pacs get " + node + "--study 1.2 ",
      "pacs get " + node + "--study 1.2 --port-in 11112 -o /tmp/x",
      "pacs store " + node};
  for (const std::string& args : bad) {
    const auto t0 = Clock::now();
    const CliResult r = runCli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << args << "\n" << r.err;
    EXPECT_LT(Clock::now() - t0, std::chrono::seconds(5)) << args;
  }
}

TEST(PacsCli, NetworkFailuresExit2Quickly) {
  VIREN_START_PACS(env, false);
  struct Case {
    std::string args, message;
  };
  TcpStub silent(TcpStub::Mode::Silent), closer(TcpStub::Mode::CloseAfterAccept);
  const std::string local = " --host 127.0.0.1 --timeout 2 --port ";
  const std::vector<Case> cases = {
      {"pacs echo" + local + std::to_string(freeTcpPort()) + " --called-aet X",
       "connection refused"},
      {"pacs find" + local + std::to_string(env.server->dicomPort()) + " --called-aet WRONG",
       "association rejected by WRONG"},
      {"pacs echo" + local + std::to_string(silent.port()) + " --called-aet X", "no answer"},
      {"pacs get" + local + std::to_string(silent.port()) + " --called-aet X --study 1.2 -o " +
           (env.dir / "silent").string(),
       "no answer"},
      {"pacs echo" + local + std::to_string(closer.port()) + " --called-aet X",
       "connection dropped"},
      {"pacs find" + local + std::to_string(env.server->dicomPort()) +
           " --called-aet ORTHANC --calling-aet STRANGER",
       "STRANGER"},
  };
  for (const Case& c : cases) {
    const auto t0 = Clock::now();
    const CliResult r = runCli(c.args);
    EXPECT_LT(Clock::now() - t0, std::chrono::seconds(6)) << c.args;  // 3x --timeout
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
  }
}

}  // namespace
}  // namespace viren::test
