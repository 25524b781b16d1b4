// Sessions in the workstation: save and open give the reading back (items, window/level, the
// layout, the camera on its path); the unsaved-changes question on open and on close offers
// saving the session; a corrupt session is refused and the open study kept; a read-only or full
// target keeps the old file; autosave writes a recovery file while there is unsaved work (its
// owner record names this process) and a clean save removes it; an orphaned recovery (its
// process gone) is offered at start and opens as unsaved work.
#include <sys/wait.h>
#include <unistd.h>

#include <QAbstractButton>
#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMessageBox>
#include <QOpenGLWidget>
#include <QSignalSpy>
#include <QTimer>
#include <QVector3D>
#include <filesystem>
#include <fstream>

#include "Autosave.h"
#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "SmallDisk.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/LabelMap.h"
#include "viren/core/PathItem.h"
#include "viren/core/Session.h"
#include "viren/core/Study.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;
using namespace viren::test;
namespace fs = std::filesystem;

namespace {

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// Presses the button of the next message box named `name` whose text is `button`, as soon as
/// it shows; `informative` gets its informative text.
void answerBox(const QString& name, const QString& button, bool* asked,
               QString* informative = nullptr) {
  auto* timer = new QTimer(qApp);
  timer->setInterval(20);
  QObject::connect(timer, &QTimer::timeout, [=] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box || box->objectName() != name) return;
    for (QAbstractButton* b : box->buttons())
      if (b->text().remove('&') == button) {
        *asked = true;
        if (informative) *informative = box->informativeText();
        timer->deleteLater();
        b->click();
        return;
      }
  });
  timer->start();
}

/// Runs `start(done)` and waits for done(ok, error).
template <typename Start>
std::pair<bool, QString> waitFor(Start start, int ms = 30000) {
  bool finished = false, ok = false;
  QString error;
  start([&](bool o, const QString& e) {
    finished = true;
    ok = o;
    error = e;
  });
  for (int i = 0; i < ms / 20 && !finished; ++i) QTest::qWait(20);
  EXPECT_TRUE(finished);
  return {ok, error};
}

class SessionGui : public WorkstationSuite {
 protected:
  static void SetUpTestSuite() {
    setUpSuite("viren_session_gui");
    // A tube with its lumen as label map, for the navigation's round trip.
    PhantomOptions o;
    o.kind = "tube";
    o.dimensions = {60, 60, 40};
    o.spacing = {1.0, 1.0, 2.0};
    o.noiseHu = 0;
    const Volume ct = makePhantom(o);
    tubePath = (dir / "tube.nrrd").string();
    writeVolume(modules->writers, ct, tubePath, nullProgress().range());
    lumen = std::make_shared<Volume>(ct.geometry(), ScalarType::UInt8);
    for (std::int64_t i = 0; i < ct.geometry().voxelCount(); ++i)
      lumen->dataAs<std::uint8_t>()[i] = ct.dataAs<std::int16_t>()[i] < -500;
    halfZ = (o.dimensions[2] - 1) * o.spacing[2] / 2;
  }
  void SetUp() override {
    WorkstationSuite::SetUp();
    recovery = dir / ("recovery_" +
                      std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(recovery);
    qputenv("VIREN_RECOVERY_DIR", QByteArray::fromStdString(recovery.string()));
  }

  /// Unsaved work: a label map "colon mask" with `voxels` voxels set.
  static void addWork(MainWindow& w, int voxels = 1) {
    auto vol = w.study().itemAs<VolumeItem>(w.study().activeVolume());
    ASSERT_TRUE(vol);
    auto lm = LabelMapItem::emptyLike(*vol->volume());
    lm->setName("colon mask");
    lm->setProvenance({{vol->id()}, "segment", ""});
    for (int i = 0; i < voxels; ++i) lm->voxels()[i] = 1;
    w.study().addItemUndoable(lm);
    ASSERT_TRUE(w.study().isModified());
  }
  static std::pair<bool, QString> save(MainWindow& w, const fs::path& file, bool embed = false) {
    return waitFor(
        [&](auto done) { w.writeSession(QString::fromStdString(file.string()), embed, done); });
  }

  static inline std::string tubePath;
  static inline std::shared_ptr<Volume> lumen;
  static inline double halfZ = 0;
  fs::path recovery;
};

QObject* navigationOf(MainWindow& w) {
  auto* view = w.findChild<QOpenGLWidget*>("EndoscopicView");
  return view ? view->property("navigation").value<QObject*>() : nullptr;
}

double distance(const QVector3D& a, const QVector3D& b) { return (a - b).length(); }

}  // namespace

