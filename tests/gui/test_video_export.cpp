// File > Export fly-through video... through the workstation as a user drives it (issue 14): the
// action is disabled until the active volume has a path; the dialog on a straight tube with a
// path and a finding, a small frame and a high speed, exports as a background job and the video
// holds the frames the settings ask for, the GUI's event loop running meanwhile; the dialog's
// checks (an output over the CT, too many frames, a wrong extension) keep it open with the
// reason; Cancel mid-way leaves no file; a read-only folder fails with the reason in a box and
// leaves the existing video as it was.
#include <gtest/gtest.h>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QOpenGLWidget>
#include <QPushButton>
#include <QRegularExpression>
#include <QSpinBox>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>
#include <filesystem>
#include <fstream>
#include <functional>

#include <opencv2/videoio.hpp>

#include "GuiTestSupport.h"
#include "SmallDisk.h"
#include "StenosisTube.h"
#include "viren/core/Finding.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/nav/PathFrames.h"
#include "viren/render/FlyThrough.h"
#include "viren/ui/LayoutManager.h"

using namespace viren;

namespace {

class VideoExportGui : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() {
    setUpSuite("gui_video");
    tubePath = (dir / "tube.nrrd").string();
    writeVolume(modules->writers, *test::StenosisTube().ct, tubePath, nullProgress().range());
  }
  static inline std::string tubePath;

  // The window with the tube open, its path and one finding (on the wall at z = -20 mm).
  void openTube(MainWindow& w, bool withPath = true) {
    w.resize(1200, 800);
    w.show();
    ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(tubePath)).first);
    if (!withPath) return;
    auto path = std::make_shared<PathItem>(test::StenosisTube::path());
    path->setName("tube axis");
    w.study().addItem(path);
    FindingData f;
    f.category = "polyp";
    f.pointMm = {0, 5.5, -20};
    f.pathId = path->id();
    f.arcLengthMm = 20;
    auto finding = std::make_shared<FindingItem>(f);
    finding->setProvenance({{w.study().activeVolume()}, "marked", ""});
    w.study().addItem(finding);
    test::waitIdle(w);
  }
};

template <typename T>
T* child(QObject* parent, const char* name) {
  T* c = parent->findChild<T*>(name);
  EXPECT_NE(c, nullptr) << name;
  return c;
}

/// Triggers `action` (which opens the modal dialog) and runs `drive` on it once it shows.
void withDialog(QAction* action, const std::function<void(QDialog*)>& drive) {
  bool ran = false;
  QTimer::singleShot(200, [&] {
    auto* d = qobject_cast<QDialog*>(QApplication::activeModalWidget());
    ran = true;
    ASSERT_NE(d, nullptr);
    drive(d);
    if (d->isVisible()) d->reject();  // never leave the test hanging in exec()
  });
  action->trigger();
  EXPECT_TRUE(ran);
}

// Small frames and whatever speed and fps the test wants, into `file`.
void fill(QDialog* d, int width, int height, double speed, double fps, const std::string& file) {
  child<QSpinBox>(d, "VideoWidth")->setValue(width);
  child<QSpinBox>(d, "VideoHeight")->setValue(height);
  child<QDoubleSpinBox>(d, "VideoSpeed")->setValue(speed);
  child<QDoubleSpinBox>(d, "VideoFps")->setValue(fps);
  child<QLineEdit>(d, "VideoFileEdit")->setText(QString::fromStdString(file));
}

void clickExport(QDialog* d) {
  QTest::mouseClick(child<QDialogButtonBox>(d, "VideoDialogButtons")->button(QDialogButtonBox::Ok),
                    Qt::LeftButton);
}

QMessageBox* waitForBox(MainWindow& w, const char* name) {
  for (int i = 0; i < 500; ++i) {
    for (QMessageBox* b : w.findChildren<QMessageBox*>(name))
      if (b->isVisible()) return b;
    QTest::qWait(20);
  }
  return nullptr;
}

QStringList fileMenuTexts(MainWindow& w) {
  QStringList t;
  for (QAction* a : w.menuBar()->actions())
    if (a->menu() && a->text().remove('&') == "File")
      for (QAction* f : a->menu()->actions()) t << (f->isSeparator() ? "|" : f->text());
  return t;
}

