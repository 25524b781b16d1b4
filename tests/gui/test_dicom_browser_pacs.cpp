// The DICOM browser against a real PACS (Debian's Orthanc, tests/common/OrthancServer.h; every
// case skips with a message when Orthanc is absent): a node configured in Tools > PACS Nodes...,
// a query with the pane's filters fills the tree, expanding a study queries its series, a
// retrieve by C-GET (and by C-MOVE to the workstation's storage SCP) puts the series into the
// local database and "Open retrieved" opens it in the slice views; and the pane's screenshot
// after a query against tests/baselines/dicom_browser_query.png (fixed synthetic studies and
// UIDs, fixed dates in the date fields, no settings).
#include <gtest/gtest.h>

#include <QComboBox>
#include <QDateEdit>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QTest>
#include <QTreeView>
#include <memory>

#include "DicomBrowserTestSupport.h"
#include "GuiTestSupport.h"
#include "ImageCompare.h"
#include "MainWindow.h"
#include "OrthancServer.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {

constexpr int kCols = 48, kRows = 40;

class DicomBrowserPacs : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() {
    setUpSuite("gui_dicom_browser_pacs");
    localPort = test::freeTcpPort();
    test::OrthancServer::Options o;
    o.modalities["viren"] = {"VIREN", "127.0.0.1", localPort};
    server = new test::OrthancServer(o);
    std::string why;
    if (!server->start(&why)) {
      skipWhy = why;
      return;
    }
    // SMITH^ANNA: CT Colonography (#2 Supine 6, #3 Prone 4) and MR Pelvis (#1 T2 axial 3);
    // DOE^JOHN: CT Abdomen (#5 Portal venous 5).
    auto series = [](std::string name, std::string id, std::string sex, std::string study,
                     std::string date, std::string description, std::string accession,
                     std::string seriesUid, std::string number, std::string seriesDescription,
                     std::string modality, int slices) {
      test::SyntheticSeries s;
      s.patientName = name;
      s.patientId = id;
      s.patientSex = sex;
      s.patientBirthDate = id == "P001" ? "19600102" : "19551230";
      s.studyUid = study;
      s.studyDate = date;
      s.studyDescription = description;
      s.accessionNumber = accession;
      s.seriesUid = seriesUid;
      s.seriesNumber = number;
      s.seriesDescription = seriesDescription;
      s.modality = modality;
      s.slices = slices;
      s.cols = kCols;
      s.rows = kRows;
      return s;
    };
    const std::vector<test::SyntheticSeries> all{
        series("SMITH^ANNA", "P001", "F", "1.2.826.0.1.3680043.9.7.201", "20240315",
               "CT Colonography", "ACC100", "1.2.826.0.1.3680043.9.7.201.2", "2", "Supine", "CT",
               6),
        series("SMITH^ANNA", "P001", "F", "1.2.826.0.1.3680043.9.7.201", "20240315",
               "CT Colonography", "ACC100", "1.2.826.0.1.3680043.9.7.201.3", "3", "Prone", "CT", 4),
        series("SMITH^ANNA", "P001", "F", "1.2.826.0.1.3680043.9.7.202", "20230601", "MR Pelvis",
               "ACC200", "1.2.826.0.1.3680043.9.7.202.1", "1", "T2 axial", "MR", 3),
        series("DOE^JOHN", "P002", "M", "1.2.826.0.1.3680043.9.7.203", "20240110", "CT Abdomen",
               "ACC300", "1.2.826.0.1.3680043.9.7.203.5", "5", "Portal venous", "CT", 5)};
    for (std::size_t i = 0; i < all.size(); ++i) {
      const auto files =
          test::writeSyntheticSeries((dir / ("series" + std::to_string(i))).string(), all[i]);
      if (files.empty() || !server->uploadAll(files, &why)) {
        skipWhy = "could not fill Orthanc: " + why;
        return;
      }
    }
  }
  static void TearDownTestSuite() {
    delete server;
    server = nullptr;
    WorkstationSuite::TearDownTestSuite();
  }
  void SetUp() override {
    WorkstationSuite::SetUp();
    if (!skipWhy.empty()) GTEST_SKIP() << skipWhy;
  }

  /// Adds the Orthanc node through Tools > PACS Nodes... (C-MOVE when `move`).
  void addNode(MainWindow& w, bool move) {
    QAction* nodes = test::findAction(&w, "PACS Nodes...");
    ASSERT_NE(nodes, nullptr);
    test::withDialog(nodes, [move](QDialog* d) {
      d->findChild<QPushButton*>("pacsNodeAdd")->click();
      d->findChild<QLineEdit*>("pacsNodeName")->setText("Orthanc");
      d->findChild<QLineEdit*>("pacsNodeAet")->setText(QString::fromStdString(server->aet()));
      d->findChild<QLineEdit*>("pacsNodeHost")->setText("127.0.0.1");
      d->findChild<QSpinBox*>("pacsNodePort")->setValue(server->dicomPort());
      d->findChild<QComboBox*>("pacsNodeRetrieve")->setCurrentIndex(move ? 1 : 0);
      d->findChild<QLineEdit*>("pacsLocalAet")->setText("VIREN");
      d->findChild<QSpinBox*>("pacsLocalPort")->setValue(localPort);
      // The C-ECHO test of the node, off the GUI thread, with its result line.
      d->findChild<QPushButton*>("pacsNodeTest")->click();
      auto* result = d->findChild<QLabel*>("pacsNodeTestResult");
      for (int i = 0;
           i < 500 && !result->text().contains("succeeded") && !result->text().contains("failed");
           ++i)
        QTest::qWait(20);
      EXPECT_TRUE(result->text().contains("succeeded")) << result->text().toStdString();
      d->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok)->click();
    });
  }

  /// Chooses the node as the source and queries with `text`; returns the tree.
  QTreeView* query(MainWindow& w, const QString& text) {
    auto* source = w.findChild<QComboBox*>("dicomSource");
    EXPECT_EQ(source->count(), 2);
    source->setCurrentIndex(1);
    w.findChild<QLineEdit*>("dicomSearch")->setText(text);
    w.findChild<QPushButton*>("dicomQuery")->click();
    test::waitIdle(w);
    return w.findChild<QTreeView*>("dicomTree");
  }

  /// Expands a study of the query and waits for its series.
  static void expandStudy(MainWindow& w, QTreeView* tree, const QModelIndex& study) {
    tree->expand(study.parent());
    tree->expand(study);
    QTest::qWait(50);
    test::waitIdle(w);
  }

  static inline test::OrthancServer* server = nullptr;
  static inline std::string skipWhy;
  static inline int localPort = 0;
};

}  // namespace

