// The study's lifecycle in the workstation: opening a second study closes the first with all
// its items, markers and views (asking about unsaved work when interactive: save / discard /
// cancel); File > Close Study; saving the study's work; adding a volume of the same patient and
// refusing one of another; the patient's identity in the title and the views, hidden when
// anonymized; window/level kept per volume; the Tools menu listing each entry once.
#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QAction>
#include <QApplication>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QTest>
#include <QTimer>
#include <filesystem>
#include <set>

#include "DicomSeriesWriter.h"
#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "SmallDisk.h"
#include "viren/core/LabelMap.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/ui/PatientOverlay.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;
using namespace viren::test;
namespace fs = std::filesystem;

namespace {

class StudyLifecycle : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("viren_study_lifecycle"); }

  /// Unsaved work on the open study: a label map and seeds, added through the undo stack.
  static void addWork(MainWindow& w) {
    auto vol = w.study().itemAs<VolumeItem>(w.study().activeVolume());
    ASSERT_TRUE(vol);
    auto lm = LabelMapItem::emptyLike(*vol->volume());
    lm->setName("colon mask");
    lm->setProvenance({{vol->id()}, "segment", ""});
    lm->voxels()[0] = 1;
    w.study().addItemUndoable(lm);
    auto seeds = std::make_shared<SeedsItem>();
    seeds->points().push_back(vol->volume()->geometry().worldCenter());
    seeds->setProvenance({{vol->id()}, "seeds", ""});
    w.study().addItemUndoable(seeds);
    ASSERT_TRUE(w.study().isModified());
    ASSERT_FALSE(w.viewer().overlays().labelMaps.empty());
    ASSERT_FALSE(w.viewer().overlays().seeds.empty());
  }

  /// Presses `button` of the unsaved-study question as soon as it shows.
  static void answerUnsavedQuestion(QMessageBox::StandardButton button, bool* asked) {
    auto* timer = new QTimer(qApp);
    timer->setInterval(20);
    QObject::connect(timer, &QTimer::timeout, [timer, button, asked] {
      auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
      if (!box || box->objectName() != "UnsavedStudyBox") return;
      *asked = true;
      box->button(button)->click();
      timer->deleteLater();
    });
    timer->start();
  }

  /// Saves the study's work (not interactive: into the save folder) and waits; true when saved.
  static bool saveAndWait(MainWindow& w) {
    bool finished = false, saved = false;
    w.saveStudyWork([&](bool ok) {
      finished = true;
      saved = ok;
    });
    for (int i = 0; i < 500 && !finished; ++i) QTest::qWait(20);
    EXPECT_TRUE(finished);
    return saved;
  }
};

}  // namespace

TEST_F(StudyLifecycle, OpeningASecondStudyClosesTheFirstWithItsItemsAndMarkers) {
  MainWindow w(*modules, *plugins, {false, false});
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  addWork(w);
  ItemId closedSignals = 0;
  QObject::connect(&w.study(), &Study::aboutToClear, [&] { ++closedSignals; });
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  EXPECT_EQ(closedSignals, 1u);
  ASSERT_EQ(w.study().items().size(), 1u) << "the first study's items were kept";
  EXPECT_TRUE(w.study().itemAs<VolumeItem>(w.study().activeVolume()));
  EXPECT_FALSE(w.study().isModified());
  EXPECT_FALSE(w.study().undoStack().canUndo()) << "undo would bring back the other study's work";
  EXPECT_TRUE(w.viewer().overlays().labelMaps.empty());
  EXPECT_TRUE(w.viewer().overlays().seeds.empty());
}

