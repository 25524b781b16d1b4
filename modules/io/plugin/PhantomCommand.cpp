#include <ostream>

#include "IoCommands.h"
#include "logic/Phantoms.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Progress.h"
#include "viren/core/VolumeIO.h"

namespace viren {
namespace {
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
           "Defaults: --size 128,128,96 --spacing 1,1,1.5 --noise 20 --seed 1.\n";
  }
  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    CliArgs a(args, {"out", "size", "spacing", "origin", "noise", "seed"}, {"oblique"},
              {{"-o", "out"}});
    a.requirePositional(1, 1, "one phantom kind (head, tube or colon)");
    PhantomOptions o;
    o.kind = a.positional()[0];
    if (a.has("size")) {
      const Vec3 s = CliArgs::parseVec3(a.required("size"), "--size");
      for (int i = 0; i < 3; ++i) o.dimensions[i] = static_cast<std::int64_t>(s[i]);
    }
    if (a.has("spacing")) o.spacing = CliArgs::parseVec3(a.required("spacing"), "--spacing");
    if (a.has("origin")) o.origin = CliArgs::parseVec3(a.required("origin"), "--origin");
    o.oblique = a.flag("oblique");
    o.noiseHu = a.number("noise", o.noiseHu);
    o.seed = static_cast<unsigned>(a.integer("seed", o.seed));
    const std::string out = a.required("out");
    if (!findWriter(ctx.modules.writers, out))
      throw IoError("cannot tell the output format from " + out);
    ctx.progress.setMessage("generating " + o.kind + " phantom");
    Volume v = makePhantom(o);
    writeVolume(ctx.modules.writers, v, out, ctx.progress.range(0.5, 1));
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};
}  // namespace

std::unique_ptr<CliCommand> makePhantomCommand() { return std::make_unique<PhantomCommand>(); }

}  // namespace viren
