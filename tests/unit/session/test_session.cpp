// The session file (Session.h): round trip of every item type, references remapped, volumes
// referenced or embedded, a moved session, changed files, schema versions, and atomic writes.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <zlib.h>

#include "DicomSeriesWriter.h"
#include "SessionTestData.h"
#include "SmallDisk.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/Session.h"

namespace fs = std::filesystem;
using namespace viren;
using namespace viren::test;

namespace {

session::Loaded roundTrip(const Study& study, const fs::path& file, const Registries& r,
                          bool embed = false) {
  session::SaveOptions opt;
  opt.embedVolumes = embed;
  Progress p;
  session::writeSession(session::snapshotOf(study, R"({"layout":"four-up","wl":[40,400]})"),
                        file.string(), r.writers, opt, p.range());
  EXPECT_DOUBLE_EQ(p.fraction(), 1.0);
  Progress rp;
  auto loaded = session::readSession(file.string(), r.readers, {}, rp.range());
  EXPECT_DOUBLE_EQ(rp.fraction(), 1.0);
  return loaded;
}

template <class T>
std::shared_ptr<T> only(Study& s) {
  auto all = s.itemsOf<T>();
  EXPECT_EQ(all.size(), 1u);
  return all.empty() ? nullptr : all.front();
}

bool sameVoxels(const Volume& a, const Volume& b) {
  return a.scalarType() == b.scalarType() && a.byteSize() == b.byteSize() &&
         std::memcmp(a.data(), b.data(), a.byteSize()) == 0;
}

// The manifest text of a session file: its first entry, stored, right after the 30-byte local
// header and the name "manifest.json".
std::string manifestText(const fs::path& file) {
  const std::string bytes = slurp(file);
  const std::size_t start = 30 + 13;
  const auto end = bytes.find("\n}\n", start);
  return bytes.substr(start, end + 3 - start);
}

}  // namespace

