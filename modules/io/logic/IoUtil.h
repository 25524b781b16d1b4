#pragma once
/// \file IoUtil.h
/// Helpers shared by the volume formats VirEn parses itself (NRRD, NIfTI, MetaImage): bounded
/// file reading, gzip/zlib streams that grow as data arrives, byte order, header text parsing,
/// header size limits checked before any allocation, and conversion of stored voxel types to the
/// ScalarType of a Volume.
///
/// Every function throws viren::IoError with a message meant for the user.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "viren/core/ImageGeometry.h"
#include "viren/core/Progress.h"
#include "viren/core/Volume.h"

namespace viren::io {

/// Largest voxel data a header may declare (bytes, before any type conversion).
constexpr std::uint64_t kMaxVoxelBytes = 16ULL << 30;
/// Largest number of voxels a header may declare.
constexpr std::uint64_t kMaxVoxelCount = 1ULL << 31;
/// Largest text header we read (NRRD, MetaImage). Real headers are a few KB.
constexpr std::size_t kMaxHeaderBytes = 16u << 20;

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
// Compression
// ---------------------------------------------------------------------------------------------

/// True when the bytes start with the gzip magic (1f 8b).
bool isGzip(std::string_view bytes);

/// Incremental gzip / zlib decompression (the wrapper is detected; concatenated gzip members are
/// followed). The output grows as data arrives: nothing of a declared size is allocated up front.
class Inflater {
 public:
  /// `compressed` must stay alive while the Inflater is used. `what` names the data in messages.
  Inflater(std::string_view compressed, std::string what);
  ~Inflater();
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;

