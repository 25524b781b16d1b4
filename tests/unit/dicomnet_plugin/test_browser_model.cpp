// The DICOM browser's presenter (BrowserModel.h, Thumbnail.h) without a display: the patient /
// study / series tree of a study database filled by importing synthetic DICOM series, the
// filters as database filters and C-FIND queries, the tree of a query's matches, the drop rule
// of the import, and series thumbnails decoded with GDCM.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QFile>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "BrowserModel.h"
#include "DicomSeriesWriter.h"
#include "TestData.h"
#include "Thumbnail.h"

using namespace viren;
using namespace viren::dicomnet;

namespace {

// Qt SQL loads its SQLite driver as a plugin, which needs an application object.
QCoreApplication& application() {
  static int argc = 1;
  static char name[] = "viren_dicomnet_plugin_tests";
  static char* argv[] = {name, nullptr};
  static QCoreApplication app(argc, argv);
  return app;
}

/// Writes `n` slices of one series into `dir`.
void writeSeries(const std::filesystem::path& dir, int n, const std::string& description,
                 const std::string& seriesUid, const test::DicomIdentity& id) {
  std::filesystem::create_directories(dir);
  for (int k = 0; k < n; ++k)
    ASSERT_TRUE(test::writeSmallCtSlice((dir / ("s" + std::to_string(k) + ".dcm")).string(), k, 8,
                                        6, description, seriesUid, id));
}

test::DicomIdentity identity(const std::string& name, const std::string& id,
                             const std::string& studyUid, const std::string& date,
                             const std::string& description, const std::string& accession,
                             const std::string& modality = "CT") {
  test::DicomIdentity i;
  i.patientName = name;
  i.patientId = id;
  i.patientBirthDate = "19600102";
  i.patientSex = "F";
  i.studyInstanceUid = studyUid;
  i.studyDate = date;
  i.studyDescription = description;
  i.accessionNumber = accession;
  i.modality = modality;
  return i;
}

class BrowserModelDb : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    application();
    dir = test::scratchDir("dicomnet_browser_model");
    // SMITH^ANNA: a CT colonography (3 + 2 slices) and an MR study; DOE^JOHN: one CT.
    auto anna = identity("SMITH^ANNA", "P001", "1.2.826.0.1.3680043.9.7.1", "20240315",
                         "CT Colonography", "ACC100");
    anna.seriesNumber = "2";
    writeSeries(dir / "in" / "a1", 3, "Supine", "1.2.826.0.1.3680043.9.7.1.1", anna);
    anna.seriesNumber = "3";
    writeSeries(dir / "in" / "a2", 2, "Prone", "1.2.826.0.1.3680043.9.7.1.2", anna);
    auto mr = identity("SMITH^ANNA", "P001", "1.2.826.0.1.3680043.9.7.2", "20230601", "MR Pelvis",
                       "ACC200", "MR");
    mr.seriesNumber = "1";
    writeSeries(dir / "in" / "m1", 2, "T2 axial", "1.2.826.0.1.3680043.9.7.2.1", mr);
    auto john = identity("DOE^JOHN", "P002", "1.2.826.0.1.3680043.9.7.3", "20240110", "CT Abdomen",
                         "ACC300");
    john.seriesNumber = "5";
    writeSeries(dir / "in" / "j1", 4, "Portal venous", "1.2.826.0.1.3680043.9.7.3.1", john);
    db = new StudyDb((dir / "studies.sqlite").string());
    const ImportResult r =
        db->import({(dir / "in").string()}, ImportMode::Link, nullProgress().range());
    ASSERT_EQ(r.added, 11);
    ASSERT_EQ(r.failed, 0);
  }
  static void TearDownTestSuite() {
    delete db;
    db = nullptr;
    std::filesystem::remove_all(dir);
  }
  static inline std::filesystem::path dir;
  static inline StudyDb* db = nullptr;
};

QStandardItem* child(QStandardItem* parent, int row) { return parent->child(row, kColName); }
QString cell(QStandardItem* parent, int row, int column) {
  return parent->child(row, column)->text();
}

}  // namespace