TEST(Session, RoundTripOfEveryItemTypeWithReferencesRemapped) {
  const fs::path dir = scratchDir("session_roundtrip");
  Registries r;
  Study study;
  const StudyIds ids = fullStudy(study, writtenVolume(r, dir / "ct.nrrd"));
  auto loaded = roundTrip(study, dir / "a.viren", r);
  EXPECT_EQ(loaded.schemaVersionRead, session::kSchemaVersion);
  EXPECT_TRUE(loaded.warnings.empty()) << loaded.warnings.front();
  // The lumen is derived: not stored.
  ASSERT_EQ(loaded.items.size(), 6u);
  EXPECT_EQ(loaded.activeVolume, ids.volume);
  QJsonObject ui = QJsonDocument::fromJson(QByteArray::fromStdString(loaded.uiJson)).object();
  EXPECT_EQ(ui.value("layout").toString(), "four-up");
  EXPECT_EQ(ui.value("wl").toArray().at(1).toInt(), 400);

  // Into a study that already holds something: every id changes.
  Study other;
  auto filler = std::make_shared<SeedsItem>();
  other.addItem(filler);
  other.addItem(std::make_shared<SeedsItem>());
  other.undoStack().push(std::make_unique<SeedsEditCommand>(other, 1, std::vector<Vec3>{}, "x"));
  ASSERT_TRUE(other.isModified());
  const auto map = session::addToStudy(other, std::move(loaded));
  EXPECT_FALSE(other.isModified());
  ASSERT_EQ(map.size(), 6u);
  for (const auto& [fileId, studyId] : map) EXPECT_NE(fileId, studyId);
  EXPECT_EQ(other.activeVolume(), map.at(ids.volume));

  const auto& srcVol = *study.itemAs<VolumeItem>(ids.volume)->volume();
  auto vol = other.itemAs<VolumeItem>(map.at(ids.volume));
  ASSERT_TRUE(vol);
  EXPECT_EQ(vol->name(), "ct.nrrd");
  EXPECT_EQ(vol->volume()->geometry(), srcVol.geometry());
  EXPECT_TRUE(sameVoxels(*vol->volume(), srcVol));
  EXPECT_EQ(vol->volume()->metadata().sourcePath, srcVol.metadata().sourcePath);

  auto lm = other.itemAs<LabelMapItem>(map.at(ids.labelMap));
  auto srcLm = study.itemAs<LabelMapItem>(ids.labelMap);
  ASSERT_TRUE(lm);
  EXPECT_EQ(lm->volume()->geometry(), srcLm->volume()->geometry());
  EXPECT_TRUE(sameVoxels(*lm->volume(), *srcLm->volume()));
  ASSERT_EQ(lm->labels().size(), 2u);
  EXPECT_EQ(lm->labels()[1].name, "Polyp");
  EXPECT_EQ(lm->labels()[1].color, (std::array<std::uint8_t, 3>{200, 100, 0}));
  EXPECT_FALSE(lm->labels()[1].visible);
  EXPECT_EQ(lm->opacity(), 0.3);
  EXPECT_EQ(lm->provenance().sources, std::vector<ItemId>{map.at(ids.volume)});
  EXPECT_EQ(lm->provenance().operation, "region growing");
  EXPECT_EQ(lm->provenance().parameters, "{\"low\":-1000}");

  auto seeds = other.itemAs<SeedsItem>(map.at(ids.seeds));
  ASSERT_TRUE(seeds);
  EXPECT_EQ(seeds->points(), study.itemAs<SeedsItem>(ids.seeds)->points());

  auto path = other.itemAs<PathItem>(map.at(ids.path));
  ASSERT_TRUE(path);
  const PathData& pd = path->data();
  const PathData& src = study.itemAs<PathItem>(ids.path)->data();
  EXPECT_EQ(pd.pointsMm, src.pointsMm);  // exact: full precision
  EXPECT_EQ(pd.radiusMm, src.radiusMm);
  EXPECT_EQ(pd.skeletonMm, src.skeletonMm);
  EXPECT_EQ(pd.fillCavities, false);
  EXPECT_EQ(pd.closeMm, 1.25);
  EXPECT_EQ(pd.lumenId, 0u);
  EXPECT_EQ(pd.surfaceId, 0u);
  // The lumen source is dropped (it was not stored), the label map's remapped.
  EXPECT_EQ(path->provenance().sources, std::vector<ItemId>{map.at(ids.labelMap)});

  auto ruler = other.itemAs<MeasurementItem>(map.at(ids.ruler));
  ASSERT_TRUE(ruler);
  EXPECT_EQ(ruler->data(), study.itemAs<MeasurementItem>(ids.ruler)->data());
  EXPECT_EQ(ruler->name(), "Ruler 1");

  auto finding = other.itemAs<FindingItem>(map.at(ids.finding));
  ASSERT_TRUE(finding);
  FindingData expected = study.itemAs<FindingItem>(ids.finding)->data();
  expected.pathId = map.at(ids.path);
  expected.sizeRulerId = map.at(ids.ruler);
  EXPECT_EQ(finding->data(), expected);
  EXPECT_EQ(finding->data().keyImages.at(0).png.size(), 11u);
  EXPECT_EQ(findingSizeMm(other, finding->data()), 5.0);
}

TEST(Session, SnapshotIsADeepCopyOfWhatEditsChange) {
  const fs::path dir = scratchDir("session_snapshot");
  Registries r;
  Study study;
  const StudyIds ids = fullStudy(study, writtenVolume(r, dir / "ct.nrrd"));
  const auto snap = session::snapshotOf(study);
  ASSERT_EQ(snap.ids.size(), study.items().size());
  study.itemAs<LabelMapItem>(ids.labelMap)->voxels()[0] = 77;
  study.itemAs<SeedsItem>(ids.seeds)->points().clear();
  for (std::size_t i = 0; i < snap.items.size(); ++i) {
    if (snap.ids[i] == ids.labelMap) {
      const auto& copy = dynamic_cast<const LabelMapItem&>(*snap.items[i]);
      EXPECT_NE(copy.volume()->dataAs<std::uint8_t>()[0], 77);
      EXPECT_NE(copy.volume(), study.itemAs<LabelMapItem>(ids.labelMap)->volume());
    }
    if (snap.ids[i] == ids.seeds) {
      EXPECT_EQ(dynamic_cast<const SeedsItem&>(*snap.items[i]).points().size(), 2u);
    }
    if (snap.ids[i] == ids.volume) {
      EXPECT_EQ(snap.items[i], study.item(ids.volume));
    }
  }
}

