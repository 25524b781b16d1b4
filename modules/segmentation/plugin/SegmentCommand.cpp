#include <QJsonDocument>
#include <QJsonObject>
#include <cctype>
#include <cstdio>
#include <ostream>

#include "SegmentationModule.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/Progress.h"
#include "viren/core/VolumeIO.h"
#include "viren/seg/LabelMapIO.h"
#include "viren/seg/Morphology.h"
#include "viren/seg/RegionGrower.h"
#include "viren/seg/SegmentParameters.h"
#include "viren/seg/SegmentPresets.h"

namespace viren {
namespace {

// Case-insensitive on the path only: `ext` is given in lower case.
bool endsWith(const std::string& path, const std::string& ext) {
  if (path.size() < ext.size()) return false;
  for (std::size_t i = 0; i < ext.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + i])) != ext[i])
      return false;
  return true;
}

/// The extensions saveLabelMap writes (NRRD with Slicer's segmentation keys, NIfTI).
bool isLabelMapPath(const std::string& p) {
  return endsWith(p, ".nrrd") || endsWith(p, ".nhdr") || endsWith(p, ".nii") ||
         endsWith(p, ".nii.gz");
}

/// "air|lung-airway|cta", from the table the pane lists.
std::string presetChoices() {
  std::string c;
  for (const seg::ThresholdPreset& p : seg::thresholdPresets())
    c += (c.empty() ? "" : "|") + std::string(p.id);
  return c;
}

/// One usage line per preset: id, range and the pane's name.
std::string presetLines() {
  std::string lines;
  for (const seg::ThresholdPreset& p : seg::thresholdPresets()) {
    char line[160];
    std::snprintf(line, sizeof line, "                      %-12s %g..%g HU (%s)\n", p.id, p.lower,
                  p.upper, p.name);
    lines += line;
  }
  return lines;
}

class SegmentCommand : public CliCommand {
 public:
  std::string name() const override { return "segment"; }
  std::string summary() const override {
    return "grow a region from seed points and write it as a mask";
  }
  std::string usage() const override {
    return "usage: viren-cli segment IN --seed X,Y,Z [--seed X,Y,Z ...] --lower L --upper U\n"
           "                         [--connectivity 6|26] [--fill-holes] [--max-distance MM]\n"
           "                         [--name NAME] -o MASK\n"
           "       viren-cli segment IN --seed X,Y,Z --preset " +
           presetChoices() +
           " [--lower L] [--upper U]\n"
           "                         [...] -o MASK\n"
           "       viren-cli segment IN --seed X,Y,Z --auto [--multiplier 2.5] [--iterations 4]\n"
           "                         [--radius 1] [...] -o MASK\n"
           "Region growing from seeds in world coordinates (LPS mm, as `info` reports them):\n"
           "voxels connected to a seed through values in [L, U] (inclusive, HU for CT).\n"
           "  --preset          the task's range (the Segmentation pane's presets); --lower or\n"
           "                    --upper given as well replaces that limit:\n" +
           presetLines() +
           "  --auto            confidence connected: the range is mean +- multiplier * stddev\n"
           "                    of the region (first of the (2*radius+1)^3 voxels around the\n"
           "                    seeds), re-estimated --iterations times; --lower/--upper unused\n"
           "  --connectivity    6 (faces, default) or 26 (faces, edges, corners)\n"
           "  --max-distance    leak guard: only voxels within MM (straight-line distance) of\n"
           "                    a seed can join\n"
           "  --fill-holes      fill enclosed cavities of the result\n"
           "  --name            segment name stored in the mask (default Segment_1)\n"
           "MASK: uint8 0/1 volume in the input's geometry. .seg.nrrd/.nrrd/.nhdr carry 3D\n"
           "Slicer's segmentation keys; .nii/.nii.gz voxels only; other writable extensions\n"
           "(.mha, .vti) store the plain mask.\n"
           "Prints one JSON line: {\"voxels\": N, \"volume_ml\": V, \"lower\": L, \"upper\": U, "
           "...}.\n"
           "Exit 2 with the reason on stderr for a seed outside the volume or outside the\n"
           "range, and for bad arguments.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const CliArgs a(args,
                    {"seed", "lower", "upper", "connectivity", "max-distance", "out", "multiplier",
                     "iterations", "radius", "name", "preset"},
                    {"fill-holes", "auto"}, {{"-o", "out"}});
    a.requirePositional(1, 1, "one input volume (file or DICOM folder)");
    const std::string in = a.positional()[0];
    const std::string out = a.required("out");
    // Checked before the input is read, so a wrong extension does not cost a read and a grow.
    if (!isLabelMapPath(out) && !findWriter(ctx.modules.writers, out))
      throw IoError("cannot tell the output format from '" + out +
                    "': use .seg.nrrd, .nrrd, .nii.gz, .nii, .mha or .vti");

