#include "viren/core/Session.h"

#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QTemporaryDir>
#include <algorithm>
#include <functional>
#include <optional>
#include <set>

#include "SessionArchive.h"
#include "SessionJson.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/Finding.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Measurement.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"

namespace viren::session {

using detail::JsonIn;
using detail::nrrdBytes;
using detail::sha256Of;
using detail::ZipReader;
using detail::ZipWriter;

namespace {

constexpr const char* kManifest = "manifest.json";
constexpr std::uint64_t kMaxEntryBytes = 0xffffffffull;  // what a zip without ZIP64 holds

QString q(const std::string& s) { return QString::fromStdString(s); }

// A view name as part of an entry name: [a-z0-9_-] only.
std::string safeName(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    out.push_back(ok ? c : '_');
  }
  return out.empty() ? "image" : out.substr(0, 64);
}

// One archive entry, produced when it is written (embedded volumes are encoded one at a time).
struct PendingEntry {
  std::string name;
  std::function<std::string(const Progress::Range&)> bytes;
};

// The volume's reference: the files it was read from with their checksums. Empty when the
// volume has no source files or one of them cannot be read (then it is embedded).
std::optional<QJsonObject> volumeReference(const Volume& v, const QDir& sessionDir) {
  const VolumeMetadata& md = v.metadata();
  if (md.sourceFiles.empty() && md.sourcePath.empty()) return std::nullopt;
  QJsonArray files;
  for (const std::string& f : sourceFilesOf(v)) {
    const std::string abs = QFileInfo(q(f)).absoluteFilePath().toStdString();
    const std::string sha = sha256Of(abs);
    if (sha.empty()) return std::nullopt;
    files.append(QJsonObject{{"path", q(abs)},
                             {"relative_path", sessionDir.relativeFilePath(q(abs))},
                             {"sha256", q(sha)}});
  }
  const QString source =
      QFileInfo(q(md.sourcePath.empty() ? md.sourceFiles.front() : md.sourcePath))
          .absoluteFilePath();
  QJsonObject o{{"storage", "reference"},
                {"source_path", source},
                {"relative_path", sessionDir.relativeFilePath(source)},
                {"source_format", q(md.sourceFormat)},
                {"files", files}};
  const auto uid = md.extra.find("series_instance_uid");
  if (uid != md.extra.end()) o["series_instance_uid"] = q(uid->second);
  return o;
}

}  // namespace

Snapshot snapshotOf(const Study& study, std::string uiJson) {
  Snapshot s;
  s.activeVolume = study.activeVolume();
  s.uiJson = std::move(uiJson);
  for (const auto& item : study.items()) {
    std::shared_ptr<StudyItem> copy;
    // Deep copies of what edits change in place; volumes and paths are replaced, never edited.
    if (auto lm = std::dynamic_pointer_cast<LabelMapItem>(item)) {
      auto c = std::make_shared<LabelMapItem>(std::make_shared<Volume>(lm->volume()->clone()),
                                              lm->labels());
      c->setOpacity(lm->opacity());
      copy = c;
    } else if (auto seeds = std::dynamic_pointer_cast<SeedsItem>(item)) {
      auto c = std::make_shared<SeedsItem>();
      c->points() = seeds->points();
      copy = c;
    } else if (auto m = std::dynamic_pointer_cast<MeasurementItem>(item)) {
      copy = std::make_shared<MeasurementItem>(m->data());
    } else if (auto f = std::dynamic_pointer_cast<FindingItem>(item)) {
      copy = std::make_shared<FindingItem>(f->data());
    }
    if (copy) {
      copy->setName(item->name());
      copy->setProvenance(item->provenance());
      s.items.push_back(copy);
    } else {
      s.items.push_back(item);
    }
    s.ids.push_back(item->id());
  }
  return s;
}

