// Reading a session file (Session.h): the manifest, its migration from older schema versions,
// every item, and adding what was read to a study.
#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QTemporaryDir>
#include <map>
#include <optional>
#include <set>

#include "SessionArchive.h"
#include "SessionJson.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/Finding.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Measurement.h"
#include "viren/core/PathItem.h"
#include "viren/core/Session.h"
#include "viren/core/Study.h"

namespace viren::session {

using detail::JsonIn;
using detail::sha256Of;
using detail::volumeFromNrrd;
using detail::ZipReader;

namespace {

constexpr const char* kManifest = "manifest.json";
constexpr std::uint64_t kMaxManifestBytes = 256ull << 20;
constexpr std::uint64_t kMaxEntryBytes = 0xffffffffull;
constexpr std::uint64_t kMaxImageBytes = 256ull << 20;
constexpr std::uint64_t kMaxPathBytes = 1ull << 30;

QString q(const std::string& s) { return QString::fromStdString(s); }

// ---- migrations: each turns a manifest of version v into one of version v + 1 ----

// Version 0 (the draft layout before provenance was recorded): items had no "provenance".
// They get an empty one that says so.
void migrate0to1(QJsonObject& manifest) {
  QJsonArray items = manifest.value("items").toArray();
  for (auto it = items.begin(); it != items.end(); ++it) {
    QJsonObject o = it->toObject();
    if (!o.contains("provenance"))
      o["provenance"] = QJsonObject{{"sources", QJsonArray{}},
                                    {"operation", "session schema 0 (no provenance recorded)"},
                                    {"parameters", ""}};
    *it = o;
  }
  manifest["items"] = items;
  manifest["schema_version"] = 1;
}

using Migration = void (*)(QJsonObject&);
const std::map<int, Migration>& migrations() {
  static const std::map<int, Migration> table{{0, &migrate0to1}};
  return table;
}
constexpr int kOldestVersion = 0;

// The manifest as JSON (format and version checked, migrated to kSchemaVersion).
QJsonObject manifestOf(ZipReader& zip, const std::string& file, int& versionRead) {
  if (!zip.find(kManifest))
    throw IoError(file + " is not a VirEn session: the archive has no manifest.json");
  const std::string text = zip.read(kManifest, kMaxManifestBytes);
  QJsonParseError pe;
  const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(text), &pe);
  if (pe.error != QJsonParseError::NoError || !doc.isObject())
    throw IoError(file + ": manifest.json is not a JSON object (" + pe.errorString().toStdString() +
                  ")");
  QJsonObject m = doc.object();
  if (m.value("format").toString() != kFormatName)
    throw IoError(file + " is not a VirEn session (manifest format '" +
                  m.value("format").toString().toStdString() + "', expected '" + kFormatName +
                  "')");
  const QJsonValue v = m.value("schema_version");
  const double d = v.toDouble(-1);
  if (!v.isDouble() || d != static_cast<int>(d))
    throw IoError(file + ": the manifest's schema_version is not an integer");
  versionRead = static_cast<int>(d);
  if (versionRead > kSchemaVersion)
    throw IoError(file + " was written with session schema version " + std::to_string(versionRead) +
                  "; this VirEn reads versions up to " + std::to_string(kSchemaVersion) +
                  " (a newer VirEn wrote it)");
  if (versionRead < kOldestVersion)
    throw IoError(file + ": unknown session schema version " + std::to_string(versionRead));
  for (int ver = versionRead; ver < kSchemaVersion; ++ver) migrations().at(ver)(m);
  return m;
}

// Where a referenced file is now: its recorded path, else the path relative to the session.
// Empty when neither exists; `relative` tells which one was found.
std::string locate(const std::string& recorded, const std::string& rel, const QDir& sessionDir,
                   bool& relative) {
  relative = false;
  if (!recorded.empty() && QFileInfo::exists(q(recorded))) return recorded;
  if (!rel.empty()) {
    const QString cand = QDir::cleanPath(sessionDir.absoluteFilePath(q(rel)));
    if (QFileInfo::exists(cand)) {
      relative = true;
      return cand.toStdString();
    }
  }
  return {};
}

struct ItemReader {
  ZipReader& zip;
  const std::string& file;
  QDir sessionDir;
  const ReaderRegistry& readers;
  const ReadOptions& readOptions;
  Loaded& loaded;

