/// \file CenterlineJson.cpp
/// PATH.json of `viren-cli centerline` (contract in issue 4): hand-written so that the keys keep
/// the contract's order and coordinates have a fixed precision (4 decimals, i.e. 0.1 um).

#include <cmath>
#include <cstdio>
#include <string>

#include "logic/Centerline.h"

namespace viren::path {

namespace {

void appendNumber(std::string& out, double v, const char* format) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  if (std::string(buf) == "-0.0000") std::snprintf(buf, sizeof buf, format, 0.0);
  out += buf;
}

void appendMm(std::string& out, double v) { appendNumber(out, v, "%.4f"); }

void appendString(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}

void appendPoints(std::string& out, const std::vector<Vec3>& points) {
  out += '[';
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i) out += ", ";
    out += '[';
    for (int a = 0; a < 3; ++a) {
      if (a) out += ", ";
      appendMm(out, points[i][a]);
    }
    out += ']';
  }
  out += ']';
}

}  // namespace

std::string centerlineToJson(const CenterlineResult& result) {
  std::string out;
  out += "{\n  \"points_mm\": ";
  appendPoints(out, result.path.pointsMm);
  out += ",\n  \"radius_mm\": [";
  for (std::size_t i = 0; i < result.path.radiusMm.size(); ++i) {
    if (i) out += ", ";
    appendMm(out, result.path.radiusMm[i]);
  }
  out += "],\n  \"length_mm\": ";
  appendMm(out, result.path.lengthMm);
  out += ",\n  \"method\": ";
  appendString(out, centerlineMethodName(result.method));
  out += ",\n  \"variant\": ";
  appendString(out, thinningVariantName(result.variant));
  out += ",\n  \"preparation\": {\"fill_cavities\": ";
  out += result.preparation.fillCavities ? "true" : "false";
  out += ", \"close_mm\": ";
  appendMm(out, result.preparation.closeHandlesMm);
  out += "}";

  const SkeletonGraph& g = result.skeleton;
  out += ",\n  \"skeleton\": {\n    \"voxels\": " + std::to_string(g.voxelCount());
  out += ",\n    \"end_points\": " + std::to_string(g.endPointCount());
  out += ",\n    \"junctions\": " + std::to_string(g.junctionCount());
  if (g.rootNode >= 0) {
    const Vec3& root = g.nodes[static_cast<std::size_t>(g.rootNode)].positionMm;
    out += ",\n    \"root_mm\": [";
    for (int a = 0; a < 3; ++a) {
      if (a) out += ", ";
      appendMm(out, root[a]);
    }
    out += ']';
  }
  out += ",\n    \"branches\": [";
  // Output index of each live branch (the parent refers to it).
  std::vector<int> outIndex(g.branches.size(), -1);
  int live = 0;
  for (std::size_t i = 0; i < g.branches.size(); ++i)
    if (!g.branches[i].removed) outIndex[i] = live++;
  bool first = true;
  for (const SkeletonBranch& b : g.branches) {
    if (b.removed) continue;
    out += first ? "\n      {\"points_mm\": " : ",\n      {\"points_mm\": ";
    first = false;
    appendPoints(out, b.pointsMm);
    out += ", \"length_mm\": ";
    appendMm(out, b.lengthMm);
    const int parent = b.parent >= 0 ? outIndex[static_cast<std::size_t>(b.parent)] : -1;
    out += ", \"parent\": " + std::to_string(parent);
    out += ", \"generation\": " + std::to_string(b.generation);
    out += '}';
  }
  out += first ? "]\n  },\n  \"seconds\": {" : "\n    ]\n  },\n  \"seconds\": {";
  for (std::size_t i = 0; i < result.seconds.size(); ++i) {
    out += i ? ", " : "";
    appendString(out, result.seconds[i].first);
    out += ": ";
    appendNumber(out, result.seconds[i].second, "%.6f");
  }
  out += "}\n}\n";
  return out;
}

}  // namespace viren::path
