// The contract of `viren-cli session` (issue 14): a session built from a phantom volume, a mask
// and a path from `viren-cli centerline`, read back with readSession and checked item by item
// and finding field by field; bad arguments exit 2 with a reason; the real abdomen CT's aorta.
#include <gtest/gtest.h>

#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>

#include "CliRunner.h"
#include "TestData.h"
#include "viren/core/Finding.h"
#include "viren/core/LabelMap.h"
#include "viren/core/PathItem.h"
#include "viren/core/Session.h"
#include "viren/io/NiftiFormat.h"
#include "viren/io/NrrdFormat.h"

namespace {

using viren::Vec3;
using viren::test::runCli;

double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The arc length of the polyline point nearest to p, and that point (brute force).
std::pair<double, Vec3> nearestOnPath(const std::vector<Vec3>& pts, const Vec3& p) {
  double bestD = 1e300, bestS = 0, along = 0;
  Vec3 bestQ = pts.front();
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Vec3 d = sub(pts[i], pts[i - 1]);
    const double len = norm(d);
    const double t = len > 0 ? std::clamp(dot(sub(p, pts[i - 1]), d) / (len * len), 0.0, 1.0) : 0;
    const Vec3 q{pts[i - 1][0] + t * d[0], pts[i - 1][1] + t * d[1], pts[i - 1][2] + t * d[2]};
    if (norm(sub(p, q)) < bestD) {
      bestD = norm(sub(p, q));
      bestS = along + t * len;
      bestQ = q;
    }
    along += len;
  }
  return {bestS, bestQ};
}

struct Readers {
  viren::ReaderRegistry r;
  Readers() {
    r.add("io", std::make_unique<viren::io::NrrdReader>());
    r.add("io", std::make_unique<viren::io::NiftiReader>());
  }
};

// Every finding of `loaded` is placed as the contract says on `path`, in `volume`'s grid.
void expectPlaced(const viren::FindingData& f, const viren::PathData& path,
                  const viren::ImageGeometry& g, viren::ItemId pathId) {
  EXPECT_EQ(f.pathId, pathId);
  const auto [s, q] = nearestOnPath(path.pointsMm, f.pointMm);
  EXPECT_NEAR(f.arcLengthMm, s, 1e-6);
  EXPECT_NEAR(f.distanceFromStartMm, norm(sub(f.pointMm, path.pointsMm.front())), 1e-9);
  const viren::Index3 v = g.worldToNearestIndex(f.pointMm);
  EXPECT_EQ(f.sliceIndex, (std::array<std::int64_t, 3>{v[0], v[1], v[2]}));
  ASSERT_TRUE(f.hasCamera);
  EXPECT_EQ(f.camera.fieldOfViewDeg, 60);
  // The camera is on the path, before the point by max(2 r, 10 mm) (clamped to the start).
  const auto [camS, camQ] = nearestOnPath(path.pointsMm, f.camera.positionMm);
  EXPECT_LT(norm(sub(camQ, f.camera.positionMm)), 1e-6);
  EXPECT_NEAR(camS, f.cameraArcLengthMm, 1e-6);
  // The local radius: that of the path point nearest in arc length.
  double radius = 0, best = 1e300, along = 0;
  for (std::size_t i = 0; i < path.pointsMm.size() && path.radiusMm.size() == path.pointsMm.size();
       ++i) {
    if (i > 0) along += norm(sub(path.pointsMm[i], path.pointsMm[i - 1]));
    if (std::abs(along - s) < best) best = std::abs(along - s), radius = path.radiusMm[i];
  }
  EXPECT_NEAR(f.cameraArcLengthMm, std::max(0.0, s - std::max(2 * radius, 10.0)), 1e-6);
  // Looking at the point, up a unit vector orthogonal to the view.
  const Vec3 view = sub(f.pointMm, f.camera.positionMm);
  if (norm(view) > 1e-6) {
    EXPECT_GT(dot(view, f.camera.forward) / norm(view), 1 - 1e-9);
  }
  EXPECT_NEAR(norm(f.camera.forward), 1, 1e-9);
  EXPECT_NEAR(norm(f.camera.up), 1, 1e-9);
  EXPECT_NEAR(dot(f.camera.up, f.camera.forward), 0, 1e-9);
}

class SessionCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = viren::test::scratchDir("cli_session");
    volume_ = file("tube.nrrd");
    auto r = runCli("phantom tube --size 64,64,48 --spacing 1,1,1.5 --noise 0 -o " + volume_);
    ASSERT_EQ(r.code, 0) << r.err;
    // The mask: the tube's air.
    const viren::Volume v = viren::io::NrrdReader().read(volume_, viren::nullProgress().range());
    viren::Volume m(v.geometry(), viren::ScalarType::UInt8);
    for (std::int64_t i = 0; i < v.geometry().voxelCount(); ++i)
      m.dataAs<std::uint8_t>()[i] = v.dataAs<std::int16_t>()[i] < -500;
    mask_ = file("mask.nrrd");
    viren::io::NrrdWriter().write(m, mask_, viren::nullProgress().range());
    path_ = file("tube.path.json");
    // The tube's centre at z = -30 and z = 30 mm (Phantoms.cpp: 18 sin(t pi), 10 sin(t pi / 2)).
    r = runCli("centerline " + mask_ + " --start -8.11,-9.73,-30 --end 8.11,9.73,30 -o " + path_);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
  std::string volume_, mask_, path_;
  Readers readers_;
};

TEST_F(SessionCli, EveryItemAndFindingFieldAsTheContractSays) {
  const std::string out = file("case.viren");
  const auto r = runCli("session " + volume_ + " --labelmap " + mask_ + " --path " + path_ +
                        " --finding 7,0,0:polyp:sessile,\\ 6\\ mm --finding 0,0,-20:stenosis" +
                        " --finding -8.11,-9.73,-30:other -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject j = QJsonDocument::fromJson(QByteArray::fromStdString(r.out)).object();
  EXPECT_EQ(j["items"].toInt(), 6);
  EXPECT_EQ(j["findings"].toInt(), 3);
  ASSERT_TRUE(viren::session::isSessionFile(out));

  const auto loaded =
      viren::session::readSession(out, readers_.r, {}, viren::nullProgress().range());
  EXPECT_TRUE(loaded.warnings.empty());
  ASSERT_EQ(loaded.items.size(), 6u);
  auto vol = std::dynamic_pointer_cast<viren::VolumeItem>(loaded.items[0].item);
  ASSERT_TRUE(vol);
  EXPECT_EQ(vol->name(), "tube.nrrd");
  EXPECT_EQ(loaded.activeVolume, loaded.items[0].fileId);
  const viren::Volume original =
      viren::io::NrrdReader().read(volume_, viren::nullProgress().range());
  EXPECT_EQ(vol->volume()->geometry(), original.geometry());

  auto lm = std::dynamic_pointer_cast<viren::LabelMapItem>(loaded.items[1].item);
  ASSERT_TRUE(lm);
  EXPECT_EQ(lm->name(), "mask.nrrd");
  EXPECT_EQ(lm->provenance().sources, std::vector<viren::ItemId>{loaded.items[0].fileId});
  const viren::Volume mask = viren::io::NrrdReader().read(mask_, viren::nullProgress().range());
  EXPECT_EQ(std::memcmp(mask.data(), lm->volume()->data(), mask.byteSize()), 0);
  ASSERT_EQ(lm->labels().size(), 1u);
  EXPECT_EQ(lm->labels()[0].value, 1);

  auto pi = std::dynamic_pointer_cast<viren::PathItem>(loaded.items[2].item);
  ASSERT_TRUE(pi);
  const viren::PathData path = viren::readPathJson(path_);
  EXPECT_EQ(pi->data().pointsMm, path.pointsMm);
  EXPECT_EQ(pi->data().radiusMm, path.radiusMm);
  EXPECT_EQ(pi->provenance().sources, std::vector<viren::ItemId>{loaded.items[1].fileId});

  const char* categories[] = {"polyp", "stenosis", "other"};
  const char* notes[] = {"sessile, 6 mm", "", ""};
  for (int i = 0; i < 3; ++i) {
    auto fi = std::dynamic_pointer_cast<viren::FindingItem>(loaded.items[3 + i].item);
    ASSERT_TRUE(fi);
    EXPECT_EQ(fi->name(), "Finding " + std::to_string(i + 1));
    const viren::FindingData& f = fi->data();
    EXPECT_EQ(f.category, categories[i]);
    EXPECT_EQ(f.note, notes[i]);
    EXPECT_TRUE(f.keyImages.empty());
    expectPlaced(f, path, original.geometry(), loaded.items[2].fileId);
  }
  // The finding at the path's start: the camera at the start (clamped), arc length about 0.
  auto first = std::dynamic_pointer_cast<viren::FindingItem>(loaded.items[5].item)->data();
  EXPECT_LT(first.arcLengthMm, 1.0);
  EXPECT_EQ(first.cameraArcLengthMm, 0);
  // The wall point at z = 0: the camera 10 mm or more before it along the path.
  auto wall = std::dynamic_pointer_cast<viren::FindingItem>(loaded.items[3].item)->data();
  EXPECT_GE(wall.arcLengthMm - wall.cameraArcLengthMm, 10 - 1e-6);

  // Embedded: the session reads without the volume's file.
  const std::string embedded = file("embedded.viren");
  ASSERT_EQ(runCli("session " + volume_ + " --embed -o " + embedded).code, 0);
  std::filesystem::rename(volume_, file("gone.nrrd"));
  const auto e =
      viren::session::readSession(embedded, readers_.r, {}, viren::nullProgress().range());
  ASSERT_EQ(e.items.size(), 1u);
  EXPECT_EQ(std::dynamic_pointer_cast<viren::VolumeItem>(e.items[0].item)->volume()->geometry(),
            original.geometry());
  EXPECT_THROW(viren::session::readSession(out, readers_.r, {}, viren::nullProgress().range()),
               viren::IoError);
}

TEST_F(SessionCli, BadArgumentsExitTwoWithAReason) {
  const std::string out = file("bad.viren");
  // A mask of another grid.
  const std::string other = file("other.nrrd");
  ASSERT_EQ(runCli("phantom tube --size 32,32,24 -o " + other).code, 0);
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases{
      {"session " + volume_ + " -o " + file("x.nrrd"), ".viren"},
      {"session " + volume_, "out"},
      {"session " + volume_ + " --labelmap " + other + " -o " + out, "geometry"},
      {"session " + volume_ + " --finding 1,2:polyp -o " + out, "finding"},
      {"session " + volume_ + " --finding 1,2,3 -o " + out, "X,Y,Z:CATEGORY"},
      {"session " + volume_ + " --finding 1,2,3: -o " + out, "category"},
      {"session " + volume_ + " --finding 500,0,0:polyp -o " + out, "outside the volume"},
      {"session " + file("missing.nrrd") + " -o " + out, "missing.nrrd"},
      {"session " + volume_ + " --path " + file("missing.json") + " -o " + out, "missing.json"},
      {"session " + volume_ + " --path " + mask_ + " -o " + out, "JSON"},
      {"session " + volume_ + " -o " + file("tube.viren") + " --labelmap " + file("tube.viren"),
       "input"},
  };
  for (const Case& c : cases) {
    const auto r = runCli(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

// The abdominal aorta of ../shared/data (TotalSegmentator's example): the CT, the aorta's mask
// and its centerline; a finding on the aorta's wall is located along it.
TEST(SessionRealData, AbdomenCtWithTheAortaPath) {
  VIREN_REQUIRE_SHARED_DATA(ct, "abdomen_ct/abdomen_ct.nii.gz");
  VIREN_REQUIRE_SHARED_DATA(mask, "abdomen_ct/mask_aorta.nii.gz");
  const auto dir = viren::test::scratchDir("cli_session_aorta");
  const std::string path = (dir / "aorta.path.json").string(), out = (dir / "aorta.viren").string();
  auto r = runCli("centerline " + mask.string() +
                  " --start 16.6,-174.8,280.3 --end 15.3,-144.9,424.3 -o " + path);
  ASSERT_EQ(r.code, 0) << r.err;
  r = runCli("session " + ct.string() + " --labelmap " + mask.string() + " --path " + path +
             " --finding 16,-160,350:stenosis:mid-aorta -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  Readers readers;
  const auto loaded =
      viren::session::readSession(out, readers.r, {}, viren::nullProgress().range());
  ASSERT_EQ(loaded.items.size(), 4u);
  const viren::PathData p = viren::readPathJson(path);
  auto f = std::dynamic_pointer_cast<viren::FindingItem>(loaded.items[3].item);
  ASSERT_TRUE(f);
  const auto& vol = *std::dynamic_pointer_cast<viren::VolumeItem>(loaded.items[0].item)->volume();
  expectPlaced(f->data(), p, vol.geometry(), loaded.items[2].fileId);
  std::printf("[ aorta    ] path %.1f mm, finding at %.1f mm along it, camera at %.1f mm\n",
              p.lengthMm(), f->data().arcLengthMm, f->data().cameraArcLengthMm);
}

}  // namespace
