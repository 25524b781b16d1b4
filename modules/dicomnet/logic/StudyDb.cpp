/// \file StudyDb.cpp
/// The study database's file (StudyDb.h): opening, the schema and its migrations, the queries
/// and removing a study. The import is in StudyDbImport.cpp, the header reader in
/// StudyDbHeader.cpp.

#include <QDir>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QUrl>
#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "StudyDbSql.h"

namespace viren::dicomnet {

namespace fs = std::filesystem;
using sql::qs;
using sql::str;

namespace {

/// PRAGMA application_id of a VirEn study database ("ViRn"): tells it from other SQLite files.
constexpr int kApplicationId = 0x5669526E;

/// Schema version 1: patients, their studies, their series, their instances. The UNIQUE
/// constraints are the UID indices; ON DELETE CASCADE removes a study's series and instances.
void createSchemaV1(QSqlDatabase& db, const std::string& file) {
  const char* statements[] = {
      "CREATE TABLE patients (id INTEGER PRIMARY KEY, patient_id TEXT NOT NULL, "
      "patient_name TEXT NOT NULL, birth_date TEXT NOT NULL, sex TEXT NOT NULL, "
      "UNIQUE (patient_id, patient_name))",
      "CREATE TABLE studies (id INTEGER PRIMARY KEY, "
      "patient INTEGER NOT NULL REFERENCES patients(id) ON DELETE CASCADE, "
      "study_uid TEXT NOT NULL UNIQUE, study_date TEXT NOT NULL, study_time TEXT NOT NULL, "
      "description TEXT NOT NULL, accession_number TEXT NOT NULL, "
      "uid_synthesized INTEGER NOT NULL, added TEXT NOT NULL)",
      "CREATE INDEX studies_patient ON studies (patient)",
      "CREATE INDEX studies_date ON studies (study_date)",
      "CREATE TABLE series (id INTEGER PRIMARY KEY, "
      "study INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE, "
      "series_uid TEXT NOT NULL UNIQUE, series_number TEXT NOT NULL, description TEXT NOT NULL, "
      "modality TEXT NOT NULL)",
      "CREATE INDEX series_study ON series (study)",
      "CREATE TABLE instances (id INTEGER PRIMARY KEY, "
      "series INTEGER NOT NULL REFERENCES series(id) ON DELETE CASCADE, "
      "sop_uid TEXT NOT NULL UNIQUE, sop_class_uid TEXT NOT NULL, "
      "instance_number INTEGER NOT NULL, rows INTEGER NOT NULL, columns INTEGER NOT NULL, "
      "path TEXT NOT NULL, copied INTEGER NOT NULL, file_size INTEGER NOT NULL)",
      "CREATE INDEX instances_series ON instances (series)",
  };
  for (const char* s : statements) sql::exec(db, s, file);
}

/// The schema's history: step i takes a database from version i to i + 1. Version 0 is an
/// empty SQLite file (no tables, user_version 0: a new or 0-byte file). A later schema appends
/// its step here and raises StudyDb::kSchemaVersion; the steps run in one transaction on open.
struct Migration {
  const char* what;
  void (*apply)(QSqlDatabase&, const std::string& file);
};
constexpr Migration kMigrations[] = {
    {"create patients, studies, series and instances", createSchemaV1},
};
static_assert(std::size(kMigrations) == StudyDb::kSchemaVersion,
              "one migration step per schema version");

int pragmaInt(QSqlDatabase& db, const char* pragma, const std::string& file) {
  QSqlQuery q(db);
  if (!q.exec(QString("PRAGMA ") + pragma) || !q.next()) sql::fail(q.lastError(), pragma, file);
  return q.value(0).toInt();
}

bool countTables(QSqlDatabase& db, int& count) {
  QSqlQuery q(db);
  if (!q.exec("SELECT count(*) FROM sqlite_master") || !q.next()) return false;
  count = q.value(0).toInt();
  return true;
}

bool hasSqliteHeader(const std::string& file) {
  std::ifstream f(file, std::ios::binary);
  char magic[16] = {};
  f.read(magic, sizeof magic);
  return f.gcount() == 16 && std::memcmp(magic, "SQLite format 3", 16) == 0;
}

std::string connectionName() {
  static std::atomic<unsigned long long> counter{0};
  return "viren-studydb-" + std::to_string(++counter);
}

/// The text filter: wildcards match a whole value, plain text any part of it; both ignore case.
class TextMatch {
 public:
  explicit TextMatch(const std::string& text) : text_(qs(text)) {
    if (!text_.contains('*') && !text_.contains('?')) return;
    QString pattern;
    for (const QChar c : text_)
      pattern += c == '*' ? QString(".*") : c == '?' ? QString(".") : QRegularExpression::escape(c);
    re_ = QRegularExpression(
        QRegularExpression::anchoredPattern(pattern),
        QRegularExpression::CaseInsensitiveOption | QRegularExpression::DotMatchesEverythingOption);
  }
  bool operator()(const std::string& value) const {
    if (text_.isEmpty()) return true;
    const QString v = qs(value);
    return re_.pattern().isEmpty() ? v.contains(text_, Qt::CaseInsensitive)
                                   : re_.match(v).hasMatch();
  }