  std::shared_ptr<StudyItem> volume(const QJsonObject& o, const JsonIn& in, const std::string& name,
                                    const Progress::Range& p) {
    const std::string storage = in.string(o, "storage");
    VolumeMetadata recorded;
    detail::metadataFrom(in.object(o, "metadata"), in, recorded);
    if (storage == "embedded") {
      const std::string entry = in.string(o, "entry");
      Volume v = volumeFromNrrd(zip.read(entry, kMaxEntryBytes), readers,
                                "the embedded volume '" + name + "'", p);
      recorded.sourceFiles.clear();
      recorded.sourcePath.clear();
      v.metadata() = recorded;
      return std::make_shared<VolumeItem>(std::make_shared<Volume>(std::move(v)));
    }
    if (storage != "reference") in.fail("unknown volume storage '" + storage + "'");
    const std::string source = in.string(o, "source_path");
    const std::string sourceRel = in.stringOr(o, "relative_path", "");
    const std::string uid = in.stringOr(o, "series_instance_uid", "");
    const QJsonArray files = in.array(o, "files");
    bool relative = false;
    std::string readPath;
    // A series is read through one of its own files: the reader then reads that series, not the
    // folder's largest.
    if (!uid.empty() && !files.isEmpty()) {
      for (const QJsonValue& f : files) {
        const QJsonObject fo = f.toObject();
        readPath = locate(in.string(fo, "path"), in.stringOr(fo, "relative_path", ""), sessionDir,
                          relative);
        if (!readPath.empty()) break;
      }
    }
    if (readPath.empty()) readPath = locate(source, sourceRel, sessionDir, relative);
    if (readPath.empty())
      throw IoError(file + ": the volume '" + name + "' is missing: not at " + source +
                    (sourceRel.empty()
                         ? std::string()
                         : " nor at " + sessionDir.absoluteFilePath(q(sourceRel)).toStdString() +
                               " (relative to the session)"));
    if (relative)
      loaded.warnings.push_back("the volume '" + name + "' was found at " + readPath +
                                ", relative to the session (it was saved at " + source + ")");
    Volume v = readVolume(readers, readPath, p, readOptions);
    if (!uid.empty()) {
      const auto it = v.metadata().extra.find("series_instance_uid");
      if (it == v.metadata().extra.end() || it->second != uid)
        loaded.warnings.push_back("the volume '" + name + "' read from " + readPath +
                                  " is not the series " + uid + " the session was saved with");
    }
    int changed = 0, missing = 0;
    std::string firstChanged;
    for (const QJsonValue& f : files) {
      const QJsonObject fo = f.toObject();
      bool rel = false;
      const std::string at =
          locate(in.string(fo, "path"), in.stringOr(fo, "relative_path", ""), sessionDir, rel);
      if (at.empty()) {
        ++missing;
        continue;
      }
      if (sha256Of(at) != in.string(fo, "sha256") && changed++ == 0) firstChanged = at;
    }
    if (changed > 0)
      loaded.warnings.push_back("the volume '" + name + "' changed since the session was saved: " +
                                std::to_string(changed) + " of " + std::to_string(files.size()) +
                                " files differ (checksum), e.g. " + firstChanged);
    if (missing > 0)
      loaded.warnings.push_back("the volume '" + name + "': " + std::to_string(missing) + " of " +
                                std::to_string(files.size()) +
                                " files it was saved with are missing");
    return std::make_shared<VolumeItem>(std::make_shared<Volume>(std::move(v)));
  }

  std::shared_ptr<StudyItem> labelMap(const QJsonObject& o, const JsonIn& in,
                                      const std::string& name, const Progress::Range& p) {
    Volume v = volumeFromNrrd(zip.read(in.string(o, "entry"), kMaxEntryBytes), readers,
                              "the label map '" + name + "'", p);
    if (v.scalarType() != ScalarType::UInt8) in.fail("the label map is not uint8");
    auto lm = std::make_shared<LabelMapItem>(std::make_shared<Volume>(std::move(v)),
                                             detail::labelsFrom(in.array(o, "labels"), in));
    const double opacity = in.number(o, "opacity");
    if (opacity < 0 || opacity > 1) in.fail("opacity must be 0..1");
    lm->setOpacity(opacity);
    return lm;
  }

  std::shared_ptr<StudyItem> read(const QJsonObject& o, const JsonIn& in, const std::string& type,
                                  const std::string& name, const Progress::Range& p) {
    if (type == "volume") return volume(o, in, name, p);
    if (type == "labelmap") return labelMap(o, in, name, p);
    if (type == "seeds") {
      auto s = std::make_shared<SeedsItem>();
      s->points() = in.points(o, "points_mm");
      return s;
    }
    if (type == "path") {
      const std::string entry = in.string(o, "entry");
      PathData d = parsePathJson(zip.read(entry, kMaxPathBytes), file + ":" + entry);
      return std::make_shared<PathItem>(std::move(d));
    }
    if (type == "measurement")
      return std::make_shared<MeasurementItem>(
          detail::measurementFrom(in.object(o, "measurement"), in));
    if (type == "finding") {
      std::vector<std::pair<std::string, std::string>> images;
      FindingData f = detail::findingFrom(in.object(o, "finding"), in, images);
      for (const auto& [view, entry] : images)
        f.keyImages.push_back({view, zip.read(entry, kMaxImageBytes)});
      return std::make_shared<FindingItem>(std::move(f));
    }
    loaded.warnings.push_back("item '" + name + "' of unknown type '" + type + "' skipped");
    return nullptr;
  }
};

}  // namespace

