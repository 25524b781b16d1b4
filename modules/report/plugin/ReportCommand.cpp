/// \file ReportCommand.cpp
/// `viren-cli report SESSION.viren [--anonymize] [--impression TEXT] -o OUT`: the reading's
/// report from a session, as PDF, self-contained HTML or DICOM Encapsulated PDF (with the key
/// images as Secondary Capture beside it). The arguments and exit codes are a contract (issue 14;
/// tests/unit/cli/test_report_cli.cpp).

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <chrono>
#include <ostream>

#include "ReportExport.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Session.h"
#include "viren/core/Study.h"
#include "viren/report/Report.h"

namespace viren {

namespace {

class ReportCommand : public CliCommand {
 public:
  std::string name() const override { return "report"; }
  std::string summary() const override {
    return "the reading's report from a session: PDF, HTML or DICOM (Encapsulated PDF)";
  }
  std::string usage() const override {
    return "usage: viren-cli report SESSION.viren [--anonymize] [--impression TEXT]\n"
           "                        -o OUT.pdf|OUT.html|OUT.dcm\n"
           "Writes the report of a session: the patient and study (from the volume's DICOM\n"
           "attributes where present), the procedure (organ, segmentation volume, path length),\n"
           "the findings in order along the path (category, location along the path, size,\n"
           "confidence, note) with their key images, the measurements, the lumen profile with\n"
           "its stenoses, the overview with the findings' markers, and the impression. Key\n"
           "images a finding lacks (a session from `viren-cli session`) are rendered now: the\n"
           "endoscopic view from the finding's camera, the three slices through its point and\n"
           "the overview; this needs an OpenGL context (a display or Xvfb).\n"
           "  --anonymize   no patient name, ID or birth date; the header says \"anonymized\"\n"
           "  --impression  the impression's text (\\n in the shell's quoting for line breaks)\n"
           "  -o, --out     OUT.pdf (A4), OUT.html (self-contained: images embedded as base64\n"
           "                PNG) or OUT.dcm (DICOM Encapsulated PDF in the volume's Study\n"
           "                Instance UID, and the key images as Secondary Capture instances\n"
           "                OUT_key01.dcm, OUT_key02.dcm, ... beside it)\n"
           "Prints one JSON line: {\"output\", \"files\", \"findings\", \"key_images_rendered\",\n"
           "\"stenoses\", \"seconds\"}. Exit 2 with the reason on stderr for bad arguments, a "
           "file\n"
           "that is not a session, a session whose volume cannot be read, no OpenGL context, or\n"
           "a failed write (an existing OUT is left as it was).\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const CliArgs a(args, {"impression", "out"}, {"anonymize"}, {{"-o", "out"}});
    a.requirePositional(1, 1, "one session file (SESSION.viren)");
    const std::string in = a.positional()[0];
    const std::string out = a.required("out");
    const std::string ext = CliArgs::lowerExtension(out);
    if (ext != ".pdf" && ext != ".html" && ext != ".dcm")
      throw Error("cannot tell the report's format from '" + out + "': use .pdf, .html or .dcm");
    report::ReportOptions o;
    o.anonymize = a.flag("anonymize");
    // The plain "\n" of a shell argument is a line break in the impression.
    const std::string typed = a.value("impression", "");
    for (std::size_t i = 0; i < typed.size(); ++i) {
      if (typed[i] == '\\' && i + 1 < typed.size() && typed[i + 1] == 'n') {
        o.impression += '\n';
        ++i;
      } else {
        o.impression += typed[i];
      }
    }
    checkOutputsAgainstInputs({out}, {in});
    if (!session::isSessionFile(in)) throw IoError("'" + in + "' is not a VirEn session file");

    ctx.progress.setMessage("reading " + in);
    session::Loaded loaded = session::readSession(
        in, ctx.modules.readers, ReadOptions{ctx.allowExternalData}, ctx.progress.range(0, 0.3));
    for (const auto& w : loaded.warnings) ctx.err << "viren-cli report: warning: " << w << "\n";
    Study study;
    session::addToStudy(study, std::move(loaded));
    report::ReportInput input = report::gatherInput(study);
    const int rendered = report::renderMissingImages(input, o, ctx.progress.range(0.3, 0.7));
    ctx.progress.setMessage("building the report");
    const report::ReportContent content =
        report::buildContent(input, o, ctx.progress.range(0.7, 0.85));
    const std::vector<std::string> outputs = report::reportOutputs(content, out);
    std::vector<std::string> inputs{in};
    for (const auto& f : input.metadata.sourceFiles) inputs.push_back(f);
    checkOutputsAgainstInputs(outputs, inputs);
    report::writeReport(content, out, ctx.progress.range(0.85, 1));

    QJsonObject j;
    j["output"] = QString::fromStdString(out);
    QJsonArray files;
    for (const auto& f : outputs) files.append(QString::fromStdString(f));
    j["files"] = files;
    j["findings"] = static_cast<double>(content.findings.size());
    j["key_images_rendered"] = rendered;
    j["stenoses"] = static_cast<double>(content.stenoses.size());
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    ctx.err << "wrote " << out << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeReportCommand() { return std::make_unique<ReportCommand>(); }

}  // namespace viren
