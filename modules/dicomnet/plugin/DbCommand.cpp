/// \file DbCommand.cpp
/// `viren-cli db`: the local study database (StudyDb.h) from the command line: import files and
/// folders (copied into its storage or linked in place), list the studies, remove one. The
/// arguments, the JSON and the exit codes are a contract (issue 15; tests/unit/cli/
/// test_db_cli.cpp).

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <chrono>
#include <filesystem>
#include <optional>
#include <ostream>
#include <set>

#include "DicomnetModule.h"
#include "viren/core/CliArgs.h"
#include "viren/core/CliCommand.h"
#include "viren/core/Error.h"
#include "viren/dicomnet/StudyDb.h"

namespace viren {

namespace {

using dicomnet::StudyDb;

QString qs(const std::string& s) { return QString::fromStdString(s); }

QJsonArray strings(const std::vector<std::string>& v) {
  QJsonArray a;
  for (const std::string& s : v) a.append(qs(s));
  return a;
}

/// One study as `list` prints it: the StudyRecord's attributes in viren-cli info's snake_case.
QJsonObject studyJson(const dicomnet::StudyRecord& r) {
  QJsonObject o;
  o["study_instance_uid"] = qs(r.studyInstanceUid);
  o["patient_name"] = qs(r.patientName);
  o["patient_id"] = qs(r.patientId);
  o["patient_birth_date"] = qs(r.patientBirthDate);
  o["patient_sex"] = qs(r.patientSex);
  o["study_date"] = qs(r.studyDate);
  o["study_time"] = qs(r.studyTime);
  o["study_description"] = qs(r.studyDescription);
  o["accession_number"] = qs(r.accessionNumber);
  o["modalities"] = qs(r.modalities);
  o["instance_count"] = r.instanceCount;
  o["series_count"] = static_cast<int>(r.series.size());
  QJsonArray series;
  for (const dicomnet::SeriesRecord& s : r.series) {
    QJsonObject j;
    j["series_instance_uid"] = qs(s.seriesInstanceUid);
    j["series_number"] = qs(s.seriesNumber);
    j["series_description"] = qs(s.description);
    j["modality"] = qs(s.modality);
    j["instance_count"] = s.instanceCount;
    series.append(j);
  }
  o["series"] = series;
  return o;
}

/// "FROM-TO", "FROM-" or "-TO" with YYYYMMDD dates (as `viren-cli pacs find --study-date`).
void parseDateRange(const std::string& text, dicomnet::StudyFilter& f) {
  const auto dash = text.find('-');
  const auto date = [&](const std::string& d) {
    if (d.empty()) return d;
    if (d.size() != 8 || d.find_first_not_of("0123456789") != std::string::npos)
      throw Error("--study-date '" + text + "': dates are YYYYMMDD (FROM-TO, FROM- or -TO)");
    return d;
  };
  if (dash == std::string::npos) {
    f.dateFrom = f.dateTo = date(text);
  } else {
    f.dateFrom = date(text.substr(0, dash));
    f.dateTo = date(text.substr(dash + 1));
  }
  if (f.dateFrom.empty() && f.dateTo.empty())
    throw Error("--study-date '" + text + "' names no date");
}

class DbCommand : public CliCommand {
 public:
  std::string name() const override { return "db"; }
  std::string summary() const override {
    return "the local study database: import DICOM files and folders, list, remove a study";
  }
  std::string usage() const override {
    return "usage: viren-cli db [--db FILE] import [--copy | --link] PATH...\n"
           "       viren-cli db [--db FILE] list [--match TEXT] [--study-date FROM-TO]\n"
           "                                     [--modality M]\n"
           "       viren-cli db [--db FILE] remove STUDY_UID\n"
           "The workstation's study database (SQLite; default " +
           StudyDb::defaultPath() +
           ").\n"
           "  --db      another database file (created when absent); its copies go to the\n"
           "            folder FILE without .sqlite, plus .storage\n"
           "  import    reads the DICOM files among PATH (folders recursively, symbolic links\n"
           "            inside them not followed); --copy (the default) copies them into the\n"
           "            database's storage, --link records them where they are. Instances\n"
           "            already in the database (same SOP Instance UID) are skipped; files that\n"
           "            are not DICOM are counted as skipped. Progress on stderr; Ctrl-C stops\n"
           "            after the files done so far are committed. Prints one JSON line:\n"
           "            {\"database\", \"files_seen\", \"added\", \"duplicates\", \"skipped\",\n"
           "            \"failed\", \"errors\", \"studies\", \"series\", \"seconds\"} (studies "
           "and\n"
           "            series: the UIDs that got instances)\n"
           "  list      prints a JSON list of the studies, newest study date first: their\n"
           "            patient and study attributes, modalities, instance_count, series_count\n"
           "            and series (series_instance_uid, series_number, series_description,\n"
           "            modality, instance_count). --match: patient name, patient ID, study\n"
           "            description or accession number, ignoring case (a part of it, or the\n"
           "            whole with * and ? wildcards); --study-date FROM-TO (YYYYMMDD, either end\n"
           "            open); --modality: studies with a series of it\n"
           "  remove    removes a study, its series and instances, and its copied files\n"
           "            (linked files stay). Prints {\"removed\", \"instances\"}\n"
           "Exit 2 with the reason on stderr for bad arguments, a database that cannot be\n"
           "opened or written, a PATH that does not exist, or an unknown STUDY_UID.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    std::optional<CliArgs> parsed;
    std::string action;
    dicomnet::StudyFilter filter;
    try {
      parsed.emplace(args, std::set<std::string>{"db", "match", "study-date", "modality"},
                     std::set<std::string>{"copy", "link"});
      const CliArgs& a = *parsed;
      if (a.positional().empty()) throw Error("no action given (import, list or remove)");
      action = a.positional()[0];
      const std::size_t n = a.positional().size() - 1;
      if (action == "import") {
        if (n == 0) throw Error("import needs at least one PATH");
        if (a.flag("copy") && a.flag("link")) throw Error("--copy and --link exclude each other");
      } else if (action == "list") {
        if (n != 0) throw Error("list takes no PATH");
      } else if (action == "remove") {
        if (n != 1) throw Error("remove takes one STUDY_UID");
      } else {
        throw Error("unknown action '" + action + "' (import, list or remove)");
      }
      if (action != "import" && (a.flag("copy") || a.flag("link")))
        throw Error("--copy and --link belong to import");
      if (action != "list" && (a.has("match") || a.has("study-date") || a.has("modality")))
        throw Error("--match, --study-date and --modality belong to list");
      if (a.has("db") && a.value("db", "").empty()) throw Error("--db names no file");
      filter.text = a.value("match", "");
      filter.modality = a.value("modality", "");
      if (a.has("study-date")) parseDateRange(a.value("study-date", ""), filter);
    } catch (const Error& e) {
      ctx.err << "viren-cli db: error: " << e.what() << "\n" << usage();
      return kExitBadInput;
    }
    const CliArgs& a = *parsed;
    const std::vector<std::string> rest(a.positional().begin() + 1, a.positional().end());
    if (action == "import")
      for (const std::string& p : rest)
        if (std::error_code ec; !std::filesystem::exists(p, ec))
          throw Error("'" + p + "' does not exist");

    StudyDb db(a.value("db", StudyDb::defaultPath()));
    if (action == "import") return import(db, rest, a.flag("link"), ctx);
    if (action == "list") return list(db, filter, ctx);
    return remove(db, rest[0], ctx);
  }

