// The local study database (StudyDb.h): import by copy and by link, duplicates, the study list
// and its filters, the instances' order, removing a study, cancel, the real JPEG-2000 series.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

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

class StudyDbTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ensureQtApplication();
    dir_ = scratchDir("studydb");
    dbFile_ = (dir_ / "db" / "studies.sqlite").string();
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Two studies in `in`: study A (DOE^JANE, 20240105, CT, accession ACC123) with series of 3
  /// and 2 instances; study B (ROE^RICHARD, 20230610, MR) with one series of 4 instances.
  void writeTwoStudies(const fs::path& in) {
    InstanceSpec a;
    a.identity.patientName = "DOE^JANE";
    a.identity.patientId = "PID-1";
    a.identity.patientBirthDate = "19700101";
    a.identity.patientSex = "F";
    a.identity.studyDate = "20240105";
    a.identity.studyDescription = "CT colonography";
    a.accessionNumber = "ACC123";
    a.studyTime = "101500";
    studyA_ = newUid();
    a.identity.seriesNumber = "2";
    a.seriesDescription = "supine";
    seriesA2_ = writeSeries(in / "a" / "s2", studyA_, 3, a);
    a.identity.seriesNumber = "1";
    a.seriesDescription = "scout";
    seriesA1_ = writeSeries(in / "a" / "s1", studyA_, 2, a);
    InstanceSpec b;
    b.modality = "MR";
    b.identity.patientName = "ROE^RICHARD";
    b.identity.patientId = "PID-2";
    b.identity.studyDate = "20230610";
    b.identity.studyDescription = "MR pelvis";
    b.identity.seriesNumber = "5";
    studyB_ = newUid();
    seriesB_ = writeSeries(in / "b", studyB_, 4, b);
    ASSERT_FALSE(seriesA1_.empty() || seriesA2_.empty() || seriesB_.empty());
  }

  fs::path dir_;
  std::string dbFile_;
  std::string studyA_, studyB_, seriesA1_, seriesA2_, seriesB_;
};

TEST_F(StudyDbTest, ImportsByCopyAndListsStudiesSeriesAndInstances) {
  writeTwoStudies(dir_ / "in");
  std::ofstream(dir_ / "in" / "notes.txt") << "not DICOM";
  StudyDb db(dbFile_);
  EXPECT_EQ(db.schemaVersion(), StudyDb::kSchemaVersion);
  EXPECT_EQ(db.storageDir(), (dir_ / "db" / "studies.storage").string());
  Progress progress;
  std::vector<double> fractions;
  progress.setObserver([&](const Progress& p) { fractions.push_back(p.fraction()); });
  const ImportResult r = db.import({(dir_ / "in").string()}, ImportMode::Copy, progress.range());
  EXPECT_EQ(r.filesSeen, 10);
  EXPECT_EQ(r.added, 9);
  EXPECT_EQ(r.skipped, 1);
  EXPECT_EQ(r.duplicates, 0);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(r.studyUids.size(), 2u);
  EXPECT_EQ(r.seriesUids.size(), 3u);
  EXPECT_DOUBLE_EQ(progress.fraction(), 1.0);
  EXPECT_GE(fractions.size(), 10u);

  const std::vector<StudyRecord> studies = db.studies();
  ASSERT_EQ(studies.size(), 2u);
  // Newest study date first.
  const StudyRecord& a = studies[0];
  EXPECT_EQ(a.studyInstanceUid, studyA_);
  EXPECT_EQ(a.patientName, "DOE^JANE");
  EXPECT_EQ(a.patientId, "PID-1");
  EXPECT_EQ(a.patientBirthDate, "19700101");
  EXPECT_EQ(a.patientSex, "F");
  EXPECT_EQ(a.studyDate, "20240105");
  EXPECT_EQ(a.studyTime, "101500");
  EXPECT_EQ(a.studyDescription, "CT colonography");
  EXPECT_EQ(a.accessionNumber, "ACC123");
  EXPECT_EQ(a.modalities, "CT");
  EXPECT_EQ(a.instanceCount, 5);
  ASSERT_EQ(a.series.size(), 2u);
  // Series-number order.
  EXPECT_EQ(a.series[0].seriesInstanceUid, seriesA1_);
  EXPECT_EQ(a.series[0].seriesNumber, "1");
  EXPECT_EQ(a.series[0].description, "scout");
  EXPECT_EQ(a.series[0].modality, "CT");
  EXPECT_EQ(a.series[0].instanceCount, 2);
  EXPECT_EQ(a.series[1].instanceCount, 3);
  EXPECT_EQ(studies[1].studyInstanceUid, studyB_);
  EXPECT_EQ(studies[1].modalities, "MR");
  EXPECT_EQ(studies[1].instanceCount, 4);

  // Instances in instance-number order, copied into storage/<study>/<series>/<sop>.dcm.
  const std::vector<InstanceRecord> inst = db.instances(seriesA2_);
  ASSERT_EQ(inst.size(), 3u);
  for (std::size_t i = 0; i < inst.size(); ++i) {
    EXPECT_EQ(inst[i].instanceNumber, static_cast<int>(i + 1));
    EXPECT_TRUE(inst[i].copied);
    EXPECT_EQ(fs::path(inst[i].path),
              fs::path(db.storageDir()) / studyA_ / seriesA2_ / (inst[i].sopInstanceUid + ".dcm"));
    EXPECT_TRUE(fs::is_regular_file(inst[i].path));
    EXPECT_EQ(inst[i].sopClassUid, kCtImageStorage);
  }
  const std::vector<InstanceRecord> all = db.studyInstances(studyA_);
  ASSERT_EQ(all.size(), 5u);
  EXPECT_EQ(all[0].sopInstanceUid, db.instances(seriesA1_)[0].sopInstanceUid);
  EXPECT_TRUE(db.instances("1.2.3.unknown").empty());

  const auto one = db.study(studyB_);
  ASSERT_TRUE(one.has_value());
  EXPECT_EQ(one->patientName, "ROE^RICHARD");
  EXPECT_EQ(one->series.size(), 1u);
  EXPECT_FALSE(db.study("1.2.3.unknown").has_value());
}

