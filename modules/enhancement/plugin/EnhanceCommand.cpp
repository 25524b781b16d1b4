#include <iomanip>
#include <ostream>
#include <sstream>

#include "EnhancementModule.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Progress.h"
#include "viren/core/VolumeIO.h"
#include "viren/enhance/Filters.h"

namespace viren {
namespace {

// Default stream formatting: "1", "0.5", "1000", as a user would type the values.
std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// The text of `viren-cli enhance --list`: every filter with its parameters, defaults and ranges.
/// Generated from filterSpecs(), the same table the GUI builds its controls from, so the CLI
/// help cannot fall out of step with the filters.
std::string filterList() {
  std::ostringstream os;
  for (const auto& f : enhance::filterSpecs()) {
    os << f.name << " (" << (f.perSlice ? "per slice" : "3D") << "): " << f.help << "\n";
    for (const auto& p : f.params) {
      std::string range = number(p.min) + ".." + number(p.max);
      if (!p.unit.empty()) range += " " + p.unit;
      if (p.kind == enhance::ParamKind::Integer) range += ", integer";
      if (p.kind == enhance::ParamKind::OddInteger) range += ", odd integer";
      os << "    " << std::left << std::setw(22) << (p.name + "=" + number(p.value)) << " ["
         << range << "] " << p.help << "\n";
    }
  }
  return os.str();
}

class EnhanceCommand : public CliCommand {
 public:
  std::string name() const override { return "enhance"; }
  std::string summary() const override {
    return "filter a volume (median, Gaussian, bilateral, non-local means, CLAHE, diffusion)";
  }
  std::string usage() const override {
    return "usage: viren-cli enhance IN --filter NAME[:PARAM=VALUE,...] [--filter ...] -o OUT\n"
           "       viren-cli enhance --list\n"
           "Applies the filters in the order given and writes the result (same geometry and\n"
           "voxel type as IN; integer volumes are rounded back to integers). IN: DICOM folder or\n"
           "file, .nii/.nii.gz, .nrrd/.nhdr, .mha/.mhd, .vti; OUT's extension picks the format.\n"
           "Parameters left out take their defaults; --list shows filters, defaults and ranges.\n"
           "Example: viren-cli enhance ct.nrrd --filter median:radius=1 --filter "
           "gaussian3d:sigma_mm=0.8 -o smooth.nrrd\n"
           "Exit 0, or 2 with the reason on stderr for bad input, filters or parameters.\n";
  }
  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    CliArgs a(args, {"filter", "out"}, {"list"}, {{"-o", "out"}, {"-f", "filter"}});
    if (a.flag("list")) {
      ctx.out << filterList();
      return kExitOk;
    }
    a.requirePositional(1, 1, "one input volume (a file or a DICOM folder); see --help");
    const std::vector<std::string> texts = a.values("filter");
    if (texts.empty()) throw Error("no --filter given (viren-cli enhance --list shows them)");
    // Validate everything before spending time on reading.
    std::vector<enhance::FilterStep> steps;
    for (const auto& t : texts) steps.push_back(enhance::parseFilterStep(t));
    const std::string out = a.required("out");
    if (!findWriter(ctx.modules.writers, out))
      throw IoError("cannot tell the output format from " + out);

    ctx.progress.setMessage("reading " + a.positional()[0]);
    // volumeOutputs: a .nhdr output also writes its data file; neither may be a file the input
    // is read from.
    const Volume in = readInputVolume(ctx, a.positional()[0], ctx.progress.range(0, 0.2),
                                      volumeOutputs(ctx, out));
    std::string description;
    for (const auto& s : steps)
      description += (description.empty() ? "" : "; ") + enhance::describeStep(s);
    ctx.err << "enhance: " << description << "\n";
    Volume result = enhance::applyFilters(in, steps, ctx.progress.range(0.2, 0.9));
    // Recorded in the output's metadata (NRRD writes it as a key/value pair), so the file says how
    // it was made.
    result.metadata().extra["enhancement"] = description;
    ctx.progress.setMessage("writing " + out);
    writeVolume(ctx.modules.writers, result, out, ctx.progress.range(0.9, 1.0));
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeEnhanceCommand() { return std::make_unique<EnhanceCommand>(); }

}  // namespace viren
