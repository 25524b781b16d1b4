#pragma once
/// \file RawVoxels.h
/// Stored voxels to a Volume, shared by the formats VirEn parses itself (NRRD, NIfTI,
/// MetaImage): the limits a header's declared size is checked against before anything is
/// allocated, the voxel types found in files, and the conversion of stored values (byte order,
/// rescale slope/intercept, 64-bit types) into the ScalarType of a Volume, straight into the
/// volume or through a fixed buffer so that a read never holds a second copy of the data.
///
/// Every function throws viren::IoError with a message meant for the user.

#include <array>
#include <cstddef>
#include <cstdint>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "viren/core/Error.h"
#include "viren/core/ImageGeometry.h"
#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/io/ByteSource.h"

namespace viren::io {

// ---------------------------------------------------------------------------------------------
// Header limits
// ---------------------------------------------------------------------------------------------

/// Largest voxel data a header may declare (bytes, before any type conversion).
constexpr std::uint64_t kMaxVoxelBytes = 16ULL << 30;
/// Largest number of voxels a header may declare.
constexpr std::uint64_t kMaxVoxelCount = 1ULL << 31;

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

// ---------------------------------------------------------------------------------------------
// Stored voxels to a Volume
// ---------------------------------------------------------------------------------------------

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

/// Copies the voxels of `v` into a byte string in little-endian order.
std::string volumeBytesLittleEndian(const Volume& v);

/// Runs `body` and turns std::bad_alloc and other standard exceptions into IoError, so readers
/// only ever throw viren::Error (IoError or Canceled).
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
