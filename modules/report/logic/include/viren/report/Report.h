#pragma once
/// \file Report.h
/// The reading's report: what it shows (ReportContent), taken from a study (gatherInput on the
/// GUI thread, then buildContent anywhere), and its three outputs: self-contained HTML (images
/// as base64 PNG data URIs), PDF (QTextDocument with the same HTML, A4, through QPdfWriter) and
/// DICOM (an Encapsulated PDF instance in the volume's Study Instance UID, and the key images as
/// Secondary Capture instances beside it). Every file goes through AtomicFile: a failed write
/// leaves the old files untouched.
///
/// Threads: gatherInput() and renderMissingImages() on the GUI thread (the study; OpenGL for the
/// endoscopic and overview images: a display or Xvfb); buildContent(), the encoders and
/// writeReport() on any thread. Text layout (the plot's labels, the PDF) needs a QGuiApplication
/// (the CLI's report command makes one on the offscreen platform).
///
/// Lengths in mm with one decimal.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "viren/core/DerivedItems.h"
#include "viren/core/Finding.h"
#include "viren/core/Measurement.h"
#include "viren/core/PathItem.h"
#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/measure/Profile.h"

namespace viren {
class Study;
}

namespace viren::report {

struct ReportOptions {
  bool anonymize = false;  ///< no patient name, ID or birth date anywhere; "anonymized" shown
  std::string impression;  ///< free text typed before the export
  int keyImageSize = 256;  ///< pixels per side of a key image rendered for the report
  int overviewSize = 512;  ///< pixels per side of the overview image
  /// Window/level of the slice key images (HU); the lung window shows air-filled lumens.
  double window = 1500, level = -600;
};

/// What a report needs from a study, copied or shared (const) so that the study may change
/// while the report is written.
struct ReportInput {
  VolumeMetadata metadata;              ///< of the reported volume
  std::shared_ptr<const Volume> ct;     ///< the reported volume (slices, endoscopic view)
  std::string organ;                    ///< the label's name, else the label map's name
  double segmentationVolumeMl = -1;     ///< the organ's voxels times the voxel volume; -1: none
  std::shared_ptr<const Volume> mask;   ///< the label map (a lumen is prepared from it if needed)
  int label = 0;                        ///< the organ's label value in `mask` (0: every nonzero)
  std::shared_ptr<const Volume> lumen;  ///< the path's lumen (LumenItem), may be null
  bool hasPath = false;
  PathData path;
  vtkSmartPointer<vtkPolyData> surface;  ///< the organ's mesh (SurfaceItem), may be null
  /// The findings in order along the path, their sizes (findingSizeMm) beside them.
  std::vector<FindingData> findings;
  std::vector<double> findingSizesMm;
  std::vector<NamedMeasurement> measurements;
  std::string overviewPng;  ///< rendered by renderMissingImages (empty: none)
  /// The wall's coverage of the path flown (CoverageItem of its surface): seen percent (-1:
  /// none), reviewed percent and what was flown.
  double coverageSeenPercent = -1;
  double coverageReviewedPercent = 0;
  std::string coverageFlown;
};

/// Takes the report's input from `study` for `volume` (0: the active volume). Throws
/// viren::Error when the study has no such volume.
ReportInput gatherInput(const Study& study, ItemId volume = 0);

/// Renders the images the input lacks: the key images of findings that have none (the
/// endoscopic view from the finding's camera, the axial, coronal and sagittal slices through its
/// point, the overview with its marker) and the report's overview (the organ's surface, the path
/// and the numbered findings). The surface is extracted from the lumen when the input has none.
/// The endoscopic and overview images need an OpenGL context (viren::Error without one).
/// Returns the number of key images added.
int renderMissingImages(ReportInput& input, const ReportOptions& options,
                        const Progress::Range& progress = nullProgress().range());

struct FindingRow {
  int number = 0;  ///< 1, 2, ... in path order
  std::string category;
  double locationMm = -1;  ///< arc length along the path (-1: not on a path)
  double sizeMm = 0;       ///< 0: none
  std::string note;
  std::string confidence;  ///< confidenceName
  std::vector<KeyImage> keyImages;
};

struct MeasurementRow {
  std::string name, kind, value, unit;  ///< value formatted (one decimal), "" for a point
};

/// The report as shown: text already formatted, images as PNG.
struct ReportContent {
  bool anonymized = false;
  /// (label, value) pairs in order: the header from the volume's metadata, the procedure.
  std::vector<std::pair<std::string, std::string>> header, procedure;
  std::vector<FindingRow> findings;
  std::vector<MeasurementRow> measurements;
  std::vector<measure::Stenosis> stenoses;
  std::string profilePng;   ///< the lumen profile plot (empty: no path or lumen)
  std::string overviewPng;  ///< the overview with the findings' markers (empty: none)
  std::string impression;
  std::string created;  ///< date and time the content was built (ISO 8601)

  /// The identity a DICOM export copies (empty when anonymized: name, ID, birth date).
  struct Dicom {
    std::string studyInstanceUid, patientName, patientId, patientBirthDate, patientSex, studyDate,
        studyDescription, institutionName, modality, seriesDescription;
  } dicom;
};

/// Builds the content (any thread): the header and procedure, the tables, the lumen profile
/// (computeProfile on the path's lumen, prepared from the mask when the input has none) with its
/// stenoses and its plot. Honours cancel (viren::Canceled).
ReportContent buildContent(const ReportInput& input, const ReportOptions& options,
                           const Progress::Range& progress = nullProgress().range());

/// One decimal: "12.3" (lengths in mm, volumes in ml).
std::string oneDecimal(double v);

/// The self-contained HTML page (UTF-8): every image a data:image/png;base64 URI, every text
/// escaped, no external reference.
std::string reportHtml(const ReportContent& content);

/// The PDF (A4) of the same HTML laid out by QTextDocument. `pages` (when given) receives the
/// page count.
std::string reportPdf(const ReportContent& content, int* pages = nullptr);

/// The SOP classes the DICOM export writes.
inline constexpr const char* kEncapsulatedPdfSopClass = "1.2.840.10008.5.1.4.1.1.104.1";
inline constexpr const char* kSecondaryCaptureSopClass = "1.2.840.10008.5.1.4.1.1.7";

/// DICOM Part 10 files: the Encapsulated PDF instance of `pdf`, and one Secondary Capture
/// instance per key image (findings in order, then the overview), all in the content's Study
/// Instance UID (a new one when the volume had none) and one new series each (report, key
/// images), with the patient and study attributes copied (or anonymized).
struct DicomFiles {
  std::string pdfInstance;
  std::vector<std::string> keyImageInstances;
};
DicomFiles reportDicom(const ReportContent& content, const std::string& pdf);

/// The files writing `out` creates: `out`, and for a .dcm the key images' Secondary Capture
/// files beside it, OUT_key01.dcm, OUT_key02.dcm, ... (OUT without its .dcm).
std::vector<std::string> reportOutputs(const ReportContent& content, const std::string& out);

/// Writes the report by `out`'s extension (.html, .pdf, .dcm; case-insensitive). Throws
/// viren::Error for another extension, IoError when a write fails (every old file untouched:
/// the files are finished before any replaces its old one).
void writeReport(const ReportContent& content, const std::string& out,
                 const Progress::Range& progress = nullProgress().range());

}  // namespace viren::report