TEST_F(StudyDbTest, SkipsDuplicatesBySopInstanceUidAndNeverCopiesAFileOntoItself) {
  writeTwoStudies(dir_ / "in");
  StudyDb db(dbFile_);
  EXPECT_EQ(db.import({(dir_ / "in").string()}, ImportMode::Copy, nullProgress().range()).added, 9);
  // The same files again, the same instances under other names, and the storage itself.
  fs::copy(dir_ / "in" / "b", dir_ / "again", fs::copy_options::recursive);
  const ImportResult r = db.import({(dir_ / "in").string(), (dir_ / "again").string()},
                                   ImportMode::Link, nullProgress().range());
  EXPECT_EQ(r.added, 0);
  EXPECT_EQ(r.duplicates, 13);
  EXPECT_TRUE(r.studyUids.empty());
  const ImportResult s = db.import({db.storageDir()}, ImportMode::Copy, nullProgress().range());
  EXPECT_EQ(s.duplicates, 9);
  EXPECT_EQ(s.failed, 0);
  for (const InstanceRecord& i : db.studyInstances(studyA_)) EXPECT_TRUE(fs::exists(i.path));
  // The same file named twice is looked at once.
  const std::string file = (dir_ / "in" / "b" / "i0001.dcm").string();
  EXPECT_EQ(db.import({file, file}, ImportMode::Copy, nullProgress().range()).filesSeen, 1);
  EXPECT_EQ(db.studies()[1].instanceCount, 4);
}

TEST_F(StudyDbTest, LinkKeepsFilesInPlaceAndRemoveLeavesThem) {
  writeTwoStudies(dir_ / "in");
  StudyDb db(dbFile_);
  const ImportResult r =
      db.import({(dir_ / "in" / "b").string()}, ImportMode::Link, nullProgress().range());
  EXPECT_EQ(r.added, 4);
  const std::vector<InstanceRecord> inst = db.instances(seriesB_);
  ASSERT_EQ(inst.size(), 4u);
  std::set<std::string> expected;
  for (const auto& e : fs::directory_iterator(dir_ / "in" / "b"))
    expected.insert(fs::absolute(e.path()).lexically_normal().string());
  for (const InstanceRecord& i : inst) {
    EXPECT_FALSE(i.copied);
    EXPECT_EQ(expected.count(i.path), 1u) << i.path;
  }
  EXPECT_FALSE(fs::exists(fs::path(db.storageDir()) / studyB_));
  EXPECT_TRUE(db.removeStudy(studyB_));
  EXPECT_TRUE(db.studies().empty());
  for (const std::string& f : expected) EXPECT_TRUE(fs::exists(f)) << f;
}

