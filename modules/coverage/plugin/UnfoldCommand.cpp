/// \file UnfoldCommand.cpp
/// `viren-cli unfold`: the unfolded views of the wall along a path (Unfold.h) as a PNG: the
/// cylindrical unfolding (virtual dissection) or the unfolded cube at one path position. The
/// arguments and exit codes are a contract (issue 16; tests/unit/cli/test_unfold_cli.cpp).

#include <QBuffer>
#include <QByteArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <chrono>
#include <cmath>
#include <ostream>

#include "CoverageModule.h"
#include "UnfoldPresenter.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/PathItem.h"
#include "viren/core/VolumeIO.h"
#include "viren/coverage/Coverage.h"
#include "viren/path/CenterlineParameters.h"

namespace viren {

namespace {

/// "WxH" as two positive integers.
std::pair<int, int> parseSize(const std::string& text) {
  const auto x = text.find('x');
  if (x == std::string::npos || text.find('x', x + 1) != std::string::npos)
    throw Error("--size needs WxH (two whole numbers of pixels, e.g. 360x400)");
  const double w = CliArgs::parseNumber(text.substr(0, x), "--size");
  const double h = CliArgs::parseNumber(text.substr(x + 1), "--size");
  if (w != std::floor(w) || h != std::floor(h) || w < 1 || h < 1 || w > 1e6 || h > 1e6)
    throw Error("--size needs WxH with whole positive numbers of pixels");
  return {static_cast<int>(w), static_cast<int>(h)};
}

class UnfoldCommand : public CliCommand {
 public:
  std::string name() const override { return "unfold"; }
  std::string summary() const override {
    return "unfolded view of the wall along a path (cylindrical virtual dissection or unfolded "
           "cube; PNG)";
  }
  std::string usage() const override {
    return "usage: viren-cli unfold VOLUME --path PATH.json [--mode cylindrical|cube]\n"
           "                        [--size WxH] [--preset air|contrast] [--at-mm S]\n"
           "                        [--max-ray-mm R] -o IMAGE.png\n"
           "Casts rays from the path to the wall of the lumen (the CT's value crossing the\n"
           "preset's wall level, as in the endoscopic view: air -600 HU, contrast 150 HU) and\n"
           "shades the wall as the endoscopic view does. The path's frames are the camera's\n"
           "rotation-minimising ones, so the image does not twist where the path turns.\n"
           "  --path        the path (viren-cli centerline, or the workstation's PATH.json)\n"
           "  --mode        cylindrical (default): rows along the path from its start (top) to\n"
           "                its end, columns around it (column c at 2 pi c / W from the path\n"
           "                frame's normal towards its binormal);\n"
           "                cube: six 90 degree views at --at-mm laid out as a cross:\n"
           "                up above front, then left, front, right, back in a row, down\n"
           "                below front (front looks along the path, up along the frame's\n"
           "                normal)\n"
           "  --size        cylindrical: W columns x H rows (default 360 x one row per 0.5 mm\n"
           "                of path); cube: 4N x 3N for faces of N pixels (default 512x384)\n"
           "  --preset      what fills the lumen: air (default; colon, airway) or contrast\n"
           "  --at-mm       the cube's arc length on the path, mm (default: the path's middle)\n"
           "  --max-ray-mm  rays that meet no wall within R mm stay black (default 60)\n"
           "  -o, --out     IMAGE.png (RGB)\n"
           "Prints one JSON line: {\"output\", \"mode\", \"width\", \"height\", \"length_mm\",\n"
           "\"wall_fraction\" (pixels that show the wall), \"at_mm\" (cube), \"seconds\"}.\n"
           "Exit 2 with the reason on stderr for bad arguments, an unreadable volume or path, or\n"
           "a path whose points lie outside the volume (another study's).\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const CliArgs a(args, {"path", "mode", "size", "preset", "at-mm", "max-ray-mm", "out"}, {},
                    {{"-o", "out"}});
    a.requirePositional(1, 1, "one volume (file or DICOM folder)");
    const std::string in = a.positional()[0];
    const std::string pathFile = a.required("path");
    const std::string out = a.required("out");
    if (CliArgs::lowerExtension(out) != ".png")
      throw Error("the unfolded view is written as PNG: '" + out + "' must end in .png");
    const std::string mode = a.value("mode", "cylindrical");
    if (mode != "cylindrical" && mode != "cube")
      throw Error("unknown --mode '" + mode + "' (use cylindrical or cube)");
    const bool cube = mode == "cube";
    coverage::UnfoldOptions o;
    o.preset = parseLumenPreset(a.value("preset", "air"));
    o.maxRayMm = a.number("max-ray-mm", o.maxRayMm);
    if (!(o.maxRayMm >= 1 && o.maxRayMm <= 1000)) throw Error("--max-ray-mm must be 1 to 1000 mm");
    if (a.has("at-mm") && !cube) throw Error("--at-mm applies to --mode cube only");
    int width = 0, height = 0;
    if (a.has("size")) {
      std::tie(width, height) = parseSize(a.required("size"));
      if (cube && (width % 4 != 0 || height % 3 != 0 || width / 4 != height / 3))
        throw Error("the cube's --size must be 4N x 3N (faces of N pixels), e.g. 512x384");
      if (cube && (width / 4 < 4 || width / 4 > 4096))
        throw Error("the cube's faces must be 4 to 4096 pixels (--size 16x12 to 16384x12288)");
      if (!cube && (width < 4 || width > 8192 || height < 2 || height > 32768))
        throw Error("--size must be 4 to 8192 columns by 2 to 32768 rows");
    }