TEST(Session, EmbeddedVolumeTravelsWithoutItsFile) {
  const fs::path dir = scratchDir("session_embed");
  Registries r;
  Study study;
  auto v = writtenVolume(r, dir / "ct.nrrd");
  v->metadata().patientName = "DOE^JANE";
  v->metadata().extra["series_instance_uid"] = "1.2.3";
  const StudyIds ids = fullStudy(study, v);
  const session::SaveOptions embed{true};
  session::writeSession(session::snapshotOf(study), (dir / "e.viren").string(), r.writers, embed,
                        nullProgress().range());
  fs::remove(dir / "ct.nrrd");
  auto loaded =
      session::readSession((dir / "e.viren").string(), r.readers, {}, nullProgress().range());
  Study other;
  const auto map = session::addToStudy(other, std::move(loaded));
  auto vol = other.itemAs<VolumeItem>(map.at(ids.volume));
  ASSERT_TRUE(vol);
  EXPECT_TRUE(sameVoxels(*vol->volume(), *v));
  EXPECT_EQ(vol->volume()->geometry(), v->geometry());
  EXPECT_EQ(vol->volume()->metadata().patientName, "DOE^JANE");
  EXPECT_EQ(vol->volume()->metadata().extra.at("series_instance_uid"), "1.2.3");
  EXPECT_EQ(vol->volume()->metadata().sourceFormat, "NRRD");
  // It lives in the session now: nothing on disk to protect or to reference.
  EXPECT_TRUE(vol->volume()->metadata().sourceFiles.empty());
}

TEST(Session, ReferencedVolumeMissingIsAnErrorNamingThePath) {
  const fs::path dir = scratchDir("session_missing");
  Registries r;
  Study study;
  fullStudy(study, writtenVolume(r, dir / "ct.nrrd"));
  session::writeSession(session::snapshotOf(study), (dir / "a.viren").string(), r.writers, {},
                        nullProgress().range());
  fs::remove(dir / "ct.nrrd");
  try {
    session::readSession((dir / "a.viren").string(), r.readers, {}, nullProgress().range());
    FAIL() << "a missing volume must be refused";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "ct.nrrd").string()), std::string::npos)
        << e.what();
  }
}

TEST(Session, MovedSessionFindsItsVolumeRelativelyAndWarnsOfChanges) {
  const fs::path dir = scratchDir("session_moved");
  Registries r;
  fs::create_directories(dir / "case" / "data");
  Study study;
  auto v = writtenVolume(r, dir / "case" / "data" / "ct.nrrd");
  fullStudy(study, v);
  session::writeSession(session::snapshotOf(study), (dir / "case" / "s.viren").string(), r.writers,
                        {}, nullProgress().range());
  fs::rename(dir / "case", dir / "moved");
  auto loaded = session::readSession((dir / "moved" / "s.viren").string(), r.readers, {},
                                     nullProgress().range());
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("relative to the session"), std::string::npos);
  auto vol = std::dynamic_pointer_cast<VolumeItem>(loaded.items.front().item);
  ASSERT_TRUE(vol);
  EXPECT_TRUE(sameVoxels(*vol->volume(), *v));

  // The file changed since: a warning, the volume still read.
  {
    // A comment line after the magic: the same volume, another file.
    std::string nrrd = slurp(dir / "moved" / "data" / "ct.nrrd");
    nrrd.insert(nrrd.find('\n') + 1, "# edited\n");
    std::ofstream(dir / "moved" / "data" / "ct.nrrd", std::ios::binary) << nrrd;
  }
  auto again = session::readSession((dir / "moved" / "s.viren").string(), r.readers, {},
                                    nullProgress().range());
  ASSERT_EQ(again.warnings.size(), 2u);
  EXPECT_NE(again.warnings[1].find("checksum"), std::string::npos) << again.warnings[1];
}

