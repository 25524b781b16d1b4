// The study database against bad files and bad databases: truncated, random, empty and
// DICOMDIR files, the character set, files that are not a VirEn database, the schema's
// versions and migration, a read-only and a full disk.
#include <gdcmWriter.h>
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <QSqlDatabase>
#include <QSqlQuery>
#include <QVariant>
#include <filesystem>
#include <fstream>
#include <random>

#include "SmallDisk.h"
#include "StudyDbFixture.h"
#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/core/Progress.h"
#include "viren/dicomnet/StudyDb.h"

namespace fs = std::filesystem;
using namespace viren;
using namespace viren::dicomnet;
using namespace viren::test;

namespace {

class StudyDbFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    ensureQtApplication();
    dir_ = scratchDir("studydb_files");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

void writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

/// Runs `statements` on an SQLite file through its own Qt SQL connection.
void sqlite(const fs::path& file, const std::vector<std::string>& statements) {
  {
    QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "studydb-test-raw");
    db.setDatabaseName(QString::fromStdString(file.string()));
    ASSERT_TRUE(db.open());
    for (const std::string& s : statements) {
      QSqlQuery q(db);
      ASSERT_TRUE(q.exec(QString::fromStdString(s))) << s;
    }
    db.close();
  }
  QSqlDatabase::removeDatabase("studydb-test-raw");
}

/// A DICOMDIR: the meta header of Media Storage Directory Storage and a directory record
/// sequence, as dcmmkdir writes one.
bool writeDicomDir(const fs::path& p) {
  gdcm::Writer w;
  gdcm::File& f = w.GetFile();
  gdcm::FileMetaInformation& meta = f.GetHeader();
  setDicomString(meta, 0x0002, 0x0002, gdcm::VR::UI, "1.2.840.10008.1.3.10");
  setDicomString(meta, 0x0002, 0x0003, gdcm::VR::UI, newUid());
  setDicomString(meta, 0x0002, 0x0010, gdcm::VR::UI, "1.2.840.10008.1.2.1");
  meta.SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
  gdcm::DataSet& ds = f.GetDataSet();
  setDicomString(ds, 0x0004, 0x1130, gdcm::VR::CS, "VIREN");
  gdcm::DataElement seq(gdcm::Tag(0x0004, 0x1220));
  seq.SetVR(gdcm::VR::SQ);
  gdcm::SmartPointer<gdcm::SequenceOfItems> items = new gdcm::SequenceOfItems;
  gdcm::Item item;
  gdcm::DataSet& rec = item.GetNestedDataSet();
  setDicomString(rec, 0x0004, 0x1430, gdcm::VR::CS, "PATIENT");
  setDicomString(rec, 0x0010, 0x0020, gdcm::VR::LO, "PID");
  items->AddItem(item);
  seq.SetValue(*items);
  ds.Insert(seq);
  w.SetCheckFileMetaInformation(false);
  w.SetFileName(p.string().c_str());
  return w.Write();
}

TEST_F(StudyDbFiles, HostileFilesAreToldAndSkippedNeverACrash) {
  const fs::path good = dir_ / "good.dcm";
  InstanceSpec spec;
  spec.studyUid = newUid();
  spec.seriesUid = newUid();
  spec.sopUid = newUid();
  spec.size = 64;
  ASSERT_TRUE(writeInstance(good.string(), spec));
  const std::string bytes = slurp(good);
  const fs::path bad = dir_ / "bad";
  fs::create_directories(bad);
  // Cut inside the meta header, inside the data set, and just after DICM.
  for (std::size_t cut : {std::size_t{100}, std::size_t{140}, std::size_t{200}, std::size_t{300}})
    writeBytes(bad / ("cut" + std::to_string(cut)), bytes.substr(0, cut));
  writeBytes(bad / "empty", "");
  std::mt19937 rng(15);
  std::string random(4096, '\0');
  for (char& c : random) c = static_cast<char>(rng());
  writeBytes(bad / "random", random);
  // Random bytes after a valid preamble and marker.
  writeBytes(bad / "dicm_random", std::string(128, '\0') + "DICM" + random);
  writeBytes(bad / "text.txt", "hello, not DICOM at all\n");
  ASSERT_TRUE(writeDicomDir(bad / "DICOMDIR"));

  for (const auto& e : fs::directory_iterator(bad)) {
    std::string why;
    EXPECT_FALSE(readDicomHeader(e.path().string(), &why)) << e.path();
    EXPECT_FALSE(why.empty()) << e.path();
  }
  std::string why;
  EXPECT_FALSE(readDicomHeader((bad / "DICOMDIR").string(), &why));
  EXPECT_NE(why.find("DICOMDIR"), std::string::npos) << why;
  EXPECT_FALSE(readDicomHeader((bad / "empty").string(), &why));
  EXPECT_NE(why.find("empty"), std::string::npos) << why;
  EXPECT_FALSE(readDicomHeader((dir_ / "absent").string(), &why));
  EXPECT_FALSE(why.empty());
  const auto h = readDicomHeader(good.string(), &why);
  ASSERT_TRUE(h) << why;
  EXPECT_EQ(h->rows, 64);
  EXPECT_EQ(h->columns, 64);
  EXPECT_FALSE(h->uidSynthesized);
  EXPECT_EQ(h->path, good.string());
  // Cut inside its pixel data, the header is whole: the instance is still recorded.
  writeBytes(dir_ / "pixels_cut.dcm", bytes.substr(0, bytes.size() - 1000));
  EXPECT_TRUE(readDicomHeader((dir_ / "pixels_cut.dcm").string()));

  StudyDb db((dir_ / "s.sqlite").string());
  const ImportResult r =
      db.import({bad.string(), good.string()}, ImportMode::Copy, nullProgress().range());
  EXPECT_EQ(r.filesSeen, 10);
  EXPECT_EQ(r.skipped, 9);
  EXPECT_EQ(r.added, 1);
  EXPECT_EQ(r.failed, 0);
  const ImportResult missing =
      db.import({(dir_ / "absent").string()}, ImportMode::Copy, nullProgress().range());
  EXPECT_EQ(missing.skipped, 1);
  ASSERT_EQ(missing.errors.size(), 1u);
  EXPECT_NE(missing.errors[0].find("no such file"), std::string::npos);
}

