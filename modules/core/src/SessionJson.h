#pragma once
/// \file SessionJson.h
/// The manifest's JSON of the session's item contents (private to core): writing them, and
/// reading them strictly (a wrong type or a non-finite number is an IoError naming the item and
/// the key: a session with a made-up point would put a finding somewhere wrong).

#include <QJsonArray>
#include <QJsonObject>
#include <string>
#include <vector>

#include "viren/core/Finding.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Measurement.h"
#include "viren/core/StudyItem.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"

namespace viren::session::detail {

/// Reads values of one manifest object; every failure throws IoError("<where>: <what>").
class JsonIn {
 public:
  explicit JsonIn(std::string where) : where_(std::move(where)) {}
  [[noreturn]] void fail(const std::string& what) const;
  const std::string& where() const { return where_; }

  double number(const QJsonObject& o, const char* key) const;
  double numberOr(const QJsonObject& o, const char* key, double fallback) const;
  /// A non-negative integer that fits an ItemId exactly.
  ItemId id(const QJsonObject& o, const char* key) const;
  std::string string(const QJsonObject& o, const char* key) const;
  std::string stringOr(const QJsonObject& o, const char* key, const std::string& fallback) const;
  bool boolean(const QJsonObject& o, const char* key, bool fallback) const;
  QJsonObject object(const QJsonObject& o, const char* key) const;
  QJsonArray array(const QJsonObject& o, const char* key) const;
  Vec3 vec3(const QJsonValue& v, const char* what) const;
  std::vector<Vec3> points(const QJsonObject& o, const char* key) const;

 private:
  std::string where_;
};

/// The SHA-256 of a file, lower-case hex; empty when it cannot be read.
std::string sha256Of(const std::string& path);
/// A volume (or label map) as the bytes of a NRRD file, through the registry's ".nrrd" writer
/// (IoError when there is none); `what` names it in messages.
std::string nrrdBytes(const Volume& v, const WriterRegistry& writers, const std::string& what,
                      const Progress::Range& progress);
/// The volume of a NRRD entry's bytes, read through the registry (no source files: it lives in
/// the session).
Volume volumeFromNrrd(const std::string& bytes, const ReaderRegistry& readers,
                      const std::string& what, const Progress::Range& progress);

QJsonArray vec3Json(const Vec3& p);
QJsonArray pointsJson(const std::vector<Vec3>& pts);

QJsonObject provenanceJson(const Provenance& p);
Provenance provenanceFrom(const QJsonObject& o, const JsonIn& in);

/// The descriptive metadata (modality, patient and study identity, format, extra); not the
/// source files (a reference lists those itself).
QJsonObject metadataJson(const VolumeMetadata& m);
void metadataFrom(const QJsonObject& o, const JsonIn& in, VolumeMetadata& m);

QJsonArray labelsJson(const std::vector<Label>& labels);
std::vector<Label> labelsFrom(const QJsonArray& a, const JsonIn& in);

QJsonObject measurementJson(const MeasurementData& m);
MeasurementData measurementFrom(const QJsonObject& o, const JsonIn& in);

/// `imageEntries[k]`: the archive entry of key image k.
QJsonObject findingJson(const FindingData& f, const std::vector<std::string>& imageEntries);
/// The finding without its key images' bytes; `imageEntries` receives (view, entry) per image.
FindingData findingFrom(const QJsonObject& o, const JsonIn& in,
                        std::vector<std::pair<std::string, std::string>>& imageEntries);

}  // namespace viren::session::detail