TEST(Session, NewerVersionRefusedOlderMigratedUnknownTypeSkipped) {
  const fs::path dir = scratchDir("session_versions");
  Registries r;
  Study study;
  fullStudy(study, writtenVolume(r, dir / "ct.nrrd"));
  session::writeSession(session::snapshotOf(study), (dir / "a.viren").string(), r.writers, {},
                        nullProgress().range());
  QJsonObject m =
      QJsonDocument::fromJson(QByteArray::fromStdString(manifestText(dir / "a.viren"))).object();
  ASSERT_EQ(m.value("format").toString(), "viren-session");
  ASSERT_EQ(m.value("schema_version").toInt(), 1);

  // Rebuilds the archive with another manifest and the same entries.
  auto rewrite = [&](const QJsonObject& manifest, const fs::path& out) {
    std::string bytes = slurp(dir / "a.viren");
    const std::string old = manifestText(dir / "a.viren");
    const std::string now = QJsonDocument(manifest).toJson().toStdString();
    ASSERT_GE(old.size(), now.size()) << "the edited manifest must not be longer";
    std::string padded =
        now.substr(0, now.size() - 1) + std::string(old.size() - now.size(), ' ') + "\n";
    // Same length: the offsets stay; the CRC in both headers is patched.
    const std::size_t at = bytes.find(old);
    bytes.replace(at, old.size(), padded);
    auto crc = [](const std::string& s) {
      return static_cast<std::uint32_t>(
          ::crc32(0, reinterpret_cast<const Bytef*>(s.data()), static_cast<uInt>(s.size())));
    };
    const std::uint32_t oldCrc = crc(old), newCrc = crc(padded);
    for (std::size_t p = 0; (p = bytes.find(std::string(reinterpret_cast<const char*>(&oldCrc), 4),
                                            p)) != std::string::npos;)
      bytes.replace(p, 4, std::string(reinterpret_cast<const char*>(&newCrc), 4));
    std::ofstream(out, std::ios::binary) << bytes;
  };

  QJsonObject newer = m;
  newer["schema_version"] = 2;
  rewrite(newer, dir / "newer.viren");
  try {
    session::readSession((dir / "newer.viren").string(), r.readers, {}, nullProgress().range());
    FAIL() << "a newer schema must be refused";
  } catch (const IoError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("version 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("up to 1"), std::string::npos) << msg;
  }
  EXPECT_TRUE(session::isSessionFile((dir / "a.viren").string()));
  EXPECT_FALSE(session::isSessionFile((dir / "newer.viren").string()));

  // Version 0: no provenance; migrated, an empty provenance that says so.
  QJsonObject v0 = m;
  v0["schema_version"] = 0;
  QJsonArray items = v0.value("items").toArray();
  for (auto it = items.begin(); it != items.end(); ++it) {
    QJsonObject o = it->toObject();
    o.remove("provenance");
    *it = o;
  }
  // An item of a type this build does not know.
  items.append(QJsonObject{{"id", 99}, {"type", "hologram"}, {"name", "H"}});
  v0["items"] = items;
  rewrite(v0, dir / "v0.viren");
  auto loaded =
      session::readSession((dir / "v0.viren").string(), r.readers, {}, nullProgress().range());
  EXPECT_EQ(loaded.schemaVersionRead, 0);
  ASSERT_EQ(loaded.items.size(), 6u);
  EXPECT_TRUE(loaded.items[1].item->provenance().sources.empty());
  EXPECT_NE(loaded.items[1].item->provenance().operation.find("schema 0"), std::string::npos);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("hologram"), std::string::npos);

  // A version 1 manifest must have provenance (the migration is what supplies it).
  QJsonObject v1 = v0;
  v1["schema_version"] = 1;
  rewrite(v1, dir / "v1bad.viren");
  EXPECT_THROW(
      session::readSession((dir / "v1bad.viren").string(), r.readers, {}, nullProgress().range()),
      IoError);

  QJsonObject wrong = m;
  wrong["format"] = "other-app";
  rewrite(wrong, dir / "wrong.viren");
  EXPECT_THROW(
      session::readSession((dir / "wrong.viren").string(), r.readers, {}, nullProgress().range()),
      IoError);
}

