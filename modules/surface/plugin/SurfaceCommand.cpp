/// \file SurfaceCommand.cpp
/// `viren-cli surface`: the organ's surface mesh from a mask file (Surface.h's extractSurface,
/// world LPS mm) written as STL, OBJ, PLY or VTP. The arguments, the JSON line and the exit codes
/// are a contract (tests/unit/cli/test_surface_cli.cpp).

#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <ostream>

#include "SurfaceModule.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/Progress.h"
#include "viren/core/VolumeIO.h"
#include "viren/surface/Surface.h"

namespace viren {

// Checked before any work, by both the CLI and the GUI dialog: a wrong extension or a missing
// folder should fail at once, not after minutes of mesh extraction.
void requireMeshOutput(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string ext = CliArgs::lowerExtension(path);
  if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".vtp")
    throw Error("cannot tell the mesh format of '" + path +
                "' from its extension: use .stl, .obj, .ply or .vtp");
  const std::filesystem::path parent = p.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw IoError("cannot write '" + path + "': no such folder " + parent.string());
}

namespace {

class SurfaceCommand : public CliCommand {
 public:
  std::string name() const override { return "surface"; }
  std::string summary() const override {
    return "surface mesh of a mask (STL, OBJ, PLY, VTP) with its area and volume";
  }
  std::string usage() const override {
    return "usage: viren-cli surface MASK [--label N] [--reduction N] [--smooth ITER]\n"
           "                         [--pass-band F] [--decimate F] -o MESH\n"
           "The surface of the object of MASK (any readable volume: a label map, a 0/1 mask)\n"
           "by flying edges at the half level, in world LPS mm (the mask's origin, spacing and\n"
           "direction), with consistent outward normals.\n"
           "  --label       the voxel value of the organ (default 0: every nonzero voxel)\n"
           "  --reduction   1 (default) = full resolution; N = box average of N x N x N voxels\n"
           "                first (1 to 16)\n"
           "  --smooth      windowed-sinc smoothing iterations (default 15; 0 = off; up to 500)\n"
           "  --pass-band   windowed-sinc pass band, smaller = smoother (default 0.1; > 0 to 2)\n"
           "  --decimate    fraction of the triangles to remove by quadric decimation\n"
           "                (default 0; 0 to 0.95)\n"
           "  -o, --out     MESH.stl (binary), .obj, .ply (binary) or .vtp: the extension picks\n"
           "                the format\n"
           "Prints one JSON line: {\"output\", \"triangles\", \"points\", \"area_mm2\",\n"
           "\"volume_ml\" (enclosed by the surface), \"seconds\" (reading, extraction and\n"
           "writing)}. Exit 2 with the reason on stderr for bad arguments, an unreadable mask,\n"
           "a mask without object voxels or without the label.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const auto t0 = std::chrono::steady_clock::now();
    // The ranges below repeat extractSurface's own checks so that the message names the option
    // the user typed (--smooth rather than "smoothing iterations").
    const CliArgs a(args, {"label", "reduction", "smooth", "pass-band", "decimate", "out"}, {},
                    {{"-o", "out"}});
    a.requirePositional(1, 1, "one mask volume (file or DICOM folder)");
    const std::string in = a.positional()[0];
    surface::SurfaceOptions o;
    // Labels of a label map are at most 16-bit; 0 means every nonzero voxel.
    const std::int64_t label = a.integer("label", 0);
    if (label < 0 || label > 65535) throw Error("--label must be 0 to 65535");
    o.label = static_cast<int>(label);
    const std::int64_t reduction = a.integer("reduction", o.reduction);
    if (reduction < 1 || reduction > 16) throw Error("--reduction must be 1 to 16");
    o.reduction = static_cast<int>(reduction);
    const std::int64_t smooth = a.integer("smooth", o.smoothingIterations);
    if (smooth < 0 || smooth > 500) throw Error("--smooth must be 0 to 500 iterations");
    o.smoothingIterations = static_cast<int>(smooth);
    o.passBand = a.number("pass-band", o.passBand);
    if (!(o.passBand > 0 && o.passBand <= 2))
      throw Error("--pass-band must be greater than 0 and at most 2");
    o.decimation = a.number("decimate", o.decimation);
    if (!(o.decimation >= 0 && o.decimation <= 0.95))
      throw Error("--decimate must be a fraction from 0 to 0.95");
    const std::string out = a.required("out");
    requireMeshOutput(out);

    ctx.progress.setMessage("reading " + in);
    // `{out}`: an output that is the input, or a file the input was read from (a DICOM slice,
    // a .nhdr's data file), is refused before it could be replaced.
    const Volume mask = readInputVolume(ctx, in, ctx.progress.range(0, 0.2), {out});
    ctx.progress.setMessage("extracting the surface");
    const surface::SurfaceResult r = surface::extractSurface(mask, o, ctx.progress.range(0.2, 0.9));
    ctx.progress.setMessage("writing " + out);
    surface::writeSurface(r.mesh, out);
    ctx.progress.setFraction(1);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // One JSON line on stdout for scripts (the format is a contract, see the file comment);
    // human messages go to stderr.
    QJsonObject j;
    j["output"] = QString::fromStdString(out);
    j["triangles"] = static_cast<double>(r.triangles);
    j["points"] = static_cast<double>(r.mesh->GetNumberOfPoints());
    j["area_mm2"] = r.areaMm2;
    j["volume_ml"] = r.volumeMl;
    j["seconds"] = seconds;
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeSurfaceCommand() { return std::make_unique<SurfaceCommand>(); }

}  // namespace viren
