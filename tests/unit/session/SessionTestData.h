#pragma once
// A small study of every item type the session stores, with the io module's NRRD reader and
// writer registered the way viren-cli does.
#include <QCoreApplication>
#include <filesystem>
#include <memory>
#include <string>

#include "TestData.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/Finding.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Measurement.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/DicomSeriesReader.h"
#include "viren/io/NrrdFormat.h"

namespace viren::test {

struct Registries {
  ReaderRegistry readers;
  WriterRegistry writers;
  Registries() {
    readers.add("io", std::make_unique<io::NrrdReader>());
    readers.add("io", std::make_unique<io::DicomSeriesReader>());
    writers.add("io", std::make_unique<io::NrrdWriter>());
  }
};

inline ImageGeometry smallGrid() {
  ImageGeometry g;
  g.dimensions = {7, 6, 5};
  g.origin = {-10.25, 20.5, -3.125};
  g.spacing = {0.7, 0.8, 1.5};
  // An oblique, mirrored direction: its signs must survive the round trip.
  g.direction = {0, 1, 0, 1, 0, 0, 0, 0, -1};
  return g;
}

/// A CT-like int16 volume written to `file` (NRRD) and read back, so that it has source files.
inline std::shared_ptr<Volume> writtenVolume(const Registries& r, const std::filesystem::path& file,
                                             int seed = 0) {
  Volume v(smallGrid(), ScalarType::Int16);
  auto* p = v.dataAs<std::int16_t>();
  for (std::int64_t i = 0; i < v.geometry().voxelCount(); ++i)
    p[i] = static_cast<std::int16_t>((i * 37 + seed) % 2000 - 1000);
  writeVolume(r.writers, v, file.string(), nullProgress().range());
  return std::make_shared<Volume>(readVolume(r.readers, file.string(), nullProgress().range()));
}

/// Ids of the items fullStudy adds.
struct StudyIds {
  ItemId volume, labelMap, seeds, path, ruler, finding, lumen;
};

/// Every stored item type, with references between them (provenance, a finding's path and
/// ruler, a path's lumen), plus a lumen item that is derived and not stored.
inline StudyIds fullStudy(Study& study, std::shared_ptr<Volume> volume) {
  StudyIds ids{};
  auto vi = std::make_shared<VolumeItem>(volume);
  vi->setName("ct.nrrd");
  ids.volume = study.addItem(vi);

  auto lm = LabelMapItem::emptyLike(*volume);
  for (std::int64_t i = 0; i < volume->geometry().voxelCount(); i += 3)
    lm->voxels()[i] = static_cast<std::uint8_t>(1 + i % 2);
  lm->labels() = {Label{1, "Colon", {10, 20, 30}, true}, Label{2, "Polyp", {200, 100, 0}, false}};
  lm->setOpacity(0.3);
  lm->setName("Segmentation");
  lm->setProvenance({{ids.volume}, "region growing", "{\"low\":-1000}"});
  ids.labelMap = study.addItem(lm);

  auto seeds = std::make_shared<SeedsItem>();
  seeds->points() = {{1.5, 2.25, -3.0}, {0.1, 0.2, 0.3}};
  seeds->setName("Seeds");
  seeds->setProvenance({{ids.volume}, "placed", ""});
  ids.seeds = study.addItem(seeds);

  auto lumen = std::make_shared<LumenItem>(
      std::make_shared<Volume>(Volume(smallGrid(), ScalarType::UInt8)), LumenParameters{});
  lumen->setName("Lumen");
  lumen->setProvenance({{ids.labelMap}, "prepare lumen", ""});
  ids.lumen = study.addItem(lumen);

  PathData pd;
  pd.pointsMm = {{0, 0, 0}, {1.0 / 3.0, 2, 3}, {4, 5.123456789012345, 6}};
  pd.radiusMm = {1.5, 2.0 / 3.0, 3};
  pd.skeletonMm = {{{0, 0, 0}, {1, 1, 1}}, {{2, 2, 2}, {3, 3, 3}, {4, 4, 4}}};
  pd.lumenId = ids.lumen;
  pd.fillCavities = false;
  pd.closeMm = 1.25;
  auto path = std::make_shared<PathItem>(pd);
  path->setName("Colon path");
  path->setProvenance({{ids.labelMap, ids.lumen}, "centerline", "{\"method\":\"dijkstra\"}"});
  ids.path = study.addItem(path);

  FindingData f;
  f.category = "polyp";
  f.pointMm = {1.25, 2.5, 3.75};
  f.hasCamera = true;
  f.camera = {{0.5, 0.25, 0.125}, {0, 0, 1}, {0, -1, 0}, 55};
  f.pathId = ids.path;
  f.arcLengthMm = 12.5;
  f.distanceFromStartMm = 9.75;
  f.cameraArcLengthMm = 2.5;
  f.sliceIndex = {3, 2, 1};
  f.sizeMm = 6.5;
  f.confidence = FindingConfidence::High;
  f.note = "sessile, \"flat\" \xc3\xa9";
  f.keyImages = {{"endoscopic", std::string("\x89PNG\r\n\x1a\n\0\x01\x02", 11)},
                 {"axial", std::string("\x89PNG axial")}};
  auto finding = std::make_shared<FindingItem>(f);
  finding->setName("Finding 1");
  finding->setProvenance({{ids.volume}, "marked", ""});
  ids.finding = study.addItem(finding);

  // Drawn after the finding and linked to it: a reference to a later item.
  MeasurementData m;
  m.kind = MeasurementKind::Ruler;
  m.pointsMm = {{1, 2, 3}, {4, 6, 3}};
  m.color = {1, 2, 3};
  m.locked = true;
  m.description = "polyp size";
  auto ruler = std::make_shared<MeasurementItem>(m);
  ruler->setName("Ruler 1");
  ruler->setProvenance({{ids.volume}, "ruler", ""});
  ids.ruler = study.addItem(ruler);
  FindingData linked = f;
  linked.sizeRulerId = ids.ruler;
  finding->setData(linked);
  study.setActiveVolume(ids.volume);
  return ids;
}

}  // namespace viren::test