TEST_F(StudyLifecycle, CancelKeepsTheStudyDiscardClosesIt) {
  MainWindow w(*modules, *plugins, {false, true});
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  addWork(w);
  const std::size_t before = w.study().items().size();
  bool asked = false;
  answerUnsavedQuestion(QMessageBox::Cancel, &asked);
  auto [ok, error] = test::openAndWait(w, QString::fromStdString(phantomPath), false);
  EXPECT_TRUE(asked);
  EXPECT_FALSE(ok);
  EXPECT_EQ(w.study().items().size(), before) << "Cancel must leave the open study as it was";
  EXPECT_TRUE(w.study().isModified());

  asked = false;
  answerUnsavedQuestion(QMessageBox::Discard, &asked);
  std::tie(ok, error) = test::openAndWait(w, QString::fromStdString(phantomPath), false);
  EXPECT_TRUE(asked);
  EXPECT_TRUE(ok) << error.toStdString();
  EXPECT_EQ(w.study().items().size(), 1u);
  EXPECT_FALSE(w.study().isModified());
}

TEST_F(StudyLifecycle, AFailedOpenLeavesTheStudyAsItWas) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  addWork(w);
  const std::size_t before = w.study().items().size();
  const auto [ok, error] =
      test::openAndWait(w, QString::fromStdString((dir / "missing.nrrd").string()));
  EXPECT_FALSE(ok);
  EXPECT_EQ(w.study().items().size(), before);
  EXPECT_TRUE(w.study().isModified());
}

TEST_F(StudyLifecycle, CloseStudyEmptiesTheWindow) {
  MainWindow w(*modules, *plugins, {false, false});
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  addWork(w);
  w.closeStudy();
  EXPECT_TRUE(w.study().items().empty());
  EXPECT_FALSE(w.viewer().volume());
  EXPECT_TRUE(w.viewer().overlays().labelMaps.empty());
  EXPECT_EQ(w.windowTitle(), "VirEn Workstation");
  // The menu entry is there, once.
  int entries = 0;
  for (QAction* a : w.findChildren<QAction*>())
    if (a->text().remove('&') == "Close Study") ++entries;
  EXPECT_EQ(entries, 1);
}

TEST_F(StudyLifecycle, SaveStudyWorkWritesTheDerivedItemsAndMarksTheStudySaved) {
  const fs::path out = dir / "saved_work";
  fs::remove_all(out);
  fs::create_directories(out);
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  auto vol = w.study().itemAs<VolumeItem>(w.study().activeVolume());
  auto derived = std::make_shared<VolumeItem>(std::make_shared<Volume>(vol->volume()->clone()));
  derived->setName("head smoothed / median");  // the slash must not make a folder
  derived->setProvenance({{vol->id()}, "median", "radius 1"});
  w.study().addItemUndoable(derived);
  ASSERT_TRUE(w.study().isModified());
  w.setSaveFolder(QString::fromStdString(out.string()));
  EXPECT_TRUE(saveAndWait(w));
  EXPECT_TRUE(fs::exists(out / "head_smoothed___median.nrrd"));
  EXPECT_FALSE(w.study().isModified());
  // The source volume (read from a file) is not written again.
  int files = 0;
  for (const auto& e : fs::directory_iterator(out)) files += e.path().extension() == ".nrrd";
  EXPECT_EQ(files, 1);
}