TEST_F(SessionGui, SaveAndOpenGiveTheReadingBack) {
  const fs::path file = dir / "tube reading.viren";
  fs::remove(file);
  QVector3D camera;
  double arcLength = 0;
  std::size_t items = 0;
  std::vector<std::uint8_t> coverage;  ///< the wall's coverage when saved (coverage plugin)
  {
    MainWindow w(*modules, *plugins, {false, false});
    w.resize(1200, 800);
    w.show();
    ASSERT_TRUE(openAndWait(w, QString::fromStdString(tubePath)).first);
    const ItemId vol = w.study().activeVolume();
    auto mask = std::make_shared<LabelMapItem>(std::make_shared<Volume>(lumen->clone()));
    mask->setName("tube lumen mask");
    mask->setProvenance({{vol}, "segment", ""});
    const ItemId maskId = w.study().addItemUndoable(mask);
    PathData d;
    for (double z = -34; z <= 34.001; z += 0.5) {
      const double t = z / halfZ;
      d.pointsMm.push_back({18 * std::sin(t * M_PI), 10 * std::sin(t * M_PI * 0.5), z});
    }
    d.radiusMm.assign(d.pointsMm.size(), 6.0);
    auto path = std::make_shared<PathItem>(d);
    path->setName("tube centre");
    path->setProvenance({{maskId}, "centerline", ""});
    w.study().addItemUndoable(path);
    waitIdle(w);
    QObject* nav = navigationOf(w);
    ASSERT_NE(nav, nullptr);
    ASSERT_TRUE(nav->property("prepared").toBool());
    ASSERT_TRUE(w.layouts().applyPreset("Endoscopy"));
    w.viewer().setWindowLevel({1234, -321});
    QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, 20.0));
    QMetaObject::invokeMethod(nav, "setModeIndex", Q_ARG(int, 1));  // guided, on the path
    ASSERT_EQ(nav->property("mode").toInt(), 1);
    camera = nav->property("cameraPosition").value<QVector3D>();
    arcLength = nav->property("pathPosition").toDouble();
    // The coverage plugin counts what the camera has shown; its state goes with the session.
    for (int i = 0; i < 500 && (w.study().itemsOf<CoverageItem>().empty() ||
                                w.study().itemsOf<CoverageItem>().front()->frames() == 0);
         ++i)
      QTest::qWait(20);
    if (const PluginSpec* c = plugins->plugin("coverage"); c && c->state == PluginState::Running) {
      ASSERT_EQ(w.study().itemsOf<CoverageItem>().size(), 1u);
      coverage = w.study().itemsOf<CoverageItem>().front()->states();
    }
    items = w.study().items().size();
    const auto [ok, error] = save(w, file);
    ASSERT_TRUE(ok) << error.toStdString();
    EXPECT_TRUE(fs::exists(file));
    EXPECT_FALSE(w.study().isModified());
    EXPECT_EQ(w.sessionFile(), QFileInfo(QString::fromStdString(file.string())).absoluteFilePath());
    EXPECT_FALSE(w.windowTitle().startsWith("*"));
  }
  // A fresh window (the Slices layout, no volume) opens it through openPath, as the command
  // line and the recent files do.
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1200, 800);
  w.show();
  ASSERT_FALSE(w.layouts().dock("viren.rendering.overview")->isVisible());
  const auto [ok, error] = openAndWait(w, QString::fromStdString(file.string()));
  ASSERT_TRUE(ok) << error.toStdString();
  EXPECT_FALSE(w.study().isModified())
      << "a session opened is its saved state: " << w.study().undoStack().undoText() << " "
      << w.study().undoStack().count();
  waitIdle(w);  // the navigation prepares the path's lumen again
  EXPECT_FALSE(w.study().isModified()) << "the lumen and surface prepared again are no edit";
  EXPECT_EQ(w.sessionFile(), QFileInfo(QString::fromStdString(file.string())).absoluteFilePath());
  ASSERT_EQ(w.study().itemsOf<VolumeItem>().size(), 1u);
  ASSERT_EQ(w.study().itemsOf<LabelMapItem>().size(), 1u);
  ASSERT_EQ(w.study().itemsOf<PathItem>().size(), 1u);
  EXPECT_GE(w.study().items().size(), items - 2) << "derived items may be prepared again";
  EXPECT_EQ(w.study().itemsOf<LabelMapItem>().front()->name(), "tube lumen mask");
  EXPECT_EQ(w.study().itemsOf<PathItem>().front()->name(), "tube centre");
  EXPECT_EQ(w.viewer().windowLevel(), (WindowLevel{1234, -321}));
  EXPECT_TRUE(w.layouts().dock("viren.rendering.overview")->isVisible()) << "the layout is back";
  EXPECT_TRUE(w.layouts().dock("viren.rendering.endoscopic")->isVisible());
  QObject* nav = navigationOf(w);
  ASSERT_NE(nav, nullptr);
  EXPECT_NEAR(nav->property("pathPosition").toDouble(), arcLength, 1e-3);
  EXPECT_LT(distance(nav->property("cameraPosition").value<QVector3D>(), camera), 1e-3);
  EXPECT_EQ(nav->property("mode").toInt(), 1) << "the guided mode once the path is prepared";
  // The coverage is back on the surface prepared again (the camera's view counted on top).
  if (!coverage.empty()) {
    for (int i = 0; i < 500 && w.study().itemsOf<CoverageItem>().empty(); ++i) QTest::qWait(20);
    ASSERT_EQ(w.study().itemsOf<CoverageItem>().size(), 1u);
    const auto restored = w.study().itemsOf<CoverageItem>().front();
    ASSERT_EQ(restored->states().size(), coverage.size());
    EXPECT_EQ(restored->surfaceId(), w.study().itemsOf<PathItem>().front()->data().surfaceId);
    std::size_t seen = 0, lost = 0;
    for (std::size_t t = 0; t < coverage.size(); ++t) {
      seen += coverage[t] != CoverageItem::kUnseen;
      lost += coverage[t] != CoverageItem::kUnseen && restored->states()[t] != coverage[t];
    }
    EXPECT_GT(seen, 0u);
    EXPECT_EQ(lost, 0u);
  }
}

