// C-GET and C-MOVE (viren/dicomnet/Dimse.h) against a real Orthanc (PacsTestEnv.h): a study
// and one series into a folder, the files readable, progress and cancel, and the refusals
// (a port in use, an unknown calling AE title).
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <gtest/gtest.h>

#include <QTcpServer>
#include <chrono>
#include <set>

#include "PacsTestEnv.h"

namespace viren::test {
namespace {

using namespace dicomnet;
namespace fs = std::filesystem;

// The files of `dir` and that each is `<its SOP Instance UID>.dcm` of `series` (any when empty).
std::set<std::string> checkFiles(const fs::path& dir, const std::string& series = {}) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    names.insert(e.path().filename().string());
    DcmFileFormat ff;
    EXPECT_TRUE(ff.loadFile(e.path().c_str()).good()) << e.path();
    OFString sop, ser;
    ff.getDataset()->findAndGetOFString(DCM_SOPInstanceUID, sop);
    ff.getDataset()->findAndGetOFString(DCM_SeriesInstanceUID, ser);
    EXPECT_EQ(e.path().filename().string(), std::string(sop.c_str()) + ".dcm");
    if (!series.empty()) {
      EXPECT_EQ(std::string(ser.c_str()), series);
    }
  }
  return names;
}

TEST(DimseGet, StudyAndSeries) {
  VIREN_START_PACS(env);
  Progress p;
  std::vector<double> fractions;
  p.setObserver([&](const Progress& pr) { fractions.push_back(pr.fraction()); });
  const fs::path out = env.dir / "get_study";
  const auto r = get(env.node(), env.local(), PacsTestEnv::kStudyA1, "", out.string(), p.range());
  EXPECT_EQ(r.completed, 12);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(r.files.size(), 12u);
  EXPECT_EQ(checkFiles(out).size(), 12u);
  EXPECT_DOUBLE_EQ(p.fraction(), 1.0);
  EXPECT_GT(fractions.size(), 5u);  // per instance, not only at the end

  const fs::path one = env.dir / "get_series";
  const auto s = get(env.node(), env.local(), PacsTestEnv::kStudyA1, PacsTestEnv::kSeriesA1b,
                     one.string(), nullProgress().range());
  EXPECT_EQ(s.completed, 2);
  EXPECT_EQ(checkFiles(one, PacsTestEnv::kSeriesA1b).size(), 2u);

  // An unknown study: Orthanc refuses (status 0xC000), nothing is written.
  const fs::path none = env.dir / "get_none";
  try {
    get(env.node(), env.local(), "1.2.3.999", "", none.string(), nullProgress().range());
    FAIL() << "a C-GET of an unknown study succeeded";
  } catch (const DimseError& e) {
    EXPECT_NE(std::string(e.what()).find("1.2.3.999"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(none));
}

TEST(DimseGet, Jpeg2000InstancesComeAsStored) {
  VIREN_START_PACS(env);
  if (!env.jpeg2000Files) GTEST_SKIP() << "shared data 'dicom_jpeg2000_series' not found";
  const fs::path out = env.dir / "get_j2k";
  const auto r =
      get(env.node(), env.local(), PacsTestEnv::kStudyJ, "", out.string(), nullProgress().range());
  EXPECT_EQ(r.completed, env.jpeg2000Files);
  DcmFileFormat ff;
  ASSERT_TRUE(ff.loadFile(r.files.at(0).c_str()).good());
  EXPECT_EQ(ff.getDataset()->getOriginalXfer(), EXS_JPEG2000LosslessOnly);
}

TEST(DimseGet, CancelBetweenInstances) {
  VIREN_START_PACS(env);
  Progress p;
  p.setObserver([&p](const Progress& pr) {
    if (pr.message().rfind("C-GET: 3 ", 0) == 0) p.cancel();
  });
  const fs::path out = env.dir / "get_cancel";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(get(env.node(), env.local(), PacsTestEnv::kStudyA1, PacsTestEnv::kSeriesA1a,
                   out.string(), p.range()),
               Canceled);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  // The instances written before the cancel stay, complete.
  const auto files = checkFiles(out, PacsTestEnv::kSeriesA1a);
  EXPECT_GE(files.size(), 3u);
  EXPECT_LT(files.size(), 10u);
  // The node is still fine afterwards.
  EXPECT_NO_THROW(echo(env.node(), env.local()));
}

TEST(DimseGet, StudyUidRequiredAndOutputMustBeAFolder) {
  VIREN_START_PACS(env, false);
  EXPECT_THROW(
      get(env.node(), env.local(), "", "", (env.dir / "x").string(), nullProgress().range()),
      DimseError);
  const fs::path file = env.dir / "afile";
  { std::ofstream(file) << "x"; }
  EXPECT_THROW(get(env.node(), env.local(), PacsTestEnv::kStudyA1, "", file.string(),
                   nullProgress().range()),
               DimseError);
}

TEST(DimseMove, StudyAndSeriesToTheLocalScp) {
  VIREN_START_PACS(env);
  Progress p;
  const fs::path out = env.dir / "move_study";
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = move(env.node(), env.local(), PacsTestEnv::kStudyA1, "", out.string(), p.range());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  EXPECT_EQ(r.completed, 12);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(checkFiles(out).size(), 12u);
  EXPECT_DOUBLE_EQ(p.fraction(), 1.0);

  const fs::path one = env.dir / "move_series";
  const auto s = move(env.node(), env.local(), PacsTestEnv::kStudyA2, PacsTestEnv::kSeriesA2,
                      one.string(), nullProgress().range());
  EXPECT_EQ(s.completed, 2);
  EXPECT_EQ(checkFiles(one, PacsTestEnv::kSeriesA2).size(), 2u);
  // The storage SCP is gone after the call: the port is free again.
  QTcpServer probe;
  EXPECT_TRUE(probe.listen(QHostAddress::Any, static_cast<quint16>(env.movePort)));
}

TEST(DimseMove, PortInUseIsAClearError) {
  VIREN_START_PACS(env, false);
  QTcpServer taken;
  ASSERT_TRUE(taken.listen(QHostAddress::Any, static_cast<quint16>(env.movePort)));
  try {
    move(env.node(), env.local(), PacsTestEnv::kStudyA1, "", (env.dir / "m").string(),
         nullProgress().range());
    FAIL() << "the C-MOVE ran with its port taken";
  } catch (const DimseError& e) {
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(env.movePort)), std::string::npos);
  }
}