TEST_F(BrowserModelDb, TreeOfTheDatabaseGroupsStudiesUnderPatients) {
  QStandardItemModel model;
  fillFromDatabase(model, db->studies());
  ASSERT_EQ(model.columnCount(), kColumnCount);
  ASSERT_EQ(model.rowCount(), 2);  // two patients
  // Newest study first: Anna's CT (2024-03-15) before John's (2024-01-10).
  QStandardItem* anna = model.item(0, kColName);
  EXPECT_EQ(anna->text(), "SMITH, ANNA");
  EXPECT_EQ(model.item(0, kColPatientId)->text(), "P001");
  EXPECT_EQ(model.item(0, kColBirthDate)->text(), "1960-01-02");
  EXPECT_EQ(model.item(0, kColSex)->text(), "F");
  EXPECT_EQ(anna->data(kRoleLevel).toInt(), int(BrowserLevel::Patient));
  ASSERT_EQ(anna->rowCount(), 2);  // the CT and the MR
  QStandardItem* ct = child(anna, 0);
  EXPECT_EQ(ct->text(), "CT Colonography");
  EXPECT_EQ(cell(anna, 0, kColDate), "2024-03-15");
  EXPECT_EQ(cell(anna, 0, kColAccession), "ACC100");
  EXPECT_EQ(cell(anna, 0, kColModality), "CT");
  EXPECT_EQ(cell(anna, 0, kColInstances), "5");
  EXPECT_EQ(ct->data(kRoleStudyUid).toString(), "1.2.826.0.1.3680043.9.7.1");
  ASSERT_EQ(ct->rowCount(), 2);
  EXPECT_EQ(child(ct, 0)->text(), "#2  Supine");
  EXPECT_EQ(cell(ct, 0, kColInstances), "3");
  EXPECT_EQ(cell(ct, 1, kColModality), "CT");
  EXPECT_EQ(child(ct, 1)->data(kRoleSeriesUid).toString(), "1.2.826.0.1.3680043.9.7.1.2");
  EXPECT_EQ(largestSeries(ct), child(ct, 0));
  EXPECT_EQ(cell(anna, 1, kColModality), "MR");
  EXPECT_EQ(model.item(1, kColName)->text(), "DOE, JOHN");
  EXPECT_EQ(findStudyItem(model, "1.2.826.0.1.3680043.9.7.3"), child(model.item(1), 0));
  EXPECT_EQ(findStudyItem(model, "9.9.9"), nullptr);
}

TEST_F(BrowserModelDb, FiltersNarrowTheTree) {
  QStandardItemModel model;
  BrowserFilter f;
  f.text = "doe";
  fillFromDatabase(model, db->studies(toStudyFilter(f)));
  ASSERT_EQ(model.rowCount(), 1);
  EXPECT_EQ(model.item(0)->text(), "DOE, JOHN");
  f.text = "ACC2*";  // accession, wildcard
  fillFromDatabase(model, db->studies(toStudyFilter(f)));
  ASSERT_EQ(model.rowCount(), 1);
  ASSERT_EQ(model.item(0)->rowCount(), 1);
  EXPECT_EQ(model.item(0)->child(0)->text(), "MR Pelvis");
  f = {};
  f.modality = "mr";
  fillFromDatabase(model, db->studies(toStudyFilter(f)));
  ASSERT_EQ(model.rowCount(), 1);
  EXPECT_EQ(model.item(0)->rowCount(), 1);
  f = {};
  f.from = QDate(2024, 1, 1);
  f.to = QDate(2024, 2, 1);
  fillFromDatabase(model, db->studies(toStudyFilter(f)));
  ASSERT_EQ(model.rowCount(), 1);
  EXPECT_EQ(model.item(0)->child(0)->text(), "CT Abdomen");
  f.text = "smith";
  fillFromDatabase(model, db->studies(toStudyFilter(f)));
  EXPECT_EQ(model.rowCount(), 0);
}

TEST_F(BrowserModelDb, ThumbnailOfAMiddleInstance) {
  const auto files = db->instances("1.2.826.0.1.3680043.9.7.3.1");
  ASSERT_EQ(files.size(), 4u);
  std::string why;
  const QImage t = renderThumbnail(files[files.size() / 2].path, 64, &why);
  ASSERT_FALSE(t.isNull()) << why;
  // 8 x 6 pixels scaled to fit 64: 64 x 48; the values grow with i + 10 j, so the window of
  // the min/max makes the top left dark and the bottom right bright.
  EXPECT_EQ(t.size(), QSize(64, 48));
  EXPECT_LT(qGray(t.pixel(1, 1)), 40);
  EXPECT_GT(qGray(t.pixel(62, 46)), 215);
  ThumbnailCache cache;
  EXPECT_FALSE(cache.contains("x"));
  cache.put("x", t);
  cache.putFailed("y");
  EXPECT_TRUE(cache.contains("y"));
  EXPECT_TRUE(cache.failed("y"));
  EXPECT_FALSE(cache.failed("x"));
  EXPECT_EQ(cache.get("x").size(), t.size());
  // A file that is no image says why.
  const auto text = dir / "not_dicom.txt";
  std::ofstream(text) << "hello";
  EXPECT_TRUE(renderThumbnail(text.string(), 64, &why).isNull());
  EXPECT_FALSE(why.empty());
}

