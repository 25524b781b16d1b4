// The workstation's side of issue 10: a header whose data file lies outside its folder is read
// only after the user says yes, and a save that would replace a file the open study was read
// from asks first (default No).
#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QApplication>
#include <QMessageBox>
#include <QSettings>
#include <QTimer>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "SmallDisk.h"
#include "TestData.h"
#include "viren/core/Study.h"
#include "viren/core/StudyItem.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/Phantoms.h"
#include "viren/ui/SaveGuard.h"

using namespace viren;
namespace fs = std::filesystem;

namespace {

/// Answers the application's modal message boxes in order with `answers` (then Ok/first
/// button) and records their texts.
class DialogAnswerer : public QObject {
 public:
  explicit DialogAnswerer(std::vector<QMessageBox::StandardButton> answers)
      : answers_(std::move(answers)) {
    timer_.setInterval(30);
    QObject::connect(&timer_, &QTimer::timeout, this, [this] { poll(); });
    timer_.start();
  }
  const std::vector<QString>& texts() const { return texts_; }

 private:
  void poll() {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box || !box->isVisible()) return;
    texts_.push_back(box->windowTitle() + ": " + box->text());
    QAbstractButton* b = nullptr;
    if (next_ < answers_.size()) b = box->button(answers_[next_++]);
    if (!b) b = box->button(QMessageBox::Ok);
    if (!b && !box->buttons().isEmpty()) b = box->buttons().front();
    if (b) b->click();
  }
  std::vector<QMessageBox::StandardButton> answers_;
  std::size_t next_ = 0;
  std::vector<QString> texts_;
  QTimer timer_;
};

class SaveGuardGui : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("gui_saveguard_suite"); }
};

/// study/ext.nhdr whose raw data is ../elsewhere/voxels.raw.
fs::path writeExternalHeader(const fs::path& dir) {
  fs::create_directories(dir / "study");
  fs::create_directories(dir / "elsewhere");
  std::ofstream(dir / "elsewhere" / "voxels.raw", std::ios::binary)
      << std::string(8 * 8 * 8, '\x05');
  std::ofstream(dir / "study" / "ext.nhdr")
      << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 8 8 8\nencoding: raw\ndata file: "
         "../elsewhere/voxels.raw\n";
  return dir / "study" / "ext.nhdr";
}

}  // namespace

TEST_F(SaveGuardGui, ExternalDataFileIsReadOnlyWhenTheUserAllowsIt) {
  const auto dir = test::scratchDir("gui_external");
  const QString header = QString::fromStdString(writeExternalHeader(dir).string());
  {
    MainWindow w(*modules, *plugins, {false, true});
    DialogAnswerer no({QMessageBox::No});
    auto [ok, error] = test::openAndWait(w, header);
    EXPECT_FALSE(ok);
    EXPECT_TRUE(error.contains("outside")) << error.toStdString();
    EXPECT_TRUE(w.study().itemsOf<VolumeItem>().empty());
    ASSERT_FALSE(no.texts().empty());
    EXPECT_TRUE(no.texts()[0].contains("voxels.raw")) << no.texts()[0].toStdString();
  }
  {
    MainWindow w(*modules, *plugins, {false, true});
    DialogAnswerer yes({QMessageBox::Yes});
    auto [ok, error] = test::openAndWait(w, header);
    EXPECT_TRUE(ok) << error.toStdString();
    ASSERT_EQ(w.study().itemsOf<VolumeItem>().size(), 1u);
    EXPECT_EQ(yes.texts().size(), 1u);
  }
  {  // Not interactive (--screenshot): refused with the message, nothing asked.
    MainWindow w(*modules, *plugins, {false, false});
    auto [ok, error] = test::openAndWait(w, header);
    EXPECT_FALSE(ok);
    EXPECT_TRUE(error.contains("--allow-external-data")) << error.toStdString();
  }
}

TEST_F(SaveGuardGui, SavingOverAFileTheStudyWasReadFromAsksFirst) {
  const auto dir = test::scratchDir("gui_saveguard");
  PhantomOptions o;
  o.dimensions = {16, 16, 8};
  const std::string scan = (dir / "scan.nhdr").string();
  writeVolume(modules->writers, makePhantom(o), scan, nullProgress().range());
  MainWindow w(*modules, *plugins, {false, true});
  auto [ok, error] = test::openAndWait(w, QString::fromStdString(scan));
  ASSERT_TRUE(ok) << error.toStdString();
  const auto sources = studySourceFiles(w.study());
  // The header and its data file (the header twice: the volume's files and its provenance).
  EXPECT_NE(std::find(sources.begin(), sources.end(), (dir / "scan.raw.gz").string()),
            sources.end());
  EXPECT_NE(std::find(sources.begin(), sources.end(), scan), sources.end());
  // Another name: no question.
  {
    DialogAnswerer none({});
    EXPECT_TRUE(
        confirmOutputsAgainstStudy(&w, w.study(), {(dir / "copy.nrrd").string()}, "Save volume"));
    EXPECT_TRUE(none.texts().empty());
  }
  // Saving as scan.nhdr again writes the header and scan.raw.gz, both sources of the study.
  const auto replaced = volumeOutputFiles(modules->writers, (dir / "scan.nhdr").string());
  {
    DialogAnswerer no({QMessageBox::No});
    EXPECT_FALSE(confirmOutputsAgainstStudy(&w, w.study(), replaced, "Save volume"));
    ASSERT_EQ(no.texts().size(), 1u);
    EXPECT_TRUE(no.texts()[0].contains("scan.raw.gz")) << no.texts()[0].toStdString();
  }
  {
    DialogAnswerer yes({QMessageBox::Yes});
    EXPECT_TRUE(confirmOutputsAgainstStudy(&w, w.study(), replaced, "Save volume"));
  }
}