TEST_F(StudyLifecycle, SaveStudyWorkWritesLabelMapsAndPathsThatLoadBack) {
  const fs::path out = dir / "saved_items";
  fs::remove_all(out);
  fs::create_directories(out);
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  addWork(w);  // "colon mask"
  const ItemId vol = w.study().activeVolume();
  PathData d;
  d.pointsMm = {{1.5, 2.25, 3}, {10, 12.5, -4.125}, {20, 20, -8}};
  d.radiusMm = {3, 4, 5};
  d.closeMm = 2;
  auto path = std::make_shared<PathItem>(d);
  path->setName("colon path");
  path->setProvenance({{vol}, "centerline", ""});
  w.study().addItemUndoable(path);
  w.setSaveFolder(QString::fromStdString(out.string()));
  ASSERT_TRUE(saveAndWait(w));
  ASSERT_TRUE(fs::exists(out / "colon_mask.seg.nrrd"));
  ASSERT_TRUE(fs::exists(out / "colon_path.path.json"));
  // Both load back through the plugins' loaders.
  w.closeStudy();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  for (const char* option : {"labelmap", "path"}) {
    const fs::path file =
        out / (std::string(option) == "path" ? "colon_path.path.json" : "colon_mask.seg.nrrd");
    bool done = false, ok = false;
    QString why;
    ASSERT_TRUE(
        w.loadItem(option, QString::fromStdString(file.string()), [&](bool o, const QString& e) {
          done = true;
          ok = o;
          why = e;
        }));
    for (int i = 0; i < 500 && !done; ++i) QTest::qWait(20);
    EXPECT_TRUE(ok) << option << ": " << why.toStdString();
  }
  test::waitIdle(w);
  ASSERT_EQ(w.study().itemsOf<LabelMapItem>().size(), 1u);
  EXPECT_EQ(w.study().itemsOf<LabelMapItem>().front()->voxels()[0], 1);
  ASSERT_EQ(w.study().itemsOf<PathItem>().size(), 1u);
  const PathData back = w.study().itemsOf<PathItem>().front()->data();
  ASSERT_EQ(back.pointsMm.size(), 3u);
  EXPECT_DOUBLE_EQ(back.pointsMm[1][2], -4.125);
  EXPECT_EQ(back.radiusMm, d.radiusMm);
  EXPECT_DOUBLE_EQ(back.closeMm, 2);
}

TEST_F(StudyLifecycle, TheTitleAndTheViewsNameThePatientUnlessAnonymized) {
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1200, 800);
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  auto vol = w.study().itemAs<VolumeItem>(w.study().activeVolume());
  VolumeMetadata& md = vol->volume()->metadata();
  md.patientName = "DOE^JANE";
  md.patientId = "P-0042";
  md.patientBirthDate = "19610203";
  md.patientSex = "F";
  md.studyDescription = "CT COLONOGRAPHY";
  md.studyDate = "20261219";
  md.institutionName = "General Hospital";
  w.study().setActiveVolume(0);
  w.study().setActiveVolume(vol->id());
  EXPECT_TRUE(w.windowTitle().contains("DOE, JANE")) << w.windowTitle().toStdString();
  EXPECT_TRUE(w.windowTitle().contains("P-0042"));
  EXPECT_TRUE(w.windowTitle().contains("CT COLONOGRAPHY"));
  SliceView* axial = w.sliceView(0);
  ASSERT_TRUE(axial);
  QTest::qWait(200);
  auto corner = [&] { return axial->grab().toImage().copy(0, 0, axial->width() / 2, 60); };
  const QImage named = corner();
  QAction* anonymize = w.findChild<QAction*>("AnonymizeDisplay");
  ASSERT_TRUE(anonymize);
  anonymize->setChecked(true);
  QTest::qWait(200);
  EXPECT_FALSE(w.windowTitle().contains("DOE")) << w.windowTitle().toStdString();
  EXPECT_FALSE(w.windowTitle().contains("P-0042"));
  EXPECT_TRUE(w.windowTitle().contains("Anonymized"));
  const QImage anonymous = corner();
  EXPECT_NE(named, anonymous) << "the corner overlay did not change when anonymized";
  // The name's pixels: the named corner has more light text pixels than "Anonymized".
  auto light = [](const QImage& im) {
    int n = 0;
    for (int y = 0; y < im.height(); ++y)
      for (int x = 0; x < im.width(); ++x) n += qGray(im.pixel(x, y)) > 200;
    return n;
  };
  EXPECT_GT(light(named), light(anonymous));
}

