#pragma once
/// \file GzipStream.h
/// Streaming gzip / zlib for the volume formats, with bounded memory and libdeflate speed.
///
/// Reading: `InflateStream` pulls compressed bytes from a ByteSource through a fixed input
/// buffer and inflates straight into the caller's memory (the volume's voxel buffer), so a read
/// peaks at the volume plus a few MB; skipped bytes (NRRD `byte skip`, NIfTI `vox_offset`) are
/// inflated into a fixed scratch buffer and dropped. Members that VirEn wrote (each carries its
/// compressed size in a gzip extra field, subfield 'V','Z') are decoded by libdeflate, two
/// members at a time on two threads; other gzip and zlib streams go through zlib's streaming
/// inflate.
///
/// Writing: `GzipMemberWriter` cuts the data into 1 MiB blocks, compresses them with libdeflate
/// on both cores and writes them as independent gzip members in order to an AtomicFile. Every
/// gzip reader reads concatenated members (zlib's gzread, teem/ITK/3D Slicer, Python's gzip).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "viren/core/AtomicFile.h"
#include "viren/io/ByteSource.h"
#include "viren/io/RawVoxels.h"

namespace viren::io {

/// Bytes of a gzip stream that may be inflated only to be skipped (NRRD `byte skip`, NIfTI
/// `vox_offset` of a .nii.gz): real headers skip a few KB; more is refused as a bomb.
constexpr std::uint64_t kMaxCompressedSkipBytes = 64ULL << 20;
/// DEFLATE cannot expand data by more than about 1032:1; a header declaring more than this
/// many bytes per compressed byte is refused before anything is inflated.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

/// libdeflate level used for everything VirEn compresses (chosen for speed; see ARCHITECTURE).
constexpr int kGzipLevel = 1;

/// Refuses (IoError naming `what`) a compressed region of `compressedBytes` that would have to
/// inflate to `declaredBytes`: beyond DEFLATE's maximum ratio the data is truncated or crafted.
void checkCompressedSize(std::uint64_t compressedBytes, std::uint64_t declaredBytes,
                         const std::string& what);

/// Refuses (IoError) an allocation of `bytes` that this machine cannot hold: more than the
/// memory available (MemAvailable plus free swap) - before anything is allocated.
void checkMemoryFor(std::uint64_t bytes, const std::string& what);

class InflateStream {
 public:
  /// Streams the compressed bytes [offset, offset + length) of `src` (which must outlive the
  /// stream). `what` names the data in messages ("NRRD gzip data").
  InflateStream(const ByteSource& src, std::uint64_t offset, std::uint64_t length,
                std::string what);
  ~InflateStream();
  InflateStream(const InflateStream&) = delete;
  InflateStream& operator=(const InflateStream&) = delete;

  /// Inflates up to `n` bytes into `dst`; returns how many (fewer only when the data ends).
  /// Throws IoError on corrupt data, Canceled when `progress` is canceled.
  std::uint64_t read(void* dst, std::uint64_t n, const Progress::Range* progress = nullptr);
  /// Inflates `n` bytes and drops them (through a fixed buffer); returns how many.
  std::uint64_t skip(std::uint64_t n, const Progress::Range* progress = nullptr);
  /// Reads exactly `n` bytes or throws "compressed data ends after N of M bytes".
  void readExactly(void* dst, std::uint64_t n, const Progress::Range* progress = nullptr);

  /// After the last byte wanted: inflates (and drops) the rest of the current zlib stream to
  /// its trailer, so that a corrupt stream fails its CRC check and a truncated one is an
  /// IoError; more than kMaxCompressedSkipBytes beyond the declared size is refused too.
  /// Members decoded by libdeflate were checked whole.
  void checkTrailer();

  /// Members decoded by libdeflate so far (VirEn's own files), for tests and benchmarks.
  std::uint64_t fastMembers() const;
  /// Largest input buffer held at once (bytes), for the memory tests.
  std::size_t peakBufferBytes() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// Skips `skip` inflated bytes of `z` (at most kMaxCompressedSkipBytes) and inflates the voxels
/// of `g` straight into a new Volume, as readRawVolume does for raw data. When slope/intercept
/// change the type, the stored voxels are inflated into one buffer and converted (makeVolume).
/// The caller checks the sizes against the compressed length first (checkCompressedSize).
Volume readCompressedVolume(InflateStream& z, std::uint64_t skip, const ImageGeometry& g,
                            StoredType stored, bool bigEndian, double slope, double intercept,
                            const Progress::Range& progress, const std::string& what);
/// Checks skip + voxel bytes against the compressed bytes available and reads the volume.
Volume readCompressedVolume(const ByteSource& src, std::uint64_t offset, std::uint64_t length,
                            std::uint64_t skip, const ImageGeometry& g, StoredType stored,
                            bool bigEndian, double slope, double intercept,
                            const Progress::Range& progress, const std::string& what);

/// Writes gzip members of `blockBytes` input each to `out` (see file comment).
class GzipMemberWriter {
 public:
  explicit GzipMemberWriter(AtomicFile& out, int level = kGzipLevel,
                            std::size_t blockBytes = 1u << 20);
  ~GzipMemberWriter();
  GzipMemberWriter(const GzipMemberWriter&) = delete;
  GzipMemberWriter& operator=(const GzipMemberWriter&) = delete;

  /// Appends bytes of the uncompressed stream (buffered; compressed in batches).
  void write(const void* data, std::size_t n, const Progress::Range* progress = nullptr);
  /// Compresses and writes what is buffered. Further writes start new members.
  void finish(const Progress::Range* progress = nullptr);
  /// Compressed bytes written so far.
  std::uint64_t compressedBytes() const { return compressed_; }

 private:
  void flushBatch(const Progress::Range* progress);
  AtomicFile& out_;
  int level_;
  std::size_t blockBytes_;
  std::vector<std::string> pending_;  // full blocks waiting for compression
  std::string current_;               // the block being filled
  std::uint64_t compressed_ = 0;
};

/// Writes the voxels of `v` in little-endian order to `out`, through a GzipMemberWriter when
/// `gzip` (or into `gz` when given: a stream the caller already started, e.g. after a NIfTI
/// header), in chunks (no copy of the volume). Reports progress and honours cancel.
void writeVoxelsLittleEndian(const Volume& v, AtomicFile& out, bool gzip,
                             const Progress::Range& progress, GzipMemberWriter* gz = nullptr);

/// One-shot compression with libdeflate (gzip members as above, or one zlib stream, which is
/// what MetaImage's CompressedData holds).
std::string gzipMembers(std::string_view data, int level = kGzipLevel);
std::string zlibCompressFast(std::string_view data, int level = kGzipLevel);

}  // namespace viren::io
