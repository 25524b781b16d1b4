/// \file PacsCommand.cpp
/// `viren-cli pacs echo|find|get|store`: C-ECHO, C-FIND, C-GET or C-MOVE, and C-STORE with a
/// PACS node (viren/dicomnet/Dimse.h). The arguments, the JSON printed and the exit codes are a
/// contract (issue 15; tests/unit/dicomnet/test_pacs_cli.cpp).

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <chrono>
#include <ostream>
#include <set>

#include "DicomnetModule.h"
#include "viren/core/CliArgs.h"
#include "viren/core/CliCommand.h"
#include "viren/core/Error.h"
#include "viren/dicomnet/Dimse.h"

namespace viren {

namespace {

using namespace dicomnet;

const std::set<std::string> kNodeOptions = {"host", "port", "called-aet", "calling-aet", "timeout"};

// "YYYYMMDD", "YYYYMMDD-YYYYMMDD", "YYYYMMDD-" or "-YYYYMMDD" into the query's range; the
// dates themselves are checked by dicomnet::find.
void parseStudyDate(const std::string& text, FindQuery& q) {
  const auto dash = text.find('-');
  if (dash == std::string::npos) {
    q.studyDateFrom = q.studyDateTo = text;
  } else {
    if (text.find('-', dash + 1) != std::string::npos || text == "-")
      throw Error("--study-date '" + text +
                  "' must be YYYYMMDD, YYYYMMDD-YYYYMMDD, YYYYMMDD- or -YYYYMMDD");
    q.studyDateFrom = text.substr(0, dash);
    q.studyDateTo = text.substr(dash + 1);
  }
  for (const std::string* d : {&q.studyDateFrom, &q.studyDateTo})
    if (!d->empty() && (d->size() != 8 || d->find_first_not_of("0123456789") != std::string::npos))
      throw Error("--study-date '" + text + "': '" + *d + "' is not a date YYYYMMDD");
}

int parsePort(const std::string& text, const std::string& what) {
  return static_cast<int>(CliArgs::parseSize(text, what, 1, ',', 1, 65535)[0]);
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void print(CliContext& ctx, const QJsonValue& v) {
  const QJsonDocument doc = v.isArray() ? QJsonDocument(v.toArray()) : QJsonDocument(v.toObject());
  ctx.out << doc.toJson(QJsonDocument::Compact).toStdString() << "\n";
}

QString q(const std::string& s) { return QString::fromStdString(s); }

class PacsCommand : public CliCommand {
 public:
  std::string name() const override { return "pacs"; }
  std::string summary() const override {
    return "C-ECHO, C-FIND, C-GET/C-MOVE and C-STORE with a PACS node (DICOM networking)";
  }
  std::string usage() const override {
    return "usage: viren-cli pacs echo|find|get|store --host H --port P --called-aet AET\n"
           "                      [--calling-aet AET] [--timeout S] ...\n"
           "  echo                     C-ECHO; prints {\"ok\", \"node\", \"milliseconds\"}\n"
           "  find [--patient-id ID] [--patient-name NAME] [--study-date FROM-TO]\n"
           "       [--modality M] [--accession N] [--level study|series] [--study UID]\n"
           "                           C-FIND (Study Root); prints a JSON list of the matches,\n"
           "                           each with its attributes by DICOM keyword (PatientName,\n"
           "                           PatientID, StudyInstanceUID, StudyDate, ModalitiesInStudy,\n"
           "                           NumberOfStudyRelatedInstances, ...; at series level also\n"
           "                           SeriesInstanceUID, SeriesNumber, Modality, ...). Names\n"
           "                           take the wildcards * and ?; --study-date is YYYYMMDD,\n"
           "                           YYYYMMDD-YYYYMMDD, YYYYMMDD- or -YYYYMMDD; --modality\n"
           "                           matches ModalitiesInStudy (study) or Modality (series);\n"
           "                           the series level needs --study\n"
           "  get --study UID [--series UID] [--move [--port-in N]] -o DIR\n"
           "                           retrieves the study (or one series) into DIR, one file\n"
           "                           <SOP Instance UID>.dcm per instance (viren-cli info DIR\n"
           "                           reads it): by C-GET, or with --move by C-MOVE to the\n"
           "                           calling AE title, received on port N (default 11112; the\n"
           "                           node must know that AE title at this host and port);\n"
           "                           progress on stderr; prints {\"method\", \"completed\",\n"
           "                           \"failed\", \"warning\", \"output\", \"seconds\"}\n"
           "  store FILE_OR_DIR...     sends the DICOM files (folders recursively, by content) in\n"
           "                           one association; prints {\"files\", \"sent\", \"failed\",\n"
           "                           \"errors\", \"seconds\"}\n"
           "  --host, --port           the node's address\n"
           "  --called-aet             the node's AE title\n"
           "  --calling-aet            this side's AE title (default VIREN)\n"
           "  --timeout S              seconds for connecting and for each answer (default 10\n"
           "                           and 30)\n"
           "Exit 2 with the reason on stderr for a bad argument, an unreachable node, a refused\n"
           "association, a timeout, a dropped connection, nothing retrieved or an instance not\n"
           "stored.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    if (args.empty()) throw Error("expected a sub-command: echo, find, get or store");
    const std::string& sub = args[0];
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    std::set<std::string> values = kNodeOptions, flags;
    if (sub == "find") {
      values.insert(
          {"patient-id", "patient-name", "study-date", "modality", "accession", "level", "study"});
    } else if (sub == "get") {
      values.insert({"study", "series", "port-in", "out"});
      flags.insert("move");
    } else if (sub != "echo" && sub != "store") {
      throw Error("unknown sub-command '" + sub + "': echo, find, get or store");
    }
    const CliArgs a(rest, values, flags, {{"-o", "out"}});
    PacsNode node;
    node.host = a.required("host");
    node.port = parsePort(a.required("port"), "--port");
    node.calledAet = a.required("called-aet");
    LocalAe local;
    local.aet = a.value("calling-aet", local.aet);
    NetOptions options;
    if (a.has("timeout"))
      options.connectTimeoutSeconds = options.dimseTimeoutSeconds = static_cast<int>(
          CliArgs::parseSize(a.required("timeout"), "--timeout", 1, ',', 1, 3600)[0]);
    if (sub == "echo") return runEcho(a, ctx, node, local, options);
    if (sub == "find") return runFind(a, ctx, node, local, options);
    if (sub == "get") return runGet(a, ctx, node, local, options);
    return runStore(a, ctx, node, local, options);
  }

 private:
  static int runEcho(const CliArgs& a, CliContext& ctx, const PacsNode& node, const LocalAe& local,
                     const NetOptions& options) {
    a.requirePositional(0, 0, "no arguments after echo but options");
    const auto t0 = std::chrono::steady_clock::now();
    echo(node, local, options);
    QJsonObject j;
    j["ok"] = true;
    j["node"] = q(node.calledAet + " at " + node.host + ":" + std::to_string(node.port));
    j["milliseconds"] = 1000 * secondsSince(t0);
    print(ctx, j);
    return kExitOk;
  }

  static int runFind(const CliArgs& a, CliContext& ctx, const PacsNode& node, const LocalAe& local,
                     const NetOptions& options) {
    a.requirePositional(0, 0, "no arguments after find but options");
    FindQuery query;
    const std::string level = a.value("level", "study");
    if (level == "series")
      query.level = QueryLevel::Series;
    else if (level != "study")
      throw Error("--level '" + level + "' must be study or series");
    query.patientId = a.value("patient-id", "");
    query.patientName = a.value("patient-name", "");
    query.modality = a.value("modality", "");
    query.accessionNumber = a.value("accession", "");
    query.studyInstanceUid = a.value("study", "");
    if (a.has("study-date")) parseStudyDate(a.required("study-date"), query);
    if (query.level == QueryLevel::Series && query.studyInstanceUid.empty())
      throw Error("--level series needs --study UID (the study whose series are listed)");
    const Progress::Range progress = ctx.progress.range();
    const auto matches = find(node, local, query, options, &progress);
    QJsonArray list;
    for (const FindMatch& m : matches) {
      QJsonObject o;
      for (const auto& [key, value] : m) o[q(key)] = q(value);
      list.append(o);
    }
    print(ctx, list);
    return kExitOk;
  }

  static int runGet(const CliArgs& a, CliContext& ctx, const PacsNode& node, LocalAe local,
                    const NetOptions& options) {
    a.requirePositional(0, 0, "no arguments after get but options");
    const std::string study = a.required("study");
    const std::string series = a.value("series", "");
    const std::string out = a.required("out");
    const bool byMove = a.flag("move");
    if (a.has("port-in") && !byMove) throw Error("--port-in is for --move only");
    if (a.has("port-in")) local.port = parsePort(a.required("port-in"), "--port-in");
    const auto t0 = std::chrono::steady_clock::now();
    const RetrieveResult r =
        byMove ? move(node, local, study, series, out, ctx.progress.range(), options)
               : get(node, local, study, series, out, ctx.progress.range(), options);
    QJsonObject j;
    j["method"] = byMove ? "C-MOVE" : "C-GET";
    j["completed"] = r.completed;
    j["failed"] = r.failed;
    j["warning"] = r.warning;
    j["output"] = q(out);
    j["seconds"] = secondsSince(t0);
    print(ctx, j);
    const std::string what = series.empty() ? "study " + study : "series " + series;
    if (r.completed == 0) {
      ctx.err << "viren-cli pacs: error: nothing retrieved: the node has no instances of " << what
              << "\n";
      return kExitBadInput;
    }
    if (r.failed > 0) {
      ctx.err << "viren-cli pacs: error: " << r.failed << " instances of " << what
              << " were not retrieved\n";
      return kExitBadInput;
    }
    ctx.err << "retrieved " << r.completed << " instances into " << out << "\n";
    return kExitOk;
  }

  static int runStore(const CliArgs& a, CliContext& ctx, const PacsNode& node, const LocalAe& local,
                      const NetOptions& options) {
    a.requirePositional(1, 1000000, "the DICOM files or folders to send");
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::string> files = collectDicomFiles(a.positional());
    if (files.empty()) throw Error("no DICOM files among the paths given");
    const StoreResult r = store(node, local, files, ctx.progress.range(), options);
    QJsonObject j;
    j["files"] = static_cast<int>(files.size());
    j["sent"] = r.sent;
    j["failed"] = r.failed;
    QJsonArray errors;
    for (const std::string& e : r.errors) errors.append(q(e));
    j["errors"] = errors;
    j["seconds"] = secondsSince(t0);
    print(ctx, j);
    for (const std::string& e : r.errors) ctx.err << "viren-cli pacs: " << e << "\n";
    if (r.failed > 0) {
      ctx.err << "viren-cli pacs: error: " << r.failed << " of " << files.size()
              << " files were not stored\n";
      return kExitBadInput;
    }
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makePacsCommand() { return std::make_unique<PacsCommand>(); }

}  // namespace viren