    // The path first: a missing or malformed PATH.json fails before a large volume is read.
    checkOutputsAgainstInputs({out}, {pathFile});
    const PathData path = path::readPathJson(pathFile);
    const nav::PathFrames frames(path.pointsMm);
    double atMm = frames.length() / 2;
    if (cube && a.has("at-mm")) {
      atMm = a.number("at-mm", atMm);
      if (!(atMm >= 0 && atMm <= frames.length()))
        throw Error("--at-mm must lie on the path: 0 to " + std::to_string(frames.length()) +
                    " mm");
    }
    if (!cube && height == 0) {
      width = 360;
      height = std::clamp(static_cast<int>(std::lround(frames.length() / 0.5)) + 1, 2, 32768);
    }
    ctx.progress.setMessage("reading " + in);
    const Volume volume = readInputVolume(ctx, in, ctx.progress.range(0, 0.3), {out}, {pathFile});
    coverage::requirePathInside(volume, path.pointsMm, false);
    ctx.progress.setMessage(cube ? "casting the cube's faces" : "unfolding along the path");
    const coverage::UnfoldImage img =
        cube ? coverage::unfoldCube(volume, frames, atMm, width > 0 ? width / 4 : 128, o,
                                    ctx.progress.range(0.3, 0.95))
             : coverage::unfoldCylindrical(volume, frames, width, height, o,
                                           ctx.progress.range(0.3, 0.95));
    QByteArray png;
    QBuffer buffer(&png);
    buffer.open(QIODevice::WriteOnly);
    if (!unfoldQImage(img).save(&buffer, "PNG"))
      throw IoError("cannot encode the unfolded view as PNG");
    writeFileAtomically(out,
                        std::string_view(png.constData(), static_cast<std::size_t>(png.size())));
    ctx.progress.setFraction(1);

    QJsonObject j;
    j["output"] = QString::fromStdString(out);
    j["mode"] = QString::fromStdString(mode);
    j["width"] = img.width;
    j["height"] = img.height;
    j["length_mm"] = frames.length();
    j["wall_fraction"] = img.hitFraction();
    if (cube) j["at_mm"] = atMm;
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeUnfoldCommand() { return std::make_unique<UnfoldCommand>(); }

}  // namespace viren
