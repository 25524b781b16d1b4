#pragma once
/// \file StudyDb.h
/// The local study database: the DICOM studies imported on this workstation (patients, studies,
/// series, instances with their usual attributes and file paths) in one SQLite file through Qt
/// SQL, with the copied files in a storage folder beside it.
///
/// - One file, by default `<user data folder>/VirEn/studies.sqlite` (QStandardPaths::
///   GenericDataLocation, ~/.local/share on Linux: the same file for the workstation and
///   viren-cli; `viren-cli db --db FILE` and the workstation's `--db FILE` choose another); the
///   copies go to `<file without .sqlite>.storage/<Study UID>/<Series UID>/<SOP UID>.dcm`, so one
///   series is one folder (the workstation opens it by its first file).
/// - Schema versioned (`PRAGMA user_version`), migrated forward on open; a newer version than
///   this build knows is refused with IoError, never written.
/// - Crash-safe: WAL journal, each batch of an import in one transaction; a file is copied
///   (temporary file, fsync, rename) before its row is committed, so a killed import leaves every
///   committed instance with its file and no row without one (an orphan copy is taken again by
///   the next import of the same file).
/// - Duplicates are told by SOP Instance UID: an instance already in the database is skipped
///   (counted in ImportResult::duplicates), whatever its path.
///
/// Threads: a StudyDb belongs to the thread that opened it (Qt SQL connections are per thread).
/// A background import opens its own StudyDb on the same file; SQLite's locking (busy timeout
/// of 10 s) serialises the writers.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viren/core/Progress.h"

namespace viren::dicomnet {

/// The attributes of one DICOM instance the database keeps, read from its header (DCMTK, up to
/// the pixel data). Text as stored, trimmed of padding, in UTF-8; dates YYYYMMDD.
struct DicomHeader {
  std::string path;  ///< absolute path of the file read
  // patient
  std::string patientName;  ///< "DOE^JANE"
  std::string patientId;
  std::string patientBirthDate;
  std::string patientSex;  ///< M, F, O or empty
  // study
  std::string studyInstanceUid;
  std::string studyDate;
  std::string studyTime;
  std::string studyDescription;
  std::string accessionNumber;
  // series
  std::string seriesInstanceUid;
  std::string seriesNumber;  ///< as text (may be empty)
  std::string seriesDescription;
  std::string modality;
  // instance
  std::string sopInstanceUid;
  std::string sopClassUid;
  int instanceNumber = 0;
  int rows = 0, columns = 0;  ///< 0 for non-image objects (an Encapsulated PDF)
  /// true when the file has no Study or Series Instance UID and one was synthesized from other
  /// attributes (patient ID, study date and time, series number, modality; deterministic, so
  /// the slices of one such series stay together), as DicomSeriesReader does.
  bool uidSynthesized = false;
};

/// Reads the header of `path` (Part 10 file or raw data set). nullopt when it is not a DICOM
/// file, is cut inside its header, or lacks a SOP Instance UID; `why` then says which. A missing
/// Study or Series Instance UID is synthesized (uidSynthesized). Never throws for a bad file.
std::optional<DicomHeader> readDicomHeader(const std::string& path, std::string* why = nullptr);

/// One instance of the database.
struct InstanceRecord {
  std::string sopInstanceUid;
  std::string sopClassUid;
  int instanceNumber = 0;
  std::string path;     ///< absolute path of the file (in storage, or where it was linked)
  bool copied = false;  ///< true: in the database's storage (removed with the study)
};

/// One series of a study.
struct SeriesRecord {
  std::string seriesInstanceUid;
  std::string seriesNumber;
  std::string description;
  std::string modality;
  int instanceCount = 0;
};

/// One study with its patient and its series (series in series-number order).
struct StudyRecord {
  std::string patientName, patientId, patientBirthDate, patientSex;
  std::string studyInstanceUid;
  std::string studyDate, studyTime, studyDescription, accessionNumber;
  std::string modalities;  ///< the series' modalities, distinct, joined by '\' ("CT\SR")
  int instanceCount = 0;
  std::vector<SeriesRecord> series;
};

/// What the database lists (every field optional; all given must match).
struct StudyFilter {
  /// Case-insensitive, matched against patient name, patient ID, study description and accession
  /// number; '*' and '?' are wildcards, else a substring match.
  std::string text;
  std::string dateFrom, dateTo;  ///< YYYYMMDD, inclusive; empty: open
  std::string modality;          ///< a study with a series of this modality
};

enum class ImportMode {
  Copy,  ///< copy the files into the database's storage (removed with the study)
  Link,  ///< keep them where they are; the database refers to them
};

struct ImportResult {
  int filesSeen = 0;                    ///< files looked at
  int added = 0;                        ///< instances added
  int duplicates = 0;                   ///< already in the database (same SOP Instance UID)
  int skipped = 0;                      ///< not DICOM, or without the UIDs (DICOMDIR, other files)
  int failed = 0;                       ///< DICOM but could not be copied or recorded
  std::vector<std::string> errors;      ///< one line per failure (the first 20)
  std::vector<std::string> studyUids;   ///< studies that got instances, in first-seen order
  std::vector<std::string> seriesUids;  ///< series that got instances, in first-seen order
};

class StudyDb {
 public:
  /// The schema this build writes (PRAGMA user_version).
  static constexpr int kSchemaVersion = 1;

  /// `<user data folder>/VirEn/studies.sqlite` (QStandardPaths::GenericDataLocation, e.g.
  /// $XDG_DATA_HOME or ~/.local/share, so that the workstation and viren-cli, whose application
  /// names differ, share one database; the folder is created on open).
  static std::string defaultPath();

  /// Opens `file`, creating it (and its folder) when absent and migrating an older schema.
  /// Throws IoError when it cannot be created or opened, is not a VirEn study database, or has a
  /// newer schema than kSchemaVersion.
  explicit StudyDb(const std::string& file);
  ~StudyDb();
  StudyDb(const StudyDb&) = delete;
  StudyDb& operator=(const StudyDb&) = delete;

  const std::string& file() const;
  /// Where copied files go: `<file without .sqlite>.storage`.
  std::string storageDir() const;
  int schemaVersion() const;

  /// Imports files and folders (folders recursively, symbolic links not followed). Progress is
  /// the files done of all (listing the folders is a busy stage); cancel is honoured between
  /// files and keeps what was committed (throws Canceled after committing the batch in hand).
  /// Throws IoError only when the database itself cannot be written (disk full, read-only);
  /// a bad file is counted, never thrown.
  ImportResult import(const std::vector<std::string>& paths, ImportMode mode,
                      const Progress::Range& progress);

  /// Studies matching `filter`, newest study date first, each with its series.
  std::vector<StudyRecord> studies(const StudyFilter& filter = {}) const;
  std::optional<StudyRecord> study(const std::string& studyInstanceUid) const;
  /// The instances of one series in instance-number order (then SOP Instance UID).
  std::vector<InstanceRecord> instances(const std::string& seriesInstanceUid) const;
  /// Every instance of a study (its series one after another).
  std::vector<InstanceRecord> studyInstances(const std::string& studyInstanceUid) const;

  /// Removes a study, its series and instances, its copied files and their emptied folders in
  /// storage (linked files stay). Returns false when the study is not in the database. Throws
  /// IoError when the database cannot be written.
  bool removeStudy(const std::string& studyInstanceUid);

 private:
  struct Impl;
  std::unique_ptr<Impl> d_;
};

}  // namespace viren::dicomnet