 private:
  QString text_;
  QRegularExpression re_;
};

}  // namespace

std::string StudyDb::defaultPath() {
  // The generic data folder, not the application's: the workstation and viren-cli share one
  // database.
  QString base = QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation);
  if (base.isEmpty()) base = QDir::homePath() + "/.local/share";
  return (base + "/VirEn/studies.sqlite").toStdString();
}

StudyDb::StudyDb(const std::string& file) : d_(std::make_unique<Impl>()) {
  if (file.empty()) throw IoError("no study database file given");
  d_->file = file;
  const std::string suffix = ".sqlite";
  const std::string absolute = fs::absolute(fs::path(file)).lexically_normal().string();
  const bool sqlite = absolute.size() > suffix.size() &&
                      absolute.compare(absolute.size() - suffix.size(), suffix.size(), suffix) == 0;
  d_->storage =
      (sqlite ? absolute.substr(0, absolute.size() - suffix.size()) : absolute) + ".storage";
  std::error_code ec;
  const fs::path parent = fs::absolute(fs::path(file)).parent_path();
  fs::create_directories(parent, ec);
  if (ec) throw IoError("cannot create the folder " + parent.string() + ": " + ec.message());
  if (fs::exists(file, ec) && !fs::is_regular_file(file, ec))
    throw IoError(file + " is not a study database (not a regular file)");

  d_->connection = qs(connectionName());
  d_->db = QSqlDatabase::addDatabase("QSQLITE", d_->connection);
  if (!d_->db.isValid())
    throw IoError("cannot open the study database: Qt's SQLite driver (QSQLITE) is missing");
  d_->db.setDatabaseName(qs(file));
  d_->db.setConnectOptions("QSQLITE_BUSY_TIMEOUT=10000");
  if (!d_->db.open()) sql::fail(d_->db.lastError(), "opening", file);
  QSqlDatabase& db = d_->db;

  // Read before anything is written, so that a file this build must refuse stays untouched.
  int tableCount = 0;
  if (!countTables(db, tableCount)) {
    const std::string why = db.lastError().databaseText().toStdString();
    if (!hasSqliteHeader(file))
      throw IoError(file + " is not a VirEn study database (not an SQLite file)");
    // A WAL database on a read-only medium cannot be opened for writing (SQLite needs its -shm
    // file): it is read as an immutable file, so that its studies can still be listed.
    db.close();
    db.setConnectOptions("QSQLITE_OPEN_READONLY;QSQLITE_OPEN_URI");
    db.setDatabaseName(
        "file:" + QUrl::fromLocalFile(qs(fs::absolute(file).string())).path(QUrl::FullyEncoded) +
        "?immutable=1");
    if (!db.open() || !countTables(db, tableCount))
      throw IoError("the study database " + file + " cannot be opened: " + why);
    d_->readOnly = true;
  }
  const int version = pragmaInt(db, "user_version", file);
  const int appId = pragmaInt(db, "application_id", file);
  if (appId != kApplicationId && !(appId == 0 && version == 0 && tableCount == 0))
    throw IoError(file + " is not a VirEn study database (an SQLite file of another program)");
  if (version > kSchemaVersion)
    throw IoError("the study database " + file + " has schema version " + std::to_string(version) +
                  ", newer than this VirEn knows (" + std::to_string(kSchemaVersion) +
                  "): open it with a newer VirEn");

  if (d_->readOnly) {
    if (version < kSchemaVersion)
      throw IoError("the study database " + file +
                    " is on a read-only medium and has an older schema: it cannot be migrated");
    d_->version = version;
    return;
  }
  sql::exec(db, "PRAGMA foreign_keys = ON", file);
  sql::exec(db, "PRAGMA busy_timeout = 10000", file);
  // WAL: readers do not block the writer, and a killed writer leaves the last commit intact.
  // A read-only file keeps its journal mode (listing still works, importing says why not).
  { QSqlQuery(db).exec("PRAGMA journal_mode = WAL"); }

  if (version < kSchemaVersion) {
    sql::exec(db, "BEGIN IMMEDIATE", file);
    try {
      for (int v = version; v < kSchemaVersion; ++v) kMigrations[v].apply(db, file);
      sql::exec(db, QString("PRAGMA application_id = %1").arg(kApplicationId), file);
      sql::exec(db, QString("PRAGMA user_version = %1").arg(kSchemaVersion), file);
      sql::exec(db, "COMMIT", file);
    } catch (...) {
      QSqlQuery(db).exec("ROLLBACK");
      throw;
    }
  }
  d_->version = pragmaInt(db, "user_version", file);
}

