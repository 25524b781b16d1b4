/// \file MarkupsCommand.cpp
/// `viren-cli markups`: a 3D Slicer markups file (.mrk.json) as the table of its measurements
/// with their values (CSV), or written again as markups JSON in LPS (a round trip through the
/// workstation's reader and writer). The arguments, the JSON line and the exit codes are a
/// contract (tests/unit/cli/test_markups_cli.cpp).

#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <ostream>

#include "MeasurementModule.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/measure/Markups.h"
#include "viren/measure/MeasurementTable.h"

namespace viren {

namespace {

class MarkupsCommand : public CliCommand {
 public:
  std::string name() const override { return "markups"; }
  std::string summary() const override {
    return "table (CSV) of the measurements in a 3D Slicer markups file, or its re-export";
  }
  std::string usage() const override {
    return "usage: viren-cli markups IN.mrk.json -o OUT.csv|OUT.mrk.json\n"
           "Reads a 3D Slicer markups file (Fiducial, Line, Angle, Curve, ClosedCurve; LPS or\n"
           "RAS coordinates, converted to world LPS mm) and writes\n"
           "  OUT.csv       one row per measurement: name,kind,value,unit,x_mm,y_mm,z_mm\n"
           "                (ruler and curve lengths in mm, angles in degrees, contour areas in\n"
           "                mm2; the location is the point, the first point, the angle's vertex\n"
           "                or the contour's centroid); each fiducial point is one row\n"
           "  OUT.json      the measurements as markups JSON again, in LPS\n"
           "The output may not be the input.\n"
           "Prints one JSON line: {\"output\", \"measurements\" (how many)}. Exit 2 with the\n"
           "reason on stderr for bad arguments, a file that is not markups JSON, an unknown\n"
           "markup type, a non-finite coordinate or too few points for a markup's type.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const CliArgs a(args, {"out"}, {}, {{"-o", "out"}});
    a.requirePositional(1, 1, "one markups file (.mrk.json)");
    const std::string in = a.positional()[0];
    const std::string out = a.required("out");
    // Checked before any work: a wrong extension or a missing folder fails at once.
    const std::string ext = CliArgs::lowerExtension(out);
    const bool csv = ext == ".csv";
    if (!csv && ext != ".json")
      throw Error("cannot tell the output format of '" + out +
                  "' from its extension: use .csv or .mrk.json");
    const std::filesystem::path parent = std::filesystem::path(out).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent))
      throw IoError("cannot write '" + out + "': no such folder " + parent.string());
    // A re-export onto the file it reads would replace the user's only copy with our version.
    checkOutputsAgainstInputs({out}, {in});

    ctx.progress.setMessage("reading " + in);
    const std::vector<NamedMeasurement> m = measure::readMarkups(in);
    ctx.progress.setMessage("writing " + out);
    if (csv)
      writeFileAtomically(out, measure::measurementsCsv(m));
    else
      measure::writeMarkups(out, m);
    ctx.progress.setFraction(1);

    // One JSON line on stdout for scripts (the format is a contract, see the file comment);
    // human messages go to stderr.
    QJsonObject j;
    j["output"] = QString::fromStdString(out);
    j["measurements"] = static_cast<double>(m.size());
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeMarkupsCommand() { return std::make_unique<MarkupsCommand>(); }

}  // namespace viren
