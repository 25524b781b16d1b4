// The DICOM browser in the workstation (issue 15): a folder dropped on the window is imported
// into the study database and the DICOM Browser pane shows it selected; the search filters the
// tree; a double click on a series opens it in the slice views; Remove Study removes a study with
// its copied files; Tools > PACS Nodes... saves a node in the settings and refuses an invalid one,
// and keeps it in memory only without settings. The PACS side (query, retrieve, screenshot) is in
// test_dicom_browser_pacs.cpp.
#include <gtest/gtest.h>

#include <QAbstractItemModel>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QLabel>
#include <QLineEdit>
#include <QMimeData>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QTest>
#include <QTreeView>
#include <QUrl>
#include <filesystem>

#include "DicomBrowserTestSupport.h"
#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "viren/core/Study.h"
#include "viren/core/StudyItem.h"
#include "viren/core/Volume.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {

class DicomBrowserGui : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() {
    setUpSuite("gui_dicom_browser");
    ASSERT_TRUE(test::writeBrowserStudies(dir / "incoming"));
  }
};

/// Drops `paths` on the window as a file manager does.
void drop(MainWindow& w, const QStringList& paths) {
  QMimeData data;
  QList<QUrl> urls;
  for (const QString& p : paths) urls << QUrl::fromLocalFile(p);
  data.setUrls(urls);
  QDropEvent event(QPointF(200, 200), Qt::CopyAction, &data, Qt::LeftButton, Qt::NoModifier);
  // Straight to the window's event handler: QApplication::notify passes a drop only during a
  // drag it runs itself.
  static_cast<QObject&>(w).event(&event);
}

}  // namespace

TEST_F(DicomBrowserGui, DroppedFolderIsImportedShownSearchedAndOpened) {
  MainWindow w(*modules, *plugins, {false, false});
  w.uiContext().studyDatabase = QString::fromStdString((dir / "drop.sqlite").string());
  w.resize(1400, 900);
  w.show();
  auto* dock = w.findChild<QDockWidget*>("viren.dicomnet.browser");
  ASSERT_NE(dock, nullptr);
  EXPECT_FALSE(dock->isVisible());  // a view of its own: the Slices layout leaves it closed
  // A single volume file is not the import's: it opens as a study, as before.
  bool accepted = false;
  for (DropHandler* h : w.uiContext().dropHandlers->all())
    accepted = accepted || h->accepts({QString::fromStdString(phantomPath)});
  EXPECT_FALSE(accepted);

  drop(w, {QString::fromStdString((dir / "incoming").string())});
  EXPECT_TRUE(w.isBusy());  // the import runs as the window's job
  test::waitIdle(w);
  EXPECT_TRUE(dock->isVisible());
  auto* tree = w.findChild<QTreeView*>("dicomTree");
  ASSERT_NE(tree, nullptr);
  QAbstractItemModel* model = tree->model();
  ASSERT_EQ(model->rowCount(), 2);  // two patients
  // The imported study is selected: the newest first (drops select the first imported study).
  const QModelIndex current = tree->currentIndex();
  ASSERT_TRUE(current.isValid());
  EXPECT_EQ(current.parent().parent(), QModelIndex());  // a study row (its parent a patient)

  // The search filters as one types (after a short pause).
  auto* search = w.findChild<QLineEdit*>("dicomSearch");
  ASSERT_NE(search, nullptr);
  search->setText("P002");
  QTest::qWait(500);
  ASSERT_EQ(model->rowCount(), 1);
  EXPECT_EQ(model->index(0, 0).data().toString(), "DOE, JOHN");
  search->setText("nobody*");
  QTest::qWait(500);
  EXPECT_EQ(model->rowCount(), 0);
  search->clear();
  QTest::qWait(500);
  ASSERT_EQ(model->rowCount(), 2);

  // Anna's CT study, its first series (supine, 6 slices): a double click opens it.
  const QModelIndex anna = model->index(0, 0);
  ASSERT_EQ(anna.data().toString(), "SMITH, ANNA");
  const QModelIndex study = model->index(0, 0, anna);
  tree->expand(anna);
  tree->expand(study);
  const QModelIndex series = model->index(0, 0, study);
  ASSERT_TRUE(series.isValid());
  EXPECT_EQ(series.data().toString(), "#2  Supine");
  // The thumbnails were rendered off the GUI thread; the series shows one.
  for (int i = 0; i < 100 && series.data(Qt::DecorationRole).isNull(); ++i) QTest::qWait(20);
  EXPECT_FALSE(series.data(Qt::DecorationRole).isNull());
  tree->scrollTo(series);
  const QRect r = tree->visualRect(series);
  ASSERT_FALSE(r.isEmpty());
  // As a mouse does it: a click, then the double click (QTest's sends only the latter).
  QTest::mouseClick(tree->viewport(), Qt::LeftButton, Qt::NoModifier, r.center());
  QTest::mouseDClick(tree->viewport(), Qt::LeftButton, Qt::NoModifier, r.center());
  for (int i = 0; i < 50 && !w.isBusy() && !w.viewer().volume(); ++i) QTest::qWait(20);
  test::waitIdle(w);
  ASSERT_TRUE(w.viewer().volume()) << w.findChild<QLabel*>("dicomStatus")->text().toStdString();
  EXPECT_EQ(w.viewer().volume()->geometry().dimensions,
            (std::array<std::int64_t, 3>{test::kBrowserCols, test::kBrowserRows, 6}));
  EXPECT_EQ(w.viewer().volume()->metadata().seriesDescription, "Supine");
  QAction* send = test::findAction(&w, "Send to PACS...");
  ASSERT_NE(send, nullptr);

  // Remove Study (no question when not interactive): John's study goes, with its copies.
  const QModelIndex john = model->index(1, 0);
  ASSERT_EQ(john.data().toString(), "DOE, JOHN");
  const auto johnsCopies = dir / "drop.storage" / "1.2.826.0.1.3680043.9.7.103";
  EXPECT_TRUE(std::filesystem::exists(johnsCopies));  // dropped files are copied
  tree->setCurrentIndex(model->index(0, 0, john));
  auto* remove = w.findChild<QPushButton*>("dicomRemove");
  ASSERT_TRUE(remove->isEnabled());
  remove->click();
  EXPECT_TRUE(w.isBusy());  // in the background, with the status bar's progress
  test::waitIdle(w);
  ASSERT_EQ(model->rowCount(), 1);
  EXPECT_EQ(model->index(0, 0).data().toString(), "SMITH, ANNA");
  EXPECT_FALSE(std::filesystem::exists(johnsCopies));
}

