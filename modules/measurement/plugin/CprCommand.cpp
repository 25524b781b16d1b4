/// \file CprCommand.cpp
/// `viren-cli cpr`: curved planar reformation of a volume along a path (Cpr.h), written as a 2D
/// NRRD of the volume's values or as a windowed PNG. The arguments and exit codes are a
/// contract (issue 13; tests/unit/cli/test_profile_cli.cpp).

#include <QBuffer>
#include <QImage>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>

#include "MeasurementModule.h"
#include "WindowedImage.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/PathItem.h"
#include "viren/core/VolumeIO.h"
#include "viren/measure/Cpr.h"
#include "viren/path/CenterlineParameters.h"

namespace viren {

namespace {

/// The CPR as an 8-bit grey PNG through the window (width, level), with the slice views'
/// mapping (WindowedImage.h); rows top to bottom = the path from its start.
void writeWindowedPng(const measure::CprImage& img, double width, double level,
                      const std::string& file) {
  const QImage q = windowedImage(img.values, img.columns, img.rows, WindowLevel{width, level});
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (q.isNull() || !q.save(&buffer, "PNG"))
    throw IoError("cannot encode the reformatted image as PNG");
  writeFileAtomically(file,
                      std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())));
}

class CprCommand : public CliCommand {
 public:
  std::string name() const override { return "cpr"; }
  std::string summary() const override {
    return "curved planar reformation along a path (straightened or stretched; NRRD, PNG)";
  }
  std::string usage() const override {
    return "usage: viren-cli cpr VOLUME --path PATH.json [--mode straightened|stretched]\n"
           "                     [--angle DEG] [--width-mm W] [--spacing-mm S]\n"
           "                     -o OUT.nrrd | -o OUT.png [--window W --level L]\n"
           "One 2D image of VOLUME's values along the path (trilinear interpolation): rows\n"
           "along the path from its start, columns across it.\n"
           "  --mode        straightened (default): the path is the centre column, rows at true\n"
           "                arc length, the row's line along the path frame's normal (rotation-\n"
           "                minimising frames); stretched: lines along one fixed direction\n"
           "                across the path, the curve keeps its shape and lengths\n"
           "  --angle       rotation of the sampling direction about the path (degrees,\n"
           "                default 0)\n"
           "  --width-mm    extent across the path (default 60 mm; stretched: beyond the\n"
           "                path's own span)\n"
           "  --spacing-mm  pixel size along and across (default: the volume's smallest\n"
           "                spacing)\n"
           "  -o, --out     OUT.nrrd (float values, spacing in the header) or OUT.png (8-bit\n"
           "                grey through --window and --level; default: the image's range)\n"
           "Prints one JSON line: {\"output\", \"columns\", \"rows\", \"spacing_mm\", \"mode\",\n"
           "\"seconds\"}. Exit 2 with the reason on stderr for bad arguments or an unreadable\n"
           "volume or path.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const CliArgs a(args,
                    {"path", "mode", "angle", "width-mm", "spacing-mm", "window", "level", "out"},
                    {}, {{"-o", "out"}});
    a.requirePositional(1, 1, "one volume (file or DICOM folder)");
    const std::string in = a.positional()[0];
    const std::string pathFile = a.required("path");
    const std::string out = a.required("out");
    const std::string ext = CliArgs::lowerExtension(out);
    if (ext != ".nrrd" && ext != ".png")
      throw Error("cannot tell the image format of '" + out + "': use .nrrd or .png");
    measure::CprOptions o;
    o.mode = measure::parseCprMode(a.value("mode", "straightened"));
    o.angleDeg = a.number("angle", 0);
    if (!(std::abs(o.angleDeg) <= 360)) throw Error("--angle must be -360 to 360 degrees");
    o.widthMm = a.number("width-mm", o.widthMm);
    if (!(o.widthMm >= 1 && o.widthMm <= 1000)) throw Error("--width-mm must be 1 to 1000 mm");
    if (a.has("spacing-mm")) {
      o.spacingMm = a.number("spacing-mm", 0);
      if (!(o.spacingMm >= 0.01 && o.spacingMm <= 20))
        throw Error("--spacing-mm must be 0.01 to 20 mm");
    }
    if ((a.has("window") || a.has("level")) && ext != ".png")
      throw Error("--window and --level apply to a PNG output only");
    const double window = a.number("window", 0);
    if (a.has("window") && !(window > 0)) throw Error("--window must be positive");

    checkOutputsAgainstInputs({out}, {pathFile});
    const PathData path = path::readPathJson(pathFile);
    ctx.progress.setMessage("reading " + in);
    const Volume volume = readInputVolume(ctx, in, ctx.progress.range(0, 0.3), {out}, {pathFile});
    ctx.progress.setMessage("reformatting along the path");
    const measure::CprImage img =
        measure::curvedPlanarReformation(volume, path.pointsMm, o, ctx.progress.range(0.3, 0.95));
    if (ext == ".nrrd") {
      measure::writeCprNrrd(img, out);
    } else {
      double w = window, l = a.number("level", 0);
      if (!a.has("window") || !a.has("level")) {
        // The image's own range for what was not given.
        const auto [lo, hi] = std::minmax_element(img.values.begin(), img.values.end());
        if (!a.has("window")) w = std::max(1e-6, double(*hi) - double(*lo));
        if (!a.has("level")) l = (double(*hi) + double(*lo)) / 2;
      }
      writeWindowedPng(img, w, l, out);
    }
    ctx.progress.setFraction(1);

    QJsonObject j;
    j["output"] = QString::fromStdString(out);
    j["columns"] = img.columns;
    j["rows"] = img.rows;
    j["spacing_mm"] = img.spacingMm;
    j["mode"] = measure::cprModeName(img.mode);
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeCprCommand() { return std::make_unique<CprCommand>(); }

}  // namespace viren
