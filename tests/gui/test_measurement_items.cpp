// Measurements as study items in the workstation: a 3D Slicer markups file opened with the
// measurement plugin's "markups" loader (one undo step for the whole file), and Save Study
// Work writing each measurement as a .mrk.json that loads back equal.

#include <gtest/gtest.h>

#include <QTest>
#include <filesystem>
#include <fstream>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "viren/core/Measurement.h"
#include "viren/core/Study.h"

using namespace viren;
using namespace viren::test;
namespace fs = std::filesystem;

namespace {

class MeasurementItems : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("viren_measurement_items"); }

  static bool loadAndWait(MainWindow& w, const std::string& option, const fs::path& file,
                          QString* why = nullptr) {
    bool done = false, ok = false;
    const bool found =
        w.loadItem(QString::fromStdString(option), QString::fromStdString(file.string()),
                   [&](bool o, const QString& e) {
                     done = true;
                     ok = o;
                     if (why) *why = e;
                   });
    EXPECT_TRUE(found) << option;
    for (int i = 0; i < 500 && !done; ++i) QTest::qWait(20);
    EXPECT_TRUE(done);
    return ok;
  }

  static std::vector<std::shared_ptr<MeasurementItem>> measurements(MainWindow& w) {
    return w.study().itemsOf<MeasurementItem>();
  }
};

const fs::path kSlicerFile =
    fs::path(VIREN_SOURCE_DIR) / "tests/unit/measurement/data/slicer_markups_ras.mrk.json";

}  // namespace

TEST_F(MeasurementItems, ASlicerMarkupsFileOpensAsOneUndoStep) {
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  ASSERT_TRUE(loadAndWait(w, "markups", kSlicerFile));
  const auto items = measurements(w);
  ASSERT_GE(items.size(), 5u);
  bool ruler = false;
  for (const auto& m : items)
    if (m->data().kind == MeasurementKind::Ruler) {
      ruler = true;
      EXPECT_NEAR(rulerLengthMm(m->data().pointsMm[0], m->data().pointsMm[1]), 50, 1e-6);
    }
  EXPECT_TRUE(ruler);
  // Derived from the volume they were measured on.
  EXPECT_EQ(items.front()->provenance().sources, std::vector<ItemId>{w.study().activeVolume()});
  w.study().undoStack().undo();
  EXPECT_TRUE(measurements(w).empty()) << "the whole file is one undo step";
  w.study().undoStack().redo();
  EXPECT_EQ(measurements(w).size(), items.size());

  QString why;
  const fs::path broken = dir / "broken.mrk.json";
  std::ofstream(broken) << "{\"markups\": [{\"type\": \"Line\", \"controlPoints\": [";
  EXPECT_FALSE(loadAndWait(w, "markups", broken, &why));
  EXPECT_FALSE(why.isEmpty());
  EXPECT_EQ(measurements(w).size(), items.size()) << "a failed load adds nothing";
}

TEST_F(MeasurementItems, SaveStudyWorkWritesMeasurementsThatLoadBack) {
  const fs::path out = dir / "saved_measurements";
  fs::remove_all(out);
  fs::create_directories(out);
  MainWindow w(*modules, *plugins, {false, false});
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  MeasurementData ruler;
  ruler.kind = MeasurementKind::Ruler;
  ruler.pointsMm = {{1.5, -2.25, 3}, {11.5, 5.75, -3}};
  ruler.color = {10, 200, 30};
  auto item = std::make_shared<MeasurementItem>(ruler);
  item->setName("polyp size");
  w.study().addItemUndoable(item);
  w.setSaveFolder(QString::fromStdString(out.string()));
  bool finished = false, saved = false;
  w.saveStudyWork([&](bool ok) {
    finished = true;
    saved = ok;
  });
  for (int i = 0; i < 500 && !finished; ++i) QTest::qWait(20);
  ASSERT_TRUE(saved);
  const fs::path file = out / "polyp_size.mrk.json";
  ASSERT_TRUE(fs::exists(file));
  w.closeStudy();
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(phantomPath)).first);
  ASSERT_TRUE(loadAndWait(w, "markups", file));
  const auto back = measurements(w);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back.front()->name(), "polyp size");
  EXPECT_EQ(back.front()->data().kind, MeasurementKind::Ruler);
  for (int p = 0; p < 2; ++p)
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(back.front()->data().pointsMm[p][a], ruler.pointsMm[p][a], 1e-9);
}
