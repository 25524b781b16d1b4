// `viren-cli db` (modules/dicomnet/plugin/DbCommand.cpp): the contract of import, list and
// remove, its exit codes, the default database in the user's data folder, and an import killed
// in the middle. Runs the built viren-cli; HOME and XDG_DATA_HOME always point into a scratch
// folder, so the real user folder is never touched.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QThread>
#include <QVariant>
#include <chrono>
#include <filesystem>
#include <set>

#include "StudyDbFixture.h"
#include "TestData.h"
#include "viren/dicomnet/StudyDb.h"

namespace fs = std::filesystem;
using namespace viren;
using namespace viren::dicomnet;
using namespace viren::test;

namespace {

struct DbRun {
  int code = -1;
  std::string out, err;
  QJsonDocument json() const { return QJsonDocument::fromJson(QByteArray::fromStdString(out)); }
};

class DbCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ensureQtApplication();
    dir_ = scratchDir("studydb_cli");
    home_ = dir_ / "home";
    fs::create_directories(home_);
    db_ = (dir_ / "db" / "studies.sqlite").string();
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  QProcessEnvironment environment() const {
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("HOME", QString::fromStdString(home_.string()));
    env.insert("XDG_DATA_HOME", QString::fromStdString((home_ / "data").string()));
    return env;
  }

  void start(QProcess& p, const QStringList& args) const {
    p.setProcessEnvironment(environment());
    p.start(QString(VIREN_BINARY_DIR) + "/bin/viren-cli", QStringList{"db"} + args);
  }

  /// `viren-cli db ARGS`, at most two minutes.
  DbRun db(const QStringList& args) const {
    QProcess p;
    start(p, args);
    DbRun r;
    if (!p.waitForFinished(120000)) {
      p.kill();
      p.waitForFinished(5000);
      r.err = "viren-cli did not finish in 2 minutes";
      return r;
    }
    r.code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    r.out = p.readAllStandardOutput().toStdString();
    r.err = p.readAllStandardError().toStdString();
    return r;
  }
  QStringList withDb(const QStringList& args) const {
    return QStringList{"--db", QString::fromStdString(db_)} + args;
  }
  static QString q(const fs::path& p) { return QString::fromStdString(p.string()); }

  fs::path dir_, home_;
  std::string db_;
};

