#include "SessionJson.h"

#include <QCryptographicHash>
#include <QFile>
#include <QTemporaryDir>
#include <cmath>

#include "viren/core/AtomicFile.h"

#include "viren/core/Error.h"
#include "viren/core/Vec3.h"

namespace viren::session::detail {

namespace {
QString q(const std::string& s) { return QString::fromStdString(s); }
}  // namespace

// The SHA-256 of a file, lower-case hex; empty when it cannot be read.
std::string sha256Of(const std::string& path) {
  QFile f(q(path));
  if (!f.open(QIODevice::ReadOnly)) return {};
  QCryptographicHash h(QCryptographicHash::Sha256);
  if (!h.addData(&f)) return {};
  return h.result().toHex().toStdString();
}

// A volume or label map as the bytes of a NRRD file, through the registry's ".nrrd" writer.
std::string nrrdBytes(const Volume& v, const WriterRegistry& writers, const std::string& what,
                      const Progress::Range& progress) {
  if (!findWriter(writers, "x.nrrd"))
    throw IoError("cannot embed " + what + " in the session: no NRRD writer is registered");
  QTemporaryDir dir;
  if (!dir.isValid())
    throw IoError("cannot embed " + what + ": no temporary folder (" +
                  dir.errorString().toStdString() + ")");
  const std::string path = dir.filePath("volume.nrrd").toStdString();
  writeVolume(writers, v, path, progress);
  QFile f(q(path));
  if (!f.open(QIODevice::ReadOnly)) throw IoError("cannot read back the NRRD of " + what);
  const QByteArray b = f.readAll();
  return std::string(b.constData(), static_cast<std::size_t>(b.size()));
}

// The volume held by a NRRD entry's bytes, read through the registry.
Volume volumeFromNrrd(const std::string& bytes, const ReaderRegistry& readers,
                      const std::string& what, const Progress::Range& progress) {
  QTemporaryDir dir;
  if (!dir.isValid())
    throw IoError("cannot read " + what + ": no temporary folder (" +
                  dir.errorString().toStdString() + ")");
  const std::string path = dir.filePath("volume.nrrd").toStdString();
  writeFileAtomically(path, bytes);
  Volume v = readVolume(readers, path, progress);
  v.metadata().sourcePath.clear();
  v.metadata().sourceFiles.clear();
  return v;
}

void JsonIn::fail(const std::string& what) const { throw IoError(where_ + ": " + what); }

double JsonIn::number(const QJsonObject& o, const char* key) const {
  const QJsonValue v = o.value(key);
  if (!v.isDouble()) fail(std::string("'") + key + "' must be a number");
  const double d = v.toDouble();
  if (!std::isfinite(d)) fail(std::string("'") + key + "' is not finite");
  return d;
}

double JsonIn::numberOr(const QJsonObject& o, const char* key, double fallback) const {
  return o.contains(key) ? number(o, key) : fallback;
}

ItemId JsonIn::id(const QJsonObject& o, const char* key) const {
  const double d = number(o, key);
  // 2^53: every integer below it is exact in a JSON number.
  if (d < 0 || d != std::floor(d) || d > 9007199254740992.0)
    fail(std::string("'") + key + "' must be a non-negative integer id");
  return static_cast<ItemId>(d);
}

std::string JsonIn::string(const QJsonObject& o, const char* key) const {
  const QJsonValue v = o.value(key);
  if (!v.isString()) fail(std::string("'") + key + "' must be a string");
  return v.toString().toStdString();
}

std::string JsonIn::stringOr(const QJsonObject& o, const char* key,
                             const std::string& fallback) const {
  return o.contains(key) ? string(o, key) : fallback;
}

bool JsonIn::boolean(const QJsonObject& o, const char* key, bool fallback) const {
  if (!o.contains(key)) return fallback;
  const QJsonValue v = o.value(key);
  if (!v.isBool()) fail(std::string("'") + key + "' must be true or false");
  return v.toBool();
}

QJsonObject JsonIn::object(const QJsonObject& o, const char* key) const {
  const QJsonValue v = o.value(key);
  if (!v.isObject()) fail(std::string("'") + key + "' must be an object");
  return v.toObject();
}

QJsonArray JsonIn::array(const QJsonObject& o, const char* key) const {
  const QJsonValue v = o.value(key);
  if (!v.isArray()) fail(std::string("'") + key + "' must be an array");
  return v.toArray();
}

Vec3 JsonIn::vec3(const QJsonValue& v, const char* what) const {
  const QJsonArray a = v.toArray();
  if (!v.isArray() || a.size() != 3 || !a[0].isDouble() || !a[1].isDouble() || !a[2].isDouble())
    fail(std::string(what) + " must be an [x, y, z] number triple");
  const Vec3 p{a[0].toDouble(), a[1].toDouble(), a[2].toDouble()};
  if (!isFinite(p)) fail(std::string(what) + " is not finite");
  return p;
}

std::vector<Vec3> JsonIn::points(const QJsonObject& o, const char* key) const {
  std::vector<Vec3> out;
  for (const QJsonValue& v : array(o, key)) out.push_back(vec3(v, key));
  return out;
}

QJsonArray vec3Json(const Vec3& p) { return QJsonArray{p[0], p[1], p[2]}; }

QJsonArray pointsJson(const std::vector<Vec3>& pts) {
  QJsonArray a;
  for (const Vec3& p : pts) a.append(vec3Json(p));
  return a;
}

QJsonObject provenanceJson(const Provenance& p) {
  QJsonArray sources;
  for (ItemId s : p.sources) sources.append(static_cast<double>(s));
  return QJsonObject{{"sources", sources},
                     {"operation", QString::fromStdString(p.operation)},
                     {"parameters", QString::fromStdString(p.parameters)}};
}

Provenance provenanceFrom(const QJsonObject& o, const JsonIn& in) {
  Provenance p;
  for (const QJsonValue& v : in.array(o, "sources")) {
    if (!v.isDouble() || v.toDouble() < 1 || v.toDouble() != std::floor(v.toDouble()))
      in.fail("provenance 'sources' must hold item ids");
    p.sources.push_back(static_cast<ItemId>(v.toDouble()));
  }
  p.operation = in.string(o, "operation");
  p.parameters = in.string(o, "parameters");
  return p;
}

namespace {
// The descriptive fields of VolumeMetadata by their manifest key.
template <class M>
auto metadataFields(M& m) {
  return std::vector<std::pair<const char*, decltype(&m.modality)>>{
      {"modality", &m.modality},
      {"series_description", &m.seriesDescription},
      {"patient_name", &m.patientName},
      {"patient_id", &m.patientId},
      {"patient_birth_date", &m.patientBirthDate},
      {"patient_sex", &m.patientSex},
      {"study_date", &m.studyDate},
      {"study_description", &m.studyDescription},
      {"series_number", &m.seriesNumber},
      {"institution_name", &m.institutionName},
      {"source_format", &m.sourceFormat}};
}
}  // namespace

QJsonObject metadataJson(const VolumeMetadata& m) {
  QJsonObject o;
  for (const auto& [key, field] : metadataFields(m)) o[key] = QString::fromStdString(*field);
  QJsonObject extra;
  for (const auto& [k, v] : m.extra) extra[QString::fromStdString(k)] = QString::fromStdString(v);
  o["extra"] = extra;
  return o;
}

void metadataFrom(const QJsonObject& o, const JsonIn& in, VolumeMetadata& m) {
  for (const auto& [key, field] : metadataFields(m)) *field = in.stringOr(o, key, "");
  m.extra.clear();
  const QJsonObject extra = o.value("extra").toObject();
  for (auto it = extra.begin(); it != extra.end(); ++it) {
    if (!it.value().isString()) in.fail("metadata 'extra' values must be strings");
    m.extra[it.key().toStdString()] = it.value().toString().toStdString();
  }
}

namespace {
QJsonArray colorJson(const std::array<std::uint8_t, 3>& c) { return QJsonArray{c[0], c[1], c[2]}; }
std::array<std::uint8_t, 3> colorFrom(const QJsonValue& v, const JsonIn& in) {
  const QJsonArray a = v.toArray();
  if (a.size() != 3) in.fail("a colour must be [r, g, b]");
  std::array<std::uint8_t, 3> c{};
  for (int i = 0; i < 3; ++i) {
    const double d = a[i].toDouble(-1);
    if (!a[i].isDouble() || d < 0 || d > 255 || d != std::floor(d))
      in.fail("colour components must be integers 0..255");
    c[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(d);
  }
  return c;
}
}  // namespace

QJsonArray labelsJson(const std::vector<Label>& labels) {
  QJsonArray a;
  for (const Label& l : labels)
    a.append(QJsonObject{{"value", l.value},
                         {"name", QString::fromStdString(l.name)},
                         {"color", colorJson(l.color)},
                         {"visible", l.visible}});
  return a;
}

std::vector<Label> labelsFrom(const QJsonArray& a, const JsonIn& in) {
  std::vector<Label> out;
  for (const QJsonValue& v : a) {
    const QJsonObject o = v.toObject();
    Label l;
    const double value = in.number(o, "value");
    if (value < 1 || value > 255 || value != std::floor(value))
      in.fail("a label's value must be an integer 1..255");
    l.value = static_cast<std::uint8_t>(value);
    l.name = in.string(o, "name");
    l.color = colorFrom(o.value("color"), in);
    l.visible = in.boolean(o, "visible", true);
    out.push_back(l);
  }
  return out;
}

QJsonObject measurementJson(const MeasurementData& m) {
  return QJsonObject{{"kind", QString::fromStdString(measurementKindName(m.kind))},
                     {"points_mm", pointsJson(m.pointsMm)},
                     {"color", colorJson(m.color)},
                     {"visible", m.visible},
                     {"locked", m.locked},
                     {"description", QString::fromStdString(m.description)}};
}

MeasurementData measurementFrom(const QJsonObject& o, const JsonIn& in) {
  MeasurementData m;
  const std::string kind = in.string(o, "kind");
  const auto k = measurementKindFromName(kind);
  if (!k) in.fail("unknown measurement kind '" + kind + "'");
  m.kind = *k;
  m.pointsMm = in.points(o, "points_mm");
  if (m.pointsMm.size() > maximumPoints(m.kind))
    in.fail("too many points for a " + kind + " measurement");
  m.color = colorFrom(o.value("color"), in);
  m.visible = in.boolean(o, "visible", true);
  m.locked = in.boolean(o, "locked", false);
  m.description = in.stringOr(o, "description", "");
  return m;
}

QJsonObject findingJson(const FindingData& f, const std::vector<std::string>& imageEntries) {
  QJsonObject o{{"category", QString::fromStdString(f.category)},
                {"point_mm", vec3Json(f.pointMm)},
                {"has_camera", f.hasCamera},
                {"camera", QJsonObject{{"position_mm", vec3Json(f.camera.positionMm)},
                                       {"forward", vec3Json(f.camera.forward)},
                                       {"up", vec3Json(f.camera.up)},
                                       {"field_of_view_deg", f.camera.fieldOfViewDeg}}},
                {"path_id", static_cast<double>(f.pathId)},
                {"arc_length_mm", f.arcLengthMm},
                {"distance_from_start_mm", f.distanceFromStartMm},
                {"camera_arc_length_mm", f.cameraArcLengthMm},
                {"slice_index", QJsonArray{static_cast<double>(f.sliceIndex[0]),
                                           static_cast<double>(f.sliceIndex[1]),
                                           static_cast<double>(f.sliceIndex[2])}},
                {"size_mm", f.sizeMm},
                {"size_ruler_id", static_cast<double>(f.sizeRulerId)},
                {"confidence", QString::fromStdString(confidenceName(f.confidence))},
                {"note", QString::fromStdString(f.note)}};
  QJsonArray images;
  for (std::size_t k = 0; k < f.keyImages.size(); ++k)
    images.append(QJsonObject{{"view", QString::fromStdString(f.keyImages[k].view)},
                              {"entry", QString::fromStdString(imageEntries.at(k))}});
  o["key_images"] = images;
  return o;
}

FindingData findingFrom(const QJsonObject& o, const JsonIn& in,
                        std::vector<std::pair<std::string, std::string>>& imageEntries) {
  FindingData f;
  f.category = in.string(o, "category");
  f.pointMm = in.vec3(o.value("point_mm"), "point_mm");
  f.hasCamera = in.boolean(o, "has_camera", false);
  const QJsonObject cam = in.object(o, "camera");
  f.camera.positionMm = in.vec3(cam.value("position_mm"), "camera position_mm");
  f.camera.forward = in.vec3(cam.value("forward"), "camera forward");
  f.camera.up = in.vec3(cam.value("up"), "camera up");
  f.camera.fieldOfViewDeg = in.number(cam, "field_of_view_deg");
  f.pathId = in.id(o, "path_id");
  f.arcLengthMm = in.number(o, "arc_length_mm");
  f.distanceFromStartMm = in.number(o, "distance_from_start_mm");
  f.cameraArcLengthMm = in.numberOr(o, "camera_arc_length_mm", -1);
  const QJsonArray s = in.array(o, "slice_index");
  if (s.size() != 3) in.fail("slice_index must hold three indices");
  for (int i = 0; i < 3; ++i) {
    const double d = s[i].toDouble(0.5);
    if (!s[i].isDouble() || d != std::floor(d) || std::abs(d) > 9007199254740992.0)
      in.fail("slice_index must hold integers");
    f.sliceIndex[static_cast<std::size_t>(i)] = static_cast<std::int64_t>(d);
  }
  f.sizeMm = in.number(o, "size_mm");
  f.sizeRulerId = in.id(o, "size_ruler_id");
  f.confidence = confidenceFromName(in.stringOr(o, "confidence", "unspecified"));
  f.note = in.stringOr(o, "note", "");
  for (const QJsonValue& v : in.array(o, "key_images")) {
    const QJsonObject k = v.toObject();
    imageEntries.emplace_back(in.string(k, "view"), in.string(k, "entry"));
  }
  if (const std::string p = findingProblem(f); !p.empty()) in.fail(p);
  return f;
}

}  // namespace viren::session::detail
