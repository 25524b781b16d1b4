#pragma once
/// \file VolumeIO.h
/// Reader and writer interfaces that I/O plugins register, and the registry lookups that pick
/// one for a path.

#include <memory>
#include <string>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Registry.h"
#include "viren/core/Volume.h"

namespace viren {

/// Reads one format. Implementations must never crash on bad input: they throw viren::IoError
/// with a clear message, and refuse absurd header sizes before allocating.
class VolumeReader {
 public:
  virtual ~VolumeReader() = default;
  /// Format name shown to the user ("NRRD", "DICOM series", ...).
  virtual std::string formatName() const = 0;
  /// File name patterns for open dialogs ("*.nrrd", "*.nhdr"); empty for folder readers.
  virtual std::vector<std::string> fileFilters() const = 0;
  /// How sure this reader is that it can read `path`: 0 = no, 1 = by name, 2 = by content.
  virtual int canRead(const std::string& path) const = 0;
  /// Reads the volume; throws IoError (bad input) or Canceled.
  virtual Volume read(const std::string& path, const Progress::Range& progress) const = 0;
};

/// Writes one format.
class VolumeWriter {
 public:
  virtual ~VolumeWriter() = default;
  virtual std::string formatName() const = 0;
  /// Extensions including the dot, lower case (".nrrd", ".nii.gz").
  virtual std::vector<std::string> extensions() const = 0;
  /// Writes the volume with its full geometry; throws IoError.
  virtual void write(const Volume& volume, const std::string& path,
                     const Progress::Range& progress) const = 0;
};

using ReaderRegistry = Registry<VolumeReader>;
using WriterRegistry = Registry<VolumeWriter>;

/// The reader that is most confident about `path`, or null.
const VolumeReader* findReader(const ReaderRegistry& readers, const std::string& path);
/// The writer whose extension ends `path` (longest match, case-insensitive), or null.
const VolumeWriter* findWriter(const WriterRegistry& writers, const std::string& path);

/// Reads `path` with the best reader; throws IoError when none can or when reading fails.
Volume readVolume(const ReaderRegistry& readers, const std::string& path,
                  const Progress::Range& progress);
/// Writes `path` with the writer its extension selects; throws IoError when none matches.
void writeVolume(const WriterRegistry& writers, const Volume& volume, const std::string& path,
                 const Progress::Range& progress);

}  // namespace viren
