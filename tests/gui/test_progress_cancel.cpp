// Issue 10, progress and cancel in the workstation: a second job while one runs is refused with
// a notice beside the Cancel button (never a modal box over it); the status bar shows a busy
// bar with the stage's message where no fraction is known and reads 100 % only when the work is
// done (the centerline among others); the HU readout follows the slice under a resting mouse
// (wheel, keys, code); a DICOM folder opens in a background job with progress and Cancel, and
// its series is found after thousands of other files.
#include <gdcmImageWriter.h>
#include <gtest/gtest.h>

#include <QApplication>
#include <QDockWidget>
#include <QKeyEvent>
#include <QLabel>
#include <QLayout>
#include <QMessageBox>
#include <QMouseEvent>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTest>
#include <QTimer>
#include <QToolButton>
#include <QWheelEvent>
#include <chrono>
#include <fstream>
#include <thread>

#include "DicomSeriesWriter.h"
#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "TestData.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/LabelMap.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PathItem.h"
#include "viren/core/PluginManager.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceView.h"
#include "viren/ui/SliceViewerModel.h"

using namespace viren;

namespace {

class ProgressAndCancel : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("gui_progress_cancel"); }
};

/// A job that runs until canceled (at most 20 s), reporting `fraction`.
BackgroundJob* slowJob(const QString& title, double fraction = 0.3) {
  return new BackgroundJob(title, [fraction](Progress& p) {
    p.setFraction(fraction);
    for (int i = 0; i < 4000; ++i) {
      p.throwIfCanceled();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
}

/// Closes (and counts) every modal widget that appears while it lives: a modal box over the
/// running job would block its Cancel button (and, in a test, the event loop).
struct ModalWatch {
  int seen = 0;
  QStringList texts;
  QTimer timer;
  ModalWatch() {
    timer.setInterval(20);
    QObject::connect(&timer, &QTimer::timeout, [this] {
      if (QWidget* m = QApplication::activeModalWidget()) {
        ++seen;
        if (auto* box = qobject_cast<QMessageBox*>(m)) texts << box->text();
        m->close();
      }
    });
    timer.start();
  }
};

template <typename T>
T* child(QWidget* w, const char* name) {
  T* c = w->findChild<T*>(name);
  EXPECT_NE(c, nullptr) << name;
  return c;
}

/// Sends a mouse move (no button) to `v` at `pos`.
void hover(SliceView* v, QPoint pos) {
  QMouseEvent move(QEvent::MouseMove, QPointF(pos), Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(v, &move);
}

/// Turns the wheel over `v` at `pos` by `notches` (no modifier: through the slices).
void wheel(SliceView* v, QPoint pos, int notches) {
  QWheelEvent e(QPointF(pos), QPointF(v->mapToGlobal(pos)), QPoint(), QPoint(0, 120 * notches),
                Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(v, &e);
}

/// Writes slice k of a small axial CT series (IPP z = 2 k mm).
void writeSlice(int k, const std::filesystem::path& file) {
  ASSERT_TRUE(test::writeSmallCtSlice(file.string(), k, 24, 20, "series after the junk",
                                      "1.2.826.0.1.3680043.9.7777.3.1"))
      << file;
}

/// `junk` files that are not DICOM, then (last in directory order) a series of `slices` files.
std::filesystem::path junkThenSeries(const std::string& name, int junk, int slices) {
  const auto d = test::scratchDir(name);
  for (int n = 0; n < junk + slices; ++n) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "f%05d", n);
    std::ofstream(d / buf) << "not DICOM " << n << "\n";
  }
  std::vector<std::string> order;
  for (const auto& e : std::filesystem::directory_iterator(d))
    order.push_back(e.path().filename().string());
  for (int k = 0; k < slices; ++k) writeSlice(k, d / order[order.size() - 1 - k]);
  return d;
}

}  // namespace

// (1) A second job while one runs: refused with a notice beside Cancel, no modal box; Cancel
// still stops the running job.
TEST_F(ProgressAndCancel, SecondJobIsRefusedWithoutBlockingCancel) {
  MainWindow w(*modules, *plugins, {false, /*interactive=*/true});
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  ModalWatch modal;

  BackgroundJob* first = slowJob("Long work");
  QSignalSpy firstDone(first, &BackgroundJob::finished);
  w.runJob(first);
  ASSERT_TRUE(w.isBusy());

  // A plain second job: finished at once as canceled, with the reason.
  auto* second = new BackgroundJob("Second work", [](Progress&) {});
  QSignalSpy secondDone(second, &BackgroundJob::finished);
  w.runJob(second);
  ASSERT_EQ(secondDone.count(), 1);
  EXPECT_FALSE(secondDone.first()[0].toBool());
  EXPECT_TRUE(secondDone.first()[1].toBool());
  EXPECT_TRUE(secondDone.first()[2].toString().contains("Long work"));

  // Opening a file meanwhile (as File > Open does), and a module pane's Apply.
  bool openDone = false;
  w.openPath(QString::fromStdString(phantomPath), [&](bool ok, const QString&) {
    openDone = true;
    EXPECT_FALSE(ok);
  });
  if (QDockWidget* d = w.layouts().dock("viren.enhancement")) d->raise();
  if (auto* apply = w.findChild<QPushButton*>("ApplyFilterButton")) apply->click();
  QTest::qWait(150);
  EXPECT_TRUE(openDone);
  EXPECT_EQ(w.study().itemsOf<VolumeItem>().size(), 1u);  // nothing was loaded or filtered

  // The notice says what runs and what to do; the Cancel button is there, enabled, clickable.
  auto* notice = child<QLabel>(&w, "BusyNotice");
  ASSERT_NE(notice, nullptr);
  EXPECT_TRUE(notice->isVisible());
  EXPECT_EQ(notice->text(), "Busy: not started");
  EXPECT_TRUE(notice->toolTip().contains("\"Long work\" is still running"))
      << notice->toolTip().toStdString();
  EXPECT_TRUE(notice->toolTip().contains("Cancel"));
  const QString message = w.statusBar()->currentMessage();
  EXPECT_TRUE(message.contains("was not started: \"Long work\" is still running"))
      << message.toStdString();
  auto* cancel = child<QToolButton>(&w, "CancelJobButton");
  ASSERT_NE(cancel, nullptr);
  EXPECT_TRUE(cancel->isVisible());
  EXPECT_TRUE(cancel->isEnabled());
  EXPECT_EQ(modal.seen, 0) << "a modal box over the running job: "
                           << modal.texts.join(" | ").toStdString();
  EXPECT_EQ(QApplication::activeModalWidget(), nullptr);
  w.grab().save(QString(VIREN_BINARY_DIR) + "/tests/output/busy_notice.png");

  QTest::mouseClick(cancel, Qt::LeftButton);
  ASSERT_TRUE(firstDone.wait(5000));
  EXPECT_TRUE(firstDone.first()[1].toBool());  // canceled
  EXPECT_FALSE(w.isBusy());
  EXPECT_FALSE(notice->isVisible());
  EXPECT_EQ(modal.seen, 0) << modal.texts.join(" | ").toStdString();
}

// (2) The status bar: a busy bar with the stage's message where no fraction is known; a fraction
// otherwise, truncated so that it reads 100 % only at the end.
TEST_F(ProgressAndCancel, BusyStagesShowAnIndeterminateBarWithTheirMessage) {
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  std::atomic<int> step{0};
  auto* job = new BackgroundJob("Staged work", [&step](Progress& p) {
    auto wait = [&](int s) {
      step = s;
      for (int i = 0; i < 200 && step == s; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    };
    p.setMessage("counting");
    p.setFraction(0.25);
    wait(1);
    p.setBusy("a stage without a fraction");
    wait(2);
    p.setFraction(0.9996);
    wait(3);
  });
  QSignalSpy done(job, &BackgroundJob::finished);
  w.runJob(job);
  auto* bar = child<QProgressBar>(&w, "JobProgress");
  auto* label = child<QLabel>(&w, "JobLabel");
  ASSERT_TRUE(bar && label);
  auto waitFor = [&](auto pred) {
    for (int i = 0; i < 100 && !pred(); ++i) QTest::qWait(20);
    return pred();
  };
  ASSERT_TRUE(waitFor([&] { return step == 1 && bar->maximum() == 1000 && bar->value() == 250; }));
  EXPECT_EQ(label->text(), "Staged work: counting");
  step = 10;
  ASSERT_TRUE(waitFor([&] { return step == 2 && bar->maximum() == 0; })) << bar->maximum();
  EXPECT_EQ(bar->minimum(), 0);  // range 0..0: Qt's busy indicator
  EXPECT_TRUE(label->text().contains("a stage without a fraction")) << label->text().toStdString();
  w.grab().save(QString(VIREN_BINARY_DIR) + "/tests/output/busy_bar.png");
  step = 10;
  ASSERT_TRUE(waitFor([&] { return step == 3 && bar->maximum() == 1000; }));
  EXPECT_EQ(bar->value(), 999);
  EXPECT_EQ(bar->text(), "99%");  // almost done is not done
  step = 10;
  ASSERT_TRUE(done.wait(5000));
  EXPECT_FALSE(bar->isVisible());
}

// (2) The centerline through the Centerline pane: the bar never reads 100 % while the job runs
// and never goes back; the pane's stages after the thinning show as busy when caught.
TEST_F(ProgressAndCancel, CenterlineProgressIsHonest) {
  PhantomOptions o;
  o.kind = "colon";
  o.noiseHu = 0;
  const Volume ct = makePhantom(o);
  auto mask = std::make_shared<Volume>(ct.geometry(), ScalarType::UInt8);
  for (std::int64_t i = 0; i < ct.geometry().voxelCount(); ++i)
    mask->dataAs<std::uint8_t>()[i] = ct.dataAs<std::int16_t>()[i] < -500;
  const std::vector<Vec3> curve = colonCentreCurve(o);

  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  const std::string ctPath = (dir / "colon.nrrd").string();
  writeVolume(modules->writers, ct, ctPath, nullProgress().range());
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ctPath)).first);
  auto lumen = std::make_shared<LabelMapItem>(mask);
  lumen->setName("lumen");
  w.study().addItem(lumen);
  QWidget* pane = w.findChild<QWidget*>("CenterlinePane");
  ASSERT_NE(pane, nullptr);
  w.layouts().dock("viren.pathfinding")->raise();
  QTest::qWait(50);
  w.viewer().setCrosshair(curve[40]);
  QTest::mouseClick(child<QPushButton>(pane, "SetStartButton"), Qt::LeftButton);
  w.viewer().setCrosshair(curve[curve.size() - 41]);
  QTest::mouseClick(child<QPushButton>(pane, "SetTargetButton"), Qt::LeftButton);

  auto* bar = child<QProgressBar>(&w, "JobProgress");
  auto* label = child<QLabel>(&w, "JobLabel");
  struct Seen {
    int value, maximum;
    QString text, label;
  };
  std::vector<Seen> seen;
  QTimer sampler;
  sampler.setInterval(5);
  bool grabbed = false;
  QObject::connect(&sampler, &QTimer::timeout, [&] {
    if (!w.isBusy()) return;
    seen.push_back({bar->value(), bar->maximum(), bar->text(), label->text()});
    if (bar->maximum() == 0 && !grabbed && seen.back().label.contains("Centerline:")) {
      grabbed = true;  // a busy stage of the centerline, as the user sees it (laid out)
      QApplication::sendPostedEvents();
      w.statusBar()->layout()->activate();
      w.grab().save(QString(VIREN_BINARY_DIR) + "/tests/output/centerline_busy.png");
    }
  });
  sampler.start();
  QTest::mouseClick(child<QPushButton>(pane, "ComputePathButton"), Qt::LeftButton);
  ASSERT_TRUE(w.isBusy());
  test::waitIdle(w);
  sampler.stop();
  ASSERT_EQ(w.study().itemsOf<PathItem>().size(), 1u) << "the centerline was not computed";
  ASSERT_FALSE(seen.empty());
  int last = 0, busy = 0;
  // The job's own last report is 100 %, and a sample may see it between the work's end and the
  // window handling the job's completion (a loaded machine): those trailing samples are done.
  std::size_t running = seen.size();
  while (running > 0 && seen[running - 1].maximum != 0 && seen[running - 1].value == 1000)
    --running;
  for (std::size_t q = 0; q < seen.size(); ++q) {
    const Seen& s = seen[q];
    if (q < running) {
      EXPECT_NE(s.text, "100%") << "100 % while running: " << s.label.toStdString();
    }
    if (s.maximum == 0) {
      ++busy;
      continue;
    }
    EXPECT_GE(s.value, last) << s.label.toStdString();
    if (q < running) {
      EXPECT_LT(s.value, 1000) << s.label.toStdString();
    }
    last = s.value;
  }
  std::printf("centerline job: %zu samples, %d busy, last %d/1000\n", seen.size(), busy, last);
  QStringList labels;
  for (const Seen& s : seen)
    if (labels.isEmpty() || labels.back() != s.label + (s.maximum ? "" : " [busy]"))
      labels << s.label + (s.maximum ? "" : " [busy]");
  std::printf("  %s\n", labels.join("\n  ").toStdString().c_str());
}