 private:
  static int import(StudyDb& db, const std::vector<std::string>& paths, bool link,
                    CliContext& ctx) {
    const auto t0 = std::chrono::steady_clock::now();
    const dicomnet::ImportResult r =
        db.import(paths, link ? dicomnet::ImportMode::Link : dicomnet::ImportMode::Copy,
                  ctx.progress.range());
    for (const std::string& e : r.errors) ctx.err << "viren-cli db: " << e << "\n";
    QJsonObject j;
    j["database"] = qs(db.file());
    j["files_seen"] = r.filesSeen;
    j["added"] = r.added;
    j["duplicates"] = r.duplicates;
    j["skipped"] = r.skipped;
    j["failed"] = r.failed;
    j["errors"] = strings(r.errors);
    j["studies"] = strings(r.studyUids);
    j["series"] = strings(r.seriesUids);
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    return kExitOk;
  }

  static int list(const StudyDb& db, const dicomnet::StudyFilter& filter, CliContext& ctx) {
    QJsonArray out;
    for (const dicomnet::StudyRecord& r : db.studies(filter)) out.append(studyJson(r));
    ctx.out << QJsonDocument(out).toJson(QJsonDocument::Indented).toStdString();
    return kExitOk;
  }

  static int remove(StudyDb& db, const std::string& uid, CliContext& ctx) {
    const std::size_t instances = db.studyInstances(uid).size();
    if (!db.removeStudy(uid)) {
      ctx.err << "viren-cli db: error: no study " << uid << " in " << db.file() << "\n";
      return kExitBadInput;
    }
    QJsonObject j;
    j["removed"] = qs(uid);
    j["instances"] = static_cast<int>(instances);
    ctx.out << QJsonDocument(j).toJson(QJsonDocument::Compact).toStdString() << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeDbCommand() { return std::make_unique<DbCommand>(); }

}  // namespace viren
