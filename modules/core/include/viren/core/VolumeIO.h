#pragma once
/// \file VolumeIO.h
/// Reader and writer interfaces that I/O plugins register, and the registry lookups that pick
/// one for a path.

#include <memory>
#include <string>
#include <vector>

#include "viren/core/Error.h"
#include "viren/core/Progress.h"
#include "viren/core/Registry.h"
#include "viren/core/Volume.h"

namespace viren {

/// What a read may do beyond the file it is given.
struct ReadOptions {
  /// Detached data files (NRRD `data file`, MetaImage `ElementDataFile`) that resolve outside
  /// the header's folder (absolute paths, `..`) are refused unless this is set
  /// (`viren-cli --allow-external-data`, a confirmation in the workstation).
  bool allowExternalData = false;
};

/// Thrown when a header names a data file outside its folder and ReadOptions does not allow it;
/// the workstation asks the user and reads again with allowExternalData.
class ExternalDataRefused : public IoError {
 public:
  ExternalDataRefused(const std::string& header, const std::string& dataFile);
  const std::string& header() const { return header_; }
  const std::string& dataFile() const { return dataFile_; }

 private:
  std::string header_, dataFile_;
};

/// Resolves a detached data file name of `headerPath` (relative names against the header's
/// folder) and refuses, with ExternalDataRefused, one outside that folder unless allowed.
std::string resolveDataFile(const std::string& headerPath, const std::string& name,
                            const ReadOptions& options);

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
  /// Reads the volume; throws IoError (bad input) or Canceled. Readers record every file they
  /// read in metadata().sourceFiles (header and data file, the slices of a series).
  virtual Volume read(const std::string& path, const Progress::Range& progress,
                      const ReadOptions& options = {}) const = 0;
};

/// Writes one format.
class VolumeWriter {
 public:
  virtual ~VolumeWriter() = default;
  virtual std::string formatName() const = 0;
  /// Extensions including the dot, lower case (".nrrd", ".nii.gz").
  virtual std::vector<std::string> extensions() const = 0;
  /// Writes the volume with its full geometry; throws IoError. Every file goes through
  /// AtomicFile: a failed write leaves existing files as they were.
  virtual void write(const Volume& volume, const std::string& path,
                     const Progress::Range& progress) const = 0;
  /// Every file write(path) creates or replaces (a .nhdr header and its data file).
  virtual std::vector<std::string> filesWritten(const std::string& path) const { return {path}; }
};

using ReaderRegistry = Registry<VolumeReader>;
using WriterRegistry = Registry<VolumeWriter>;

/// The reader that is most confident about `path`, or null.
const VolumeReader* findReader(const ReaderRegistry& readers, const std::string& path);
/// The writer whose extension ends `path` (longest match, case-insensitive), or null.
const VolumeWriter* findWriter(const WriterRegistry& writers, const std::string& path);

/// Reads `path` with the best reader; throws IoError when none can or when reading fails.
Volume readVolume(const ReaderRegistry& readers, const std::string& path,
                  const Progress::Range& progress, const ReadOptions& options = {});
/// Writes `path` with the writer its extension selects; throws IoError when none matches.
void writeVolume(const WriterRegistry& writers, const Volume& volume, const std::string& path,
                 const Progress::Range& progress);

/// Every file writing `path` creates or replaces ({path} when no writer matches).
std::vector<std::string> volumeOutputFiles(const WriterRegistry& writers, const std::string& path);
/// The files a volume was read from (metadata().sourceFiles, else its sourcePath).
std::vector<std::string> sourceFilesOf(const Volume& volume);

}  // namespace viren
