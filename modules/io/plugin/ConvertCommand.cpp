#include <filesystem>
#include <ostream>

#include "IoCommands.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Progress.h"
#include "viren/core/VolumeIO.h"

namespace viren {
namespace {
class ConvertCommand : public CliCommand {
 public:
  std::string name() const override { return "convert"; }
  std::string summary() const override { return "convert a volume between formats"; }
  std::string usage() const override {
    return "usage: viren-cli convert IN OUT\n"
           "IN: DICOM folder or file, .nii/.nii.gz, .nrrd/.nhdr, .mha/.mhd, .vti.\n"
           "OUT: the extension picks the format: .nrrd, .nhdr, .nii, .nii.gz, .mha, .mhd, .vti.\n"
           "Voxels and world geometry (origin, spacing, direction) are kept.\n";
  }
  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    if (args.size() != 2) {
      ctx.err << usage();
      return kExitBadInput;
    }
    // Check the output format before spending time on reading.
    // writeVolume with an empty volume throws the registry's message listing the known
    // extensions, so the user sees the same text as for a failed write.
    if (!findWriter(ctx.modules.writers, args[1]))
      writeVolume(ctx.modules.writers, Volume(), args[1], ctx.progress.range());  // throws why
    // volumeOutputs: every file the output writes (a .nhdr and its data file) must differ from
    // the input's files, or the conversion would overwrite what it reads.
    const Volume v =
        readInputVolume(ctx, args[0], ctx.progress.range(0, 0.6), volumeOutputs(ctx, args[1]));
    writeVolume(ctx.modules.writers, v, args[1], ctx.progress.range(0.6, 1.0));
    ctx.err << "wrote " << args[1] << "\n";
    return kExitOk;
  }
};
}  // namespace

std::unique_ptr<CliCommand> makeConvertCommand() { return std::make_unique<ConvertCommand>(); }

}  // namespace viren
