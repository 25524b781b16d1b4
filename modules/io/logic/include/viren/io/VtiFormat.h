#pragma once
/// \file VtiFormat.h
/// VTK XML image data (.vti) through vtkXMLImageDataReader / vtkXMLImageDataWriter, with the
/// direction matrix (VTK >= 9 writes and reads the `Direction` attribute). Errors of VTK's reader
/// and XML parser are caught with observers and become viren::IoError.

#include <string>
#include <vector>

#include "viren/core/VolumeIO.h"

namespace viren::io {

/// Reads .vti: origin, spacing (a negative spacing is folded into the direction), direction
/// matrix and a non-zero extent start. Single-component scalars only (the active scalars, or
/// the only point-data array); throws IoError otherwise.
class VtiReader : public VolumeReader {
 public:
  std::string formatName() const override { return "VTK XML image"; }
  std::vector<std::string> fileFilters() const override { return {"*.vti"}; }
  /// 2 when the file starts like `<VTKFile ... type="ImageData"`, 1 for a .vti name, else 0.
  int canRead(const std::string& path) const override;
  Volume read(const std::string& path, const Progress::Range& progress,
              const ReadOptions& options = {}) const override;
};

/// Writes .vti (appended raw binary data, zlib compressed) with origin, spacing and direction.
class VtiWriter : public VolumeWriter {
 public:
  std::string formatName() const override { return "VTK XML image"; }
  std::vector<std::string> extensions() const override { return {".vti"}; }
  void write(const Volume& volume, const std::string& path,
             const Progress::Range& progress) const override;
};

}  // namespace viren::io