std::size_t filesIn(const std::filesystem::path& d) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(d)) ++n;
  return n;
}

}  // namespace

TEST_F(VideoExportGui, ExportsTheTubeWithItsFrames) {
  MainWindow w(*modules, *plugins, {false, false});
  openTube(w, false);
  QAction* action = test::findAction(&w, "Export fly-through video...");
  ASSERT_NE(action, nullptr);
  // In the File menu, above Quit's section; disabled while the volume has no path.
  const QStringList file = fileMenuTexts(w);
  ASSERT_GE(file.size(), 3);
  EXPECT_EQ(file.last(), "&Quit") << file.join(", ").toStdString();
  EXPECT_EQ(file[file.size() - 2], "|");
  EXPECT_GE(file.indexOf("Export fly-through video..."), 0) << file.join(", ").toStdString();
  EXPECT_FALSE(action->isEnabled());
  openTube(w);
  EXPECT_TRUE(action->isEnabled());

  // The endoscopic view on screen (its own OpenGL widget) while the export renders offscreen.
  ASSERT_TRUE(w.layouts().applyPreset("Endoscopy"));
  auto* view = w.findChild<QOpenGLWidget*>("EndoscopicView");
  ASSERT_NE(view, nullptr);
  QTest::qWait(300);
  const auto out = dir / "tube_fly.avi";
  render::FlyThroughOptions o;
  o.frame.width = 160;
  o.frame.height = 120;
  o.speedMmPerS = 100;
  o.fps = 10;  // 10 mm per frame along 80 mm: 9 frames
  const int expected = render::flyThroughFrameCount(
      nav::PathFrames(test::StenosisTube::path().pointsMm).length(), o);
  ASSERT_EQ(expected, 9);
  // The event loop's longest pause while the frames render on the GUI thread.
  QElapsedTimer clock;
  qint64 last = 0, longestPause = 0;
  int ticks = 0;
  QTimer tick;
  QObject::connect(&tick, &QTimer::timeout, [&] {
    const qint64 now = clock.elapsed();
    if (ticks++ > 0) longestPause = std::max(longestPause, now - last);
    last = now;
  });
  withDialog(action, [&](QDialog* d) {
    EXPECT_TRUE(child<QComboBox>(d, "VideoPathCombo")->currentText().startsWith("tube axis (80.0"))
        << child<QComboBox>(d, "VideoPathCombo")->currentText().toStdString();
    EXPECT_TRUE(child<QCheckBox>(d, "VideoFindingsOverlay")->text().contains("1 findings"));
    EXPECT_TRUE(child<QCheckBox>(d, "VideoFindingsOverlay")->isChecked());
    EXPECT_TRUE(child<QCheckBox>(d, "VideoArcLengthOverlay")->isChecked());
    fill(d, 160, 120, 100, 10, out.string());
    o.frame.fieldOfViewDeg = child<QSpinBox>(d, "VideoFov")->value();
    EXPECT_TRUE(child<QLabel>(d, "VideoDialogStatus")->text().startsWith("9 frames, 0.9 s"))
        << child<QLabel>(d, "VideoDialogStatus")->text().toStdString();
    clock.start();
    tick.start(10);
    clickExport(d);
    EXPECT_FALSE(d->isVisible());
  });
  EXPECT_TRUE(w.isBusy());  // a background job, with the status bar's progress and Cancel
  QMessageBox* box = waitForBox(w, "VideoResultBox");
  tick.stop();
  ASSERT_NE(box, nullptr) << (w.findChild<QMessageBox*>("VideoErrorBox")
                                  ? w.findChild<QMessageBox*>("VideoErrorBox")->text().toStdString()
                                  : std::string("no box"));
  std::printf("export of %d frames: %lld ms, event loop ticks %d, longest pause %lld ms\n",
              expected, static_cast<long long>(clock.elapsed()), ticks,
              static_cast<long long>(longestPause));
  EXPECT_TRUE(box->text().contains("Wrote 9 frames")) << box->text().toStdString();
  EXPECT_TRUE(box->text().contains(QString::fromStdString(out.string())));
  EXPECT_TRUE(box->text().contains("Findings marked: 1"));
  box->close();
  EXPECT_EQ(render::videoFrameCount(out.string()), expected);
  EXPECT_GT(ticks, 3);
  EXPECT_LT(longestPause, 2000);
  test::waitIdle(w);
  // Frame 1 (10 mm along, the finding 10 mm ahead and 5.5 mm up): its marker's colour around the
  // point where the camera sees it.
  const nav::Camera camera = nav::PathFrames(test::StenosisTube::path().pointsMm).cameraAt(10);
  const auto fp = render::projectToFrame(camera, o.frame.fieldOfViewDeg, 160, 120, {0, 5.5, -20});
  ASSERT_TRUE(fp);
  cv::VideoCapture cap(out.string());
  cv::Mat frame;
  ASSERT_TRUE(cap.read(frame) && cap.read(frame));
  int near = 0, far = 0;
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x) {
      const cv::Vec3b bgr = frame.at<cv::Vec3b>(y, x);
      if (!(bgr[2] > 200 && bgr[1] > 140 && bgr[1] < 235 && bgr[0] < 80)) continue;
      const bool around = std::abs(x - fp->x) < 12 && std::abs(y - fp->y) < 12;
      // The label is drawn right of the ring in the same colour.
      const bool label = x > fp->x && x < fp->x + 60 && std::abs(y - fp->y) < 16;
      ++(around || label ? near : far);
    }
  EXPECT_GT(near, 8);
  EXPECT_EQ(far, 0);
  // The endoscopic view still renders after the offscreen frames.
  const int rendered = view->property("framesRendered").toInt();
  view->setFocus();
  QTest::keyClick(view, Qt::Key_PageUp);  // 5 mm along the path: a new frame
  QTest::qWait(500);
  EXPECT_GT(view->property("framesRendered").toInt(), rendered);
  // Without a path the action is disabled again.
  for (const auto& p : w.study().itemsOf<PathItem>()) w.study().removeItem(p->id());
  EXPECT_FALSE(action->isEnabled());
}