// (3) The HU readout under a resting mouse follows the slice when it changes by wheel, keys or
// code (another view, a module moving the crosshair).
TEST_F(ProgressAndCancel, ReadoutFollowsTheSliceUnderARestingMouse) {
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1400, 900);
  w.show();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  SliceView* axial = w.sliceView(0);
  ASSERT_NE(axial, nullptr);
  QTest::qWait(50);
  const QPoint pos = axial->rect().center() + QPoint(15, 10);
  // What a fresh mouse move at `pos` shows, for comparison.
  auto fresh = [&] {
    hover(axial, pos);
    return w.cursorReadout()->text();
  };
  const QString atStart = fresh();
  ASSERT_TRUE(atStart.contains("HU")) << atStart.toStdString();

  wheel(axial, pos, 3);
  const QString afterWheel = w.cursorReadout()->text();
  EXPECT_NE(afterWheel, atStart) << "stale after the wheel: " << afterWheel.toStdString();
  EXPECT_EQ(afterWheel, fresh());

  axial->setFocus();
  QTest::keyClick(axial, Qt::Key_PageDown);
  const QString afterKeys = w.cursorReadout()->text();
  EXPECT_NE(afterKeys, afterWheel) << "stale after Page Down: " << afterKeys.toStdString();
  EXPECT_EQ(afterKeys, fresh());

  // The crosshair moved by code (as a click in another view or a module does).
  Vec3 c = w.viewer().crosshair();
  c[2] += 20;
  w.viewer().setCrosshair(c);
  const QString afterCode = w.cursorReadout()->text();
  EXPECT_NE(afterCode, afterKeys);
  EXPECT_EQ(afterCode, fresh());
  // The z in the readout is the slice's.
  EXPECT_TRUE(afterCode.contains(QString("z %1 mm").arg(w.viewer().crosshair()[2], 0, 'f', 1)))
      << afterCode.toStdString();

  // Once the mouse left the view, nothing is reported from there.
  QEvent leave(QEvent::Leave);
  QApplication::sendEvent(axial, &leave);
  EXPECT_TRUE(w.cursorReadout()->text().isEmpty());
  c[2] -= 10;
  w.viewer().setCrosshair(c);
  EXPECT_TRUE(w.cursorReadout()->text().isEmpty());
}