TEST(BrowserModel, NamesDatesAndPresets) {
  EXPECT_EQ(displayName("DOE^JANE^^^"), "DOE, JANE");
  EXPECT_EQ(displayName("DOE^JANE^MARIE"), "DOE, JANE MARIE");
  EXPECT_EQ(displayName("ANONYMOUS"), "ANONYMOUS");
  EXPECT_EQ(displayName(""), "(no name)");
  EXPECT_EQ(displayDate("20240315"), "2024-03-15");
  EXPECT_EQ(displayDate("2024"), "2024");
  const QDate today(2024, 3, 15);
  EXPECT_EQ(datePresetRange(DatePreset::Today, today), std::make_pair(today, today));
  EXPECT_EQ(datePresetRange(DatePreset::Yesterday, today).first, QDate(2024, 3, 14));
  EXPECT_EQ(datePresetRange(DatePreset::Last7Days, today).first, QDate(2024, 3, 9));
  EXPECT_EQ(datePresetRange(DatePreset::Last30Days, today).first, QDate(2024, 2, 15));
  EXPECT_EQ(datePresetRange(DatePreset::LastYear, today).first, QDate(2023, 3, 16));
  EXPECT_FALSE(datePresetRange(DatePreset::Any, today).first.isValid());
  EXPECT_EQ(datePresetNames().size(), int(DatePreset::Custom) + 1);
}

TEST(BrowserModel, FiltersAsDatabaseFilterAndFindQueries) {
  BrowserFilter f;
  f.text = "  smi ";
  f.from = QDate(2024, 1, 1);
  f.modality = "ct";
  const StudyFilter s = toStudyFilter(f);
  EXPECT_EQ(s.text, "smi");
  EXPECT_EQ(s.dateFrom, "20240101");
  EXPECT_EQ(s.dateTo, "");
  EXPECT_EQ(s.modality, "CT");
  const std::vector<FindQuery> q = toFindQueries(f);
  ASSERT_EQ(q.size(), 3u);  // by name, by ID, by accession number
  EXPECT_EQ(q[0].patientName, "*smi*");
  EXPECT_EQ(q[1].patientId, "smi");
  EXPECT_EQ(q[2].accessionNumber, "smi");
  for (const FindQuery& one : q) {
    EXPECT_EQ(one.level, QueryLevel::Study);
    EXPECT_EQ(one.studyDateFrom, "20240101");
    EXPECT_EQ(one.modality, "CT");
  }
  f.text = "SMI*";
  EXPECT_EQ(toFindQueries(f)[0].patientName, "SMI*");
  EXPECT_EQ(toFindQueries(f)[1].patientId, "SMI*");
  f.text.clear();
  ASSERT_EQ(toFindQueries(f).size(), 1u);
  EXPECT_TRUE(toFindQueries(f)[0].patientName.empty());
}