TEST_F(VideoExportGui, DialogRefusesBadSettingsWithTheReason) {
  MainWindow w(*modules, *plugins, {false, false});
  openTube(w);
  QAction* action = test::findAction(&w, "Export fly-through video...");
  ASSERT_NE(action, nullptr);
  withDialog(action, [&](QDialog* d) {
    auto* status = child<QLabel>(d, "VideoDialogStatus");
    // Over the CT the study was read from.
    fill(d, 64, 48, 100, 10, tubePath);
    clickExport(d);
    EXPECT_TRUE(d->isVisible());
    EXPECT_TRUE(status->text().contains("read from")) << status->text().toStdString();
    // A format the encoder does not write; a folder that is not there.
    fill(d, 64, 48, 100, 10, (dir / "fly.gif").string());
    clickExport(d);
    EXPECT_TRUE(d->isVisible());
    EXPECT_TRUE(status->text().contains(".mp4 or .avi")) << status->text().toStdString();
    fill(d, 64, 48, 100, 10, (dir / "no_such_folder" / "fly.mp4").string());
    clickExport(d);
    EXPECT_TRUE(d->isVisible());
    EXPECT_TRUE(status->text().contains("does not exist")) << status->text().toStdString();
  });
  // A path of 100 mm at the dialog's slowest speed and highest frame rate: 120001 frames.
  PathData longPath;
  for (double z = -50; z <= 50.001; z += 1) longPath.pointsMm.push_back({0, 0, z});
  auto item = std::make_shared<PathItem>(longPath);
  item->setName("long");
  w.study().addItem(item);
  withDialog(action, [&](QDialog* d) {
    auto* combo = child<QComboBox>(d, "VideoPathCombo");
    combo->setCurrentIndex(combo->findText("long (100.0 mm)"));
    ASSERT_GE(combo->currentIndex(), 0);
    fill(d, 64, 48, 0.1, 120, (dir / "slow.mp4").string());
    auto* status = child<QLabel>(d, "VideoDialogStatus");
    EXPECT_TRUE(status->text().contains("would be 1.2e+05 frames")) << status->text().toStdString();
    clickExport(d);
    EXPECT_TRUE(d->isVisible());
  });
  EXPECT_FALSE(w.isBusy());
  EXPECT_FALSE(std::filesystem::exists(dir / "slow.mp4"));
}