TEST_F(SessionGui, TheUnsavedQuestionOnOpenOffersSavingTheSession) {
  const fs::path file = dir / "prompt.viren";
  fs::remove(file);
  MainWindow w(*modules, *plugins, {false, true});
  w.show();
  ASSERT_TRUE(openAndWait(w, QString::fromStdString(phantomPath)).first);
  addWork(w, 5);
  ASSERT_TRUE(save(w, file).first);
  const std::string first = readAll(file);
  addWork(w, 9);  // a second label map, unsaved
  // Cancel: nothing happens.
  bool asked = false;
  QString informative;
  answerBox("UnsavedStudyBox", "Cancel", &asked, &informative);
  auto [ok, error] = openAndWait(w, QString::fromStdString(phantomPath), false);
  EXPECT_TRUE(asked);
  EXPECT_FALSE(ok);
  EXPECT_TRUE(informative.contains("prompt.viren")) << informative.toStdString();
  EXPECT_EQ(w.study().itemsOf<LabelMapItem>().size(), 2u);
  // Save: the session is written again (with both label maps), then the volume opens.
  asked = false;
  answerBox("UnsavedStudyBox", "Save", &asked);
  std::tie(ok, error) = openAndWait(w, QString::fromStdString(phantomPath), false);
  EXPECT_TRUE(asked);
  ASSERT_TRUE(ok) << error.toStdString();
  EXPECT_NE(readAll(file), first);
  EXPECT_EQ(w.study().items().size(), 1u);
  EXPECT_TRUE(w.sessionFile().isEmpty()) << "a volume opened is no session";
  // Opening the session asks as well; Discard opens it, with both label maps.
  addWork(w);
  asked = false;
  answerBox("UnsavedStudyBox", "Discard", &asked);
  std::tie(ok, error) =
      waitFor([&](auto done) { w.openSession(QString::fromStdString(file.string()), done); });
  EXPECT_TRUE(asked);
  ASSERT_TRUE(ok) << error.toStdString();
  EXPECT_EQ(w.study().itemsOf<LabelMapItem>().size(), 2u);
  EXPECT_FALSE(w.study().isModified());
}