TEST_F(StudyLifecycle, WindowLevelIsKeptPerVolume) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  const ItemId a = w.study().activeVolume();
  const WindowLevel defaultA = w.viewer().windowLevel();
  bool done = false;
  w.addVolumeToStudy(QString::fromStdString(phantomPath), [&](bool ok, const QString&) {
    done = true;
    EXPECT_TRUE(ok);
  });
  for (int i = 0; i < 500 && !done; ++i) QTest::qWait(20);
  ASSERT_EQ(w.study().itemsOf<VolumeItem>().size(), 2u);
  const ItemId b = w.study().activeVolume();
  ASSERT_NE(a, b);
  w.viewer().setWindowLevel({400, 40});  // soft tissue on b
  w.study().setActiveVolume(a);
  EXPECT_EQ(w.viewer().windowLevel(), defaultA) << "a got b's window";
  w.viewer().setWindowLevel({1500, -600});  // lung on a
  w.study().setActiveVolume(b);
  EXPECT_EQ(w.viewer().windowLevel(), (WindowLevel{400, 40}));
  w.study().setActiveVolume(a);
  EXPECT_EQ(w.viewer().windowLevel(), (WindowLevel{1500, -600}));
}

TEST_F(StudyLifecycle, AVolumeOfAnotherPatientIsNotAddedToTheStudy) {
  // A small DICOM series of patient P-2.
  const fs::path series = dir / "other_patient";
  fs::remove_all(series);
  fs::create_directories(series);
  DicomIdentity patient;
  patient.patientName = "ROE^RICHARD";
  patient.patientId = "P-2";
  for (int k = 0; k < 4; ++k)
    ASSERT_TRUE(writeSmallCtSlice((series / ("s" + std::to_string(k) + ".dcm")).string(), k, 16, 16,
                                  "other patient", "1.2.826.0.1.3680043.2.1125.77.1", patient));
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  w.study().itemAs<VolumeItem>(w.study().activeVolume())->volume()->metadata().patientId = "P-1";
  bool done = false, added = true;
  QString why;
  w.addVolumeToStudy(QString::fromStdString(series.string()), [&](bool ok, const QString& e) {
    done = true;
    added = ok;
    why = e;
  });
  for (int i = 0; i < 500 && !done; ++i) QTest::qWait(20);
  ASSERT_TRUE(done);
  EXPECT_FALSE(added);
  EXPECT_TRUE(why.contains("another patient")) << why.toStdString();
  EXPECT_EQ(w.study().itemsOf<VolumeItem>().size(), 1u);
}

TEST_F(StudyLifecycle, TheToolsMenuListsEachEntryOnce) {
  MainWindow w(*modules, *plugins, {false, false});
  QMenu* tools = nullptr;
  for (QAction* a : w.menuBar()->actions())
    if (a->text().remove('&') == "Tools") tools = a->menu();
  ASSERT_TRUE(tools);
  std::function<void(QMenu*, const QString&)> walk;
  std::multiset<std::string> seen;
  walk = [&](QMenu* m, const QString& prefix) {
    for (QAction* a : m->actions()) {
      if (a->isSeparator()) continue;
      const QString path = prefix + "/" + a->text().remove('&');
      seen.insert(path.toStdString());
      if (a->menu()) walk(a->menu(), path);
    }
  };
  walk(tools, "Tools");
  for (const std::string& p : seen)
    EXPECT_EQ(seen.count(p), 1u) << p << " is listed more than once";
  EXPECT_EQ(seen.count("Tools/Centerline"), 1u);
}