// A folder of two series: the session keeps the smaller one by its Series Instance UID (read
// through one of its own files), not the folder's largest, also after the folder moved.
TEST(Session, DicomSeriesIsReferencedByItsUid) {
  const fs::path dir = scratchDir("session_dicom");
  fs::create_directories(dir / "case" / "dicom");
  for (int k = 0; k < 5; ++k)
    ASSERT_TRUE(writeSmallCtSlice((dir / "case" / "dicom" / ("a" + std::to_string(k))).string(), k,
                                  8, 6, "large", "1.2.826.0.1.3680043.2.1125.1"));
  for (int k = 0; k < 3; ++k)
    ASSERT_TRUE(writeSmallCtSlice((dir / "case" / "dicom" / ("b" + std::to_string(k))).string(), k,
                                  10, 4, "small", "1.2.826.0.1.3680043.2.1125.2"));
  Registries r;
  auto v = std::make_shared<Volume>(
      readVolume(r.readers, (dir / "case" / "dicom" / "b0").string(), nullProgress().range()));
  ASSERT_EQ(v->geometry().dimensions, (std::array<std::int64_t, 3>{10, 4, 3}));
  Study study;
  auto vi = std::make_shared<VolumeItem>(v);
  vi->setName("small");
  study.addItem(vi);
  session::writeSession(session::snapshotOf(study), (dir / "case" / "s.viren").string(), r.writers,
                        {}, nullProgress().range());
  const QJsonObject m =
      QJsonDocument::fromJson(QByteArray::fromStdString(manifestText(dir / "case" / "s.viren")))
          .object();
  const QJsonObject item = m.value("items").toArray().at(0).toObject();
  EXPECT_EQ(item.value("series_instance_uid").toString(), "1.2.826.0.1.3680043.2.1125.2");
  EXPECT_EQ(item.value("files").toArray().size(), 3);
  // The path it was read from (one file of the series), relative to the session.
  EXPECT_EQ(item.value("relative_path").toString(), "dicom/b0");
  fs::rename(dir / "case", dir / "moved");
  auto loaded = session::readSession((dir / "moved" / "s.viren").string(), r.readers, {},
                                     nullProgress().range());
  ASSERT_EQ(loaded.items.size(), 1u);
  auto back = std::dynamic_pointer_cast<VolumeItem>(loaded.items[0].item);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->volume()->geometry().dimensions, (std::array<std::int64_t, 3>{10, 4, 3}));
  EXPECT_TRUE(sameVoxels(*back->volume(), *v));
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("relative to the session"), std::string::npos);
}

TEST(Session, FullDiskAndReadOnlyTargetKeepTheOldFile) {
  Registries r;
  const fs::path dir = scratchDir("session_disk_src");
  Study study;
  auto v = writtenVolume(r, dir / "ct.nrrd");
  fullStudy(study, v);
  {
    SmallDisk disk("session_full", 64 * 1024, false, "s.viren", "old session");
    VIREN_REQUIRE_DISK(disk);
    // Embedded volumes do not fit: ENOSPC while writing.
    const session::SaveOptions embed{true};
    auto snap = session::snapshotOf(study);
    // A larger volume, so that the archive exceeds the disk.
    Volume big(ImageGeometry{{64, 64, 32}, {0, 0, 0}, {1, 1, 1}, {1, 0, 0, 0, 1, 0, 0, 0, 1}},
               ScalarType::Int16);
    // Random voxels: the NRRD's gzip cannot make them fit.
    std::mt19937 rng(3);
    for (std::int64_t i = 0; i < big.geometry().voxelCount(); ++i)
      big.dataAs<std::int16_t>()[i] = static_cast<std::int16_t>(rng());
    auto bigItem = std::make_shared<VolumeItem>(std::make_shared<Volume>(std::move(big)));
    snap.items.push_back(bigItem);
    snap.ids.push_back(1000);
    try {
      session::writeSession(snap, disk.path("s.viren").string(), r.writers, embed,
                            nullProgress().range());
      FAIL() << "the full disk must make the write fail";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
    }
    EXPECT_EQ(slurp(disk.path("s.viren")), "old session");
    EXPECT_EQ(disk.fileCount(), 1u);
  }
  {
    SmallDisk disk("session_ro", 1 << 20, true, "s.viren", "old session");
    VIREN_REQUIRE_DISK(disk);
    EXPECT_THROW(session::writeSession(session::snapshotOf(study), disk.path("s.viren").string(),
                                       r.writers, {}, nullProgress().range()),
                 IoError);
    EXPECT_EQ(slurp(disk.path("s.viren")), "old session");
  }
}

TEST(Session, CanceledWriteLeavesTheOldFile) {
  const fs::path dir = scratchDir("session_cancel");
  Registries r;
  Study study;
  fullStudy(study, writtenVolume(r, dir / "ct.nrrd"));
  std::ofstream(dir / "s.viren") << "old";
  Progress p;
  p.cancel();
  EXPECT_THROW(session::writeSession(session::snapshotOf(study), (dir / "s.viren").string(),
                                     r.writers, {}, p.range()),
               Canceled);
  EXPECT_EQ(slurp(dir / "s.viren"), "old");
}