TEST_F(DicomBrowserPacs, QueryFillsTheTreeAndRetrieveByGetOpens) {
  MainWindow w(*modules, *plugins, {false, false});
  w.uiContext().studyDatabase = QString::fromStdString((dir / "get.sqlite").string());
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(w.layouts().applyPreset("DICOM Browser"));
  addNode(w, false);
  QTreeView* tree = query(w, "");
  ASSERT_NE(tree, nullptr);
  QAbstractItemModel* model = tree->model();
  ASSERT_EQ(model->rowCount(), 2) << w.findChild<QLabel*>("dicomStatus")->text().toStdString();
  // The search: patient ID, name or accession number (three C-FINDs merged).
  query(w, "P002");
  ASSERT_EQ(model->rowCount(), 1);
  EXPECT_EQ(model->index(0, 0).data().toString(), "DOE, JOHN");
  query(w, "ACC1*");
  ASSERT_EQ(model->rowCount(), 1);
  ASSERT_EQ(model->rowCount(model->index(0, 0)), 1);
  // The modality filter (ModalitiesInStudy).
  w.findChild<QComboBox*>("dicomModality")->setCurrentText("MR");
  query(w, "smith");
  ASSERT_EQ(model->rowCount(), 1);
  ASSERT_EQ(model->rowCount(model->index(0, 0)), 1);
  EXPECT_EQ(model->index(0, 0, model->index(0, 0)).data().toString(), "MR Pelvis");
  w.findChild<QComboBox*>("dicomModality")->setCurrentIndex(0);
  query(w, "smith");
  const QModelIndex anna = model->index(0, 0);
  ASSERT_EQ(model->rowCount(anna), 2);
  const QModelIndex ct = model->index(0, 0, anna);
  EXPECT_EQ(ct.data().toString(), "CT Colonography");
  expandStudy(w, tree, ct);
  ASSERT_EQ(model->rowCount(ct), 2);
  const QModelIndex supine = model->index(0, 0, ct);
  EXPECT_EQ(supine.data().toString(), "#2  Supine");
  EXPECT_EQ(model->index(0, 7, ct).data().toString(), "6");

  // Retrieve the series by C-GET: into the database, then "Open retrieved".
  tree->setCurrentIndex(supine);
  w.findChild<QPushButton*>("dicomRetrieve")->click();
  test::waitIdle(w);
  auto* status = w.findChild<QLabel*>("dicomStatus");
  EXPECT_TRUE(status->text().contains("Retrieved 6 instances")) << status->text().toStdString();
  auto* open = w.findChild<QPushButton*>("dicomOpenRetrieved");
  ASSERT_TRUE(open->isVisible());
  open->click();
  for (int i = 0; i < 50 && !w.isBusy() && !w.viewer().volume(); ++i) QTest::qWait(20);
  test::waitIdle(w);
  ASSERT_TRUE(w.viewer().volume()) << status->text().toStdString();
  EXPECT_EQ(w.viewer().volume()->geometry().dimensions,
            (std::array<std::int64_t, 3>{kCols, kRows, 6}));
  // The local database has it now.
  w.findChild<QComboBox*>("dicomSource")->setCurrentIndex(0);
  ASSERT_EQ(model->rowCount(), 1);
  const QModelIndex local = model->index(0, 0, model->index(0, 0));
  EXPECT_EQ(local.data().toString(), "CT Colonography");
  EXPECT_EQ(model->rowCount(local), 1);  // only the series retrieved
}

