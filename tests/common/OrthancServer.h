#pragma once
// A real DICOM server for the network tests: Debian's Orthanc (/usr/sbin/Orthanc, package
// `orthanc`) started as a child process with a temporary configuration (storage, index and
// configuration in a temporary folder, DICOM and HTTP on free ports, HTTP on localhost only, no
// authentication, the called AE title checked) and stopped by the destructor. Instances are
// uploaded through its REST API (POST /instances) and counted (GET /statistics). Also the
// synthetic DICOM data the tests fill it with (CT series, an Encapsulated PDF) and copies of
// ../shared/data/dicom_jpeg2000_series with the UIDs it lacks.

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

class QProcess;
class QTemporaryDir;

namespace viren::test {

/// A TCP port nobody listens on at the moment (bound to port 0 on 127.0.0.1, read back,
/// closed). Returns 0 when no port could be bound.
int freeTcpPort();

/// Where the tests skip when Orthanc is missing.
inline constexpr const char* kOrthancMissing =
    "Orthanc not installed (packaging/install-deps.sh installs it)";

class OrthancServer {
 public:
  struct Options {
    std::string aet = "ORTHANC";
    /// DicomModalities: name -> {AE title, host, port}; the known calling AEs and the C-MOVE
    /// destinations (Orthanc allows them echo, find, get, move and store).
    std::map<std::string, std::tuple<std::string, std::string, int>> modalities;
    /// DicomScpTimeout: seconds Orthanc keeps an idle association open.
    int scpTimeoutSeconds = 30;
  };

  OrthancServer();
  explicit OrthancServer(Options options);
  ~OrthancServer();
  OrthancServer(const OrthancServer&) = delete;
  OrthancServer& operator=(const OrthancServer&) = delete;

  /// Starts Orthanc and waits (at most 20 s) until its HTTP port answers. False with the reason
  /// (kOrthancMissing when the executable is absent, the tail of its log when it exits or does
  /// not answer) in `why`.
  bool start(std::string* why);
  /// Stops Orthanc (SIGTERM, 0.3 s, then SIGKILL: its storage is thrown away). Also done by
  /// the destructor.
  void stop();

  int dicomPort() const { return dicomPort_; }
  int httpPort() const { return httpPort_; }
  std::string aet() const { return options_.aet; }
  /// Orthanc's log so far (stdout and stderr), for failure messages.
  std::string log() const;

  /// POST /instances with the file's bytes. False with Orthanc's answer in `why`.
  bool upload(const std::string& dicomFile, std::string* why);
  /// Uploads every file; false at the first failure.
  bool uploadAll(const std::vector<std::string>& files, std::string* why);
  /// CountInstances of GET /statistics; -1 on failure.
  int countInstances();
  /// One HTTP request to Orthanc's REST API; returns the HTTP status (-1 when there is no
  /// answer) and the body in `body`.
  int http(const std::string& method, const std::string& path, const std::string& requestBody,
           std::string* body);

 private:
  Options options_;
  std::unique_ptr<QTemporaryDir> dir_;
  std::unique_ptr<QProcess> process_;
  int dicomPort_ = 0;
  int httpPort_ = 0;
};

/// A synthetic series for the server: `slices` axial int16 slices of `cols` x `rows` voxels
/// (CT Image Storage, explicit VR little endian), SOP Instance UIDs `<seriesUid>.<k+1>`.
struct SyntheticSeries {
  std::string characterSet;  ///< (0008,0005), e.g. "ISO_IR 100" for a Latin-1 patientName
  std::string patientName = "DOE^JANE";
  std::string patientId = "P1";
  std::string patientBirthDate = "19700101";
  std::string patientSex = "F";
  std::string studyUid;
  std::string studyDate = "20240101";
  std::string studyTime = "120000";
  std::string studyDescription = "CT COLON";
  std::string accessionNumber;
  std::string seriesUid;
  std::string seriesNumber = "1";
  std::string seriesDescription = "AXIAL";
  std::string modality = "CT";
  int slices = 3;
  int cols = 16;
  int rows = 16;
};

/// Writes the series into `dir` (created) as `<k+1>.dcm`; returns the files, empty on failure.
std::vector<std::string> writeSyntheticSeries(const std::string& dir, const SyntheticSeries& s);

/// Writes an Encapsulated PDF instance (SOP class 1.2.840.10008.5.1.4.1.1.104.1) holding
/// `pdfBytes` into `file`, with the series' patient and study and its seriesUid, modality DOC.
bool writeEncapsulatedPdf(const std::string& file, const SyntheticSeries& identity,
                          const std::string& sopInstanceUid, const std::string& pdfBytes);

/// Copies of the real JPEG-2000 series (../shared/data/dicom_jpeg2000_series; its Study,
/// Series and SOP Instance UIDs and SOP Class UID are empty, and Orthanc refuses instances
/// without them) into `dir`, with those UIDs filled (the SOP ones from the file meta header),
/// patient ID `patientId`. Returns the files; empty when the data is absent (`why` says so) or
/// a copy failed.
std::vector<std::string> writeJpeg2000Copies(const std::string& dir, const std::string& studyUid,
                                             const std::string& seriesUid,
                                             const std::string& patientId, std::string* why);

}  // namespace viren::test