TEST_F(DbCli, ImportListAndRemove) {
  InstanceSpec a;
  a.identity.patientName = "DOE^JANE";
  a.identity.patientId = "PID-1";
  a.identity.studyDate = "20240105";
  a.identity.seriesNumber = "1";
  const std::string studyA = newUid();
  ASSERT_FALSE(writeSeries(dir_ / "in" / "a", studyA, 3, a).empty());
  InstanceSpec b;
  b.modality = "MR";
  b.identity.patientName = "ROE^RICHARD";
  b.identity.studyDate = "20230610";
  const std::string studyB = newUid();
  ASSERT_FALSE(writeSeries(dir_ / "in" / "b", studyB, 2, b).empty());
  std::ofstream(dir_ / "in" / "readme.txt") << "not DICOM";

  const DbRun imp = db(withDb({"import", q(dir_ / "in" / "a"), q(dir_ / "in" / "readme.txt")}));
  ASSERT_EQ(imp.code, 0) << imp.err;
  const QJsonObject s = imp.json().object();
  EXPECT_EQ(s["added"].toInt(), 3);
  EXPECT_EQ(s["skipped"].toInt(), 1);
  EXPECT_EQ(s["duplicates"].toInt(), 0);
  EXPECT_EQ(s["failed"].toInt(), 0);
  EXPECT_EQ(s["files_seen"].toInt(), 4);
  EXPECT_EQ(s["studies"].toArray(), QJsonArray{QString::fromStdString(studyA)});
  const DbRun link = db(withDb({"import", "--link", q(dir_ / "in")}));
  ASSERT_EQ(link.code, 0) << link.err;
  EXPECT_EQ(link.json().object()["added"].toInt(), 2);
  EXPECT_EQ(link.json().object()["duplicates"].toInt(), 3);

  const DbRun list = db(withDb({"list"}));
  ASSERT_EQ(list.code, 0) << list.err;
  const QJsonArray studies = list.json().array();
  ASSERT_EQ(studies.size(), 2);
  const QJsonObject first = studies[0].toObject();
  EXPECT_EQ(first["study_instance_uid"].toString().toStdString(), studyA);
  EXPECT_EQ(first["patient_name"].toString(), "DOE^JANE");
  EXPECT_EQ(first["patient_id"].toString(), "PID-1");
  EXPECT_EQ(first["study_date"].toString(), "20240105");
  EXPECT_EQ(first["modalities"].toString(), "CT");
  EXPECT_EQ(first["instance_count"].toInt(), 3);
  EXPECT_EQ(first["series_count"].toInt(), 1);
  for (const char* key :
       {"patient_birth_date", "patient_sex", "study_time", "study_description", "accession_number"})
    EXPECT_TRUE(first.contains(key)) << key;
  const QJsonObject series = first["series"].toArray()[0].toObject();
  EXPECT_EQ(series["instance_count"].toInt(), 3);
  EXPECT_EQ(series["series_number"].toString(), "1");
  EXPECT_EQ(series["modality"].toString(), "CT");
  EXPECT_TRUE(series.contains("series_instance_uid") && series.contains("series_description"));
  EXPECT_EQ(studies[1].toObject()["modalities"].toString(), "MR");

  const DbRun filtered = db(withDb({"list", "--match", "roe*", "--study-date", "20230101-"}));
  ASSERT_EQ(filtered.code, 0) << filtered.err;
  ASSERT_EQ(filtered.json().array().size(), 1);
  EXPECT_EQ(filtered.json().array()[0].toObject()["study_instance_uid"].toString().toStdString(),
            studyB);
  EXPECT_EQ(db(withDb({"list", "--modality", "US"})).json().array().size(), 0);

  std::vector<std::string> copies, linked;
  {
    StudyDb open(db_);
    for (const InstanceRecord& i : open.studyInstances(studyA)) copies.push_back(i.path);
    for (const InstanceRecord& i : open.studyInstances(studyB)) linked.push_back(i.path);
  }
  ASSERT_EQ(copies.size(), 3u);
  const DbRun rm = db(withDb({"remove", QString::fromStdString(studyA)}));
  ASSERT_EQ(rm.code, 0) << rm.err;
  EXPECT_EQ(rm.json().object()["instances"].toInt(), 3);
  for (const std::string& c : copies) EXPECT_FALSE(fs::exists(c)) << c;
  EXPECT_EQ(db(withDb({"remove", QString::fromStdString(studyB)})).code, 0);
  for (const std::string& l : linked) EXPECT_TRUE(fs::exists(l)) << l;
  EXPECT_EQ(db(withDb({"list"})).json().array().size(), 0);
  const DbRun again = db(withDb({"remove", QString::fromStdString(studyA)}));
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("no study"), std::string::npos) << again.err;
}