TEST_F(SessionGui, CloseAsksAndSaveWritesTheSessionBeforeTheWindowCloses) {
  const fs::path file = dir / "close.viren";
  fs::remove(file);
  MainWindow w(*modules, *plugins, {false, true});
  w.show();
  ASSERT_TRUE(openAndWait(w, QString::fromStdString(phantomPath)).first);
  addWork(w);
  ASSERT_TRUE(save(w, file).first);
  const std::string first = readAll(file);
  addWork(w, 3);
  bool asked = false;
  answerBox("UnsavedStudyBox", "Save", &asked);
  w.close();
  for (int i = 0; i < 500 && w.isVisible(); ++i) QTest::qWait(20);
  EXPECT_TRUE(asked);
  EXPECT_FALSE(w.isVisible()) << "the window closes once the session is saved";
  EXPECT_NE(readAll(file), first);
  EXPECT_FALSE(w.study().isModified());
}

TEST_F(SessionGui, ACorruptSessionIsRefusedAndTheOpenStudyKept) {
  const fs::path bad = dir / "corrupt.viren";
  std::ofstream(bad, std::ios::binary) << "PK\x03\x04 this is no zip archive";
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(openAndWait(w, QString::fromStdString(phantomPath)).first);
  addWork(w);
  const std::size_t before = w.study().items().size();
  const auto [ok, error] =
      waitFor([&](auto done) { w.openSession(QString::fromStdString(bad.string()), done); });
  EXPECT_FALSE(ok);
  EXPECT_FALSE(error.isEmpty());
  EXPECT_EQ(w.study().items().size(), before);
  EXPECT_TRUE(w.study().isModified());
}

TEST_F(SessionGui, AReadOnlyOrFullTargetKeepsTheOldFile) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(openAndWait(w, QString::fromStdString(phantomPath)).first);
  addWork(w);
  {
    SmallDisk disk("session_ro", 1 << 20, true, "reading.viren", "the old session");
    if (!disk.ok()) GTEST_SKIP() << disk.reason();
    const auto [ok, error] = save(w, disk.path("reading.viren"));
    EXPECT_FALSE(ok);
    EXPECT_FALSE(error.isEmpty());
    EXPECT_EQ(readAll(disk.path("reading.viren")), "the old session");
    EXPECT_TRUE(w.study().isModified());
    EXPECT_TRUE(w.sessionFile().isEmpty());
  }
  // 64 KiB: the embedded volume (320 KiB) does not fit.
  SmallDisk disk("session_full", 64 << 10, false, "reading.viren", "the old session");
  if (!disk.ok()) GTEST_SKIP() << disk.reason();
  const auto [ok, error] = save(w, disk.path("reading.viren"), true);
  EXPECT_FALSE(ok);
  EXPECT_FALSE(error.isEmpty());
  EXPECT_EQ(readAll(disk.path("reading.viren")), "the old session");
  EXPECT_EQ(disk.fileCount(), 1u) << "no temporary file left behind";
}

