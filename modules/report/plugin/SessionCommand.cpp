/// \file SessionCommand.cpp
/// `viren-cli session`: a session file (Session.h) built from files, for batch preparation (a
/// cohort prepared overnight and read the next day): the volume, a label map, a path and
/// findings placed at world points with the camera on the path looking at them. The arguments
/// and exit codes are a contract (issue 14; tests/unit/cli/test_session_cli.cpp).

#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <ostream>

#include "viren/core/AtomicFile.h"
#include "viren/core/CliArgs.h"
#include "viren/core/CliCommand.h"
#include "viren/core/Error.h"
#include "viren/core/Finding.h"
#include "viren/core/LabelMap.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PathItem.h"
#include "viren/core/Session.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"
#include "viren/nav/PathFrames.h"
#include "viren/path/CenterlineParameters.h"

namespace viren {

namespace {

struct FindingSpec {
  Vec3 pointMm{0, 0, 0};
  std::string category, note, text;
};

// "X,Y,Z:CATEGORY[:NOTE]" (the note may hold further colons).
FindingSpec parseFinding(const std::string& text) {
  const auto c1 = text.find(':');
  if (c1 == std::string::npos)
    throw Error("--finding '" + text + "' must be X,Y,Z:CATEGORY[:NOTE]");
  FindingSpec f;
  f.text = text;
  f.pointMm = CliArgs::parseVec3(text.substr(0, c1), "--finding point");
  const auto c2 = text.find(':', c1 + 1);
  f.category = text.substr(c1 + 1, c2 == std::string::npos ? std::string::npos : c2 - c1 - 1);
  if (c2 != std::string::npos) f.note = text.substr(c2 + 1);
  if (f.category.empty()) throw Error("--finding '" + text + "': the category must not be empty");
  return f;
}

std::string fileName(const std::string& path) {
  const QFileInfo fi(QString::fromStdString(path));
  // A DICOM folder given with a trailing slash still has a name.
  return (fi.fileName().isEmpty() ? QFileInfo(fi.path()).fileName() : fi.fileName()).toStdString();
}

// A label map in the volume's geometry: the mask's values as labels (integers 0..255).
std::shared_ptr<LabelMapItem> labelMapOf(const Volume& mask, const Volume& volume,
                                         const std::string& file) {
  auto dims = [](const ImageGeometry& g) {
    return std::to_string(g.dimensions[0]) + " x " + std::to_string(g.dimensions[1]) + " x " +
           std::to_string(g.dimensions[2]);
  };
  if (mask.geometry().dimensions != volume.geometry().dimensions)
    throw Error("the label map " + file + " does not have the volume's geometry: " +
                dims(mask.geometry()) + " voxels, the volume " + dims(volume.geometry()));
  if (!mask.geometry().approxEquals(volume.geometry()))
    throw Error("the label map " + file +
                " does not have the volume's geometry: another origin, spacing or direction");
  Volume labels(volume.geometry(), ScalarType::UInt8);
  std::uint8_t* out = labels.dataAs<std::uint8_t>();
  std::map<int, std::int64_t> counts;
  const std::int64_t n = mask.geometry().voxelCount();
  dispatchScalar(mask.scalarType(), const_cast<void*>(mask.data()), [&](auto* p) {
    for (std::int64_t i = 0; i < n; ++i) {
      const double v = static_cast<double>(p[i]);
      if (!(v >= 0 && v <= 255 && v == std::floor(v)))
        throw Error("the label map " + file + " holds the value " + std::to_string(v) +
                    ": labels must be integers 0 to 255");
      out[i] = static_cast<std::uint8_t>(v);
      if (out[i]) ++counts[out[i]];
    }
  });
  std::vector<Label> table;
  for (const auto& [value, count] : counts) {
    Label l;
    l.value = static_cast<std::uint8_t>(value);
    if (value != 1) l.name = "Label " + std::to_string(value);
    table.push_back(l);
  }
  if (table.empty()) table.push_back(Label{});
  labels.metadata().sourceFormat = mask.metadata().sourceFormat;
  return std::make_shared<LabelMapItem>(std::make_shared<Volume>(std::move(labels)), table);
}

nav::dvec3 dv(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vec3 vv(const nav::dvec3& v) { return {v.x, v.y, v.z}; }

// The finding at `spec`'s point located on `path`: its arc length, its distance from the start
// and the camera a little before the nearest point (back by twice the local radius, at least
// 10 mm, clamped to the start) looking at it, up from the path's rotation-minimising frame.
void placeOnPath(FindingData& f, const PathData& path, const nav::PathFrames& frames) {
  const nav::dvec3 p = dv(f.pointMm);
  const double s = frames.nearestS(p);
  f.arcLengthMm = s;
  f.distanceFromStartMm = glm::length(p - dv(path.pointsMm.front()));
  // The radius of the path point nearest in arc length.
  double radius = 0;
  if (path.radiusMm.size() == path.pointsMm.size()) {
    double best = 1e300, along = 0;
    for (std::size_t i = 0; i < path.pointsMm.size(); ++i) {
      if (i > 0) along += glm::length(dv(path.pointsMm[i]) - dv(path.pointsMm[i - 1]));
      if (std::abs(along - s) < best) {
        best = std::abs(along - s);
        radius = path.radiusMm[i];
      }
    }
  }
  const double back = std::max(2 * radius, 10.0);
  const double sCam = std::max(0.0, s - back);
  const nav::PathFrame frame = frames.at(sCam);
  nav::Camera cam;
  if (glm::length(p - frame.position) < 1e-6) {
    // The point is the camera's place itself (a finding at the path's start): look along it.
    cam = nav::Camera::looking(frame.position, frame.tangent, frame.normal);
  } else {
    const nav::dvec3 view = glm::normalize(p - frame.position);
    // The frame's up, unless the view runs along it; then the path's direction serves.
    const nav::dvec3 up =
        std::abs(glm::dot(view, frame.normal)) < 0.999 ? frame.normal : frame.tangent;
    cam = nav::Camera::lookAt(frame.position, p, up);
  }
  f.hasCamera = true;
  f.camera.positionMm = vv(cam.position);
  f.camera.forward = vv(cam.forward());
  f.camera.up = vv(cam.up());
  f.camera.fieldOfViewDeg = 60;
  f.cameraArcLengthMm = sCam;
}

class SessionCommand : public CliCommand {
 public:
  std::string name() const override { return "session"; }
  std::string summary() const override {
    return "build a session file (.viren) from a volume, a label map, a path and findings";
  }
  std::string usage() const override {
    return "usage: viren-cli session VOLUME_OR_DICOM_DIR [--labelmap MASK] [--path PATH.json]\n"
           "                         [--finding X,Y,Z:CATEGORY[:NOTE]]... [--embed]\n"
           "                         -o SESSION.viren\n"
           "Builds a session for batch preparation: the workstation (viren SESSION.viren) and\n"
           "viren-cli report open it with everything in place.\n"
           "  --labelmap  a mask in the volume's geometry (its values 1..255 become labels)\n"
           "  --path      a centerline (viren-cli centerline)\n"
           "  --finding   a finding at the world point X,Y,Z (LPS mm) with a category (polyp,\n"
           "              mass, stenosis, diverticulum, other, or any other word) and an\n"
           "              optional note; repeatable. With --path it is located along the path\n"
           "              (arc length of the nearest path point, straight distance from the\n"
           "              path's start) and gets the camera on the path, back by twice the\n"
           "              local radius (at least 10 mm) from the nearest point, looking at it\n"
           "              (field of view 60 degrees). Its key images are rendered when the\n"
           "              report is written.\n"
           "  --embed     embed the volume (NRRD) instead of referencing its files by path and\n"
           "              SHA-256 (a session that travels without its study)\n"
           "  -o, --out   the session file; must end in .viren\n"
           "Prints one JSON line: {\"output\", \"items\", \"findings\", \"seconds\"}. Exit 2 with "
           "the\n"
           "reason on stderr for bad arguments, an unreadable input, a label map of another\n"
           "geometry, a finding outside the volume, or an output that is an input.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const CliArgs a(args, {"labelmap", "path", "finding", "out"}, {"embed"}, {{"-o", "out"}});
    a.requirePositional(1, 1, "one volume (file or DICOM folder)");
    const std::string in = a.positional()[0];
    const std::string out = a.required("out");
    if (CliArgs::lowerExtension(out) != ".viren")
      throw Error("the session file '" + out + "' must end in .viren");
    const std::string maskFile = a.value("labelmap", "");
    const std::string pathFile = a.value("path", "");
    std::vector<FindingSpec> specs;
    for (const std::string& text : a.values("finding")) specs.push_back(parseFinding(text));
    std::vector<std::string> others;
    if (!maskFile.empty()) others.push_back(maskFile);
    if (!pathFile.empty()) others.push_back(pathFile);

    // The path first: a malformed PATH.json fails before a large volume is read.
    checkOutputsAgainstInputs({out}, others);
    std::optional<PathData> path;
    if (!pathFile.empty()) path = path::readPathJson(pathFile);
    ctx.progress.setMessage("reading " + in);
    auto volume = std::make_shared<Volume>(
        readInputVolume(ctx, in, ctx.progress.range(0, 0.4), {out}, others));

    Study study;
    auto vi = std::make_shared<VolumeItem>(volume);
    vi->setName(fileName(in));
    vi->setProvenance({{}, "read " + volume->metadata().sourceFormat, in});
    const ItemId volumeId = study.addItem(vi);
    ItemId maskId = 0;
    if (!maskFile.empty()) {
      ctx.progress.setMessage("reading " + maskFile);
      const Volume mask = readInputVolume(ctx, maskFile, ctx.progress.range(0.4, 0.6), {out}, {in});
      auto lm = labelMapOf(mask, *volume, maskFile);
      lm->setName(fileName(maskFile));
      lm->setProvenance({{volumeId}, "read label map", maskFile});
      maskId = study.addItem(lm);
    }
    ItemId pathId = 0;
    std::optional<nav::PathFrames> frames;
    if (path) {
      frames.emplace(path->pointsMm);
      auto pi = std::make_shared<PathItem>(*path);
      pi->setName(fileName(pathFile));
      pi->setProvenance({{maskId ? maskId : volumeId}, "read PATH.json", pathFile});
      pathId = study.addItem(pi);
    }
    const ImageGeometry& g = volume->geometry();
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const FindingSpec& s = specs[i];
      const Index3 voxel = g.worldToNearestIndex(s.pointMm);
      if (!g.containsContinuous(g.worldToIndex(s.pointMm)) || !g.contains(voxel))
        throw Error("--finding '" + s.text + "' lies outside the volume");
      FindingData f;
      f.category = s.category;
      f.note = s.note;
      f.pointMm = s.pointMm;
      f.sliceIndex = {voxel[0], voxel[1], voxel[2]};
      if (path) {
        f.pathId = pathId;
        placeOnPath(f, *path, *frames);
      }
      auto fi = std::make_shared<FindingItem>(f);
      fi->setName("Finding " + std::to_string(i + 1));
      fi->setProvenance({{volumeId}, "viren-cli session --finding", s.text});
      study.addItem(fi);
    }
    study.setActiveVolume(volumeId);

    ctx.progress.setMessage("writing " + out);
    session::SaveOptions options;
    options.embedVolumes = a.flag("embed");
    session::writeSession(session::snapshotOf(study), out, ctx.modules.writers, options,
                          ctx.progress.range(0.6, 1));
    ctx.progress.setFraction(1);

    QJsonObject j;
    j["output"] = QString::fromStdString(out);
    j["items"] = static_cast<double>(study.items().size());
    j["findings"] = static_cast<double>(specs.size());
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeSessionCommand() { return std::make_unique<SessionCommand>(); }

}  // namespace viren
