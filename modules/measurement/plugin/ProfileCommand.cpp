/// \file ProfileCommand.cpp
/// `viren-cli profile`: cross-sections and stenoses along a path through a mask (Profile.h),
/// written as JSON or CSV. The arguments, the output fields and the exit codes are a contract
/// (issue 13; tests/unit/cli/test_profile_cli.cpp).

#include <QJsonDocument>
#include <QJsonObject>
#include <chrono>
#include <ostream>

#include "MeasurementModule.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/PathItem.h"
#include "viren/core/VolumeIO.h"
#include "viren/measure/Profile.h"
#include "viren/path/Centerline.h"
#include "viren/path/CenterlineParameters.h"

namespace viren {

namespace {

class ProfileCommand : public CliCommand {
 public:
  std::string name() const override { return "profile"; }
  std::string summary() const override {
    return "lumen profile along a path: cross-section area and diameters, stenoses (JSON, CSV)";
  }
  std::string usage() const override {
    return "usage: viren-cli profile MASK --path PATH.json [--step-mm S] [--label N]\n"
           "                         [--min-stenosis PCT] [--reference-window-mm W]\n"
           "                         [--reference-s A,B] [--smoothing-mm S] -o OUT.json|OUT.csv\n"
           "Cuts the lumen (MASK's object, prepared as the path's PATH.json says: cavities\n"
           "filled, handles closed) with the planes normal to the path every S mm, keeps the\n"
           "region connected to the path point (0.5 level of the trilinearly interpolated\n"
           "mask, sub-voxel) and measures area (mm2), perimeter (mm), equivalent diameter\n"
           "(2 sqrt(A/pi)), minimum and maximum Feret diameters and the inscribed circle's\n"
           "diameter (mm). Stenoses are local minima of the equivalent diameter at least PCT\n"
           "percent narrower than the median diameter of the healthy segments of length W\n"
           "before and after the narrowing.\n"
           "  --path          the path (viren-cli centerline, or the workstation's PATH.json)\n"
           "  --step-mm       sample spacing along the path (default 1 mm)\n"
           "  --label         the organ's label value (default 0: every nonzero voxel)\n"
           "  --min-stenosis  smallest diameter stenosis reported, percent (default 20)\n"
           "  --reference-window-mm  length of each reference segment (default: twice the\n"
           "                  path's median diameter, at least 5 mm)\n"
           "  --reference-s   two arc lengths (mm) picked as references instead: the narrowest\n"
           "                  point between them is graded against their mean diameter\n"
           "  --smoothing-mm  Gaussian smoothing (sigma, mm) of each sampled plane before its 0.5\n"
           "                  level is taken (default: half the largest voxel spacing, which\n"
           "                  follows the boundary the voxels sample rather than their\n"
           "                  staircase; 0 = the bare interpolated level)\n"
           "  -o, --out       OUT.json (length_mm, samples, stenoses) or OUT.csv (one row per\n"
           "                  sample)\n"
           "Prints one JSON line: {\"output\", \"length_mm\", \"samples\", \"stenoses\",\n"
           "\"seconds\"}. Exit 2 with the reason on stderr for bad arguments, an unreadable mask\n"
           "or path, or a path that does not lie in the mask's object.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const CliArgs a(args,
                    {"path", "step-mm", "label", "min-stenosis", "reference-window-mm",
                     "reference-s", "smoothing-mm", "out"},
                    {}, {{"-o", "out"}});
    a.requirePositional(1, 1, "one mask volume (file or DICOM folder)");
    const std::string in = a.positional()[0];
    const std::string pathFile = a.required("path");
    const std::string out = a.required("out");
    const std::string ext = CliArgs::lowerExtension(out);
    if (ext != ".json" && ext != ".csv")
      throw Error("cannot tell the profile's format from '" + out + "': use .json or .csv");
    measure::ProfileOptions o;
    o.stepMm = a.number("step-mm", o.stepMm);
    if (!(o.stepMm >= 0.05 && o.stepMm <= 100)) throw Error("--step-mm must be 0.05 to 100 mm");
    const std::int64_t label = a.integer("label", 0);
    if (label < 0 || label > 65535) throw Error("--label must be 0 to 65535");
    o.stenosis.minStenosisPercent = a.number("min-stenosis", o.stenosis.minStenosisPercent);
    if (!(o.stenosis.minStenosisPercent > 0 && o.stenosis.minStenosisPercent < 100))
      throw Error("--min-stenosis must be greater than 0 and less than 100 percent");
    o.stenosis.referenceWindowMm = a.number("reference-window-mm", 0);
    if (a.has("reference-window-mm") &&
        !(o.stenosis.referenceWindowMm >= 1 && o.stenosis.referenceWindowMm <= 1000))
      throw Error("--reference-window-mm must be 1 to 1000 mm");
    if (a.has("smoothing-mm")) {
      o.section.smoothingMm = a.number("smoothing-mm", 0);
      if (!(o.section.smoothingMm >= 0 && o.section.smoothingMm <= 10))
        throw Error("--smoothing-mm must be 0 to 10 mm");
    }
    if (a.has("reference-s")) {
      const std::vector<std::string> parts = splitPair(a.required("reference-s"));
      const double s0 = CliArgs::parseNumber(parts[0], "--reference-s");
      const double s1 = CliArgs::parseNumber(parts[1], "--reference-s");
      if (!(s0 >= 0 && s1 > s0))
        throw Error("--reference-s needs two arc lengths A < B, both >= 0");
      o.stenosis.referenceS = {s0, s1};
    }

    // The path first: a missing or malformed PATH.json fails before a large mask is read.
    checkOutputsAgainstInputs({out}, {pathFile});
    const PathData path = path::readPathJson(pathFile);
    ctx.progress.setMessage("reading " + in);
    const Volume mask = readInputVolume(ctx, in, ctx.progress.range(0, 0.2), {out}, {pathFile});
    ctx.progress.setMessage("preparing the lumen");
    // The lumen the path was computed in (the one preparation, Centerline.h), so the planes
    // cut the object the path runs through.
    const Volume lumen =
        path::prepareLumen(measure::selectLabel(mask, static_cast<int>(label)),
                           {path.fillCavities, path.closeMm}, ctx.progress.range(0.2, 0.35));
    ctx.progress.setMessage("measuring cross-sections");
    if (o.stenosis.referenceS.second > path.lengthMm() + 1e-6)
      throw Error("--reference-s reaches beyond the path's length (" +
                  std::to_string(path.lengthMm()) + " mm)");
    const measure::LumenProfile profile =
        measure::computeProfile(lumen, path.pointsMm, o, ctx.progress.range(0.35, 0.98));
    const std::string text =
        ext == ".csv" ? measure::profileToCsv(profile) : measure::profileToJson(profile);
    writeFileAtomically(out, text);
    ctx.progress.setFraction(1);

    QJsonObject j;
    j["output"] = QString::fromStdString(out);
    j["length_mm"] = profile.lengthMm;
    j["samples"] = static_cast<double>(profile.samples.size());
    j["stenoses"] = static_cast<double>(profile.stenoses.size());
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }

 private:
  static std::vector<std::string> splitPair(const std::string& text) {
    const auto comma = text.find(',');
    if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
      throw Error("--reference-s needs two arc lengths A,B (mm)");
    return {text.substr(0, comma), text.substr(comma + 1)};
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeProfileCommand() { return std::make_unique<ProfileCommand>(); }

}  // namespace viren