void writeSession(const Snapshot& snapshot, const std::string& file, const WriterRegistry& writers,
                  const SaveOptions& options, const Progress::Range& progress) {
  const QDir sessionDir = QFileInfo(q(file)).absoluteDir();
  // File ids: the study's, or fresh ones above every id in use.
  const bool haveIds = snapshot.ids.size() == snapshot.items.size();
  ItemId next = 1;
  for (std::size_t i = 0; i < snapshot.items.size(); ++i)
    next = std::max(next, (haveIds ? snapshot.ids[i] : snapshot.items[i]->id()) + 1);
  std::set<ItemId> used;

  QJsonArray items;
  std::vector<PendingEntry> entries;
  for (std::size_t i = 0; i < snapshot.items.size(); ++i) {
    const StudyItem& item = *snapshot.items[i];
    ItemId id = haveIds ? snapshot.ids[i] : item.id();
    if (id == 0 || !used.insert(id).second) id = next++;
    used.insert(id);
    const std::string sid = std::to_string(id);
    QJsonObject o{{"id", static_cast<double>(id)},
                  {"type", q(item.typeName())},
                  {"name", q(item.name())},
                  {"provenance", detail::provenanceJson(item.provenance())}};
    if (auto* vi = dynamic_cast<const VolumeItem*>(&item)) {
      std::shared_ptr<const Volume> v = vi->volume();
      if (!v) continue;
      std::optional<QJsonObject> ref;
      if (!options.embedVolumes) ref = volumeReference(*v, sessionDir);
      if (ref) {
        for (auto it = ref->begin(); it != ref->end(); ++it) o[it.key()] = it.value();
      } else {
        const std::string entry = "volumes/" + sid + ".nrrd";
        o["storage"] = "embedded";
        o["entry"] = q(entry);
        const std::string what = "the volume '" + item.name() + "'";
        entries.push_back({entry, [v, &writers, what](const Progress::Range& p) {
                             return nrrdBytes(*v, writers, what, p);
                           }});
      }
      o["metadata"] = detail::metadataJson(v->metadata());
    } else if (auto* lm = dynamic_cast<const LabelMapItem*>(&item)) {
      std::shared_ptr<const Volume> v = lm->volume();
      const std::string entry = "labelmaps/" + sid + ".nrrd";
      o["entry"] = q(entry);
      o["labels"] = detail::labelsJson(lm->labels());
      o["opacity"] = lm->opacity();
      const std::string what = "the label map '" + item.name() + "'";
      entries.push_back({entry, [v, &writers, what](const Progress::Range& p) {
                           return nrrdBytes(*v, writers, what, p);
                         }});
    } else if (auto* seeds = dynamic_cast<const SeedsItem*>(&item)) {
      o["points_mm"] = detail::pointsJson(seeds->points());
    } else if (auto* path = dynamic_cast<const PathItem*>(&item)) {
      const std::string entry = "paths/" + sid + ".path.json";
      o["entry"] = q(entry);
      PathData d = path->data();  // small; the derived items are not stored
      entries.push_back({entry, [d](const Progress::Range&) { return pathJsonText(d); }});
    } else if (auto* m = dynamic_cast<const MeasurementItem*>(&item)) {
      o["measurement"] = detail::measurementJson(m->data());
    } else if (auto* f = dynamic_cast<const FindingItem*>(&item)) {
      std::vector<std::string> names;
      for (std::size_t k = 0; k < f->data().keyImages.size(); ++k) {
        const KeyImage& image = f->data().keyImages[k];
        names.push_back("findings/" + sid + "/" + std::to_string(k + 1) + "_" +
                        safeName(image.view) + ".png");
        const std::string png = image.png;
        entries.push_back({names.back(), [png](const Progress::Range&) { return png; }});
      }
      o["finding"] = detail::findingJson(f->data(), names);
    } else {
      // Lumens and surfaces are prepared again from their path; other types are not known here.
      continue;
    }
    items.append(o);
  }

  QJsonParseError pe;
  const QJsonDocument ui = QJsonDocument::fromJson(QByteArray::fromStdString(snapshot.uiJson), &pe);
  if (pe.error != QJsonParseError::NoError || !ui.isObject())
    throw IoError("cannot write the session: the workstation state is not a JSON object");
  const ItemId active = snapshot.activeVolume;  // the study's ids are the file's
  QJsonObject manifest{{"format", kFormatName},
                       {"schema_version", kSchemaVersion},
                       {"app_version", VIREN_VERSION},
                       {"created", QDateTime::currentDateTimeUtc().toString(Qt::ISODate)},
                       {"active_volume", static_cast<double>(used.count(active) ? active : 0)},
                       {"items", items},
                       {"ui", ui.object()}};
  const std::string manifestText =
      QJsonDocument(manifest).toJson(QJsonDocument::Indented).toStdString();

  AtomicFile out(file);
  ZipWriter zip(out);
  zip.add(kManifest, manifestText);
  const double n = static_cast<double>(entries.size()) + 1;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    progress.throwIfCanceled();
    progress.setMessage("writing " + entries[i].name);
    zip.add(entries[i].name, entries[i].bytes(progress.sub(i / n, (i + 1) / n)));
  }
  zip.finish();
  out.finish();
  // Read back before it replaces the old file: every entry where it was written, CRC-checked.
  progress.setMessage("checking " + file);
  {
    ZipReader check(out.tempPath());
    if (check.entries().size() != zip.entries().size())
      throw IoError("cannot write " + file + ": the archive read back has a different entry count");
    for (std::size_t i = 0; i < zip.entries().size(); ++i) {
      const auto& w = zip.entries()[i];
      const auto& r = check.entries()[i];
      if (r.name != w.name || r.crc != w.crc || r.size != w.size || r.localOffset != w.offset)
        throw IoError("cannot write " + file + ": entry '" + w.name + "' reads back differently");
      check.read(r, kMaxEntryBytes);
    }
  }
  progress.throwIfCanceled();
  out.commit();
  progress.setFraction(1);
}

}  // namespace viren::session
