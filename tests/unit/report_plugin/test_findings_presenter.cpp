// The Findings presenter without a display: a finding marked on a synthetic straight path gets
// its arc length, distance from the path's start, nearest voxel and a camera (the navigation's,
// or one on the path looking at it); marking, editing and deleting are one undo step each; the
// rows are in order along the path; the categories come from the settings; a selected finding
// asks the navigation for its pose.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QSettings>
#include <QTemporaryDir>
#include <cmath>

#include "FindingsPresenter.h"
#include "viren/core/Error.h"
#include "viren/core/Measurement.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"

using namespace viren;

namespace {

/// A 40 x 40 x 80 volume (1 mm voxels at the origin) with a straight path along z from
/// (20, 20, 10) to (20, 20, 70); returns the path's id.
ItemId straightPathStudy(Study& study) {
  ImageGeometry g;
  g.dimensions = {40, 40, 80};
  auto v = std::make_shared<Volume>(g, ScalarType::Int16);
  const ItemId volume = study.addItem(std::make_shared<VolumeItem>(v));
  study.setActiveVolume(volume);
  PathData path;
  for (int z = 10; z <= 70; ++z) path.pointsMm.push_back({20, 20, double(z)});
  auto item = std::make_shared<PathItem>(path);
  item->setProvenance({{volume}, "test path", {}});
  return study.addItem(item);
}

/// Settings in a folder of the test's own (the categories are read from them).
class FindingsPresenterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(dir_.isValid());
    QCoreApplication::setOrganizationName("VirEnTest");
    QCoreApplication::setApplicationName("findings_presenter_test");
    QSettings::setDefaultFormat(QSettings::IniFormat);
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, dir_.path());
    QSettings().clear();
  }
  QTemporaryDir dir_;
};

}  // namespace

TEST_F(FindingsPresenterTest, MarkLocatesAlongTheStraightPath) {
  Study study;
  const ItemId path = straightPathStudy(study);
  FindingsPresenter p(study, nullptr);
  const ItemId id = p.mark({25, 20, 40}, false);
  auto f = study.itemAs<FindingItem>(id);
  ASSERT_TRUE(f);
  const FindingData& d = f->data();
  EXPECT_EQ(d.pathId, path);
  EXPECT_NEAR(d.arcLengthMm, 30.0, 1e-9);
  EXPECT_NEAR(d.distanceFromStartMm, std::sqrt(25.0 + 900.0), 1e-9);
  EXPECT_EQ(d.sliceIndex, (std::array<std::int64_t, 3>{25, 20, 40}));
  EXPECT_EQ(d.category, "polyp");  // the first default category
  // No navigation: a camera on the path at the nearest point, looking at the finding.
  ASSERT_TRUE(d.hasCamera);
  EXPECT_NEAR(distance(d.camera.positionMm, {20, 20, 40}), 0, 1e-9);
  EXPECT_NEAR(distance(d.camera.forward, {1, 0, 0}), 0, 1e-9);
  EXPECT_NEAR(dot(d.camera.up, d.camera.forward), 0, 1e-9);
  EXPECT_NEAR(norm(d.camera.up), 1, 1e-9);
  EXPECT_NEAR(d.cameraArcLengthMm, 30.0, 1e-9);
  // Provenance: the active volume; one undo step, which removes it.
  EXPECT_EQ(study.sourceVolumeOf(id), study.activeVolume());
  EXPECT_EQ(f->name(), "Finding 1");
  EXPECT_EQ(p.selected(), id);
  EXPECT_EQ(study.undoStack().count(), 1u);
  study.undoStack().undo();
  EXPECT_FALSE(study.itemAs<FindingItem>(id));
  study.undoStack().redo();
  EXPECT_TRUE(study.itemAs<FindingItem>(id));
}

TEST_F(FindingsPresenterTest, FromTheCameraKeepsTheNavigationPose) {
  Study study;
  const ItemId path = straightPathStudy(study);
  NavigationPosition nav;
  const CameraPose pose{{20, 20, 22}, {0, 0.6, 0.8}, {0, 0.8, -0.6}, 75};
  nav.publishCamera(pose);
  nav.publish(path, 12, {20, 20, 22});
  FindingsPresenter p(study, &nav);
  int imagesAsked = 0;
  const ItemId id = p.mark({20, 24, 30}, true, [&](const Vec3& at) {
    ++imagesAsked;
    // Taken after the add: the finding is in the study (its marker drawn) when they are taken.
    EXPECT_EQ(study.itemsOf<FindingItem>().size(), 1u);
    EXPECT_EQ(at, (Vec3{20, 24, 30}));
    return std::vector<KeyImage>{{"endoscopic", "png-bytes"}};
  });
  const FindingData& d = study.itemAs<FindingItem>(id)->data();
  EXPECT_EQ(imagesAsked, 1);
  ASSERT_EQ(d.keyImages.size(), 1u);
  EXPECT_EQ(d.keyImages[0].view, "endoscopic");
  EXPECT_TRUE(d.hasCamera);
  EXPECT_EQ(d.camera, pose);
  EXPECT_DOUBLE_EQ(d.cameraArcLengthMm, 12);
  EXPECT_NEAR(d.arcLengthMm, 20.0, 1e-9);
  EXPECT_NEAR(d.distanceFromStartMm, std::sqrt(16.0 + 400.0), 1e-9);

  // Selecting it asks the navigation for exactly that pose on that path.
  ItemId askedPath = 0;
  double askedS = -1;
  CameraPose asked;
  QObject::connect(&nav, &NavigationPosition::poseRequested,
                   [&](qulonglong pth, double s, const CameraPose& c) {
                     askedPath = pth;
                     askedS = s;
                     asked = c;
                   });
  EXPECT_TRUE(p.flyTo(id));
  EXPECT_EQ(askedPath, path);
  EXPECT_DOUBLE_EQ(askedS, 12);
  EXPECT_EQ(asked, pose);
}

