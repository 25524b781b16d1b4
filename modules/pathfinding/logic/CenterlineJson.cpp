/// \file CenterlineJson.cpp
/// PATH.json of `viren-cli centerline` and the Centerline pane (contract in issue 4), written by
/// Qt's JSON writer. The contract fixes the field names and the precision: coordinates, radii and
/// lengths in mm with 4 decimals (0.1 um), seconds with 6. Qt prints a double in its shortest
/// round-trip form (QByteArray::number(v, 'g', QLocale::FloatingPointShortest)), so each value
/// is rounded to its decimals first: 12.34564999 is written "12.3456", 50 "50", never a long
/// binary expansion. Non-finite values are written as null (Qt would too; said explicitly).

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <string>

#include "viren/path/Centerline.h"

namespace viren::path {

namespace {

/// `v` rounded to `decimals`, as a JSON number; null when it is not finite. -0 becomes 0 (a
/// tiny negative value rounds to -0, which Qt would print as "-0").
QJsonValue rounded(double v, int decimals) {
  if (!std::isfinite(v)) return QJsonValue(QJsonValue::Null);
  const double scale = std::pow(10.0, decimals);
  double r = std::round(v * scale) / scale;
  // Beyond 2^53 / scale the product is already whole: rounding changes nothing, keep v.
  if (!std::isfinite(r)) r = v;
  return QJsonValue(r == 0 ? 0.0 : r);
}

QJsonValue mm(double v) { return rounded(v, 4); }

QJsonArray point(const Vec3& p) { return QJsonArray{mm(p[0]), mm(p[1]), mm(p[2])}; }

QJsonArray points(const std::vector<Vec3>& pts) {
  QJsonArray out;
  for (const Vec3& p : pts) out.append(point(p));
  return out;
}

}  // namespace

std::string centerlineToJson(const CenterlineResult& result) {
  QJsonObject o;
  o["points_mm"] = points(result.path.pointsMm);
  QJsonArray radii;
  for (double r : result.path.radiusMm) radii.append(mm(r));
  o["radius_mm"] = radii;
  o["length_mm"] = mm(result.path.lengthMm);
  o["method"] = centerlineMethodName(result.method);
  o["variant"] = thinningVariantName(result.variant);
  o["preparation"] = QJsonObject{{"fill_cavities", result.preparation.fillCavities},
                                 {"close_mm", mm(result.preparation.closeHandlesMm)}};

  const SkeletonGraph& g = result.skeleton;
  QJsonObject sk;
  sk["voxels"] = static_cast<double>(g.voxelCount());
  sk["end_points"] = g.endPointCount();
  sk["junctions"] = g.junctionCount();
  if (g.rootNode >= 0)
    sk["root_mm"] = point(g.nodes[static_cast<std::size_t>(g.rootNode)].positionMm);
  // Output index of each live branch (the parent refers to it).
  std::vector<int> outIndex(g.branches.size(), -1);
  int live = 0;
  for (std::size_t i = 0; i < g.branches.size(); ++i)
    if (!g.branches[i].removed) outIndex[i] = live++;
  QJsonArray branches;
  for (const SkeletonBranch& b : g.branches) {
    if (b.removed) continue;
    const int parent = b.parent >= 0 ? outIndex[static_cast<std::size_t>(b.parent)] : -1;
    branches.append(QJsonObject{{"points_mm", points(b.pointsMm)},
                                {"length_mm", mm(b.lengthMm)},
                                {"parent", parent},
                                {"generation", b.generation}});
  }
  sk["branches"] = branches;
  o["skeleton"] = sk;

  QJsonObject seconds;
  for (const auto& [stage, s] : result.seconds)
    seconds[QString::fromStdString(stage)] = rounded(s, 6);
  o["seconds"] = seconds;
  // Compact: Qt's indented form puts every number of every triple on a line of its own (a path
  // with its skeleton would be about four times the size); `jq .` shows it indented.
  return QJsonDocument(o).toJson(QJsonDocument::Compact).toStdString() + "\n";
}

}  // namespace viren::path
