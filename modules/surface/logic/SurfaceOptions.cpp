/// \file SurfaceOptions.cpp
/// SurfaceOptions as the provenance of a SurfaceItem, so that the surface export can tell whether
/// the study's mesh is the one its settings would make (then it writes that mesh, and the volume
/// it reports is the one the other panes show).

#include <QJsonDocument>
#include <QJsonObject>

#include "viren/surface/Surface.h"

namespace viren::surface {

// 64-bit FNV-1a over the dimensions and one bit per voxel (inside the selected label or not):
// cheap, and any edit of the selected object changes it with near certainty. Not a
// cryptographic hash: it detects stale meshes, not tampering. Other voxel types hash the
// dimensions only; surfaces are made from uint8 masks.
std::uint64_t maskFingerprint(const Volume& mask, int label) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a offset basis
  auto mix = [&h](std::uint64_t byte) {
    h ^= byte;
    h *= 1099511628211ull;  // FNV prime
  };
  for (std::int64_t d : mask.geometry().dimensions)
    for (int b = 0; b < 8; ++b) mix(static_cast<std::uint64_t>(d >> (8 * b)) & 0xff);
  if (mask.scalarType() != ScalarType::UInt8 || !mask.data()) return h;
  const auto* v = mask.dataAs<std::uint8_t>();
  const std::int64_t n = mask.geometry().voxelCount();
  for (std::int64_t i = 0; i < n; ++i) mix(label ? v[i] == label : v[i] != 0);
  return h;
}

// The label is not compared here (the caller matches it against the lumen's provenance), and
// the pass band only matters when smoothing runs. Exact double comparison is intended: the
// values come from the same spin boxes or JSON round trips, not from arithmetic.
bool sameMeshOptions(const SurfaceOptions& a, const SurfaceOptions& b) {
  return a.reduction == b.reduction && a.smoothingIterations == b.smoothingIterations &&
         (a.smoothingIterations == 0 || a.passBand == b.passBand) && a.decimation == b.decimation;
}

// Compact JSON for SurfaceItem provenance; parseSurfaceOptionsJson reads it back.
std::string surfaceOptionsJson(const SurfaceOptions& o) {
  const QJsonObject j{{"label", o.label},
                      {"reduction", o.reduction},
                      {"smoothing_iterations", o.smoothingIterations},
                      {"pass_band", o.passBand},
                      {"decimation", o.decimation}};
  return QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString();
}

// Every key must be present and numeric: provenance written by another version (or by hand)
// that lacks one is treated as "unknown options", so the exporter makes a fresh mesh.
std::optional<SurfaceOptions> parseSurfaceOptionsJson(const std::string& json) {
  QJsonParseError err;
  const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(json), &err);
  if (err.error != QJsonParseError::NoError || !doc.isObject()) return std::nullopt;
  const QJsonObject j = doc.object();
  for (const char* key : {"label", "reduction", "smoothing_iterations", "pass_band", "decimation"})
    if (!j.value(key).isDouble()) return std::nullopt;
  SurfaceOptions o;
  o.label = j.value("label").toInt();
  o.reduction = j.value("reduction").toInt();
  o.smoothingIterations = j.value("smoothing_iterations").toInt();
  o.passBand = j.value("pass_band").toDouble();
  o.decimation = j.value("decimation").toDouble();
  return o;
}

}  // namespace viren::surface