TEST_F(StudyDbFiles, SymbolicLinksInsideFoldersAreNotFollowed) {
  InstanceSpec spec;
  const std::string study = newUid();
  ASSERT_FALSE(writeSeries(dir_ / "elsewhere", study, 2, spec).empty());
  fs::create_directories(dir_ / "in");
  fs::create_directory_symlink(dir_ / "elsewhere", dir_ / "in" / "linked_folder");
  fs::create_symlink(dir_ / "elsewhere" / "i0001.dcm", dir_ / "in" / "linked_file.dcm");
  fs::create_directory_symlink(dir_ / "in", dir_ / "in" / "loop");
  StudyDb db((dir_ / "s.sqlite").string());
  const ImportResult r =
      db.import({(dir_ / "in").string()}, ImportMode::Link, nullProgress().range());
  EXPECT_EQ(r.filesSeen, 0);
  EXPECT_EQ(r.added, 0);
  // Named on the command line, a link is what the user chose.
  EXPECT_EQ(db.import({(dir_ / "in" / "linked_folder").string()}, ImportMode::Link,
                      nullProgress().range())
                .added,
            2);
}

TEST_F(StudyDbFiles, SpecificCharacterSetIsConvertedToUtf8) {
  InstanceSpec spec;
  spec.studyUid = newUid();
  spec.seriesUid = newUid();
  spec.sopUid = newUid();
  spec.identity.characterSet = "ISO_IR 100";
  spec.identity.patientName = "M\xFCller^J\xFCrgen";  // ISO 8859-1
  spec.identity.studyDescription = "Darmspiegelung \xE0 la carte";
  ASSERT_TRUE(writeInstance((dir_ / "latin1.dcm").string(), spec));
  std::string why;
  const auto h = readDicomHeader((dir_ / "latin1.dcm").string(), &why);
  ASSERT_TRUE(h) << why;
  EXPECT_EQ(h->patientName, "M\xC3\xBCller^J\xC3\xBCrgen");
  EXPECT_EQ(h->studyDescription, "Darmspiegelung \xC3\xA0 la carte");
  StudyDb db((dir_ / "s.sqlite").string());
  db.import({(dir_ / "latin1.dcm").string()}, ImportMode::Link, nullProgress().range());
  StudyFilter f;
  f.text =
      "m\xC3\xBC"
      "ller";
  ASSERT_EQ(db.studies(f).size(), 1u);
  EXPECT_EQ(db.studies(f)[0].patientName, "M\xC3\xBCller^J\xC3\xBCrgen");
}

