#pragma once
/// \file Dimse.h
/// DICOM networking with a PACS node on DCMTK's network API (DcmSCU, DcmStorageSCP): C-ECHO,
/// C-FIND (Study Root, study and series level), C-GET, C-MOVE to the workstation's own storage
/// SCP (started for the retrieve on LocalAe::port) and C-STORE.
///
/// Every call opens one association and closes it. Timeouts (NetOptions) bound each step: a node
/// that does not answer, refuses the association (unknown called or calling AE title), or drops
/// the connection ends with a DimseError whose message says which, within the timeouts, never a
/// hang. Cancel (Progress) is honoured between instances and aborts the association.
/// Thread-safe in the sense that separate calls may run on separate threads.

#include <map>
#include <string>
#include <vector>

#include "viren/core/Error.h"
#include "viren/core/Progress.h"

namespace viren::dicomnet {

/// A failed network operation: unreachable node, refused association, a failure status, a
/// timeout, a dropped connection. `viren-cli pacs` exits 2 with its message.
class DimseError : public Error {
 public:
  using Error::Error;
};

/// A remote DICOM node (a PACS).
struct PacsNode {
  std::string name;       ///< what the user calls it ("Orthanc"); not sent
  std::string calledAet;  ///< its AE title
  std::string host;
  int port = 104;
};

/// The workstation's own application entity.
struct LocalAe {
  std::string aet = "VIREN";  ///< calling AE title (and the C-MOVE destination)
  int port = 11112;           ///< the storage SCP's port for C-MOVE (started on demand)
};

struct NetOptions {
  int connectTimeoutSeconds = 10;  ///< TCP connect and association negotiation
  int dimseTimeoutSeconds = 30;    ///< waiting for one DIMSE message
};

/// C-ECHO. Throws DimseError.
void echo(const PacsNode& node, const LocalAe& local, const NetOptions& options = {});

enum class QueryLevel { Study, Series };

/// A C-FIND query (Study Root). Empty fields are returned but not matched.
struct FindQuery {
  QueryLevel level = QueryLevel::Study;
  std::string patientName;  ///< wildcards '*' and '?'
  std::string patientId;
  std::string studyDateFrom;  ///< YYYYMMDD; with studyDateTo a range, empty ends open
  std::string studyDateTo;
  std::string modality;  ///< study level: ModalitiesInStudy; series level: Modality
  std::string accessionNumber;
  std::string studyInstanceUid;  ///< required for the series level (the study's series)
};

/// One match: DICOM keyword -> value, e.g. "PatientName", "PatientID", "PatientBirthDate",
/// "PatientSex", "StudyInstanceUID", "StudyDate", "StudyTime", "StudyDescription",
/// "AccessionNumber", "ModalitiesInStudy", "NumberOfStudyRelatedSeries",
/// "NumberOfStudyRelatedInstances"; at series level also "SeriesInstanceUID", "SeriesNumber",
/// "SeriesDescription", "Modality", "NumberOfSeriesRelatedInstances". Values are trimmed, in
/// UTF-8; an attribute the node did not return is absent.
using FindMatch = std::map<std::string, std::string>;

/// C-FIND. Throws DimseError (also for a series-level query without studyInstanceUid) or
/// Canceled.
std::vector<FindMatch> find(const PacsNode& node, const LocalAe& local, const FindQuery& query,
                            const NetOptions& options = {},
                            const Progress::Range* progress = nullptr);

struct RetrieveResult {
  int completed = 0;               ///< instances received and written
  int failed = 0;                  ///< sub-operations the node reported failed
  int warning = 0;                 ///< sub-operations with a warning
  std::vector<std::string> files;  ///< the files written, in arrival order
};

/// C-GET of a study (or one of its series when seriesUid is not empty) into `outDir` (created
/// when absent): each instance as `<outDir>/<SOP Instance UID>.dcm`, written to a temporary file
/// and renamed. Progress per instance (from the node's remaining/completed counts). Throws
/// DimseError or Canceled (files already written stay).
RetrieveResult get(const PacsNode& node, const LocalAe& local, const std::string& studyUid,
                   const std::string& seriesUid, const std::string& outDir,
                   const Progress::Range& progress, const NetOptions& options = {});

/// C-MOVE of a study or series to `local.aet`, received by a storage SCP this call starts on
/// `local.port` for its duration (the node must know local.aet at this host and port). Files as
/// get(). Throws DimseError (the port in use included) or Canceled.
RetrieveResult move(const PacsNode& node, const LocalAe& local, const std::string& studyUid,
                    const std::string& seriesUid, const std::string& outDir,
                    const Progress::Range& progress, const NetOptions& options = {});

struct StoreResult {
  int sent = 0;                     ///< instances the node accepted (success or warning status)
  int failed = 0;                   ///< refused by the node or unreadable
  std::vector<std::string> errors;  ///< one line per failure (the first 20)
};

/// The DICOM files among `paths` (folders recursively, by content), sorted.
std::vector<std::string> collectDicomFiles(const std::vector<std::string>& paths);

/// C-STORE of `files` in one association (presentation contexts from their SOP classes and
/// transfer syntaxes). Throws DimseError when the association fails; a refused instance is
/// counted in StoreResult::failed.
StoreResult store(const PacsNode& node, const LocalAe& local, const std::vector<std::string>& files,
                  const Progress::Range& progress, const NetOptions& options = {});

}  // namespace viren::dicomnet