Loaded readSession(const std::string& file, const ReaderRegistry& readers,
                   const ReadOptions& readOptions, const Progress::Range& progress) {
  if (!QFileInfo(q(file)).isFile()) throw IoError("cannot open " + file + ": no such file");
  ZipReader zip = [&] {
    try {
      return ZipReader(file);
    } catch (const IoError& e) {
      throw IoError(std::string("not a session file: ") + e.what());
    }
  }();
  Loaded loaded;
  const QJsonObject manifest = manifestOf(zip, file, loaded.schemaVersionRead);
  const JsonIn top(file + ": manifest");
  loaded.activeVolume = top.id(manifest, "active_volume");
  const QJsonObject ui = manifest.value("ui").toObject();
  loaded.uiJson = QJsonDocument(ui).toJson(QJsonDocument::Compact).toStdString();
  const QJsonArray items = top.array(manifest, "items");
  ItemReader reader{zip, file, QFileInfo(q(file)).absoluteDir(), readers, readOptions, loaded};
  std::set<ItemId> ids;
  const double n = std::max(1, static_cast<int>(items.size()));
  for (int i = 0; i < items.size(); ++i) {
    progress.throwIfCanceled();
    if (!items[i].isObject()) top.fail("item " + std::to_string(i + 1) + " is not an object");
    const QJsonObject o = items[i].toObject();
    const ItemId id = top.id(o, "id");
    const std::string type = top.string(o, "type");
    const JsonIn in(file + ": item " + std::to_string(id) + " (" + type + ")");
    if (id == 0 || !ids.insert(id).second) in.fail("the id is 0 or used twice");
    const std::string name = in.string(o, "name");
    const Provenance prov = detail::provenanceFrom(in.object(o, "provenance"), in);
    progress.setMessage("reading " + name);
    std::shared_ptr<StudyItem> item =
        reader.read(o, in, type, name, progress.sub(i / n, (i + 1) / n));
    if (!item) continue;
    item->setName(name);
    item->setProvenance(prov);
    loaded.items.push_back({id, std::move(item)});
  }
  progress.setFraction(1);
  return loaded;
}

bool isSessionFile(const std::string& file) {
  try {
    if (!QFileInfo(q(file)).isFile()) return false;
    ZipReader zip(file);
    int version = 0;
    manifestOf(zip, file, version);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::map<ItemId, ItemId> addToStudy(Study& study, Loaded&& loaded) {
  std::map<ItemId, ItemId> ids;
  auto mapped = [&](ItemId fileId) {
    const auto it = ids.find(fileId);
    return it == ids.end() ? ItemId{0} : it->second;
  };
  // The references as the file had them.
  struct Refs {
    Provenance provenance;
    std::optional<FindingData> finding;
  };
  // Sets an item's references in study ids (those to items not loaded, or not yet added, are
  // dropped); returns whether anything changed.
  auto apply = [&](StudyItem& item, const Refs& refs) {
    Provenance p = refs.provenance;
    p.sources.clear();
    for (ItemId s : refs.provenance.sources)
      if (ItemId m = mapped(s)) p.sources.push_back(m);
    bool changed = p.sources != item.provenance().sources;
    item.setProvenance(p);
    if (auto* f = dynamic_cast<FindingItem*>(&item); f && refs.finding) {
      FindingData d = *refs.finding;
      d.pathId = mapped(d.pathId);
      if (d.pathId == 0) d.arcLengthMm = d.distanceFromStartMm = -1;
      d.sizeRulerId = mapped(d.sizeRulerId);
      changed = changed || !(d == f->data());
      f->setData(std::move(d));
    }
    return changed;
  };
  // Sources come before what derives from them, but a finding may name a ruler drawn after it:
  // each item is added with the references known so far, the rest rewritten once every item
  // has its id (itemChanged for those).
  std::vector<std::pair<ItemId, Refs>> added;
  for (auto& e : loaded.items) {
    Refs refs{e.item->provenance(), std::nullopt};
    if (auto f = std::dynamic_pointer_cast<FindingItem>(e.item)) refs.finding = f->data();
    if (auto path = std::dynamic_pointer_cast<PathItem>(e.item)) {
      PathData d = path->data();
      d.lumenId = d.surfaceId = 0;  // never stored: the navigation prepares them again
      path->setData(std::move(d));
    }
    apply(*e.item, refs);
    ids[e.fileId] = study.addItem(e.item);
    added.emplace_back(ids[e.fileId], std::move(refs));
  }
  for (auto& [id, refs] : added)
    if (auto item = study.item(id); item && apply(*item, refs)) study.notifyItemChanged(id);
  if (ItemId active = mapped(loaded.activeVolume)) study.setActiveVolume(active);
  study.undoStack().setClean();
  return ids;
}

}  // namespace viren::session
