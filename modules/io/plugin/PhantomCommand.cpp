#include <cmath>
#include <ostream>

#include "IoCommands.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Progress.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/HeaderGeometry.h"
#include "viren/io/Phantoms.h"

namespace viren {
namespace {

/// Largest phantom (voxels): 1 GiB of int16, plus the colon's float work grid.
constexpr double kMaxVoxels = 512.0 * 1024 * 1024;
/// The largest |origin| per axis the readers accept (checkAndCleanGeometry in HeaderGeometry.cpp).
constexpr double kReaderOriginLimitMm = 1e12;

class PhantomCommand : public CliCommand {
 public:
  std::string name() const override { return "phantom"; }
  std::string summary() const override { return "generate a synthetic CT phantom volume"; }
  std::string usage() const override {
    return "usage: viren-cli phantom KIND -o OUT [--size NX,NY,NZ] [--spacing SX,SY,SZ]\n"
           "                         [--origin X,Y,Z] [--oblique] [--noise HU] [--seed N]\n"
           "KIND: head (skull, sinuses, nasal airway), tube (curved air tube in tissue) or\n"
           "      colon (tortuous air-filled colon segment with haustral folds and two polyps,\n"
           "      closed at both ends, 40 HU wall in -100 HU fat; scaled to the grid).\n"
           "Writes an int16 HU volume centred on --origin (world LPS mm, default 0,0,0).\n"
           "Defaults: --size 128,128,96 --spacing 1,1,1.5 --noise 20 --seed 1.\n"
           "Limits: --size 2 to 2048 whole voxels per axis (at most 536870912 in all),\n"
           "--spacing 0.01 to 100 mm, --noise 0 to 1000 HU, --seed 0 to 4294967295, and an\n"
           "origin the readers accept (|x| <= 1e12 mm for the first voxel).\n";
  }
  // Every option is checked before the phantom is generated: a large colon phantom takes a
  // while, and a bad option should fail at once.
  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    CliArgs a(args, {"out", "size", "spacing", "origin", "noise", "seed"}, {"oblique"},
              {{"-o", "out"}});
    a.requirePositional(1, 1, "one phantom kind (head, tube or colon)");
    PhantomOptions o;
    o.kind = a.positional()[0];
    // The product is computed in double: three 2048s overflow nothing there, and the limit is
    // checked before anything is allocated.
    if (a.has("size")) {
      const auto s = CliArgs::parseSize(a.required("size"), "--size", 3, ',', 2, 2048);
      for (int i = 0; i < 3; ++i) o.dimensions[i] = s[static_cast<std::size_t>(i)];
      const double voxels = double(s[0]) * double(s[1]) * double(s[2]);
      if (voxels > kMaxVoxels)
        throw Error("--size " + a.required("size") + " is " + std::to_string(std::int64_t(voxels)) +
                    " voxels; a phantom has at most " + std::to_string(std::int64_t(kMaxVoxels)) +
                    " (e.g. 800,800,800)");
    }
    if (a.has("spacing")) {
      o.spacing = CliArgs::parseVec3(a.required("spacing"), "--spacing");
      for (double sp : o.spacing)
        if (!(sp >= 0.01 && sp <= 100))
          throw Error("--spacing " + a.required("spacing") +
                      ": each spacing must be 0.01 to 100 mm");
    }
    if (a.has("origin")) o.origin = CliArgs::parseVec3(a.required("origin"), "--origin");
    o.oblique = a.flag("oblique");
    o.noiseHu = a.number("noise", o.noiseHu);
    if (!(o.noiseHu >= 0 && o.noiseHu <= 1000))
      throw Error("--noise " + a.required("noise") + ": the noise must be 0 to 1000 HU");
    // PhantomOptions::seed is unsigned 32-bit (the mt19937 seed), hence the range.
    const std::int64_t seed = a.integer("seed", o.seed);
    if (seed < 0 || seed > 4294967295LL)
      throw Error("--seed " + a.required("seed") + ": the seed must be 0 to 4294967295");
    o.seed = static_cast<unsigned>(seed);
    // The readers' rules (checkAndCleanGeometry): a phantom that `info` would refuse is not
    // written. The origin readers see is voxel 0,0,0's, half the extent from --origin.
    ImageGeometry g = phantomGrid(o);
    for (int i = 0; i < 3; ++i)
      if (!(std::fabs(o.origin[i]) <= kReaderOriginLimitMm &&
            std::fabs(g.origin[i]) <= kReaderOriginLimitMm))
        throw Error("--origin " + a.value("origin", "0,0,0") +
                    " mm is outside the range readers accept (|x|, |y|, |z| <= 1e12 mm for the "
                    "volume's first voxel)");
    try {
      io::checkAndCleanGeometry(g, "the phantom's geometry", nullptr);
    } catch (const IoError& e) {
      throw Error(std::string(e.what()) + " (readers would refuse the file)");
    }
    const std::string out = a.required("out");
    // The output format is checked before generating, not only when writing.
    if (!findWriter(ctx.modules.writers, out))
      throw IoError("cannot tell the output format from " + out);
    ctx.progress.setMessage("generating " + o.kind + " phantom");
    // Generation reports no progress; writing takes the second half of the bar.
    Volume v = makePhantom(o);
    writeVolume(ctx.modules.writers, v, out, ctx.progress.range(0.5, 1));
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};
}  // namespace

std::unique_ptr<CliCommand> makePhantomCommand() { return std::make_unique<PhantomCommand>(); }

}  // namespace viren