StudyDb::~StudyDb() {
  // The connection is removed once no QSqlDatabase refers to it any more.
  d_->db.close();
  d_->db = QSqlDatabase();
  QSqlDatabase::removeDatabase(d_->connection);
}

const std::string& StudyDb::file() const { return d_->file; }
std::string StudyDb::storageDir() const { return d_->storage; }
int StudyDb::schemaVersion() const { return d_->version; }

std::vector<StudyRecord> StudyDb::studies(const StudyFilter& filter) const {
  QString where = "WHERE 1";
  if (!filter.dateFrom.empty()) where += " AND s.study_date <> '' AND s.study_date >= :from";
  if (!filter.dateTo.empty()) where += " AND s.study_date <> '' AND s.study_date <= :to";
  if (!filter.modality.empty())
    where +=
        " AND EXISTS (SELECT 1 FROM series x WHERE x.study = s.id AND "
        "upper(x.modality) = upper(:modality))";
  QSqlQuery q(d_->db);
  sql::prepare(q,
               "SELECT s.id, p.patient_name, p.patient_id, p.birth_date, p.sex, s.study_uid, "
               "s.study_date, s.study_time, s.description, s.accession_number "
               "FROM studies s JOIN patients p ON p.id = s.patient " +
                   where + " ORDER BY s.study_date DESC, s.study_time DESC, s.study_uid",
               d_->file);
  if (!filter.dateFrom.empty()) q.bindValue(":from", qs(filter.dateFrom));
  if (!filter.dateTo.empty()) q.bindValue(":to", qs(filter.dateTo));
  if (!filter.modality.empty()) q.bindValue(":modality", qs(filter.modality));
  if (!q.exec()) sql::fail(q.lastError(), "listing the studies", d_->file);
  const TextMatch match(filter.text);
  std::vector<StudyRecord> out;
  std::map<qlonglong, std::size_t> index;  // study row -> position in out
  while (q.next()) {
    StudyRecord r;
    r.patientName = str(q.value(1));
    r.patientId = str(q.value(2));
    r.patientBirthDate = str(q.value(3));
    r.patientSex = str(q.value(4));
    r.studyInstanceUid = str(q.value(5));
    r.studyDate = str(q.value(6));
    r.studyTime = str(q.value(7));
    r.studyDescription = str(q.value(8));
    r.accessionNumber = str(q.value(9));
    if (!(match(r.patientName) || match(r.patientId) || match(r.studyDescription) ||
          match(r.accessionNumber)))
      continue;
    index[q.value(0).toLongLong()] = out.size();
    out.push_back(std::move(r));
  }
  q.finish();
  if (out.empty()) return out;

  QSqlQuery se(d_->db);
  if (!se.exec("SELECT se.study, se.series_uid, se.series_number, se.description, se.modality, "
               "(SELECT count(*) FROM instances i WHERE i.series = se.id) FROM series se "
               "ORDER BY se.study, CAST(se.series_number AS INTEGER), se.series_number, "
               "se.series_uid"))
    sql::fail(se.lastError(), "listing the series", d_->file);
  while (se.next()) {
    const auto it = index.find(se.value(0).toLongLong());
    if (it == index.end()) continue;
    SeriesRecord s;
    s.seriesInstanceUid = str(se.value(1));
    s.seriesNumber = str(se.value(2));
    s.description = str(se.value(3));
    s.modality = str(se.value(4));
    s.instanceCount = se.value(5).toInt();
    out[it->second].series.push_back(std::move(s));
  }
  for (StudyRecord& r : out) {
    std::set<std::string> seen;
    for (const SeriesRecord& s : r.series) {
      r.instanceCount += s.instanceCount;
      if (!s.modality.empty() && seen.insert(s.modality).second)
        r.modalities += (r.modalities.empty() ? "" : "\\") + s.modality;
    }
  }
  return out;
}

