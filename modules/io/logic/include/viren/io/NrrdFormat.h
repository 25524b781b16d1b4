#pragma once
/// \file NrrdFormat.h
/// NRRD volumes (teem / 3D Slicer): .nrrd with attached data, .nhdr with a detached data file.
/// Parsed by VirEn itself because VTK's reader drops the sign and direction of
/// `space directions` (see docs/pitfalls.md).

#include <string>
#include <vector>

#include "viren/core/VolumeIO.h"

namespace viren::io {

/// Reads NRRD: types of every spelling the spec allows (8 to 64-bit integers, float, double),
/// encodings raw, gzip/gz, ascii/text/txt and hex, both byte orders, `space` LPS/RAS/LAS,
/// `space directions` (oblique and mirrored), `space origin`, legacy `spacings`, `byte skip`,
/// `line skip` and a single detached `data file`. A fourth axis is accepted only when its size
/// is 1 (e.g. a one-component `list` axis). Throws IoError on anything else.
class NrrdReader : public VolumeReader {
 public:
  std::string formatName() const override { return "NRRD"; }
  std::vector<std::string> fileFilters() const override { return {"*.nrrd", "*.nhdr"}; }
  /// 2 when the file starts with the "NRRD000" magic, 1 for a .nrrd/.nhdr name, else 0.
  int canRead(const std::string& path) const override;
  Volume read(const std::string& path, const Progress::Range& progress,
              const ReadOptions& options = {}) const override;

  /// Reads a NRRD held in memory (the fuzzing entry point). A detached `data file` is looked up
  /// in `baseDirForDetachedData`; when that is empty, detached headers are refused.
  static Volume readFromBuffer(const std::string& bytes, const std::string& baseDirForDetachedData,
                               const Progress::Range& progress = nullProgress().range());
};

/// Writes NRRD that 3D Slicer reads: `space: left-posterior-superior`, `space directions`,
/// `space origin`, kinds domain domain domain, little endian. A .nrrd file gets attached data,
/// a .nhdr header a data file beside it (<stem>.raw.gz, or <stem>.raw without compression).
class NrrdWriter : public VolumeWriter {
 public:
  /// `compress`: gzip encoding (the default) or raw.
  explicit NrrdWriter(bool compress = true) : compress_(compress) {}
  std::string formatName() const override { return "NRRD"; }
  std::vector<std::string> extensions() const override { return {".nrrd", ".nhdr"}; }
  void write(const Volume& volume, const std::string& path,
             const Progress::Range& progress) const override;
  /// The header and, for .nhdr, its data file <stem>.raw.gz (or <stem>.raw).
  std::vector<std::string> filesWritten(const std::string& path) const override;

  /// The header text (ending with the blank line for attached data). `dataFile` is empty for
  /// attached data, else the detached data file name written into `data file:`.
  static std::string header(const Volume& volume, bool compress, const std::string& dataFile);

 private:
  bool compress_;
};

}  // namespace viren::io