TEST_F(DicomBrowserPacs, RetrieveAStudyByMove) {
  MainWindow w(*modules, *plugins, {false, false});
  w.uiContext().studyDatabase = QString::fromStdString((dir / "move.sqlite").string());
  w.show();
  ASSERT_TRUE(w.layouts().applyPreset("DICOM Browser"));  // the local list fills when shown
  addNode(w, true);
  QTreeView* tree = query(w, "DOE*");
  QAbstractItemModel* model = tree->model();
  ASSERT_EQ(model->rowCount(), 1);
  tree->setCurrentIndex(model->index(0, 0, model->index(0, 0)));
  w.findChild<QPushButton*>("dicomRetrieve")->click();
  test::waitIdle(w);
  auto* status = w.findChild<QLabel*>("dicomStatus");
  EXPECT_TRUE(status->text().contains("Retrieved 5 instances")) << status->text().toStdString();
  w.findChild<QComboBox*>("dicomSource")->setCurrentIndex(0);
  ASSERT_EQ(model->rowCount(), 1);
  EXPECT_EQ(model->index(0, 0).data().toString(), "DOE, JOHN");
  EXPECT_EQ(model->index(0, 7, model->index(0, 0)).data().toString(), "5");
}

// The pane after a query, with the first CT study expanded and its supine series retrieved (its
// thumbnail shown), against the baseline (text rendering is the same on the same fonts; a 24
// level tolerance and 2 % of pixels allow for antialiasing). With VIREN_BROWSER_SHOT set, the
// whole window is written there once the retrieved series is open (for a look by eye).
TEST_F(DicomBrowserPacs, ScreenshotAfterQuery) {
  MainWindow w(*modules, *plugins, {false, false});
  w.uiContext().studyDatabase = QString::fromStdString((dir / "shot.sqlite").string());
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(w.layouts().applyPreset("DICOM Browser"));
  addNode(w, false);
  // Fixed dates in the (disabled) date fields: the screenshot must not show today.
  w.findChild<QDateEdit*>("dicomDateFrom")->setDate(QDate(2024, 3, 8));
  w.findChild<QDateEdit*>("dicomDateTo")->setDate(QDate(2024, 3, 15));
  QTreeView* tree = query(w, "");
  QAbstractItemModel* model = tree->model();
  ASSERT_EQ(model->rowCount(), 2);
  const QModelIndex anna = model->index(0, 0);  // the newest study's patient first
  ASSERT_EQ(anna.data().toString(), "SMITH, ANNA");
  const QModelIndex ct = model->index(0, 0, anna);
  ASSERT_EQ(ct.data().toString(), "CT Colonography");
  expandStudy(w, tree, ct);
  ASSERT_EQ(model->rowCount(ct), 2);
  tree->setCurrentIndex(model->index(0, 0, ct));
  w.findChild<QPushButton*>("dicomRetrieve")->click();
  test::waitIdle(w);  // the retrieve, then the thumbnail
  QTest::qWait(200);
  EXPECT_FALSE(model->index(0, 0, ct).data(Qt::DecorationRole).isNull());
  auto* dock = w.findChild<QDockWidget*>("viren.dicomnet.browser");
  ASSERT_TRUE(dock->isVisible());
  // The pane at the size the preset gives it in the 1400 x 900 window.
  const QImage shot = dock->widget()->grab().toImage();
  const std::string why = test::checkBaseline(shot, "dicom_browser_query", 24, 0.02);
  EXPECT_TRUE(why.empty()) << why;
  if (const QByteArray out = qgetenv("VIREN_BROWSER_SHOT"); !out.isEmpty()) {
    w.findChild<QPushButton*>("dicomOpenRetrieved")->click();
    for (int i = 0; i < 50 && !w.isBusy() && !w.viewer().volume(); ++i) QTest::qWait(20);
    test::waitIdle(w);
    QTest::qWait(300);
    w.grab().save(QString::fromLocal8Bit(out));
  }
}

// File > Send to PACS... with a node: the open study's DICOM files (the 4 slices of the series
// opened) go to the node by C-STORE (Orthanc counts them).
TEST_F(DicomBrowserPacs, SendTheOpenStudyToPacs) {
  ASSERT_TRUE(test::writeBrowserStudies(dir / "to_send"));
  MainWindow w(*modules, *plugins, {false, false});
  w.uiContext().studyDatabase = QString::fromStdString((dir / "send.sqlite").string());
  w.show();
  QAction* send = test::findAction(&w, "Send to PACS...");
  ASSERT_NE(send, nullptr);
  ASSERT_TRUE(test::openAndWait(
                  w, QString::fromStdString((dir / "to_send" / "ct_prone" / "s0.dcm").string()))
                  .first);
  addNode(w, false);
  const int before = server->countInstances();
  test::withDialog(send, [](QDialog* d) {
    auto* study = d->findChild<QRadioButton*>("sendStudy");
    ASSERT_TRUE(study->isEnabled());
    EXPECT_TRUE(study->text().contains("4 files")) << study->text().toStdString();
    study->setChecked(true);
    d->findChild<QPushButton*>("sendButton")->click();
  });
  test::waitIdle(w);
  EXPECT_EQ(server->countInstances(), before + 4);
}