    std::vector<Vec3> seeds;
    // Seeds are world LPS mm, as `info` and the workstation's status bar report positions, so a
    // point can be copied from either; the grower resolves each to its nearest voxel.
    for (const std::string& s : a.values("seed")) seeds.push_back(CliArgs::parseVec3(s, "--seed"));
    if (seeds.empty()) throw Error("at least one --seed X,Y,Z (world LPS mm) is needed");
    const auto connectivity = a.integer("connectivity", 6);
    if (connectivity != 6 && connectivity != 26)
      throw Error("--connectivity must be 6 or 26, not " + a.required("connectivity"));
    const double maxDistance = a.number("max-distance", seg::kMaxDistanceMm.defaultValue);
    seg::kMaxDistanceMm.check(maxDistance, "--max-distance");
    const bool automatic = a.flag("auto");
    // Options of the other mode are refused rather than ignored, so a script cannot believe it set
    // a range that was never used.
    if (automatic && (a.has("lower") || a.has("upper") || a.has("preset")))
      throw Error("--auto computes the range itself: leave out --preset, --lower and --upper");
    if (!automatic && (a.has("multiplier") || a.has("iterations") || a.has("radius")))
      throw Error("--multiplier, --iterations and --radius belong to --auto");
    const seg::ThresholdPreset* preset = nullptr;
    if (a.has("preset")) {
      preset = seg::presetById(a.required("preset"));
      if (!preset)
        throw Error("unknown --preset '" + a.required("preset") +
                    "' (have: " + seg::presetIdList() + ")");
    }
    double lower = 0, upper = 0;
    if (!automatic) {
      // A preset's limits are defaults: --lower or --upper replaces the one given.
      lower = preset ? a.number("lower", preset->lower) : a.requiredNumber("lower");
      seg::kLower.check(lower, "--lower");
      upper = preset ? a.number("upper", preset->upper) : a.requiredNumber("upper");
      seg::kUpper.check(upper, "--upper");
    }
    // Limits and defaults from the same table the pane's spin boxes use (SegmentParameters.h).
    const double multiplier = a.number("multiplier", seg::kMultiplier.defaultValue);
    seg::kMultiplier.check(multiplier, "--multiplier");
    const auto iterations =
        a.integer("iterations", static_cast<std::int64_t>(seg::kIterations.defaultValue));
    const auto radius =
        a.integer("radius", static_cast<std::int64_t>(seg::kSeedRadius.defaultValue));
    seg::kIterations.check(static_cast<double>(iterations), "--iterations");
    seg::kSeedRadius.check(static_cast<double>(radius), "--radius");

    // volumeOutputs: reading refuses an input that the output would overwrite.
    const Volume image =
        readInputVolume(ctx, in, ctx.progress.range(0, 0.3), volumeOutputs(ctx, out));
    Volume mask;
    if (automatic) {
      seg::ConfidenceResult r = seg::growConfidenceConnected(
          image, seeds, multiplier, static_cast<int>(iterations), static_cast<int>(radius),
          static_cast<int>(connectivity), maxDistance, ctx.progress.range(0.3, 0.85));
      mask = std::move(r.mask);
      lower = r.lower;
      upper = r.upper;
      // The confidence grower has no fill option of its own; the default 6-connected background is
      // the same filling the threshold grower does.
      if (a.flag("fill-holes")) mask = seg::fillHoles(mask);
    } else {
      seg::GrowOptions o;
      o.lower = lower;
      o.upper = upper;
      o.connectivity = static_cast<int>(connectivity);
      o.maxDistanceMm = maxDistance;
      o.fillHoles = a.flag("fill-holes");
      mask = seg::growConnectedThreshold(image, seeds, o, ctx.progress.range(0.3, 0.85));
    }
    // The mask inherits the image's metadata; it is not a CT any more, so the modality goes.
    mask.metadata().modality.clear();
    mask.metadata().seriesDescription = "segmentation of " + in;

    if (isLabelMapPath(out)) {
      // The grown region is label 1 of a one-segment label map.
      const seg::LabelInfo info{1, a.value("name", "Segment_1"), seg::defaultLabelColor(1)};
      seg::saveLabelMap(mask, {info}, out, ctx.progress.range(0.85, 1));
    } else {
      writeVolume(ctx.modules.writers, mask, out, ctx.progress.range(0.85, 1));
    }

    QJsonObject j;
    // The range actually used is reported (for --auto the last pass's), so a script can reuse it
    // with the threshold mode.
    j["voxels"] = static_cast<double>(seg::countVoxels(mask));
    j["volume_ml"] = seg::volumeMl(mask);
    j["lower"] = lower;
    j["upper"] = upper;
    j["connectivity"] = static_cast<double>(connectivity);
    j["mode"] = automatic ? "confidence" : "threshold";
    if (preset) j["preset"] = preset->id;
    j["output"] = QString::fromStdString(out);
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeSegmentCommand() { return std::make_unique<SegmentCommand>(); }

}  // namespace viren