TEST_F(StudyDbFiles, NewEmptyAndHandMadeVersionZeroFilesAreMigrated) {
  // Absent (and its folder too), a 0-byte file, and an SQLite file without tables (version 0).
  const fs::path absent = dir_ / "new" / "folder" / "studies.sqlite";
  const fs::path zero = dir_ / "zero.sqlite";
  writeBytes(zero, "");
  const fs::path v0 = dir_ / "v0.sqlite";
  sqlite(v0, {"PRAGMA user_version = 0", "CREATE TABLE t (x)", "DROP TABLE t"});
  for (const fs::path& p : {absent, zero, v0}) {
    {
      StudyDb db(p.string());
      EXPECT_EQ(db.schemaVersion(), StudyDb::kSchemaVersion) << p;
      EXPECT_TRUE(db.studies().empty());
    }
    StudyDb again(p.string());
    EXPECT_EQ(again.schemaVersion(), StudyDb::kSchemaVersion);
    QSqlDatabase raw = QSqlDatabase::addDatabase("QSQLITE", "studydb-test-check");
    raw.setDatabaseName(QString::fromStdString(p.string()));
    ASSERT_TRUE(raw.open());
    QSqlQuery q(raw);
    ASSERT_TRUE(q.exec("PRAGMA user_version") && q.next());
    EXPECT_EQ(q.value(0).toInt(), StudyDb::kSchemaVersion);
    ASSERT_TRUE(q.exec("PRAGMA journal_mode") && q.next());
    EXPECT_EQ(q.value(0).toString(), "wal");
    ASSERT_TRUE(q.exec("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                       "('patients', 'studies', 'series', 'instances')") &&
                q.next());
    EXPECT_EQ(q.value(0).toInt(), 4);
    q.finish();
    raw.close();
    raw = QSqlDatabase();
    QSqlDatabase::removeDatabase("studydb-test-check");
  }
}

TEST_F(StudyDbFiles, NewerSchemaAndForeignFilesAreRefusedAndLeftUntouched) {
  const fs::path made = dir_ / "made.sqlite";
  { StudyDb db(made.string()); }
  sqlite(made, {"PRAGMA journal_mode = DELETE",
                "PRAGMA user_version = " + std::to_string(StudyDb::kSchemaVersion + 1)});
  const fs::path text = dir_ / "text.sqlite";
  writeBytes(text, std::string(5000, 'x'));
  const fs::path other = dir_ / "other.sqlite";
  sqlite(other, {"PRAGMA journal_mode = DELETE", "CREATE TABLE notes (body TEXT)",
                 "INSERT INTO notes VALUES ('mine')"});
  const fs::path folder = dir_ / "folder.sqlite";
  fs::create_directories(folder);
  const std::pair<fs::path, std::string> cases[] = {{made, "newer"},
                                                    {text, "not a VirEn study database"},
                                                    {other, "not a VirEn study database"},
                                                    {folder, "not a"}};
  for (const auto& [p, words] : cases) {
    const std::string before = fs::is_regular_file(p) ? slurp(p) : "";
    const auto stamp = fs::last_write_time(p);
    try {
      StudyDb db(p.string());
      ADD_FAILURE() << p << " was opened";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    if (fs::is_regular_file(p)) {
      EXPECT_EQ(slurp(p), before) << p;
      EXPECT_EQ(fs::last_write_time(p), stamp) << p;
    }
    EXPECT_FALSE(fs::exists(p.string() + "-wal")) << p;
  }
}

TEST_F(StudyDbFiles, ReadOnlyDatabaseListsButRefusesToWrite) {
  SmallDisk disk("studydb_ro", 4 << 20);
  VIREN_REQUIRE_DISK(disk);
  InstanceSpec spec;
  const std::string study = newUid();
  ASSERT_FALSE(writeSeries(dir_ / "in", study, 3, spec).empty());
  const std::string file = disk.path("studies.sqlite").string();
  {
    StudyDb db(file);
    db.import({(dir_ / "in").string()}, ImportMode::Link, nullProgress().range());
  }
  ASSERT_EQ(::mount("tmpfs", disk.dir().c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr), 0);
  {
    // Its studies can be listed; writing says why not.
    StudyDb db(file);
    EXPECT_EQ(db.studies().size(), 1u);
    EXPECT_EQ(db.instances(db.studies()[0].series[0].seriesInstanceUid).size(), 3u);
    try {
      db.import({(dir_ / "in").string()}, ImportMode::Copy, nullProgress().range());
      ADD_FAILURE() << "imported into a read-only database";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("read-only"), std::string::npos) << e.what();
    }
    EXPECT_THROW(db.removeStudy(study), IoError);
    EXPECT_EQ(db.studies().size(), 1u);
  }
  ::mount("tmpfs", disk.dir().c_str(), "tmpfs", MS_REMOUNT, nullptr);
}

TEST_F(StudyDbFiles, FullDiskFailsCleanlyAndLeavesEveryRowWithItsFile) {
  SmallDisk disk("studydb_full", 1 << 20);
  VIREN_REQUIRE_DISK(disk);
  InstanceSpec spec;
  spec.size = 64;  // about 8.5 KiB a file: 200 of them do not fit in 1 MiB
  const std::string study = newUid();
  ASSERT_FALSE(writeSeries(dir_ / "in", study, 200, spec).empty());
  const std::string file = disk.path("studies.sqlite").string();
  int failedOrThrown = 0;
  try {
    StudyDb db(file);
    const ImportResult r =
        db.import({(dir_ / "in").string()}, ImportMode::Copy, nullProgress().range());
    failedOrThrown = r.failed;
    EXPECT_LT(r.added, 200);
    EXPECT_FALSE(r.errors.empty());
  } catch (const IoError& e) {
    failedOrThrown = 1;
    EXPECT_FALSE(std::string(e.what()).empty());
  }
  EXPECT_GT(failedOrThrown, 0);
  // What was committed is whole: every row has its file.
  StudyDb db(file);
  for (const InstanceRecord& i : db.studyInstances(study))
    EXPECT_TRUE(fs::exists(i.path)) << i.path;
}

}  // namespace
