/// \file CenterlineCommand.cpp
/// `viren-cli centerline` and `viren-cli skeleton`: the pathfinding pipeline of Centerline.h on
/// a mask file. Other tools call these; the arguments, PATH.json and the exit codes are a
/// contract (tests/unit/cli/test_centerline_cli.cpp).

#include <QJsonDocument>
#include <QJsonObject>
#include <QString>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>

#include "PathfindingModule.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/Progress.h"
#include "viren/core/VolumeIO.h"
#include "viren/path/Centerline.h"
#include "viren/path/CenterlineParameters.h"

namespace viren {
namespace {

/// PATH.json and, with --skeleton, the skeleton volume's files.
// Every file the command writes, so that reading the input can refuse a mask that one of the
// outputs would overwrite (an output never replaces its input).
std::vector<std::string> centerlineOutputs(const CliContext& ctx, const std::string& out,
                                           const std::string& skeletonOut) {
  std::vector<std::string> files{out};
  if (!skeletonOut.empty())
    for (const auto& f : volumeOutputs(ctx, skeletonOut)) files.push_back(f);
  return files;
}

/// The usage lines of a parameter of the table, wrapped at 80 columns:
/// "  --close-mm      HELP (0 to 50 mm, default 0)".
std::string parameterUsage(const path::NumericParameter& p) {
  // The help text comes from the parameter table, so it is wrapped here rather than typed wrapped;
  // a word longer than a line goes on a line of its own rather than being split.
  const std::string indent(18, ' ');
  std::string out = std::string("  --") + p.name;
  out.resize(std::max<std::size_t>(out.size() + 1, indent.size()), ' ');
  const std::string text = std::string(p.help) + " (" + p.rangeText() + ", default " +
                           QString::number(p.defaultValue).toStdString() + ")";
  std::size_t column = out.size();
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find(' ', pos);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(pos, end - pos);
    if (column + word.size() > 80 && column > indent.size()) {
      out += "\n" + indent;
      column = indent.size();
    } else if (column > indent.size() && out.back() != ' ') {
      out += ' ';
      ++column;
    }
    out += word;
    column += word.size();
    pos = end + 1;
  }
  return out + "\n";
}

/// Value options and flags both commands share (mask preparation, thinning, pruning).
std::string commonUsage() {
  return "  --variant       viren (default: topology-preserving VirEn variant) or ma-sonka (the\n"
         "                  published fully parallel algorithm)\n" +
         parameterUsage(path::kPruneFactor) + parameterUsage(path::kPruneMinMm) +
         "  --no-fill-cavities  keep enclosed background (cavities are filled by default;\n"
         "                  --fill-cavities says so explicitly)\n" +
         parameterUsage(path::kCloseMm);
}

/// Reads the options both commands share into `o`; throws viren::Error for bad values.
// Every number is checked against the same table the pane's spin boxes use, so the CLI accepts
// exactly what the GUI can set. Defaults come from CenterlineOptions, except the closing radius,
// which is the table's.
void readCommonOptions(const CliArgs& a, path::CenterlineOptions& o) {
  o.thinning.variant = path::parseThinningVariant(a.value("variant", "viren"));
  o.prune.factor = a.number("prune-factor", o.prune.factor);
  path::kPruneFactor.check(o.prune.factor, "--prune-factor");
  o.prune.minLengthMm = a.number("prune-min-mm", o.prune.minLengthMm);
  path::kPruneMinMm.check(o.prune.minLengthMm, "--prune-min-mm");
  if (a.flag("fill-cavities") && a.flag("no-fill-cavities"))
    throw Error("give either --fill-cavities or --no-fill-cavities, not both");
  // --fill-cavities is accepted only so that scripts can say the default explicitly.
  o.preparation.fillCavities = !a.flag("no-fill-cavities");
  o.preparation.closeHandlesMm = a.number("close-mm", path::kCloseMm.defaultValue);
  path::kCloseMm.check(o.preparation.closeHandlesMm, "--close-mm");
}

/// Throws unless `path` can be written by a volume writer (checked before the work starts).
// A bad extension would otherwise only be found after the whole centerline was computed.
void requireVolumeWriter(const ModuleContext& modules, const std::string& path,
                         const std::string& what) {
  if (!findWriter(modules.writers, path))
    throw IoError("cannot tell the format of " + what + " '" + path +
                  "' from its extension: use .nrrd, .nhdr, .nii.gz, .nii, .mha or .vti");
}

/// Throws unless the folder of `path` exists (so a long computation is not wasted).
void requireFolder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw IoError("cannot write '" + path + "': no such folder " + parent.string());
}

/// The live skeleton as a 0/1 uint8 volume in the mask's grid and geometry.
// computeCenterline and computeSkeleton move the graph back onto the full mask's grid, so the
// rasterized skeleton has the mask's size; the check catches a mismatch rather than writing
// garbage.
Volume skeletonVolume(const path::SkeletonGraph& graph, const Volume& mask,
                      const std::string& source) {
  const std::vector<std::uint8_t> grid = path::rasterizeSkeleton(graph);
  Volume v(mask.geometry(), ScalarType::UInt8);
  if (static_cast<std::int64_t>(grid.size()) != v.geometry().voxelCount())
    throw Error("the skeleton grid does not match the mask's grid");
  std::copy(grid.begin(), grid.end(), v.dataAs<std::uint8_t>());
  v.metadata().seriesDescription = "skeleton of " + source;
  return v;
}

