/// \file StudyDbImport.cpp
/// StudyDb::import: files and folders into the study database, in batches of one transaction,
/// each copy on disk (AtomicFile: temporary, sync, rename) before its row is committed.

#include <QDateTime>
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>
#include <vector>

#include "FileWalk.h"
#include "StudyDbSql.h"
#include "viren/core/AtomicFile.h"

namespace viren::dicomnet {

namespace fs = std::filesystem;
using sql::qs;

namespace {

/// Files per transaction: few enough that a kill loses little, many enough that the commits'
/// syncs do not dominate.
constexpr std::size_t kBatchFiles = 100;
constexpr std::size_t kMaxErrors = 20;

void addError(ImportResult& r, const std::string& line) {
  if (r.errors.size() < kMaxErrors) r.errors.push_back(line);
}

/// The regular files under `paths` (folders recursively, symbolic links inside folders not
/// followed), each once, in name order per argument. A path that is not there is an error.
std::vector<std::string> listFiles(const std::vector<std::string>& paths, ImportResult& result) {
  std::vector<std::string> files;
  std::set<std::string> seen;
  for (const std::string& p : paths) {
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    std::vector<std::string> found;
    if (fs::is_regular_file(st)) {
      found.push_back(p);
    } else if (fs::is_directory(st)) {
      found = regularFilesUnder(p, false, ec);
      if (ec) addError(result, p + ": cannot list the folder: " + ec.message());
      std::sort(found.begin(), found.end());
    } else {
      ++result.skipped;
      addError(result, p + ": no such file or folder");
    }
    for (std::string& f : found) {
      std::string key = fs::absolute(f).lexically_normal().string();
      if (seen.insert(key).second) files.push_back(std::move(key));
    }
  }
  return files;
}

/// A UID as a file name: UIDs are digits and dots; anything else (a hostile file) is replaced,
/// so that a name never leaves its folder.
std::string safeName(const std::string& uid) {
  std::string s;
  for (char c : uid.substr(0, 64))
    s +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  if (s.empty() || s == "." || s == "..") s = "_" + s;
  return s;
}

/// Copies `from` to `to` through AtomicFile (IoError with the reason on failure; `to` is then
/// as it was).
void copyFile(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw IoError("cannot read " + from);
  AtomicFile out(to);
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    if (in.gcount() > 0) out.write(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw IoError("cannot read " + from);
  out.commit();
}

/// Threads that read headers and copy files side by side: the work waits on the disk (each
/// copy's sync), not on the processor.
constexpr std::size_t kThreads = 4;

/// Runs f(0) ... f(n - 1) on up to kThreads threads (f must not throw).
template <class F>
void parallelFor(std::size_t n, const F& f) {
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i = next++; i < n; i = next++) f(i);
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < std::min(kThreads, n); ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

/// The import's prepared statements and the rows it has found or made (ids of this run's
/// transaction; a failed batch throws, so they never outlive a rollback in use).
class Importer {
 public:
  Importer(QSqlDatabase& db, const std::string& file, const std::string& storage, ImportMode mode,
           ImportResult& result)
      : db_(db),
        file_(file),
        storage_(storage),
        mode_(mode),
        result_(result),
        findInstance_(db),
        findPatient_(db),
        addPatient_(db),
        findStudy_(db),
        addStudy_(db),
        findSeries_(db),
        addSeries_(db),
        addInstance_(db) {
    sql::prepare(findInstance_, "SELECT 1 FROM instances WHERE sop_uid = ?", file);
    sql::prepare(findPatient_, "SELECT id FROM patients WHERE patient_id = ? AND patient_name = ?",
                 file);
    sql::prepare(addPatient_,
                 "INSERT INTO patients (patient_id, patient_name, birth_date, sex) "
                 "VALUES (?, ?, ?, ?)",
                 file);
    sql::prepare(findStudy_, "SELECT id FROM studies WHERE study_uid = ?", file);
    sql::prepare(addStudy_,
                 "INSERT INTO studies (patient, study_uid, study_date, study_time, description, "
                 "accession_number, uid_synthesized, added) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                 file);
    sql::prepare(findSeries_, "SELECT id FROM series WHERE series_uid = ?", file);
    sql::prepare(addSeries_,
                 "INSERT INTO series (study, series_uid, series_number, description, modality) "
                 "VALUES (?, ?, ?, ?, ?)",
                 file);
    sql::prepare(addInstance_,
                 "INSERT INTO instances (series, sop_uid, sop_class_uid, instance_number, rows, "
                 "columns, path, copied, file_size) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                 file);
  }

  void begin() {
    sql::exec(db_, "BEGIN IMMEDIATE", file_);
    batchCopies_.clear();
  }
  void commit() {
    sql::exec(db_, "COMMIT", file_);
    batchCopies_.clear();
  }
  /// After a failure of the database: the batch's rows are rolled back, and its copies (which
  /// no row refers to any more) are removed.
  void rollback() noexcept {
    QSqlQuery(db_).exec("ROLLBACK");
    std::error_code ec;
    for (const std::string& c : batchCopies_) fs::remove(c, ec);
    batchCopies_.clear();
  }

  /// Imports one batch of files in four steps: their headers read side by side; the new
  /// instances told from duplicates (the database); their copies made side by side (each synced
  /// by AtomicFile, so the syncs overlap); their rows inserted in order. `done` counts the files
  /// of earlier batches for the progress. Returns false when canceled: the rows inserted so far
  /// stay for the commit, the copies of the files not reached are removed.
  bool importBatch(const std::vector<std::string>& files, std::size_t done, std::size_t total,
                   const Progress::Range& progress) {
    struct Item {
      std::optional<DicomHeader> header;
      bool add = false;       // a new instance
      std::string stored;     // its path in the database
      std::string error;      // the copy failed
      bool copyMade = false;  // a new file in storage
    };
    std::vector<Item> items(files.size());
    parallelFor(items.size(), [&](std::size_t i) {
      if (!progress.isCanceled()) items[i].header = readDicomHeader(files[i]);
    });
    std::set<std::string> inBatch;
    for (Item& it : items) {
      ++result_.filesSeen;
      if (!it.header) continue;
      sql::run(findInstance_, {qs(it.header->sopInstanceUid)}, file_);
      const bool known = findInstance_.next();
      findInstance_.finish();
      if (known || !inBatch.insert(it.header->sopInstanceUid).second) continue;
      it.add = true;
      it.stored = mode_ == ImportMode::Copy ? storagePath(*it.header) : it.header->path;
    }
    if (mode_ == ImportMode::Copy)
      parallelFor(items.size(), [&](std::size_t i) {
        Item& it = items[i];
        if (!it.add || progress.isCanceled()) return;
        try {
          std::error_code ec;
          const fs::path dir = fs::path(it.stored).parent_path();
          fs::create_directories(dir, ec);
          if (ec) throw IoError("cannot create " + dir.string() + ": " + ec.message());
          // The file may be its own copy already (the storage folder imported again).
          if (!sameFile(it.header->path, it.stored)) {
            copyFile(it.header->path, it.stored);
            it.copyMade = true;
          }
        } catch (const std::exception& e) {
          it.error = e.what();
        }
      });
    for (const Item& it : items)
      if (it.copyMade) batchCopies_.push_back(it.stored);

    for (std::size_t i = 0; i < items.size(); ++i) {
      if (progress.isCanceled()) {
        std::error_code ec;
        for (std::size_t k = i; k < items.size(); ++k)
          if (items[k].copyMade) fs::remove(items[k].stored, ec);
        return false;
      }
      const Item& it = items[i];
      if (!it.header) {
        ++result_.skipped;
      } else if (!it.add) {
        ++result_.duplicates;
      } else if (!it.error.empty()) {
        ++result_.failed;
        addError(result_, it.header->path + ": " + it.error);
      } else {
        addRow(*it.header, it.stored);
      }
      const std::size_t n = done + i + 1;
      progress.setMessage("importing " + std::to_string(n) + " of " + std::to_string(total) +
                          " files");
      progress.setFraction(static_cast<double>(n) / static_cast<double>(total));
    }
    return true;
  }

 private:
  std::string storagePath(const DicomHeader& h) const {
    return (fs::path(storage_) / safeName(h.studyInstanceUid) / safeName(h.seriesInstanceUid) /
            (safeName(h.sopInstanceUid) + ".dcm"))
        .string();
  }

  void addRow(const DicomHeader& h, const std::string& stored) {
    std::error_code ec;
    const auto size = fs::file_size(stored, ec);
    const qlonglong series = seriesRow(h);
    sql::run(addInstance_,
             {series, qs(h.sopInstanceUid), qs(h.sopClassUid), h.instanceNumber, h.rows, h.columns,
              qs(stored), mode_ == ImportMode::Copy ? 1 : 0,
              ec ? qlonglong(-1) : static_cast<qlonglong>(size)},
             file_);
    ++result_.added;
    if (newStudies_.insert(h.studyInstanceUid).second)
      result_.studyUids.push_back(h.studyInstanceUid);
    if (newSeries_.insert(h.seriesInstanceUid).second)
      result_.seriesUids.push_back(h.seriesInstanceUid);
  }

  /// The id of a row found by `find` with `key`, or made by `add` with `values`.
  qlonglong row(QSqlQuery& find, std::initializer_list<QVariant> key, QSqlQuery& add,
                std::initializer_list<QVariant> values) {
    sql::run(find, key, file_);
    if (find.next()) {
      const qlonglong id = find.value(0).toLongLong();
      find.finish();
      return id;
    }
    find.finish();
    sql::run(add, values, file_);
    return add.lastInsertId().toLongLong();
  }

  qlonglong seriesRow(const DicomHeader& h) {
    if (auto it = seriesIds_.find(h.seriesInstanceUid); it != seriesIds_.end()) return it->second;
    qlonglong study = 0;
    if (auto it = studyIds_.find(h.studyInstanceUid); it != studyIds_.end()) {
      study = it->second;
    } else {
      const qlonglong patient =
          row(findPatient_, {qs(h.patientId), qs(h.patientName)}, addPatient_,
              {qs(h.patientId), qs(h.patientName), qs(h.patientBirthDate), qs(h.patientSex)});
      study = row(findStudy_, {qs(h.studyInstanceUid)}, addStudy_,
                  {patient, qs(h.studyInstanceUid), qs(h.studyDate), qs(h.studyTime),
                   qs(h.studyDescription), qs(h.accessionNumber), h.uidSynthesized ? 1 : 0,
                   QDateTime::currentDateTimeUtc().toString(Qt::ISODate)});
      studyIds_[h.studyInstanceUid] = study;
    }
    const qlonglong series = row(findSeries_, {qs(h.seriesInstanceUid)}, addSeries_,
                                 {study, qs(h.seriesInstanceUid), qs(h.seriesNumber),
                                  qs(h.seriesDescription), qs(h.modality)});
    seriesIds_[h.seriesInstanceUid] = series;
    return series;
  }

  QSqlDatabase& db_;
  const std::string& file_;
  const std::string& storage_;
  ImportMode mode_;
  ImportResult& result_;
  QSqlQuery findInstance_, findPatient_, addPatient_, findStudy_, addStudy_, findSeries_,
      addSeries_, addInstance_;
  std::map<std::string, qlonglong> studyIds_, seriesIds_;
  std::set<std::string> newStudies_, newSeries_;
  std::vector<std::string> batchCopies_;
};

}  // namespace

ImportResult StudyDb::import(const std::vector<std::string>& paths, ImportMode mode,
                             const Progress::Range& progress) {
  d_->requireWritable("import");
  ImportResult result;
  progress.setBusy("listing the files to import");
  const std::vector<std::string> files = listFiles(paths, result);
  progress.throwIfCanceled();
  Importer importer(d_->db, d_->file, d_->storage, mode, result);
  try {
    for (std::size_t first = 0; first < files.size(); first += kBatchFiles) {
      const auto end =
          files.begin() + static_cast<std::ptrdiff_t>(std::min(files.size(), first + kBatchFiles));
      importer.begin();
      const bool complete = importer.importBatch(
          {files.begin() + static_cast<std::ptrdiff_t>(first), end}, first, files.size(), progress);
      importer.commit();
      if (!complete) progress.throwIfCanceled();
    }
  } catch (const Canceled&) {
    throw;
  } catch (...) {
    importer.rollback();
    throw;
  }
  progress.setFraction(1);
  return result;
}

}  // namespace viren::dicomnet