TEST(DimseMove, UnknownCallingAetIsAClearError) {
  VIREN_START_PACS(env);
  LocalAe stranger{"STRANGER", freeTcpPort()};
  const auto t0 = std::chrono::steady_clock::now();
  try {
    move(env.node(), stranger, PacsTestEnv::kStudyA1, "", (env.dir / "m").string(),
         nullProgress().range());
    FAIL() << "a C-MOVE to an AE title Orthanc does not know succeeded";
  } catch (const DimseError& e) {
    EXPECT_NE(std::string(e.what()).find("STRANGER"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(15));
}

// Orthanc knows VIREN at env.movePort; the workstation listens on another port, so the node
// cannot deliver: nothing arrives and the error names the destination it must know.
TEST(DimseMove, DestinationTheNodeCannotReachIsAClearError) {
  VIREN_START_PACS(env);
  const LocalAe elsewhere{"VIREN", freeTcpPort()};
  ASSERT_NE(elsewhere.port, env.movePort);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    move(env.node(), elsewhere, PacsTestEnv::kStudyA1, "", (env.dir / "m").string(),
         nullProgress().range());
    FAIL() << "a C-MOVE the node could not deliver succeeded";
  } catch (const DimseError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("know the destination VIREN"), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(elsewhere.port)), std::string::npos) << what;
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
}

}  // namespace
}  // namespace viren::test