TEST_F(DbCli, BadArgumentsAndBadDatabasesExitTwo) {
  const QStringList usageCases[] = {{},
                                    {"frobnicate"},
                                    {"import"},
                                    {"list", "extra"},
                                    {"remove"},
                                    {"remove", "1.2", "1.3"},
                                    {"import", "--copy", "--link", "x"},
                                    {"list", "--link"},
                                    {"import", "--match", "x", "y"},
                                    {"list", "--study-date", "2024-01-01"},
                                    {"list", "--bogus"},
                                    {"--db"}};
  for (const QStringList& args : usageCases) {
    const DbRun r = db(args.isEmpty() ? QStringList{} : withDb(args));
    EXPECT_EQ(r.code, 2) << args.join(' ').toStdString() << ": " << r.err;
    EXPECT_NE(r.err.find("usage: viren-cli db"), std::string::npos)
        << args.join(' ').toStdString() << ": " << r.err;
  }
  const DbRun missing = db(withDb({"import", q(dir_ / "absent")}));
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  std::ofstream(dir_ / "text.sqlite") << "just text, long enough to be no database at all";
  const DbRun notDb = db({"--db", q(dir_ / "text.sqlite"), "list"});
  EXPECT_EQ(notDb.code, 2);
  EXPECT_NE(notDb.err.find("not a VirEn study database"), std::string::npos) << notDb.err;
  EXPECT_TRUE(notDb.out.empty());
  fs::create_directories(dir_ / "folder.sqlite");
  EXPECT_EQ(db({"--db", q(dir_ / "folder.sqlite"), "list"}).code, 2);
  const DbRun help = db({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("usage: viren-cli db"), std::string::npos);
}

TEST_F(DbCli, DefaultDatabaseIsInTheUserDataFolder) {
  ASSERT_FALSE(writeSeries(dir_ / "in", newUid(), 2).empty());
  const DbRun r = db({"import", q(dir_ / "in")});
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path expected = home_ / "data" / "VirEn" / "studies.sqlite";
  EXPECT_EQ(r.json().object()["database"].toString().toStdString(), expected.string());
  EXPECT_TRUE(fs::exists(expected));
  EXPECT_TRUE(fs::is_directory(home_ / "data" / "VirEn" / "studies.storage"));
  EXPECT_EQ(db({"list"}).json().array().size(), 1);
}

/// Instances committed in `file` (-1 while it cannot be read yet).
int committedInstances(const std::string& file) {
  if (!fs::exists(file)) return -1;
  int n = -1;
  {
    QSqlDatabase raw = QSqlDatabase::addDatabase("QSQLITE", "studydb-cli-poll");
    raw.setDatabaseName(QString::fromStdString(file));
    raw.setConnectOptions("QSQLITE_OPEN_READONLY;QSQLITE_BUSY_TIMEOUT=2000");
    if (raw.open()) {
      QSqlQuery q(raw);
      if (q.exec("SELECT count(*) FROM instances") && q.next()) n = q.value(0).toInt();
    }
    raw.close();
  }
  QSqlDatabase::removeDatabase("studydb-cli-poll");
  return n;
}

TEST_F(DbCli, KilledImportLeavesAConsistentDatabaseAndASecondImportCompletesIt) {
  constexpr int kSeries = 8, kPerSeries = 100, kTotal = kSeries * kPerSeries;
  const std::string study = newUid();
  for (int s = 0; s < kSeries; ++s)
    ASSERT_FALSE(writeSeries(dir_ / "in" / ("s" + std::to_string(s)), study, kPerSeries).empty());
  QProcess p;
  start(p, withDb({"import", q(dir_ / "in")}));
  ASSERT_TRUE(p.waitForStarted(10000));
  // SIGKILL once the first batch is committed: no chance to clean up.
  int atKill = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && p.state() == QProcess::Running) {
    atKill = committedInstances(db_);
    if (atKill >= 100) break;
    QThread::msleep(2);
  }
  ASSERT_EQ(p.state(), QProcess::Running)
      << "the import ended before it could be killed: " << p.readAllStandardError().toStdString();
  p.kill();
  ASSERT_TRUE(p.waitForFinished(10000));
  EXPECT_EQ(p.exitStatus(), QProcess::CrashExit);
  const int committed = committedInstances(db_);
  ASSERT_GE(committed, 100);
  ASSERT_LT(committed, kTotal) << "the import finished before the kill";
  std::printf("killed with %d of %d instances committed\n", committed, kTotal);

  // The database opens, is intact, and every row has its file.
  {
    StudyDb open(db_);
    const std::vector<InstanceRecord> inst = open.studyInstances(study);
    EXPECT_EQ(static_cast<int>(inst.size()), committed);
    for (const InstanceRecord& i : inst) {
      EXPECT_TRUE(i.copied);
      EXPECT_TRUE(fs::is_regular_file(i.path)) << i.path;
    }
  }
  {
    QSqlDatabase raw = QSqlDatabase::addDatabase("QSQLITE", "studydb-cli-check");
    raw.setDatabaseName(QString::fromStdString(db_));
    ASSERT_TRUE(raw.open());
    QSqlQuery check(raw);
    ASSERT_TRUE(check.exec("PRAGMA integrity_check") && check.next());
    EXPECT_EQ(check.value(0).toString(), "ok");
    ASSERT_TRUE(check.exec("PRAGMA foreign_key_check"));
    EXPECT_FALSE(check.next()) << "a row refers to a missing parent";
    check.finish();
    raw.close();
  }
  QSqlDatabase::removeDatabase("studydb-cli-check");

  // A second import completes the set, without duplicates.
  const DbRun again = db(withDb({"import", q(dir_ / "in")}));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(again.json().object()["added"].toInt(), kTotal - committed);
  EXPECT_EQ(again.json().object()["duplicates"].toInt(), committed);
  EXPECT_EQ(again.json().object()["failed"].toInt(), 0);
  StudyDb open(db_);
  const std::vector<InstanceRecord> inst = open.studyInstances(study);
  ASSERT_EQ(static_cast<int>(inst.size()), kTotal);
  std::set<std::string> sops, paths;
  for (const InstanceRecord& i : inst) {
    sops.insert(i.sopInstanceUid);
    paths.insert(i.path);
    EXPECT_TRUE(fs::is_regular_file(i.path)) << i.path;
  }
  EXPECT_EQ(static_cast<int>(sops.size()), kTotal);
  EXPECT_EQ(static_cast<int>(paths.size()), kTotal);
  ASSERT_EQ(open.studies().size(), 1u);
  EXPECT_EQ(open.studies()[0].series.size(), static_cast<std::size_t>(kSeries));
}

