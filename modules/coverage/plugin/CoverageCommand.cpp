/// \file CoverageCommand.cpp
/// `viren-cli coverage`: the wall a fly-through along a path shows (Coverage.h), its unseen
/// patches with the views that show them best, and the guided review's seen percentage and
/// reading time, as JSON; optionally the wall mesh with its per-triangle "seen" array. The
/// arguments, the output fields and the exit codes are a contract (issue 16;
/// tests/unit/cli/test_coverage_cli.cpp).

#include <QJsonDocument>
#include <QJsonObject>
#include <chrono>
#include <memory>
#include <ostream>

#include "CoverageModule.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/PathItem.h"
#include "viren/core/VolumeIO.h"
#include "viren/coverage/Coverage.h"
#include "viren/measure/Profile.h"
#include "viren/path/Centerline.h"
#include "viren/path/CenterlineParameters.h"
#include "viren/surface/Surface.h"

namespace viren {

namespace {

class CoverageCommand : public CliCommand {
 public:
  std::string name() const override { return "coverage"; }
  std::string summary() const override {
    return "seen wall of a fly-through along a path, unseen patches and their best views (JSON)";
  }
  std::string usage() const override {
    return "usage: viren-cli coverage MASK --path PATH.json [--fov DEG]\n"
           "                          [--directions forward|backward|both] [--step-mm S]\n"
           "                          [--size N] [--label N] [--max-angle DEG]\n"
           "                          [--max-distance-mm D] [--patch-views N]\n"
           "                          [--reading-speed MM_S] [--dwell-s S] [--min-patch-mm2 A]\n"
           "                          [--review-rounds N] [--round-min-patch-mm2 A]\n"
           "                          -o COVERAGE.json [--map MESH.vtp]\n"
           "Flies the path offscreen and records which part of the wall the endoscopic view\n"
           "has shown. The wall is the surface of the lumen (MASK's object, prepared as the\n"
           "path's PATH.json says: cavities filled, handles closed) at full resolution with\n"
           "the surface module's default smoothing (15 windowed-sinc iterations, pass band\n"
           "0.1, no decimation). A frame every S mm looks along the path (forward), back along\n"
           "it (backward) or both (the two flights); a triangle is seen when it is the nearest\n"
           "one in a frame's triangle-id buffer (a z-buffered rasterisation on the CPU: no\n"
           "OpenGL context or display is needed), faces the camera within --max-angle and\n"
           "lies within --max-distance-mm of it. Unseen triangles sharing edges form the\n"
           "patches, largest first; each gets the path position and direction (looking at its\n"
           "centroid) that sees most of it. The review visits every patch's view in turn.\n"
           "  --path           the path (viren-cli centerline, or the workstation's PATH.json)\n"
           "  --fov            the view's field of view, degrees (default 90; 10 to 170)\n"
           "  --directions     forward, backward or both (default both)\n"
           "  --step-mm        one frame every S mm along the path (default 1; 0.1 to 100)\n"
           "  --size           the id buffer's edge, pixels (default 256; 16 to 2048)\n"
           "  --label          the organ's label value (default 0: every nonzero voxel)\n"
           "  --max-angle      largest angle between the wall's normal and the view, degrees\n"
           "                   (default 80)\n"
           "  --max-distance-mm  farthest wall seen, mm (default 100)\n"
           "  --patch-views    find views for the largest N patches only (default: all)\n"
           "  --reading-speed  the review's fly-through speed, mm/s (default 15)\n"
           "  --dwell-s        the review's time at each visited patch, s (default 3)\n"
           "  --min-patch-mm2  the review visits patches of at least this area (default 0)\n"
           "  --review-rounds  1 (default): the review visits the listed patches; N: then the\n"
           "                   patches still unseen get views and are visited, N - 1 times\n"
           "  --round-min-patch-mm2  the smallest patch visited in the rounds after the first\n"
           "                   (default 1 mm2)\n"
           "  -o, --out        COVERAGE.json: wall_area_mm2, seen_area_mm2, seen_percent,\n"
           "                   frames, options, patches [{area_mm2, centroid_mm, view\n"
           "                   {position_mm, direction, up, arc_mm, seen_area_mm2}}] and\n"
           "                   review {seen_percent, patches_visited, reading_time_s, ...}\n"
           "  --map            MESH.vtp: the wall with a per-triangle cell array \"seen\" (0/1)\n"
           "Prints one JSON line: {\"output\", \"seen_percent\", \"patches\",\n"
           "\"review_seen_percent\", \"seconds\"}. Exit 2 with the reason on stderr for bad\n"
           "arguments, an unreadable mask, a missing or malformed path, or a path that leaves\n"
           "the mask's object (another study's, or of another label).\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const CliArgs a(args,
                    {"path", "fov", "directions", "step-mm", "size", "label", "max-angle",
                     "max-distance-mm", "patch-views", "reading-speed", "dwell-s", "min-patch-mm2",
                     "review-rounds", "round-min-patch-mm2", "out", "map"},
                    {}, {{"-o", "out"}});
    a.requirePositional(1, 1, "one mask volume (file or DICOM folder)");
    const std::string in = a.positional()[0];
    const std::string pathFile = a.required("path");
    const std::string out = a.required("out");
    if (CliArgs::lowerExtension(out) != ".json")
      throw Error("the coverage is written as JSON: '" + out + "' must end in .json");
    const std::string map = a.has("map") ? a.required("map") : std::string();
    if (!map.empty() && CliArgs::lowerExtension(map) != ".vtp")
      throw Error("--map writes a VTK PolyData file (the seen array is a cell array): '" + map +
                  "' must end in .vtp");
    if (!map.empty() && map == out) throw Error("--map and -o name the same file");