TEST(PatientOverlay, CornerLinesFromTheTagsAndNoneOfThePatientsWhenAnonymized) {
  EXPECT_EQ(formatPersonName("DOE^JANE^^^"), "DOE, JANE");
  EXPECT_EQ(formatPersonName("DOE^JANE^M"), "DOE, JANE M");
  EXPECT_EQ(formatPersonName("Anonymous"), "Anonymous");
  EXPECT_EQ(formatDicomDate("20261219"), "2026-12-19");
  EXPECT_EQ(formatDicomDate("2026"), "2026");
  VolumeMetadata md;
  md.patientName = "DOE^JANE";
  md.patientId = "P-0042";
  md.patientBirthDate = "19610203";
  md.patientSex = "F";
  md.institutionName = "General Hospital";
  md.studyDate = "20261219";
  md.studyDescription = "CT COLONOGRAPHY";
  md.seriesNumber = "3";
  md.seriesDescription = "SUPINE 1.0";
  md.modality = "CT";
  const CornerText named = patientCornerText(md, false);
  EXPECT_EQ(named.topLeft, (QStringList{"DOE, JANE", "ID P-0042", "born 1961-02-03  F"}));
  EXPECT_EQ(named.topRight, (QStringList{"General Hospital", "2026-12-19", "CT COLONOGRAPHY",
                                         "Se 3  SUPINE 1.0  CT"}));
  const CornerText anonymous = patientCornerText(md, true);
  EXPECT_EQ(anonymous.topLeft, QStringList{"Anonymized"});
  for (const QString& line : anonymous.topLeft + anonymous.topRight) {
    EXPECT_FALSE(line.contains("DOE")) << line.toStdString();
    EXPECT_FALSE(line.contains("P-0042")) << line.toStdString();
    EXPECT_FALSE(line.contains("1961")) << line.toStdString();
    EXPECT_FALSE(line.contains("Hospital")) << line.toStdString();
  }
  EXPECT_EQ(patientTitle(md, false), "DOE, JANE (ID P-0042) - CT COLONOGRAPHY 2026-12-19");
  EXPECT_EQ(patientTitle(md, true), "Anonymized - CT COLONOGRAPHY 2026-12-19");
  EXPECT_EQ(patientTitle(VolumeMetadata{}, false), "");
}

TEST_F(StudyLifecycle, TheViewsDrawTheActiveVolumesLabelMapsOnly) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  const ItemId a = w.study().activeVolume();
  addWork(w);  // a label map and seeds on a
  bool done = false;
  w.addVolumeToStudy(QString::fromStdString(phantomPath),
                     [&](bool, const QString&) { done = true; });
  for (int i = 0; i < 500 && !done; ++i) QTest::qWait(20);
  const ItemId b = w.study().activeVolume();
  ASSERT_NE(a, b);
  EXPECT_TRUE(w.viewer().overlays().labelMaps.empty()) << "a's label map is drawn on b";
  EXPECT_TRUE(w.viewer().overlays().seeds.empty()) << "a's seeds are drawn on b";
  w.study().setActiveVolume(a);
  EXPECT_EQ(w.viewer().overlays().labelMaps.size(), 1u);
  EXPECT_EQ(w.viewer().overlays().seeds.size(), 1u);
}

TEST_F(StudyLifecycle, SaveStudyWorkOnAFullOrReadOnlyDiskFailsAndKeepsEverything) {
  for (bool readOnly : {false, true}) {
    SCOPED_TRACE(readOnly ? "read-only" : "full");
    // 16 KB: the label map of the 64 x 64 x 40 phantom, random labels (160 KB raw, about 20 KB
    // compressed), does not fit.
    SmallDisk disk(readOnly ? "save_study_ro" : "save_study_full", 16 * 1024, readOnly,
                   "colon_mask.seg.nrrd", "the user's older file");
    VIREN_REQUIRE_DISK(disk);
    MainWindow w(*modules, *plugins, {false, false});
    ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
    addWork(w);
    auto lm = w.study().itemsOf<LabelMapItem>().front();
    std::uint32_t x = 12345;
    for (std::int64_t i = 0; i < lm->volume()->geometry().voxelCount(); ++i) {
      x = x * 1664525u + 1013904223u;  // a linear congruential generator: incompressible bits
      lm->voxels()[i] = static_cast<std::uint8_t>((x >> 24) & 1);
    }
    w.setSaveFolder(QString::fromStdString(disk.dir().string()));
    EXPECT_FALSE(saveAndWait(w)) << "a failed write claimed success";
    EXPECT_TRUE(w.study().isModified()) << "the work would count as saved";
    EXPECT_EQ(slurp(disk.path("colon_mask.seg.nrrd")), "the user's older file");
    EXPECT_EQ(disk.fileCount(), 1u) << "a temporary or partial file was left";
  }
}
