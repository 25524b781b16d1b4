#pragma once
/// \file DicomSeriesReader.h
/// Reads a DICOM series (a folder of single-frame slices) into a Volume with GDCM's own C++ API
/// (never the VTK bridge, see docs/pitfalls.md). Files are found by content, grouped into series,
/// sorted by Image Position (Patient) along the slice normal and decoded (uncompressed, JPEG,
/// JPEG-LS, JPEG-2000, RLE) with Rescale Slope/Intercept applied.
///
/// Geometry: world = DICOM LPS mm; column 0 of the direction is the IOP row direction (increasing
/// column index i), column 1 the IOP column direction (increasing row index j), column 2 the slice
/// normal (row x column) along which the slices are sorted, k increasing. The origin is the IPP of
/// the first sorted slice; pixel rows go to j in file order (no flip).
///
/// Metadata: modality, series description and the patient and study identity of VolumeMetadata
/// (name as stored with its '^', ID, birth date, sex, study date and description, series number,
/// institution), trimmed of padding and in UTF-8 (ISO_IR 100 converted from Latin-1).
///
/// Robustness: every file passes a structural check (element lengths against the file size)
/// before GDCM parses it, because Debian's GDCM aborts (assert) on truncated files; GDCM then
/// parses only the checked bytes before the pixel data while scanning.
/// - A file cut before or inside its header cannot be attributed to a series: it is skipped
///   while scanning and counted in metadata().extra["skipped_files"] (and in the "no DICOM files
///   found" message when nothing else is left).
/// - A file whose header is complete but whose pixel data is cut short, too short for its
///   Rows x Columns, or cannot be decoded makes the read of its series fail with an IoError
///   naming the file; other series of the folder stay readable.
/// - Non-image DICOM objects (SR, presentation states, DICOMDIR) and non-DICOM files are skipped
///   silently.
/// Not supported (clear IoError): colour images, multi-frame files, gantry-tilted series.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "viren/core/ImageGeometry.h"
#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"

namespace viren::io {

/// Header facts of one DICOM file, collected while scanning.
struct DicomSliceInfo {
  std::string path;                                     ///< the file
  bool hasPosition = false;                             ///< Image Position (Patient) present
  Vec3 position{0, 0, 0};                               ///< Image Position (Patient), LPS mm
  bool hasOrientation = false;                          ///< Image Orientation (Patient) present
  std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};  ///< IOP: row direction, column direction
  int rows = 0;                                         ///< (0028,0010)
  int columns = 0;                                      ///< (0028,0011)
  int frames = 1;                                       ///< Number of Frames (1 for classic slices)
  int samplesPerPixel = 1;                              ///< 1 grey, 3 colour
  int bitsAllocated = 16;
  std::string photometric;  ///< MONOCHROME1, MONOCHROME2, RGB, ...
  bool hasPixelSpacing = false;
  double rowSpacing = 1.0;            ///< PixelSpacing[0]: distance between rows (j)
  double columnSpacing = 1.0;         ///< PixelSpacing[1]: distance between columns (i)
  double sliceThickness = 0.0;        ///< 0 when absent
  double spacingBetweenSlices = 0.0;  ///< 0 when absent
  bool hasInstanceNumber = false;
  int instanceNumber = 0;
  double slope = 1.0;                ///< Rescale Slope
  double intercept = 0.0;            ///< Rescale Intercept
  bool complete = true;              ///< false: the file ends inside its pixel data
  std::int64_t pixelDataBytes = -1;  ///< stored length of native pixel data, -1: compressed
};

/// One series found in a folder.
struct DicomSeriesInfo {
  std::string uid;               ///< Series Instance UID, or a synthesized key when it is empty
  bool uidSynthesized = false;   ///< true when `uid` was built from other attributes
  std::string description;       ///< Series Description
  std::string modality;          ///< Modality ("CT", "MR", ...)
  std::string seriesNumber;      ///< Series Number (text, may be empty)
  std::string patientName;       ///< Patient's Name as stored ("DOE^JANE"), in UTF-8
  std::string patientId;         ///< Patient ID
  std::string patientBirthDate;  ///< Patient's Birth Date, YYYYMMDD
  std::string patientSex;        ///< Patient's Sex: M, F or O
  std::string studyDate;         ///< YYYYMMDD
  std::string studyDescription;
  std::string studyInstanceUid;
  std::string institutionName;  ///< Institution Name
  std::string manufacturer;
  std::string folder;                               ///< the folder that was scanned
  std::array<std::int64_t, 3> dimensions{0, 0, 0};  ///< columns, rows, number of files
  std::vector<DicomSliceInfo> slices;               ///< one per file, in file-name order
  int skippedFiles = 0;  ///< DICOM-looking files of the scan that could not be parsed

  /// Number of files of the series.
  std::size_t fileCount() const { return slices.size(); }
  /// One line for lists: e.g. `#3 CT "CT Body 3.0", 20 files, 512 x 512`.
  std::string label() const;
};

/// DICOM series reader. `read(path)` takes a folder (the series with the most files is read;
/// the others are listed in metadata().extra["other_series"]) or one DICOM file (the series it
/// belongs to is read from its folder).
class DicomSeriesReader : public VolumeReader {
 public:
  DicomSeriesReader();

  std::string formatName() const override { return "DICOM series"; }
  std::vector<std::string> fileFilters() const override { return {}; }
  /// For a DICOM file 2, for another file 0. A folder gets a quick, bounded look (the first 256
  /// files, 2,048 entries, sub-folders included, each sniffed by its first 132 bytes): 2 when a
  /// DICOM file is among them, 0 when the whole folder was seen without one, 1 ("may be") for
  /// a larger folder: read() then searches all of it, with progress and cancel. Never throws.
  int canRead(const std::string& path) const override;
  /// Reads a folder or the series of one file; throws IoError or Canceled.
  Volume read(const std::string& path, const Progress::Range& progress,
              const ReadOptions& options = {}) const override;

  /// Lists the series of a folder and its sub-folders (DICOMDIR itself and non-DICOM files are
  /// skipped), largest first. Every file is looked at, to the end of the folder (one read of
  /// 132 bytes for a file that is not DICOM); progress is the files looked at of all, listing
  /// the folder is a busy stage; cancel is honoured within a file. Throws IoError when the
  /// folder does not exist or holds no DICOM image file ("no DICOM files found in <dir> (N
  /// files looked at)"), Canceled when canceled.
  std::vector<DicomSeriesInfo> scanFolder(const std::string& dir,
                                          const Progress::Range& progress) const;
  /// Reads one series returned by scanFolder(). Throws IoError (inconsistent or corrupt series)
  /// or Canceled.
  Volume readSeries(const DicomSeriesInfo& series, const Progress::Range& progress) const;

  /// Decoding threads (default: hardware concurrency, at most 4). 1 decodes on the caller's
  /// thread.
  void setMaxThreads(unsigned n) { maxThreads_ = n == 0 ? 1 : n; }
  unsigned maxThreads() const { return maxThreads_; }

  /// True when `path` is a regular file that is a DICOM image by content (preamble "DICM" at
  /// byte 128, or a well-formed data set without preamble, with pixel data), structurally
  /// complete, and not a DICOMDIR.
  static bool isDicomFile(const std::string& path);

 private:
  unsigned maxThreads_;
};

}  // namespace viren::io
