#include "viren/core/PathItem.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>

#include "viren/core/Error.h"
#include "viren/core/Vec3.h"

namespace viren {

// The polyline's length in world mm (sum of segment lengths).
double PathData::lengthMm() const {
  double len = 0;
  for (std::size_t i = 1; i < pointsMm.size(); ++i)
    len += std::sqrt((pointsMm[i][0] - pointsMm[i - 1][0]) * (pointsMm[i][0] - pointsMm[i - 1][0]) +
                     (pointsMm[i][1] - pointsMm[i - 1][1]) * (pointsMm[i][1] - pointsMm[i - 1][1]) +
                     (pointsMm[i][2] - pointsMm[i - 1][2]) * (pointsMm[i][2] - pointsMm[i - 1][2]));
  return len;
}

namespace {

// Reads an array of [x, y, z] world LPS mm triples, strictly: a wrong shape or a non-finite
// coordinate fails the whole file, since a path with a made-up point would steer the
// virtual camera somewhere wrong.
std::vector<Vec3> readPoints(const QJsonArray& pts, const std::string& file, const char* what) {
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(pts.size()));
  for (const auto& v : pts) {
    const QJsonArray p = v.toArray();
    if (p.size() != 3 || !p[0].isDouble() || !p[1].isDouble() || !p[2].isDouble())
      throw IoError(file + ": " + what + " must hold [x, y, z] number triples");
    const Vec3 q{p[0].toDouble(), p[1].toDouble(), p[2].toDouble()};
    if (!isFinite(q)) throw IoError(file + ": " + what + " holds a point that is not finite");
    out.push_back(q);
  }
  return out;
}

}  // namespace

PathData readPathJson(const std::string& file) {
  QFile f(QString::fromStdString(file));
  if (!f.open(QIODevice::ReadOnly)) throw IoError("cannot open " + file);
  // Checked before readAll: a mistaken or hostile file must not be pulled into memory whole.
  if (f.size() > (std::int64_t(1) << 30)) throw IoError(file + " is larger than 1 GB: not a path");
  const QByteArray bytes = f.readAll();
  return parsePathJson(std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())),
                       file);
}

PathData parsePathJson(std::string_view text, const std::string& file) {
  QJsonParseError pe;
  const QJsonDocument doc = QJsonDocument::fromJson(
      QByteArray::fromRawData(text.data(), static_cast<int>(text.size())), &pe);
  if (pe.error != QJsonParseError::NoError || !doc.isObject())
    throw IoError(file + " is not JSON: " + pe.errorString().toStdString());
  const QJsonObject o = doc.object();
  if (!o.value("points_mm").isArray()) throw IoError(file + ": no points_mm (not a PATH.json)");
  PathData d;
  d.pointsMm = readPoints(o.value("points_mm").toArray(), file, "points_mm");
  if (d.pointsMm.size() < 2) throw IoError(file + ": points_mm needs at least two points");
  const QJsonArray r = o.value("radius_mm").toArray();
  // Radii are optional; a list that does not match the points one for one is ignored rather
  // than paired with the wrong points.
  if (r.size() == static_cast<int>(d.pointsMm.size()))
    for (const auto& v : r) d.radiusMm.push_back(v.toDouble());
  const QJsonObject prep = o.value("preparation").toObject();
  // Defaults for files written before the preparation was recorded.
  d.fillCavities = prep.value("fill_cavities").toBool(true);
  d.closeMm = prep.value("close_mm").toDouble(0.0);
  // Only what makes it a radius: the parameter's range is the pathfinding module's
  // (path::kCloseMm, checked by path::readPathJson), which core does not know.
  if (!(d.closeMm >= 0)) throw IoError(file + ": preparation.close_mm must not be negative");
  const QJsonArray branches = o.value("skeleton").toObject().value("branches").toArray();
  for (const auto& b : branches) {
    auto pts =
        readPoints(b.toObject().value("points_mm").toArray(), file, "skeleton branch points_mm");
    // The skeleton is only for display; a branch of fewer than two points draws nothing.
    if (pts.size() >= 2) d.skeletonMm.push_back(std::move(pts));
  }
  return d;
}

std::string pathJsonText(const PathData& d, int decimals) {
  const double scale = decimals >= 0 ? std::pow(10.0, decimals) : 0;
  auto mm = [scale](double v) { return scale > 0 ? std::round(v * scale) / scale : v; };
  auto points = [&mm](const std::vector<Vec3>& pts) {
    QJsonArray a;
    for (const Vec3& p : pts) a.append(QJsonArray{mm(p[0]), mm(p[1]), mm(p[2])});
    return a;
  };
  QJsonObject o;
  o["points_mm"] = points(d.pointsMm);
  QJsonArray radius;
  for (double r : d.radiusMm) radius.append(mm(r));
  if (!radius.isEmpty()) o["radius_mm"] = radius;
  o["length_mm"] = mm(d.lengthMm());
  // The preparation, so that the lumen is prepared again the same way when the path is read.
  o["preparation"] = QJsonObject{{"fill_cavities", d.fillCavities}, {"close_mm", d.closeMm}};
  QJsonArray branches;
  for (const auto& b : d.skeletonMm) branches.append(QJsonObject{{"points_mm", points(b)}});
  o["skeleton"] = QJsonObject{{"branches", branches}};
  return QJsonDocument(o).toJson(QJsonDocument::Compact).toStdString() + "\n";
}

}  // namespace viren