TEST_F(FindingsPresenterTest, RowsInPathOrderEditAndDeleteAreUndoable) {
  Study study;
  straightPathStudy(study);
  FindingsPresenter p(study, nullptr);
  const ItemId far = p.mark({20, 25, 60}, false);
  const ItemId near = p.mark({20, 15, 20}, false);
  auto rows = p.rows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].id, near);  // 10 mm along the path before the one at 50 mm
  EXPECT_EQ(rows[0].number, 1);
  EXPECT_EQ(rows[0].along, "10.0");
  EXPECT_EQ(rows[1].id, far);
  EXPECT_EQ(rows[1].along, "50.0");

  // A typed size, then one linked to a ruler; each edit one step.
  FindingData d = study.itemAs<FindingItem>(far)->data();
  d.category = "mass";
  d.sizeMm = 7.25;
  d.confidence = FindingConfidence::High;
  d.note = "sessile";
  p.edit(far, d, "Edit Finding 1");
  rows = p.rows();
  EXPECT_EQ(rows[1].category, "mass");
  EXPECT_EQ(rows[1].size, "7.3");
  EXPECT_EQ(rows[1].confidence, "high");
  EXPECT_EQ(rows[1].note, "sessile");
  MeasurementData ruler;
  ruler.kind = MeasurementKind::Ruler;
  ruler.pointsMm = {{0, 0, 0}, {0, 3, 4}};
  const ItemId rulerId = study.addItem(std::make_shared<MeasurementItem>(ruler));
  ASSERT_EQ(p.rulers().size(), 1u);
  EXPECT_DOUBLE_EQ(p.rulers()[0].lengthMm, 5.0);
  d.sizeRulerId = rulerId;
  p.edit(far, d, "Link ruler");
  EXPECT_TRUE(p.rows()[1].size.startsWith("5.0"));
  study.undoStack().undo();
  EXPECT_EQ(p.rows()[1].size, "7.3");
  study.undoStack().undo();
  EXPECT_EQ(p.rows()[1].category, "polyp");
  EXPECT_TRUE(p.rows()[1].size.isEmpty());
  // An invalid edit is refused and changes nothing.
  FindingData bad = d;
  bad.category.clear();
  EXPECT_THROW(p.edit(far, bad, "bad"), Error);
  EXPECT_EQ(p.rows()[1].category, "polyp");

  p.remove(near);
  ASSERT_EQ(p.rows().size(), 1u);
  EXPECT_EQ(p.rows()[0].number, 1);
  study.undoStack().undo();
  EXPECT_EQ(p.rows().size(), 2u);
  EXPECT_THROW(p.remove(rulerId), Error);  // not a finding
}

TEST_F(FindingsPresenterTest, CategoriesFromTheSettings) {
  EXPECT_EQ(FindingsPresenter::categories(),
            (QStringList{"polyp", "mass", "stenosis", "diverticulum", "other"}));
  FindingsPresenter::setCategories({" lesion ", "", "polyp", "lesion"});
  EXPECT_EQ(FindingsPresenter::categories(), (QStringList{"lesion", "polyp"}));
  Study study;
  straightPathStudy(study);
  FindingsPresenter p(study, nullptr);
  const ItemId id = p.mark({20, 20, 30}, false);
  EXPECT_EQ(study.itemAs<FindingItem>(id)->data().category, "lesion");
  FindingsPresenter::setCategories({});
  EXPECT_EQ(FindingsPresenter::categories().front(), "polyp");
}

TEST_F(FindingsPresenterTest, WithoutAPathTheFindingHasNoLocationAlongIt) {
  Study study;
  ImageGeometry g;
  g.dimensions = {10, 10, 10};
  study.setActiveVolume(
      study.addItem(std::make_shared<VolumeItem>(std::make_shared<Volume>(g, ScalarType::Int16))));
  FindingsPresenter p(study, nullptr);
  const ItemId id = p.mark({3, 4, 50}, false);  // outside the grid
  const FindingData& d = study.itemAs<FindingItem>(id)->data();
  EXPECT_EQ(d.pathId, 0u);
  EXPECT_EQ(d.arcLengthMm, -1);
  EXPECT_FALSE(d.hasCamera);
  EXPECT_EQ(d.sliceIndex, (std::array<std::int64_t, 3>{-1, -1, -1}));
  EXPECT_TRUE(p.rows()[0].along.isEmpty());
  EXPECT_FALSE(p.flyTo(id));
  EXPECT_THROW(p.mark({std::nan(""), 0, 0}, false), Error);
  EXPECT_EQ(study.itemsOf<FindingItem>().size(), 1u);
}
