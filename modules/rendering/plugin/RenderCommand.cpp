#include <QJsonDocument>
#include <QJsonObject>
#include <ostream>

#include "RenderingModule.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/PathItem.h"
#include "viren/core/VolumeIO.h"
#include "viren/nav/PathFrames.h"
#include "viren/path/CenterlineParameters.h"
#include "viren/render/EndoscopicRenderer.h"
#include "viren/render/FlyThrough.h"

namespace viren {
namespace {

// Shared by both commands (declared here, defined below the first user) so --fov, --size and
// --preset mean the same in render and flythrough.
void parseFrameOptions(const CliArgs& a, render::FrameOptions& o);
// --overlay (the arc length) and --marker X,Y,Z:LABEL..., the same in both commands.
render::FlyThroughOverlay parseOverlay(const CliArgs& a);

// One frame at one arc length: for scripted screenshots and for checking a GPU / Mesa setup
// without the GUI.
class RenderCommand : public CliCommand {
 public:
  std::string name() const override { return "render"; }
  std::string summary() const override {
    return "render the endoscopic view at a distance along a path (PNG)";
  }
  std::string usage() const override {
    return "usage: viren-cli render IN --path PATH.json --at S_MM [--fov DEG] [--size WxH]\n"
           "                         [--preset air|contrast] [--backward] [--overlay]\n"
           "                         [--marker X,Y,Z:LABEL]... -o FRAME.png\n"
           "Renders the endoscopic view (perspective GPU ray casting) of volume IN from the\n"
           "camera at arc length S_MM (mm from the first point) along the path's points_mm\n"
           "(viren-cli centerline), looking along the path (or back with --backward), its up\n"
           "transported without twist. --fov: vertical field of view, 30..140 degrees (default\n"
           "100); --size default 512x512; --preset: air (colon, airway; default) or contrast\n"
           "(aorta). --overlay draws the arc length (\"12.3 / 68.0 mm\"); each --marker rings\n"
           "the world point X,Y,Z (LPS mm) with LABEL where it is in view, and names it with\n"
           "its distance while within 30 mm (\"Finding LABEL 12.3 mm ahead\").\n"
           "Needs an OpenGL context (a display, e.g. Xvfb). Prints one JSON line\n"
           "{\"output\", \"width\", \"height\", \"at_mm\", \"fov_deg\", \"frame_seconds\"}.\n"
           "Exit 0, or 2 with the reason on stderr for bad input.\n";
  }
  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    // Value options, flags, then aliases: -o is the short form of --out.
    CliArgs a(args, {"path", "at", "fov", "size", "preset", "out", "marker"},
              {"backward", "overlay"}, {{"-o", "out"}});
    a.requirePositional(1, 1, "one input volume; see --help");
    render::FrameOptions o;
    parseFrameOptions(a, o);
    const render::FlyThroughOverlay overlay = parseOverlay(a);
    const double at = a.number("at", 0);
    // No default for --at: silently rendering at the path's start would hide a forgotten argument.
    if (!a.has("at")) throw Error("--at S_MM is required (arc length along the path)");
    const std::string out = a.required("out");
    // The path is read and checked before the volume, which is the slow part: a bad --at fails at
    // once instead of after reading a large study.
    const nav::PathFrames frames(path::readPathJson(a.required("path")).pointsMm);
    // The tolerance lets a script pass the length it read from the path's JSON (printed rounded)
    // without being refused by rounding.
    if (at < 0 || at > frames.length() + 1e-6)
      throw Error("--at " + std::to_string(at) + " mm is outside the path (0 to " +
                  std::to_string(frames.length()) + " mm)");
    ctx.progress.setMessage("reading " + a.positional()[0]);
    // The output and the PATH.json are passed so that an output that would overwrite the input
    // volume (or a file it was read from) or the path is refused, before reading and after.
    const Volume in = readInputVolume(ctx, a.positional()[0], ctx.progress.range(0, 0.5), {out},
                                      {a.required("path")});
    render::EndoscopicRenderer renderer(in);
    // --backward looks from s back towards the path's start (cameraAt's direction -1).
    const nav::Camera camera = frames.cameraAt(at, a.flag("backward") ? -1 : 1);
    render::Frame f = renderer.render(camera, o);
    if (!overlay.empty())
      render::drawOverlay(f, camera, o.fieldOfViewDeg, at, frames.length(), overlay);
    render::writePng(f, out);
    QJsonObject j;  // QJsonDocument: paths escaped, never a bare inf or nan
    j["output"] = QString::fromStdString(out);
    j["width"] = f.width;
    j["height"] = f.height;
    j["at_mm"] = at;
    j["fov_deg"] = o.fieldOfViewDeg;
    j["frame_seconds"] = renderer.lastSeconds();
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    return kExitOk;
  }
};

render::FlyThroughOverlay parseOverlay(const CliArgs& a) {
  render::FlyThroughOverlay ov;
  ov.arcLength = a.flag("overlay");
  for (const std::string& m : a.values("marker")) {
    const auto colon = m.find(':');
    if (colon == std::string::npos || colon + 1 == m.size())
      throw Error("--marker wants X,Y,Z:LABEL (world LPS mm, then the label), not '" + m + "'");
    const Vec3 p = CliArgs::parseVec3(m.substr(0, colon), "--marker");
    ov.markers.push_back({nav::toGlm(p), m.substr(colon + 1)});
  }
  return ov;
}

void parseFrameOptions(const CliArgs& a, render::FrameOptions& o) {
  o.fieldOfViewDeg = a.number("fov", o.fieldOfViewDeg);
  // parseSize enforces the same 16 .. 8192 limits as EndoscopicRenderer::render, with a message
  // naming the option.
  if (a.has("size")) {  // WIDTHxHEIGHT, 16 to 8192 pixels per side
    const auto wh = CliArgs::parseSize(a.required("size"), "--size", 2, 'x', 16, 8192);
    o.width = static_cast<int>(wh[0]);
    o.height = static_cast<int>(wh[1]);
  }
  if (a.has("preset")) o.preset = render::parseLumenPreset(a.required("preset"));
  // Checked here, not only in the renderer, so the error names the CLI option.
  if (!(o.fieldOfViewDeg >= 30 && o.fieldOfViewDeg <= 140))
    throw Error("--fov must be 30 to 140 degrees");
}

class FlyThroughCommand : public CliCommand {
 public:
  std::string name() const override { return "flythrough"; }
  std::string summary() const override { return "write a fly-through video along a path"; }
  std::string usage() const override {
    return "usage: viren-cli flythrough IN --path PATH.json -o FLY.mp4 [--fps N] [--size WxH]\n"
           "                             [--fov DEG] [--speed MM_PER_S] [--preset air|contrast]\n"
           "                             [--backward] [--overlay] [--marker X,Y,Z:LABEL]...\n"
           "Renders the endoscopic view of IN along the path's points_mm (viren-cli centerline)\n"
           "at --speed mm/s (default 10), --fps frames per second (default 25): frame i at arc\n"
           "length i x speed / fps, to the path's end (from the end with --backward). .mp4\n"
           "(MPEG-4) or .avi (Motion JPEG); at most 100000 frames (a larger count is refused\n"
           "with the number it would be). --overlay and --marker draw into every frame as in\n"
           "viren-cli render. Progress on stderr; prints one JSON line\n"
           "{\"output\", \"frames\", \"fps\", \"path_mm\"}.\n"
           "Exit 0, or 2 with the reason on stderr for bad input.\n";
  }
  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    CliArgs a(args, {"path", "fps", "size", "fov", "speed", "preset", "out", "marker"},
              {"backward", "overlay"}, {{"-o", "out"}});
    a.requirePositional(1, 1, "one input volume; see --help");
    render::FlyThroughOptions o;
    parseFrameOptions(a, o.frame);
    o.fps = a.number("fps", o.fps);
    o.speedMmPerS = a.number("speed", o.speedMmPerS);
    o.direction = a.flag("backward") ? -1 : 1;
    o.overlay = parseOverlay(a);
    // The same limits as writeFlyThrough, reported with the option names before anything is read.
    if (!(o.fps >= 1 && o.fps <= 120)) throw Error("--fps must be 1 to 120");
    if (!(o.speedMmPerS > 0 && o.speedMmPerS <= 1000))
      throw Error("--speed must be in (0, 1000] mm/s");
    const std::string out = a.required("out");
    const nav::PathFrames frames(path::readPathJson(a.required("path")).pointsMm);
    // The frame count before anything is read or written: a tiny --speed asks for billions.
    const int count = render::flyThroughFrameCount(frames.length(), o);
    ctx.progress.setMessage("reading " + a.positional()[0]);
    // Only 10 % of the progress for the input: the rendering of the frames dominates.
    const Volume in = readInputVolume(ctx, a.positional()[0], ctx.progress.range(0, 0.1), {out},
                                      {a.required("path")});
    render::EndoscopicRenderer renderer(in);
    ctx.progress.setMessage("rendering " + std::to_string(count) + " frames");
    const int n = render::writeFlyThrough(renderer, frames, o, out, ctx.progress.range(0.1, 1.0));
    QJsonObject j;
    j["output"] = QString::fromStdString(out);
    j["frames"] = n;
    j["fps"] = o.fps;
    j["path_mm"] = frames.length();
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeRenderCommand() { return std::make_unique<RenderCommand>(); }
std::unique_ptr<CliCommand> makeFlyThroughCommand() {
  return std::make_unique<FlyThroughCommand>();
}

}  // namespace viren