    coverage::FlightOptions o;
    o.fieldOfViewDeg = a.number("fov", o.fieldOfViewDeg);
    if (!(o.fieldOfViewDeg >= 10 && o.fieldOfViewDeg <= 170))
      throw Error("--fov must be 10 to 170 degrees");
    if (a.has("directions")) o.directions = coverage::parseDirections(a.required("directions"));
    o.stepMm = a.number("step-mm", o.stepMm);
    if (!(o.stepMm >= 0.1 && o.stepMm <= 100)) throw Error("--step-mm must be 0.1 to 100 mm");
    const std::int64_t size = a.integer("size", o.size);
    if (size < 16 || size > 2048) throw Error("--size must be 16 to 2048 pixels");
    o.size = static_cast<int>(size);
    const std::int64_t label = a.integer("label", 0);
    if (label < 0 || label > 65535) throw Error("--label must be 0 to 65535");
    o.criteria.maxAngleDeg = a.number("max-angle", o.criteria.maxAngleDeg);
    if (!(o.criteria.maxAngleDeg > 0 && o.criteria.maxAngleDeg <= 90))
      throw Error("--max-angle must be more than 0 and at most 90 degrees");
    o.criteria.maxDistanceMm = a.number("max-distance-mm", o.criteria.maxDistanceMm);
    if (!(o.criteria.maxDistanceMm >= 1 && o.criteria.maxDistanceMm <= 10000))
      throw Error("--max-distance-mm must be 1 to 10000 mm");
    const std::int64_t views = a.integer("patch-views", -1);
    if (a.has("patch-views") && (views < 0 || views > 1000000))
      throw Error("--patch-views must be 0 to 1000000");
    o.maxPatchViews = static_cast<int>(views);
    coverage::ReviewOptions review;
    review.readingSpeedMmPerS = a.number("reading-speed", review.readingSpeedMmPerS);
    if (!(review.readingSpeedMmPerS >= 0.1 && review.readingSpeedMmPerS <= 1000))
      throw Error("--reading-speed must be 0.1 to 1000 mm/s");
    review.dwellSPerPatch = a.number("dwell-s", review.dwellSPerPatch);
    if (!(review.dwellSPerPatch >= 0 && review.dwellSPerPatch <= 3600))
      throw Error("--dwell-s must be 0 to 3600 s");
    review.minPatchAreaMm2 = a.number("min-patch-mm2", review.minPatchAreaMm2);
    if (!(review.minPatchAreaMm2 >= 0)) throw Error("--min-patch-mm2 must be 0 or more");
    const std::int64_t rounds = a.integer("review-rounds", review.rounds);
    if (rounds < 1 || rounds > 20) throw Error("--review-rounds must be 1 to 20");
    review.rounds = static_cast<int>(rounds);
    review.laterMinPatchAreaMm2 = a.number("round-min-patch-mm2", review.laterMinPatchAreaMm2);
    if (!(review.laterMinPatchAreaMm2 >= 0)) throw Error("--round-min-patch-mm2 must be 0 or more");

    // The path first: a missing or malformed PATH.json fails before a large mask is read.
    std::vector<std::string> outputs{out};
    if (!map.empty()) outputs.push_back(map);
    checkOutputsAgainstInputs(outputs, {pathFile});
    const PathData path = path::readPathJson(pathFile);
    ctx.progress.setMessage("reading " + in);
    const Volume mask = readInputVolume(ctx, in, ctx.progress.range(0, 0.1), outputs, {pathFile});
    ctx.progress.setMessage("preparing the lumen");
    const Volume lumen =
        path::prepareLumen(measure::selectLabel(mask, static_cast<int>(label)),
                           {path.fillCavities, path.closeMm}, ctx.progress.range(0.1, 0.2));
    coverage::requirePathInside(lumen, path.pointsMm, true);
    ctx.progress.setMessage("extracting the wall");
    const surface::SurfaceResult surface =
        surface::extractSurface(lumen, {}, ctx.progress.range(0.2, 0.3));
    auto wall = std::make_shared<coverage::WallMesh>(coverage::wallMeshFrom(surface.mesh));
    const coverage::VisibilityRenderer renderer(wall);
    const coverage::CoverageResult result =
        coverage::simulateFlight(renderer, path.pointsMm, o, ctx.progress.range(0.3, 0.9));
    const coverage::ReviewResult reviewed = coverage::reviewInRounds(
        renderer, path.pointsMm, result, o, review, ctx.progress.range(0.9, 0.99));
    // The map first: the JSON is what says the run succeeded, so a map that cannot be written
    // (a full disk) leaves no COVERAGE.json behind.
    if (!map.empty()) surface::writeSurface(coverage::meshWithSeen(surface.mesh, result.seen), map);
    writeFileAtomically(out, coverage::coverageToJson(result, o, reviewed));
    ctx.progress.setFraction(1);

    QJsonObject j;
    j["output"] = QString::fromStdString(out);
    j["seen_percent"] = result.seenPercent;
    j["patches"] = static_cast<double>(result.patches.size());
    j["review_seen_percent"] = reviewed.seenPercent;
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << (map.empty() ? "" : " and " + map) << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeCoverageCommand() { return std::make_unique<CoverageCommand>(); }

}  // namespace viren