TEST_F(DicomBrowserGui, NodesDialogSavesANodeAndRefusesAnInvalidOne) {
  MainWindow w(*modules, *plugins, {true, false});  // settings on (the test's own file)
  w.uiContext().studyDatabase = QString::fromStdString((dir / "nodes.sqlite").string());
  w.show();
  QAction* nodes = test::findAction(&w, "PACS Nodes...");
  ASSERT_NE(nodes, nullptr);
  test::withDialog(nodes, [](QDialog* d) {
    auto* add = d->findChild<QPushButton*>("pacsNodeAdd");
    ASSERT_NE(add, nullptr);
    add->click();
    auto* ok = d->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok);
    d->findChild<QLineEdit*>("pacsNodeName")->setText("Hospital PACS");
    d->findChild<QLineEdit*>("pacsNodeAet")->setText("BAD\\AET");
    EXPECT_FALSE(ok->isEnabled());
    EXPECT_FALSE(d->findChild<QLabel*>("pacsNodeProblem")->text().isEmpty());
    d->findChild<QLineEdit*>("pacsNodeAet")->setText("HOSPACS");
    d->findChild<QLineEdit*>("pacsNodeHost")->setText("pacs.hospital.example");
    d->findChild<QSpinBox*>("pacsNodePort")->setValue(11112);
    d->findChild<QComboBox*>("pacsNodeRetrieve")->setCurrentIndex(1);
    d->findChild<QLineEdit*>("pacsLocalAet")->setText("READER1");
    EXPECT_TRUE(ok->isEnabled()) << d->findChild<QLabel*>("pacsNodeProblem")->text().toStdString();
    ok->click();
  });
  QSettings s;
  EXPECT_EQ(s.value("dicomnet/nodes/size").toInt(), 1);
  EXPECT_EQ(s.value("dicomnet/nodes/1/name").toString(), "Hospital PACS");
  EXPECT_EQ(s.value("dicomnet/nodes/1/calledAet").toString(), "HOSPACS");
  EXPECT_EQ(s.value("dicomnet/nodes/1/port").toInt(), 11112);
  EXPECT_EQ(s.value("dicomnet/nodes/1/retrieve").toString(), "move");
  EXPECT_EQ(s.value("dicomnet/localAet").toString(), "READER1");
  // The pane's source list has the node now.
  auto* source = w.findChild<QComboBox*>("dicomSource");
  ASSERT_NE(source, nullptr);
  ASSERT_EQ(source->count(), 2);
  EXPECT_EQ(source->itemText(1), "PACS: Hospital PACS");
}

TEST_F(DicomBrowserGui, WithoutSettingsNodesStayInMemory) {
  MainWindow w(*modules, *plugins, {false, false});
  w.show();
  QAction* nodes = test::findAction(&w, "PACS Nodes...");
  ASSERT_NE(nodes, nullptr);
  test::withDialog(nodes, [](QDialog* d) {
    d->findChild<QPushButton*>("pacsNodeAdd")->click();
    d->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok)->click();
  });
  EXPECT_FALSE(QSettings().contains("dicomnet/nodes/size"));
  auto* source = w.findChild<QComboBox*>("dicomSource");
  ASSERT_NE(source, nullptr);
  EXPECT_EQ(source->count(), 2);  // in memory for this run
}