TEST_F(VideoExportGui, CancelMidwayLeavesNoFile) {
  MainWindow w(*modules, *plugins, {false, false});
  openTube(w);
  QAction* action = test::findAction(&w, "Export fly-through video...");
  ASSERT_NE(action, nullptr);
  const auto folder = test::scratchDir("gui_video_cancel");
  const auto out = folder / "long.mp4";
  // 80 mm at 1 mm/s and 25 fps: 2001 frames, far more than are rendered before the cancel.
  withDialog(action, [&](QDialog* d) {
    fill(d, 96, 64, 1, 25, out.string());
    clickExport(d);
  });
  ASSERT_TRUE(w.isBusy());
  auto* label = child<QLabel>(&w, "JobLabel");
  // Some frames written ("frame i of 2001" beside the progress bar), then Cancel.
  const QRegularExpression done("frame (\\d+) of 2001");
  auto framesDone = [&] {
    const auto m = done.match(label->text());
    return m.hasMatch() ? m.captured(1).toInt() : 0;
  };
  for (int i = 0; i < 1500 && framesDone() < 3; ++i) QTest::qWait(10);
  EXPECT_GE(framesDone(), 3) << label->text().toStdString();
  EXPECT_LT(framesDone(), 2001);
  QTest::mouseClick(child<QToolButton>(&w, "CancelJobButton"), Qt::LeftButton);
  test::waitIdle(w);
  EXPECT_FALSE(w.isBusy());
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("canceled"))
      << w.statusBar()->currentMessage().toStdString();
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(filesIn(folder), 0u);  // no temporary file either
  EXPECT_EQ(w.findChild<QMessageBox*>("VideoErrorBox"), nullptr);
}

// The window closed while an export runs: it cancels and waits for the job, whose worker is
// waiting for a frame from the GUI thread; it sees the cancel and ends (no hang), and no file is
// left.
TEST_F(VideoExportGui, ClosingTheWindowDuringAnExportEndsIt) {
  const auto folder = test::scratchDir("gui_video_close");
  const auto out = folder / "long.avi";
  QElapsedTimer clock;
  {
    MainWindow w(*modules, *plugins, {false, false});
    openTube(w);
    QAction* action = test::findAction(&w, "Export fly-through video...");
    ASSERT_NE(action, nullptr);
    withDialog(action, [&](QDialog* d) {
      fill(d, 96, 64, 1, 25, out.string());
      clickExport(d);
    });
    ASSERT_TRUE(w.isBusy());
    QTest::qWait(300);
    clock.start();
  }
  std::printf("window closed during the export: %lld ms\n",
              static_cast<long long>(clock.elapsed()));
  EXPECT_LT(clock.elapsed(), 5000);
  QTest::qWait(100);
  EXPECT_EQ(filesIn(folder), 0u);
}

TEST_F(VideoExportGui, ReadOnlyFolderFailsAndKeepsTheOldVideo) {
  test::SmallDisk disk("video_ro", 1 << 20, true, "fly.avi", "old video");
  VIREN_REQUIRE_DISK(disk);
  MainWindow w(*modules, *plugins, {false, false});
  openTube(w);
  QAction* action = test::findAction(&w, "Export fly-through video...");
  ASSERT_NE(action, nullptr);
  withDialog(action, [&](QDialog* d) {
    fill(d, 64, 48, 100, 10, disk.path("fly.avi").string());
    clickExport(d);
    EXPECT_FALSE(d->isVisible());
  });
  QMessageBox* box = waitForBox(w, "VideoErrorBox");
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->text().contains("not written")) << box->text().toStdString();
  EXPECT_TRUE(box->text().contains("Read-only file system")) << box->text().toStdString();
  box->close();
  test::waitIdle(w);
  EXPECT_EQ(test::slurp(disk.path("fly.avi")), "old video");
  EXPECT_EQ(disk.fileCount(), 1u);
}
