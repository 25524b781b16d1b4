#pragma once
/// \file MetaImageFormat.h
/// MetaImage volumes (ITK MetaIO): .mha with the data in the same file, .mhd with a separate
/// data file. Parsed by VirEn itself because VTK's reader ignores TransformMatrix.

#include <optional>
#include <string>
#include <vector>

#include "viren/core/VolumeIO.h"

namespace viren::io {

/// Reads MetaImage: NDims 3 (or 4 with a last size of 1), DimSize, ElementSpacing (or
/// ElementSize), Offset / Origin / Position, TransformMatrix / Rotation / Orientation (read as
/// ITK does: the i-th group of three numbers is the world direction of grid axis i), ElementType
/// MET_UCHAR ... MET_DOUBLE (and 64-bit integers), BinaryDataByteOrderMSB / ElementByteOrderMSB,
/// CompressedData (zlib) with optional CompressedDataSize, HeaderSize, BinaryData False (ASCII),
/// ElementDataFile LOCAL or one file relative to the header. ElementNumberOfChannels must be 1.
class MetaImageReader : public VolumeReader {
 public:
  std::string formatName() const override { return "MetaImage"; }
  std::vector<std::string> fileFilters() const override { return {"*.mha", "*.mhd"}; }
  /// 2 when the start of the file looks like a MetaImage header ("ObjectType = Image" or an
  /// "NDims =" line), 1 for a .mha/.mhd name, else 0.
  int canRead(const std::string& path) const override;
  Volume read(const std::string& path, const Progress::Range& progress,
              const ReadOptions& options = {}) const override;

  /// Reads a MetaImage held in memory (the fuzzing entry point). A separate ElementDataFile is
  /// looked up in `baseDirForDetachedData`; when that is empty, only LOCAL data is accepted.
  static Volume readFromBuffer(const std::string& bytes, const std::string& baseDirForDetachedData,
                               const Progress::Range& progress = nullProgress().range());
};

/// Writes MetaImage as ITK writes it (TransformMatrix, Offset, ElementSpacing, DimSize,
/// little-endian). .mha: data attached (ElementDataFile = LOCAL); .mhd: data in <stem>.raw, or
/// <stem>.zraw when compressed. By default .mha is compressed (zlib) and .mhd is not.
class MetaImageWriter : public VolumeWriter {
 public:
  /// `compress`: force compression on or off; nullopt keeps the defaults above.
  explicit MetaImageWriter(std::optional<bool> compress = std::nullopt) : compress_(compress) {}
  std::string formatName() const override { return "MetaImage"; }
  std::vector<std::string> extensions() const override { return {".mha", ".mhd"}; }
  void write(const Volume& volume, const std::string& path,
             const Progress::Range& progress) const override;
  /// The file and, for .mhd, its data file <stem>.raw (or <stem>.zraw when compressed).
  std::vector<std::string> filesWritten(const std::string& path) const override;

  /// The header text. `dataFile` is "LOCAL" for attached data, else the data file name;
  /// `compressedSize` < 0 when the data are not compressed.
  static std::string header(const Volume& volume, const std::string& dataFile,
                            long long compressedSize);

 private:
  std::optional<bool> compress_;
};

}  // namespace viren::io