double totalSeconds(const std::vector<std::pair<std::string, double>>& stages) {
  double s = 0;
  for (const auto& [name, t] : stages) s += t;
  return s;
}

class CenterlineCommand : public CliCommand {
 public:
  std::string name() const override { return "centerline"; }
  std::string summary() const override {
    return "optimal path between two points through a hollow organ's mask";
  }
  std::string usage() const override {
    return std::string(
               "usage: viren-cli centerline MASK --start X,Y,Z --end X,Y,Z\n"
               "                         [--method thinning|distance] [--variant viren|ma-sonka]\n"
               "                         [--prune-factor F] [--prune-min-mm L] [--step-mm S]\n"
               "                         [--centring-iterations N]\n"
               "                         [--no-fill-cavities] [--close-mm R]\n"
               "                         [--skeleton SKEL.nrrd] -o PATH.json\n"
               "The centerline of the object of MASK (any readable volume; nonzero voxels are\n"
               "the object) from --start to --end (world LPS mm in the mask's frame, as `info`\n"
               "reports them).\n"
               "  --method        thinning (default: thin, skeleton graph, prune, route on the\n"
               "                  graph, smooth) or distance (minimum-cost route with a cost\n"
               "                  falling with the distance to the wall)\n"
               "  --skeleton      also write the pruned skeleton (0/1 uint8, the mask's grid);\n"
               "                  thinning method only\n") +
           parameterUsage(path::kStepMm) + parameterUsage(path::kCentringIterations) +
           commonUsage() +
           "PATH.json: points_mm, radius_mm, length_mm, method, variant, skeleton {voxels,\n"
           "end_points, junctions, branches}, seconds {per stage}.\n"
           "Prints one JSON line: {\"length_mm\", \"points\", \"skeleton_voxels\",\n"
           "\"end_points\", \"junctions\", \"seconds\", ...}.\n"
           "Exit 2 with the reason on stderr for bad arguments, an unreadable mask, a start or\n"
           "end outside the object, or an end not connected to the start.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    // Value options, then flags, then aliases; CliArgs rejects anything not listed, so a misspelt
    // option is an error (exit 2) instead of being ignored.
    const CliArgs a(args,
                    {"start", "end", "method", "variant", "prune-factor", "prune-min-mm", "step-mm",
                     "centring-iterations", "skeleton", "close-mm", "out"},
                    {"fill-cavities", "no-fill-cavities"}, {{"-o", "out"}});
    a.requirePositional(1, 1, "one mask volume (file or DICOM folder)");
    const std::string in = a.positional()[0];
    const std::string out = a.required("out");
    // World LPS mm in the mask's own frame, the coordinates `info` and the workstation show.
    const Vec3 start = CliArgs::parseVec3(a.required("start"), "--start");
    const Vec3 end = CliArgs::parseVec3(a.required("end"), "--end");
    path::CenterlineOptions o;
    o.method = path::parseCenterlineMethod(a.value("method", "thinning"));
    readCommonOptions(a, o);
    o.stepMm = a.number("step-mm", o.stepMm);
    path::kStepMm.check(o.stepMm, "--step-mm");
    const double centring = a.number("centring-iterations", o.centringIterations);
    path::kCentringIterations.check(centring, "--centring-iterations");
    // A count: a fraction would be silently truncated, so it is refused.
    if (centring != std::floor(centring))
      throw Error("--centring-iterations must be a whole number");
    o.centringIterations = static_cast<int>(centring);
    const std::string skeletonOut = a.value("skeleton", "");
    if (!skeletonOut.empty()) {
      if (o.method != path::CenterlineMethod::Thinning)
        throw Error("--skeleton needs --method thinning (the distance method builds no skeleton)");
      requireVolumeWriter(ctx.modules, skeletonOut, "--skeleton");
      requireFolder(skeletonOut);
    }
    // All argument and output checks happen before the mask is read: a typo must not cost the
    // minutes of a centerline.
    requireFolder(out);

    ctx.progress.setMessage("reading " + in);
    const Volume mask = readInputVolume(ctx, in, ctx.progress.range(0, 0.15),
                                        centerlineOutputs(ctx, out, skeletonOut));
    ctx.progress.setMessage("computing the centerline");
    const path::CenterlineResult r =
        path::computeCenterline(mask, start, end, o, ctx.progress.range(0.15, 0.95));

    // PATH.json first: it is the main result; the skeleton is an extra for inspection.
    writeFileAtomically(out, path::centerlineToJson(r));
    if (!skeletonOut.empty())
      writeVolume(ctx.modules.writers, skeletonVolume(r.skeleton, mask, in), skeletonOut,
                  ctx.progress.range(0.95, 1));

    // The summary line on stdout is for scripts (one JSON object per run); human-readable notes go
    // to stderr so they never mix with it. Counts are doubles because JSON numbers are.
    QJsonObject j;
    j["length_mm"] = r.path.lengthMm;
    j["points"] = static_cast<double>(r.path.pointsMm.size());
    j["skeleton_voxels"] = static_cast<double>(r.skeleton.voxelCount());
    // As `skeleton` counts them: the end points of the --skeleton file.
    j["end_points"] = path::rasterEndPointCount(r.skeleton);
    j["junctions"] = r.skeleton.junctionCount();
    j["seconds"] = totalSeconds(r.seconds);
    j["method"] = path::centerlineMethodName(r.method);
    j["variant"] = path::thinningVariantName(r.variant);
    j["output"] = QString::fromStdString(out);
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << (skeletonOut.empty() ? "" : " and " + skeletonOut) << "\n";
    return kExitOk;
  }
};