TEST_F(SessionGui, AutosaveWritesARecoveryWhileUnsavedAndACleanSaveRemovesIt) {
  auto w = std::make_unique<MainWindow>(*modules, *plugins, MainWindow::Options{false, false});
  ASSERT_TRUE(openAndWait(*w, QString::fromStdString(phantomPath)).first);
  QSignalSpy written(&w->autosave(), &Autosave::written);
  w->autosave().setIntervalSeconds(1);
  QTest::qWait(1500);
  EXPECT_EQ(written.count(), 0) << "nothing unsaved, nothing written";
  addWork(*w);
  ASSERT_TRUE(written.wait(20000));
  const QString recoveryFile = written.front().front().toString();
  EXPECT_TRUE(recoveryFile.startsWith(QString::fromStdString(recovery.string())))
      << "an unsaved study's recovery lies in the recovery folder: " << recoveryFile.toStdString();
  EXPECT_TRUE(QFileInfo::exists(recoveryFile));
  const QStringList records = QDir(QString::fromStdString(recovery.string())).entryList({"*.json"});
  ASSERT_EQ(records.size(), 1);
  QFile f(QDir(QString::fromStdString(recovery.string())).filePath(records.front()));
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QJsonObject record = QJsonDocument::fromJson(f.readAll()).object();
  EXPECT_EQ(record.value("pid").toInt(), QCoreApplication::applicationPid());
  EXPECT_EQ(record.value("recovery").toString(), recoveryFile);
  EXPECT_TRUE(Autosave::orphans(QString::fromStdString(recovery.string())).empty())
      << "this process is alive: its recovery is no orphan";
  // The recovery is a session: it opens.
  EXPECT_TRUE(session::isSessionFile(recoveryFile.toStdString()));
  // A clean save removes it and the record.
  const fs::path file = dir / "autosaved.viren";
  ASSERT_TRUE(save(*w, file).first);
  EXPECT_FALSE(QFileInfo::exists(recoveryFile));
  EXPECT_TRUE(QDir(QString::fromStdString(recovery.string())).entryList({"*.json"}).isEmpty());
  // With a session, the next recovery lies beside it.
  addWork(*w, 2);
  ASSERT_TRUE(written.wait(20000));
  const QString beside = QString::fromStdString((dir / ".autosaved.viren.recovery").string());
  EXPECT_EQ(written.back().front().toString(), beside);
  EXPECT_TRUE(QFileInfo::exists(beside));
  // A clean exit removes it.
  w.reset();
  EXPECT_FALSE(QFileInfo::exists(beside));
  EXPECT_TRUE(QDir(QString::fromStdString(recovery.string())).entryList({"*.json"}).isEmpty());
}

TEST_F(SessionGui, AnOrphanedRecoveryIsOfferedAndOpensAsUnsavedWork) {
  // A recovery written by "another process" that has ended: a child that exited at once.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  fs::create_directories(recovery);
  const fs::path recoveryFile = recovery / "crashed.viren";
  {
    MainWindow w(*modules, *plugins, {false, false});
    ASSERT_TRUE(openAndWait(w, QString::fromStdString(phantomPath)).first);
    addWork(w, 7);
    ASSERT_TRUE(save(w, recoveryFile).first);
    w.closeStudy();  // not this window's recovery: the test writes the record itself
  }
  const QJsonObject record{{"format", "viren-recovery"},
                           {"pid", static_cast<double>(child)},
                           {"program", "viren"},
                           {"started", "2026-01-01T10:00:00.000Z"},
                           {"saved", "2026-01-01T10:02:00.000Z"},
                           {"recovery", QString::fromStdString(recoveryFile.string())},
                           {"session", ""}};
  const fs::path recordFile = recovery / "crashed.json";
  std::ofstream(recordFile) << QJsonDocument(record).toJson().toStdString();
  ASSERT_EQ(Autosave::orphans(QString::fromStdString(recovery.string())).size(), 1u);

  // Later: nothing opens, the files stay for the next start.
  MainWindow w(*modules, *plugins, {false, true});
  w.show();
  bool asked = false;
  answerBox("RecoveryBox", "Later", &asked);
  auto [recovered, what] = waitFor([&](auto done) { w.offerRecovery(false, done); });
  EXPECT_TRUE(asked);
  EXPECT_FALSE(recovered);
  EXPECT_TRUE(w.study().items().empty());
  EXPECT_TRUE(fs::exists(recordFile));
  // Recover: the work opens, unsaved, with no session file (saving asks where).
  asked = false;
  answerBox("RecoveryBox", "Recover", &asked);
  std::tie(recovered, what) = waitFor([&](auto done) { w.offerRecovery(false, done); });
  EXPECT_TRUE(asked);
  ASSERT_TRUE(recovered);
  EXPECT_TRUE(what.contains("colon mask (labelmap)")) << what.toStdString();
  ASSERT_EQ(w.study().itemsOf<LabelMapItem>().size(), 1u);
  const auto lm = w.study().itemsOf<LabelMapItem>().front();
  EXPECT_EQ(std::count(lm->voxels(), lm->voxels() + 7, 1), 7);
  EXPECT_TRUE(w.study().isModified());
  EXPECT_TRUE(w.windowTitle().startsWith("* ")) << w.windowTitle().toStdString();
  EXPECT_TRUE(w.sessionFile().isEmpty());
  // Until this process has its own recovery (or ends cleanly) the old files stay.
  EXPECT_TRUE(fs::exists(recordFile));
  QSignalSpy written(&w.autosave(), &Autosave::written);
  w.autosave().setIntervalSeconds(1);
  ASSERT_TRUE(written.wait(20000));
  EXPECT_FALSE(fs::exists(recordFile));
  EXPECT_FALSE(fs::exists(recoveryFile));
}