TEST(BrowserModel, TreeOfAQueryAndItsSeries) {
  const FindMatch a{{"PatientName", "SMITH^ANNA"},
                    {"PatientID", "P001"},
                    {"StudyInstanceUID", "1.1"},
                    {"StudyDate", "20240315"},
                    {"StudyDescription", "CT Colonography"},
                    {"ModalitiesInStudy", "CT\\SR"}};
  const FindMatch b{{"PatientName", "SMITH^ANNA"},
                    {"PatientID", "P001"},
                    {"StudyInstanceUID", "1.2"},
                    {"NumberOfStudyRelatedInstances", "7"}};
  const FindMatch c{
      {"PatientName", "DOE^JOHN"}, {"PatientID", "P002"}, {"StudyInstanceUID", "1.3"}};
  const std::vector<FindMatch> merged = mergeMatches({{a, b}, {b, c}, {a}});
  ASSERT_EQ(merged.size(), 3u);
  QStandardItemModel model;
  fillFromFind(model, merged);
  ASSERT_EQ(model.rowCount(), 2);
  QStandardItem* anna = model.item(0);
  ASSERT_EQ(anna->rowCount(), 2);
  EXPECT_EQ(cell(anna, 0, kColModality), "CT, SR");
  EXPECT_EQ(cell(anna, 1, kColInstances), "7");
  EXPECT_EQ(child(anna, 1)->text(), "(no description)");
  QStandardItem* study = child(anna, 0);
  EXPECT_FALSE(study->data(kRoleSeriesQueried).toBool());
  ASSERT_EQ(study->rowCount(), 1);  // the placeholder that makes it expandable
  EXPECT_TRUE(child(study, 0)->data(kRoleSeriesUid).toString().isEmpty());
  EXPECT_EQ(largestSeries(study), nullptr);
  addSeriesMatches(study, {{{"SeriesInstanceUID", "1.1.3"},
                            {"SeriesNumber", "10"},
                            {"Modality", "SR"},
                            {"NumberOfSeriesRelatedInstances", "1"}},
                           {{"SeriesInstanceUID", "1.1.2"},
                            {"SeriesNumber", "2"},
                            {"SeriesDescription", "Supine"},
                            {"Modality", "CT"},
                            {"NumberOfSeriesRelatedInstances", "134"}}});
  ASSERT_EQ(study->rowCount(), 2);
  EXPECT_EQ(child(study, 0)->text(), "#2  Supine");  // by series number, not as answered
  EXPECT_EQ(cell(study, 0, kColInstances), "134");
  EXPECT_TRUE(study->data(kRoleSeriesQueried).toBool());
  EXPECT_EQ(cell(anna, 0, kColInstances), "135");  // the node did not count: the series' sum
  EXPECT_EQ(largestSeries(study), child(study, 0));
}

TEST(BrowserModel, DropRule) {
  const auto dir = test::scratchDir("dicomnet_drop");
  const std::string a = (dir / "a.dcm").string(), b = (dir / "b.dcm").string();
  ASSERT_TRUE(test::writeSmallCtSlice(a, 0, 4, 4, "x", "1.2.3.4"));
  ASSERT_TRUE(test::writeSmallCtSlice(b, 1, 4, 4, "x", "1.2.3.4"));
  const auto nrrd = dir / "head.nrrd";
  std::ofstream(nrrd) << "NRRD0004\n";
  std::filesystem::create_directories(dir / "folder");
  auto q = [](const std::filesystem::path& p) { return QString::fromStdString(p.string()); };
  EXPECT_TRUE(isDicomPart10File(q(a)));
  EXPECT_FALSE(isDicomPart10File(q(nrrd)));
  EXPECT_TRUE(dropIsForImport({q(dir / "folder")}));           // a folder: imported
  EXPECT_TRUE(dropIsForImport({q(nrrd), q(dir / "folder")}));  // with a folder in it
  EXPECT_TRUE(dropIsForImport({q(a), q(b)}));                  // several DICOM files
  EXPECT_FALSE(dropIsForImport({q(nrrd)}));                    // a volume opens as before
  EXPECT_FALSE(dropIsForImport({q(a)}));                       // so does one DICOM file
  EXPECT_FALSE(dropIsForImport({q(a), q(nrrd)}));              // mixed files: opened
  EXPECT_FALSE(dropIsForImport({}));
  std::filesystem::remove_all(dir);
}

// A real JPEG-2000 CT slice (../shared/data/dicom_jpeg2000_series): GDCM decodes it, the window
// of its header (or its min/max) gives a picture with contrast, not a flat square.
TEST(BrowserModel, ThumbnailOfARealJpeg2000Slice) {
  VIREN_REQUIRE_SHARED_DATA(series, "dicom_jpeg2000_series");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(series))
    if (e.is_regular_file()) files.push_back(e.path());
  ASSERT_FALSE(files.empty());
  std::sort(files.begin(), files.end());
  std::string why;
  const QImage t = renderThumbnail(files[files.size() / 2].string(), 96, &why);
  ASSERT_FALSE(t.isNull()) << why;
  EXPECT_EQ(std::max(t.width(), t.height()), 96);
  double sum = 0, sum2 = 0;
  for (int y = 0; y < t.height(); ++y)
    for (int x = 0; x < t.width(); ++x) {
      const double g = qGray(t.pixel(x, y));
      sum += g;
      sum2 += g * g;
    }
  const double n = double(t.width()) * t.height();
  const double sd = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
  EXPECT_GT(sd, 20.0) << "a flat thumbnail (grey level spread " << sd << ")";
}
