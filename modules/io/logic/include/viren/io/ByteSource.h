#pragma once
/// \file ByteSource.h
/// Bytes of the files VirEn parses itself (NRRD, NIfTI, MetaImage): bounded file reading, a
/// random-access ByteSource over a file or memory, the byte order of stored values, and the
/// small path helpers the header parsers need to find their data files.
///
/// Every function throws viren::IoError with a message meant for the user.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "viren/core/Error.h"

namespace viren::io {

// ---------------------------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------------------------

/// Size of a regular file in bytes; throws IoError when it does not exist or is not a file.
std::uint64_t fileSize(const std::string& path);

/// Reads a whole file. Throws IoError when it cannot be read or is larger than `maxBytes`.
std::string readFile(const std::string& path, std::uint64_t maxBytes);

/// Reads at most `maxBytes` from the start of a file (fewer when the file is shorter).
std::string readFilePrefix(const std::string& path, std::size_t maxBytes);

/// Writes `bytes` to `path` atomically (core AtomicFile); throws IoError on failure, leaving an
/// existing file as it was.
void writeFile(const std::string& path, std::string_view bytes);

/// Lower-case file name ending test, e.g. hasExtension("a/B.NII.GZ", ".nii.gz").
bool hasExtension(const std::string& path, std::string_view extension);

/// Directory part of a path ("" when it has none).
std::string parentDirectory(const std::string& path);

/// Joins a data file name found in a header to the header's directory (absolute names stay).
std::string resolveRelative(const std::string& baseDir, const std::string& name);

/// A random-access view of bytes: a whole file in memory or a file on disk. Lets raw voxels be
/// read straight into the volume without a second copy of the file.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  /// Total size in bytes.
  virtual std::uint64_t size() const = 0;
  /// Copies `n` bytes at `offset` into `dst`; throws IoError when the range is outside.
  virtual void read(std::uint64_t offset, void* dst, std::size_t n) const = 0;
  /// Name used in messages (a path, or "<memory>").
  virtual std::string name() const = 0;
  /// Bytes [offset, offset + n) as a string (n clipped to the end).
  std::string readString(std::uint64_t offset, std::size_t n) const;

  /// A source over bytes in memory (the string is kept alive by the source).
  static std::unique_ptr<ByteSource> fromMemory(std::shared_ptr<const std::string> bytes,
                                                std::string name = "<memory>");
  /// A source over a file on disk; throws IoError when it cannot be opened.
  static std::unique_ptr<ByteSource> fromFile(const std::string& path);
};

// ---------------------------------------------------------------------------------------------
// Byte order
// ---------------------------------------------------------------------------------------------

/// True on little-endian hosts.
bool hostIsLittleEndian();
/// Reverses the byte order of `count` elements of `elementSize` bytes (1, 2, 4 or 8) in place.
void swapBytes(void* data, std::size_t count, int elementSize);

/// Reads a value of type T at `offset`, swapping when `swap`; the range must be inside `bytes`.
template <typename T>
T readValue(std::string_view bytes, std::size_t offset, bool swap) {
  if (offset > bytes.size() || bytes.size() - offset < sizeof(T))
    throw IoError("header is too short: field at byte " + std::to_string(offset) +
                  " lies beyond its end");
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  if (swap) swapBytes(&v, 1, static_cast<int>(sizeof(T)));
  return v;
}

}  // namespace viren::io