TEST_F(SessionGui, DiscardDeletesAnOrphanedRecovery) {
  fs::create_directories(recovery);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  const fs::path recoveryFile = recovery / "gone.viren";
  std::ofstream(recoveryFile) << "recovery";
  const fs::path recordFile = recovery / "gone.json";
  std::ofstream(recordFile) << QJsonDocument(QJsonObject{{"format", "viren-recovery"},
                                                         {"pid", static_cast<double>(child)},
                                                         {"saved", "2026-01-01T10:02:00.000Z"},
                                                         {"recovery", QString::fromStdString(
                                                                          recoveryFile.string())}})
                                   .toJson()
                                   .toStdString();
  MainWindow w(*modules, *plugins, {false, true});
  w.show();
  bool asked = false;
  answerBox("RecoveryBox", "Discard", &asked);
  const auto [recovered, what] = waitFor([&](auto done) { w.offerRecovery(false, done); });
  EXPECT_TRUE(asked);
  EXPECT_FALSE(recovered);
  EXPECT_FALSE(fs::exists(recordFile));
  EXPECT_FALSE(fs::exists(recoveryFile));
}

// Save As: Qt's file dialog with the "Embed volumes" check box; checked, the volume travels in
// the session (NRRD inside it), unchecked the session refers to the study's file.
TEST_F(SessionGui, SaveAsOffersEmbeddingTheVolumes) {
  MainWindow w(*modules, *plugins, {false, true});
  w.show();
  ASSERT_TRUE(openAndWait(w, QString::fromStdString(phantomPath)).first);
  addWork(w);
  auto saveAs = [&](const fs::path& file, bool embed) {
    fs::remove(file);
    bool seen = false;
    auto* timer = new QTimer(qApp);
    timer->setInterval(20);
    QObject::connect(timer, &QTimer::timeout, [timer, file, embed, &seen] {
      auto* d = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
      if (!d || d->objectName() != "SaveSessionDialog") return;
      auto* check = d->findChild<QCheckBox*>("EmbedVolumesCheck");
      if (!check) return;
      seen = true;
      timer->deleteLater();
      check->setChecked(embed);
      d->selectFile(QString::fromStdString(file.string()));
      static_cast<QDialog*>(d)->accept();  // QFileDialog::accept, as its Save button
    });
    timer->start();
    bool finished = false, ok = false;
    w.saveSessionAs([&](bool o) {
      finished = true;
      ok = o;
    });
    for (int i = 0; i < 1500 && !finished; ++i) QTest::qWait(20);
    EXPECT_TRUE(seen) << "the dialog with its check box";
    return finished && ok;
  };
  const fs::path embedded = dir / "embedded.viren", referencing = dir / "referencing.viren";
  ASSERT_TRUE(saveAs(embedded, true));
  EXPECT_EQ(w.sessionFile(), QString::fromStdString(embedded.string()));
  addWork(w);
  ASSERT_TRUE(saveAs(referencing, false));
  const auto volumeBytes = fs::file_size(phantomPath);
  EXPECT_GT(fs::file_size(embedded), volumeBytes) << "the volume is inside";
  EXPECT_LT(fs::file_size(referencing) + volumeBytes / 2, fs::file_size(embedded));
  EXPECT_FALSE(w.study().isModified());
}