  /// Appends decompressed bytes to `out` until out.size() == target or the stream ends. Throws
  /// IoError on corrupt data. Returns true when the target was reached.
  bool inflateTo(std::string& out, std::uint64_t target, const Progress::Range* progress = nullptr);

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// Decompresses exactly `expectedBytes` bytes (gzip or zlib) and stops there. Throws IoError when
/// the stream is corrupt or ends early ("compressed data ends after N of M bytes").
std::string inflateExactly(std::string_view compressed, std::uint64_t expectedBytes,
                           const std::string& what, const Progress::Range* progress = nullptr);

/// Compresses to gzip members of 1 MiB input each with libdeflate (GzipStream.h); `level` is
/// libdeflate's (1 fastest .. 12).
std::string gzipCompress(std::string_view data, int level = 1);
/// Compresses with a zlib wrapper (what MetaImage's CompressedData uses), libdeflate.
std::string zlibCompress(std::string_view data, int level = 1);

// ---------------------------------------------------------------------------------------------
// Byte order
// ---------------------------------------------------------------------------------------------

/// True on little-endian hosts.
bool hostIsLittleEndian();
/// Reverses the byte order of `count` elements of `elementSize` bytes (1, 2, 4 or 8) in place.
void swapBytes(void* data, std::size_t count, int elementSize);

/// Reads a value of type T at `offset`, swapping when `swap`; the range must be inside `bytes`.
template <typename T>
T readValue(std::string_view bytes, std::size_t offset, bool swap);

// ---------------------------------------------------------------------------------------------
// Text
// ---------------------------------------------------------------------------------------------

/// Removes leading and trailing white space (space, tab, CR, LF, FF, VT).
std::string trim(std::string_view s);
/// ASCII lower case.
std::string toLower(std::string_view s);
/// Splits on runs of white space; no empty parts.
std::vector<std::string> splitWhitespace(std::string_view s);
/// Splits on one separator character; keeps empty parts.
std::vector<std::string> split(std::string_view s, char separator);
/// Parses a whole string as a number (C locale); nullopt when it is not one. Accepts "nan"/"inf".
std::optional<double> parseDouble(std::string_view s);
/// Parses a whole string as an integer; nullopt when it is not one or out of range.
std::optional<std::int64_t> parseInt(std::string_view s);
/// Formats a double so that it reads back to the same value ("%.17g", shortest form tried first).
std::string formatDouble(double v);
/// "3.6 TB", "512 MB", "4000 bytes".
std::string humanBytes(double bytes);

/// At most `maxChars` of `s` for quoting header text in a message: control and non-ASCII bytes
/// become '?', so binary junk never cuts or garbles an error message.
std::string printable(std::string_view s, std::size_t maxChars = 60);

/// Parses exactly `n` numbers separated by white space; throws IoError naming `field` otherwise.
std::vector<double> parseNumbers(std::string_view s, std::size_t n, const std::string& field);

// ---------------------------------------------------------------------------------------------
// Header limits
// ---------------------------------------------------------------------------------------------

/// Checks dimensions a header declares before anything is allocated and returns the number of
/// voxel bytes. Refuses dimensions <= 0, more than kMaxVoxelCount voxels, more than kMaxVoxelBytes
/// bytes, and - when `availableBytes` >= 0 (raw data) - fewer bytes in the file than declared.
/// `field` names the header field in messages, e.g. "NRRD header: 'sizes'".
std::uint64_t checkDeclaredSize(const std::array<std::int64_t, 3>& dims, int bytesPerVoxel,
                                std::int64_t availableBytes, const std::string& field);

// ---------------------------------------------------------------------------------------------
// Stored voxel types
// ---------------------------------------------------------------------------------------------

/// Voxel types found in files (a superset of ScalarType).
enum class StoredType {
  UInt8,
  Int8,
  UInt16,
  Int16,
  UInt32,
  Int32,
  UInt64,
  Int64,
  Float32,
  Float64
};

/// Bytes per voxel.
int storedTypeSize(StoredType t);
/// "uint8", "int64", ...
std::string storedTypeName(StoredType t);
/// The stored type of a ScalarType.
StoredType toStoredType(ScalarType t);
/// The ScalarType that holds a stored type exactly (none for 64-bit integers).
std::optional<ScalarType> toScalarIfExact(StoredType t);

/// Checks a geometry read from a header: finite origin, spacing in (1e-9, 1e9) mm, a direction
/// with non-degenerate columns. Normalises the direction columns and, when they are not
/// orthogonal (sheared headers), replaces them with the nearest orthonormal set; `warning`
/// then receives a note. Throws IoError naming `format` when the geometry is unusable.
void checkAndCleanGeometry(ImageGeometry& g, const std::string& format, std::string* warning);

/// Splits a 3x4 index-to-world affine (columns = axis steps, last column = origin) into origin,
/// spacing (column lengths) and direction (unit columns). Throws IoError when a column is zero.
ImageGeometry geometryFromAffine(const std::array<double, 12>& rowMajor3x4,
                                 const std::array<std::int64_t, 3>& dims,
                                 const std::string& format);

/// Builds a Volume from stored voxels. `bytes` holds voxelCount * storedTypeSize(stored) bytes in
/// the file's byte order (`bigEndian`); it is swapped in place when needed. `slope`/`intercept`
/// (value = slope * stored + intercept; slope 0 or non-finite means none) are applied. The
/// volume keeps the stored type when it can hold the result exactly; integral results that do
/// not fit go to the smallest signed integer type that holds them, others to float32 (float64
/// data stays float64; 64-bit integers go to 32-bit types when they fit, else float64).
Volume makeVolume(const ImageGeometry& g, StoredType stored, bool bigEndian, std::string& bytes,
                  double slope = 1.0, double intercept = 0.0);

/// Reads raw voxels from `src` at `offset` (bounds already checked by checkDeclaredSize) and
/// builds the Volume as makeVolume does. Reads straight into the volume when no conversion is
/// needed. Reports progress and honours cancel.
Volume readRawVolume(const ByteSource& src, std::uint64_t offset, const ImageGeometry& g,
                     StoredType stored, bool bigEndian, double slope, double intercept,
                     const Progress::Range& progress);

/// Stored voxel bytes read in order, for convertVolume: read() fills exactly `n` bytes (throws
/// IoError when the data ends), restart() goes back to the first voxel for a second pass.
class VoxelStream {
 public:
  virtual ~VoxelStream() = default;
  virtual void read(void* dst, std::size_t n) = 0;
  virtual void restart() = 0;
};

/// True when stored voxels need no conversion: the volume keeps the stored type and values.
bool storedIsVolumeType(StoredType stored, double slope, double intercept);

/// Builds the volume of a conversion (rescale, byte order, a type change) from `in`, through an
/// 8 MB buffer: when the target type depends on the values' range (rescaled integers, 64-bit
/// types) a first pass finds the range and a second converts, so the read peaks at the
/// converted volume plus the buffer. Chooses the type as makeVolume does.
Volume convertVolume(VoxelStream& in, const ImageGeometry& g, StoredType stored, bool bigEndian,
                     double slope, double intercept, const Progress::Range& progress);

/// Parses `count` numbers of ASCII voxel data (white space or commas between them) into stored
/// bytes in host order. Throws IoError when there are fewer numbers or a token is not a number.
std::string parseAsciiVoxels(std::string_view text, std::uint64_t count, StoredType stored,
                             const std::string& format);

/// Runs `body` and turns std::bad_alloc and other standard exceptions into IoError, so readers
/// only ever throw viren::Error (IoError or Canceled).
template <typename F>
decltype(auto) guardReader(const std::string& what, F&& body);

/// Copies the voxels of `v` into a byte string in little-endian order.
std::string volumeBytesLittleEndian(const Volume& v);

}  // namespace viren::io

// ---- templates -------------------------------------------------------------------------------
#include <cstring>
#include <new>
#include <stdexcept>

#include "viren/core/Error.h"

namespace viren::io {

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

template <typename F>
decltype(auto) guardReader(const std::string& what, F&& body) {
  try {
    return body();
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw IoError(what + ": not enough memory to read the volume");
  } catch (const std::exception& e) {
    throw IoError(what + ": " + e.what());
  }
}

}  // namespace viren::io