TEST_F(StudyDbTest, RemoveStudyDeletesItsRowsCopiesAndEmptiedFoldersOnly) {
  writeTwoStudies(dir_ / "in");
  StudyDb db(dbFile_);
  db.import({(dir_ / "in" / "a").string()}, ImportMode::Copy, nullProgress().range());
  db.import({(dir_ / "in" / "b").string()}, ImportMode::Link, nullProgress().range());
  const std::vector<InstanceRecord> copies = db.studyInstances(studyA_);
  ASSERT_EQ(copies.size(), 5u);
  EXPECT_FALSE(db.removeStudy("1.2.3.not.there"));
  EXPECT_TRUE(db.removeStudy(studyA_));
  EXPECT_FALSE(db.removeStudy(studyA_));
  for (const InstanceRecord& i : copies) EXPECT_FALSE(fs::exists(i.path)) << i.path;
  EXPECT_FALSE(fs::exists(fs::path(db.storageDir()) / studyA_));
  EXPECT_TRUE(fs::exists(db.storageDir()));  // the storage folder itself stays
  EXPECT_TRUE(db.studyInstances(studyA_).empty());
  EXPECT_TRUE(db.instances(seriesA1_).empty());
  ASSERT_EQ(db.studies().size(), 1u);
  EXPECT_EQ(db.studies()[0].studyInstanceUid, studyB_);
  // The originals of the copies are untouched; the study can be imported again.
  EXPECT_EQ(
      db.import({(dir_ / "in" / "a").string()}, ImportMode::Copy, nullProgress().range()).added, 5);
}

TEST_F(StudyDbTest, FiltersByTextWildcardsDateRangeAndModality) {
  writeTwoStudies(dir_ / "in");
  StudyDb db(dbFile_);
  db.import({(dir_ / "in").string()}, ImportMode::Link, nullProgress().range());
  const auto uids = [&](const StudyFilter& f) {
    std::vector<std::string> out;
    for (const StudyRecord& r : db.studies(f)) out.push_back(r.studyInstanceUid);
    return out;
  };
  using V = std::vector<std::string>;
  StudyFilter f;
  f.text = "jane";  // a part of the name, any case
  EXPECT_EQ(uids(f), V{studyA_});
  f.text = "doe*";  // a wildcard matches the whole value
  EXPECT_EQ(uids(f), V{studyA_});
  f.text = "oe*";
  EXPECT_TRUE(uids(f).empty());
  f.text = "*OE^*";
  EXPECT_EQ(uids(f).size(), 2u);
  f.text = "PID-?";
  EXPECT_EQ(uids(f).size(), 2u);
  f.text = "pid-2";
  EXPECT_EQ(uids(f), V{studyB_});
  f.text = "acc12";  // accession number
  EXPECT_EQ(uids(f), V{studyA_});
  f.text = "pelvis";  // study description
  EXPECT_EQ(uids(f), V{studyB_});
  f.text = "50%";  // SQL wildcards are plain text
  EXPECT_TRUE(uids(f).empty());
  f = {};
  f.dateFrom = "20240101";
  EXPECT_EQ(uids(f), V{studyA_});
  f.dateFrom = "20230610";
  f.dateTo = "20230610";  // inclusive
  EXPECT_EQ(uids(f), V{studyB_});
  f.dateFrom = "";
  f.dateTo = "20221231";
  EXPECT_TRUE(uids(f).empty());
  f = {};
  f.modality = "mr";
  EXPECT_EQ(uids(f), V{studyB_});
  f.modality = "CT";
  f.text = "doe";
  f.dateFrom = "20240105";
  EXPECT_EQ(uids(f), V{studyA_});
  f.modality = "US";
  EXPECT_TRUE(uids(f).empty());
}

TEST_F(StudyDbTest, CancelKeepsTheCommittedFilesAndThrowsCanceled) {
  InstanceSpec spec;
  spec.identity.patientName = "CANCEL^ME";
  const std::string study = newUid();
  ASSERT_FALSE(writeSeries(dir_ / "in", study, 150, spec).empty());
  StudyDb db(dbFile_);
  Progress progress;
  progress.setObserver([&](const Progress& p) {
    if (p.fraction() >= 120.0 / 150 - 1e-9) const_cast<Progress&>(p).cancel();
  });
  EXPECT_THROW(db.import({(dir_ / "in").string()}, ImportMode::Copy, progress.range()), Canceled);
  // 120 files were done when cancel was seen: all of them are committed, with their files.
  const std::vector<InstanceRecord> inst = db.studyInstances(study);
  EXPECT_EQ(inst.size(), 120u);
  for (const InstanceRecord& i : inst) EXPECT_TRUE(fs::exists(i.path));
  const ImportResult r =
      db.import({(dir_ / "in").string()}, ImportMode::Copy, nullProgress().range());
  EXPECT_EQ(r.added, 30);
  EXPECT_EQ(r.duplicates, 120);
}