TEST_F(DbCli, InterruptedImportCommitsWhatItDidAndLeavesNoStrayCopy) {
  const std::string study = newUid();
  for (int s = 0; s < 8; ++s)
    ASSERT_FALSE(writeSeries(dir_ / "in" / ("s" + std::to_string(s)), study, 100).empty());
  QProcess p;
  start(p, withDb({"import", q(dir_ / "in")}));
  ASSERT_TRUE(p.waitForStarted(10000));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && p.state() == QProcess::Running &&
         committedInstances(db_) < 100)
    QThread::msleep(2);
  ASSERT_EQ(p.state(), QProcess::Running) << "the import ended before it could be stopped";
  p.terminate();  // SIGTERM: viren-cli cancels like Ctrl-C
  ASSERT_TRUE(p.waitForFinished(30000));
  EXPECT_EQ(p.exitStatus(), QProcess::NormalExit);
  EXPECT_EQ(p.exitCode(), 128 + 15);
  EXPECT_NE(p.readAllStandardError().toStdString().find("canceled"), std::string::npos);
  StudyDb open(db_);
  const std::vector<InstanceRecord> inst = open.studyInstances(study);
  EXPECT_GE(inst.size(), 100u);
  EXPECT_LT(inst.size(), 800u);
  // Every copy in storage is an instance's: the copies of the files not reached were removed,
  // and no temporary file is left.
  std::set<std::string> rows, files;
  for (const InstanceRecord& i : inst) rows.insert(i.path);
  for (const auto& e : fs::recursive_directory_iterator(open.storageDir()))
    if (e.is_regular_file()) files.insert(e.path().string());
  EXPECT_EQ(files, rows);
}

// The closing figure: the time to import a folder of 500 files (5 series of 100 slices
// of 64 x 64), by copy and by link. Printed, not asserted as a time.
TEST_F(DbCli, ImportOfFiveHundredFilesIsTimed) {
  InstanceSpec spec;
  spec.size = 64;
  for (int s = 0; s < 5; ++s)
    ASSERT_FALSE(writeSeries(dir_ / "in" / ("s" + std::to_string(s)), newUid(), 100, spec).empty());
  for (const char* mode : {"--copy", "--link"}) {
    const std::string file = (dir_ / (std::string(mode + 2) + ".sqlite")).string();
    const auto t0 = std::chrono::steady_clock::now();
    const DbRun r = db({"--db", QString::fromStdString(file), "import", mode, q(dir_ / "in")});
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.json().object()["added"].toInt(), 500);
    // The progress on stderr (viren-cli prints it every 200 ms while it changes).
    if (wall > 0.5) {
      EXPECT_NE(r.err.find("files"), std::string::npos) << r.err;
    }
    const double seconds = r.json().object()["seconds"].toDouble();
    std::printf("viren-cli db import %s of 500 files: %.2f s import, %.2f s with start-up\n", mode,
                seconds, wall);
    RecordProperty(std::string("import_seconds") + mode, std::to_string(seconds));
  }
}

}  // namespace