class SkeletonCommand : public CliCommand {
 public:
  std::string name() const override { return "skeleton"; }
  std::string summary() const override {
    return "curve skeleton of a mask by 3D parallel thinning, as a 0/1 volume";
  }
  std::string usage() const override {
    return std::string(
               "usage: viren-cli skeleton MASK [--variant viren|ma-sonka] [--no-prune]\n"
               "                         [--prune-factor F] [--prune-min-mm L] [--break-loops]\n"
               "                         [--no-fill-cavities] [--close-mm R] -o SKEL.nrrd\n"
               "The curve skeleton of the object of MASK (nonzero voxels) by parallel\n"
               "thinning, pruned of short side branches unless --no-prune (then the thinning's\n"
               "skeleton as it is). Loops of the object stay closed (a torus gives a ring).\n"
               "  --break-loops   open every loop at its thinnest branch (a tree per component,\n"
               "                  as the centerline routes on); not with --no-prune\n") +
           commonUsage() +
           "SKEL: 0/1 uint8 volume with the mask's sizes and geometry (the output extension\n"
           "picks the writer).\n"
           "Prints one JSON line: {\"skeleton_voxels\", \"end_points\", \"junctions\", "
           "\"branches\",\n\"iterations\", \"seconds\", ...}; end_points counts the voxels of SKEL "
           "with\n"
           "exactly one 26-neighbour.\n"
           "Exit 2 with the reason on stderr for bad arguments or an unreadable or empty mask.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const CliArgs a(args, {"variant", "prune-factor", "prune-min-mm", "close-mm", "out"},
                    {"no-prune", "break-loops", "fill-cavities", "no-fill-cavities"},
                    {{"-o", "out"}});
    a.requirePositional(1, 1, "one mask volume (file or DICOM folder)");
    const std::string in = a.positional()[0];
    const std::string out = a.required("out");
    path::CenterlineOptions o;
    readCommonOptions(a, o);
    o.pruneEnabled = !a.flag("no-prune");
    // Options that would have no effect are refused rather than silently ignored.
    // The written skeleton keeps the object's topology: a loop of the organ (a torus, a tunnel
    // through a solid) is a loop of its skeleton. Breaking loops is what the centerline's route
    // graph needs (a tree), so it is done here only when asked for.
    o.breakLoops = a.flag("break-loops");
    if (!o.pruneEnabled && (a.has("prune-factor") || a.has("prune-min-mm")))
      throw Error("--prune-factor and --prune-min-mm have no effect with --no-prune");
    if (!o.pruneEnabled && o.breakLoops)
      throw Error("--break-loops has no effect with --no-prune (the thinning's skeleton as it is)");
    requireVolumeWriter(ctx.modules, out, "the output");
    requireFolder(out);

    ctx.progress.setMessage("reading " + in);
    const Volume mask =
        readInputVolume(ctx, in, ctx.progress.range(0, 0.15), volumeOutputs(ctx, out));
    ctx.progress.setMessage("thinning");
    // Timed here (thinning and graph, without reading and writing), since computeSkeleton returns
    // no per-stage seconds.
    const auto t0 = std::chrono::steady_clock::now();
    path::ParallelThinningStats stats;
    const path::SkeletonGraph g =
        path::computeSkeleton(mask, o, ctx.progress.range(0.15, 0.9), &stats);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    writeVolume(ctx.modules.writers, skeletonVolume(g, mask, in), out, ctx.progress.range(0.9, 1));

    int branches = 0;
    for (const auto& b : g.branches) branches += !b.removed;
    QJsonObject j;
    j["skeleton_voxels"] = static_cast<double>(g.voxelCount());
    // Counted in the written grid as a user counts them (a voxel with one 26-neighbour), so the
    // summary says what the file holds.
    j["end_points"] = path::rasterEndPointCount(g);
    j["junctions"] = g.junctionCount();
    j["branches"] = branches;
    j["iterations"] = stats.iterations;
    j["seconds"] = seconds;
    j["variant"] = path::thinningVariantName(o.thinning.variant);
    j["pruned"] = o.pruneEnabled;
    j["output"] = QString::fromStdString(out);
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeCenterlineCommand() {
  return std::make_unique<CenterlineCommand>();
}
std::unique_ptr<CliCommand> makeSkeletonCommand() { return std::make_unique<SkeletonCommand>(); }

}  // namespace viren