TEST_F(StudyDbTest, TwoDatabasesOpenSideBySideInOneThread) {
  writeTwoStudies(dir_ / "in");
  StudyDb one(dbFile_);
  StudyDb two(dbFile_);
  StudyDb other((dir_ / "other.sqlite").string());
  one.import({(dir_ / "in" / "a").string()}, ImportMode::Link, nullProgress().range());
  EXPECT_EQ(two.studies().size(), 1u);
  EXPECT_TRUE(other.studies().empty());
  EXPECT_EQ(two.import({(dir_ / "in").string()}, ImportMode::Link, nullProgress().range()).added,
            4);
  EXPECT_EQ(one.studies().size(), 2u);
}

TEST_F(StudyDbTest, MissingUidsAreSynthesizedSoOneSeriesStaysTogether) {
  InstanceSpec spec;
  spec.identity.patientId = "ANON";
  spec.identity.studyDate = "20200202";
  spec.identity.seriesNumber = "3";
  spec.studyTime = "120000";  // else GDCM writes the time of writing, one per file
  // Empty Study and Series Instance UIDs, as in the real JPEG-2000 series.
  ASSERT_FALSE(writeSeries(dir_ / "in", "", 6, spec).empty());
  for (const auto& e : fs::directory_iterator(dir_ / "in")) {
    std::string why;
    const auto h = readDicomHeader(e.path().string(), &why);
    ASSERT_TRUE(h) << why;
    EXPECT_TRUE(h->uidSynthesized);
  }
  const auto h1 = readDicomHeader((dir_ / "in" / "i0001.dcm").string());
  const auto h2 = readDicomHeader((dir_ / "in" / "i0002.dcm").string());
  ASSERT_TRUE(h1 && h2);
  EXPECT_EQ(h1->studyInstanceUid, h2->studyInstanceUid);
  EXPECT_EQ(h1->seriesInstanceUid, h2->seriesInstanceUid);
  EXPECT_NE(h1->studyInstanceUid, h1->seriesInstanceUid);
  EXPECT_EQ(h1->studyInstanceUid.rfind("2.25.", 0), 0u);
  EXPECT_LE(h1->seriesInstanceUid.size(), 64u);
  StudyDb db(dbFile_);
  const ImportResult r =
      db.import({(dir_ / "in").string()}, ImportMode::Copy, nullProgress().range());
  EXPECT_EQ(r.added, 6);
  ASSERT_EQ(r.seriesUids.size(), 1u);
  EXPECT_EQ(r.seriesUids[0], h1->seriesInstanceUid);
}

TEST_F(StudyDbTest, RealJpeg2000SeriesImportsAsOneSeriesOfTwenty) {
  VIREN_REQUIRE_SHARED_DATA(series, "dicom_jpeg2000_series");
  StudyDb db(dbFile_);
  const ImportResult r = db.import({series.string()}, ImportMode::Copy, nullProgress().range());
  EXPECT_EQ(r.added, 20);
  EXPECT_EQ(r.skipped, 0);
  EXPECT_EQ(r.failed, 0);
  ASSERT_EQ(r.studyUids.size(), 1u);
  ASSERT_EQ(r.seriesUids.size(), 1u);
  const std::vector<StudyRecord> studies = db.studies();
  ASSERT_EQ(studies.size(), 1u);
  EXPECT_EQ(studies[0].studyDate, "20221208");
  EXPECT_EQ(studies[0].modalities, "CT");
  ASSERT_EQ(studies[0].series.size(), 1u);
  EXPECT_EQ(studies[0].series[0].instanceCount, 20);
  EXPECT_EQ(studies[0].series[0].description, "CT Body 3.0");
  const std::vector<InstanceRecord> inst = db.instances(r.seriesUids[0]);
  ASSERT_EQ(inst.size(), 20u);
  for (std::size_t i = 1; i < inst.size(); ++i)
    EXPECT_LE(inst[i - 1].instanceNumber, inst[i].instanceNumber);
  // The copies are the files, byte for byte.
  for (const InstanceRecord& i : inst) {
    ASSERT_TRUE(fs::exists(i.path));
    const fs::path original = series / ("CT." + i.sopInstanceUid);
    ASSERT_TRUE(fs::exists(original)) << original;
    EXPECT_EQ(slurp(i.path), slurp(original)) << original;
  }
  // Read twice, the synthesized UIDs are the same: a second import finds only duplicates.
  EXPECT_EQ(db.import({series.string()}, ImportMode::Link, nullProgress().range()).duplicates, 20);
}

}  // namespace