std::optional<StudyRecord> StudyDb::study(const std::string& studyInstanceUid) const {
  QSqlQuery q(d_->db);
  sql::prepare(q, "SELECT 1 FROM studies WHERE study_uid = ?", d_->file);
  sql::run(q, {qs(studyInstanceUid)}, d_->file);
  if (!q.next()) return std::nullopt;
  q.finish();
  // The one study through the list's code (its series and counts); few studies share a date.
  for (StudyRecord& r : studies())
    if (r.studyInstanceUid == studyInstanceUid) return std::move(r);
  return std::nullopt;
}

namespace {

std::vector<InstanceRecord> instanceRows(QSqlQuery& q) {
  std::vector<InstanceRecord> out;
  while (q.next()) {
    InstanceRecord r;
    r.sopInstanceUid = str(q.value(0));
    r.sopClassUid = str(q.value(1));
    r.instanceNumber = q.value(2).toInt();
    r.path = str(q.value(3));
    r.copied = q.value(4).toInt() != 0;
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

std::vector<InstanceRecord> StudyDb::instances(const std::string& seriesInstanceUid) const {
  QSqlQuery q(d_->db);
  sql::prepare(q,
               "SELECT i.sop_uid, i.sop_class_uid, i.instance_number, i.path, i.copied "
               "FROM instances i JOIN series se ON se.id = i.series WHERE se.series_uid = ? "
               "ORDER BY i.instance_number, i.sop_uid",
               d_->file);
  sql::run(q, {qs(seriesInstanceUid)}, d_->file);
  return instanceRows(q);
}

std::vector<InstanceRecord> StudyDb::studyInstances(const std::string& studyInstanceUid) const {
  QSqlQuery q(d_->db);
  sql::prepare(q,
               "SELECT i.sop_uid, i.sop_class_uid, i.instance_number, i.path, i.copied "
               "FROM instances i JOIN series se ON se.id = i.series "
               "JOIN studies s ON s.id = se.study WHERE s.study_uid = ? "
               "ORDER BY CAST(se.series_number AS INTEGER), se.series_number, se.series_uid, "
               "i.instance_number, i.sop_uid",
               d_->file);
  sql::run(q, {qs(studyInstanceUid)}, d_->file);
  return instanceRows(q);
}

bool StudyDb::removeStudy(const std::string& studyInstanceUid) {
  QSqlDatabase& db = d_->db;
  QSqlQuery find(db);
  sql::prepare(find, "SELECT id FROM studies WHERE study_uid = ?", d_->file);
  sql::run(find, {qs(studyInstanceUid)}, d_->file);
  if (!find.next()) return false;
  d_->requireWritable("remove a study");
  const qlonglong id = find.value(0).toLongLong();
  find.finish();
  std::vector<std::string> copies;
  for (const InstanceRecord& r : studyInstances(studyInstanceUid))
    if (r.copied) copies.push_back(r.path);

  sql::exec(db, "BEGIN IMMEDIATE", d_->file);
  try {
    QSqlQuery del(db);
    sql::prepare(del, "DELETE FROM studies WHERE id = ?", d_->file);
    sql::run(del, {id}, d_->file);
    sql::exec(db, "DELETE FROM patients WHERE id NOT IN (SELECT patient FROM studies)", d_->file);
    sql::exec(db, "COMMIT", d_->file);
  } catch (...) {
    QSqlQuery(db).exec("ROLLBACK");
    throw;
  }

  // The rows are gone; now their copies, and the folders that held only them. Only files inside
  // the storage folder are ever removed.
  std::error_code ec;
  const fs::path storage = fs::absolute(d_->storage).lexically_normal();
  const auto inStorage = [&](const fs::path& p) {
    const auto rel = p.lexically_relative(storage);
    return !rel.empty() && *rel.begin() != ".." && rel != ".";
  };
  std::set<fs::path> folders;
  for (const std::string& c : copies) {
    const fs::path p = fs::path(c).lexically_normal();
    if (!inStorage(p)) continue;
    fs::remove(p, ec);
    folders.insert(p.parent_path());
  }
  for (fs::path f : folders)
    while (inStorage(f) && fs::is_directory(f, ec) && fs::is_empty(f, ec) && fs::remove(f, ec))
      f = f.parent_path();
  return true;
}

}  // namespace viren::dicomnet