// (4) A DICOM folder opens in a background job (the folder sniffing included), its series is
// found after thousands of other files, and Cancel stops the scan with the study unchanged.
TEST_F(ProgressAndCancel, DicomFolderOpensInTheBackgroundAndCancels) {
  const auto folder = junkThenSeries("gui_dicom_junk", 2500, 4);
  MainWindow w(*modules, *plugins, {false, false});
  w.resize(1400, 900);
  w.show();

  // Cancel at once: the job is canceled wherever it is (sniffing, listing, scanning).
  bool finished = false, ok = true;
  w.openPath(QString::fromStdString(folder.string()), [&](bool o, const QString&) {
    finished = true;
    ok = o;
  });
  ASSERT_TRUE(w.isBusy());  // the folder's check and scan run in the job, not here
  auto* cancel = child<QToolButton>(&w, "CancelJobButton");
  ASSERT_NE(cancel, nullptr);
  QTest::mouseClick(cancel, Qt::LeftButton);
  for (int i = 0; i < 500 && !finished; ++i) QTest::qWait(20);
  ASSERT_TRUE(finished);
  EXPECT_FALSE(ok);
  EXPECT_TRUE(w.study().itemsOf<VolumeItem>().empty());

  // Then the whole way: the series after the 2,500 other files.
  auto [opened, error] = test::openAndWait(w, QString::fromStdString(folder.string()));
  ASSERT_TRUE(opened) << error.toStdString();
  ASSERT_TRUE(w.viewer().volume());
  EXPECT_EQ(w.viewer().volume()->geometry().dimensions, (std::array<std::int64_t, 3>{24, 20, 4}));
  EXPECT_EQ(w.viewer().volume()->metadata().seriesDescription, "series after the junk");
}
