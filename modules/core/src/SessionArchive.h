#pragma once
/// \file SessionArchive.h
/// The zip archive of a session file (private to core). ZipWriter writes stored (uncompressed)
/// entries to an AtomicFile; ZipReader reads stored and deflated entries of a file, hardened like
/// the volume readers: every offset and size is checked against the file before it is used,
/// entry names with "..", absolute names or backslashes are refused, ZIP64, encrypted and
/// multi-disk archives are refused, a deflated entry must not claim more than deflate can give,
/// and every entry's CRC-32 is checked. Every failure is an IoError that names the file.

#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace viren {

class AtomicFile;

namespace session::detail {

/// CRC-32 (zlib's) of `bytes`.
std::uint32_t crc32Of(std::string_view bytes);

/// Writes entries in order, then the central directory (finish()).
class ZipWriter {
 public:
  explicit ZipWriter(AtomicFile& out) : out_(out) {}
  /// Adds one stored entry. Throws IoError for a name the reader would refuse or data over
  /// 4 GB (no ZIP64).
  void add(const std::string& name, std::string_view bytes);
  /// Writes the central directory and the end record.
  void finish();
  struct Written {
    std::string name;
    std::uint32_t crc = 0;
    std::uint64_t size = 0;
    std::uint64_t offset = 0;
  };
  const std::vector<Written>& entries() const { return entries_; }

 private:
  AtomicFile& out_;
  std::vector<Written> entries_;
  std::uint64_t offset_ = 0;
};

/// Why a zip entry name is refused ("" when it is fine).
std::string entryNameProblem(const std::string& name);

class ZipReader {
 public:
  /// Opens `file` and reads its central directory. Throws IoError ("not a zip archive", a
  /// truncated or corrupt directory).
  explicit ZipReader(const std::string& file);

  struct Entry {
    std::string name;
    std::uint16_t method = 0;  ///< 0 stored, 8 deflated
    std::uint32_t crc = 0;
    std::uint64_t compressedSize = 0, size = 0;
    std::uint64_t localOffset = 0;
  };
  const std::vector<Entry>& entries() const { return entries_; }
  /// The entry of that name, or null.
  const Entry* find(const std::string& name) const;
  /// The entry's bytes, CRC-checked. Throws IoError when it is missing, larger than `maxBytes`,
  /// corrupt or truncated.
  std::string read(const std::string& name, std::uint64_t maxBytes);
  std::string read(const Entry& e, std::uint64_t maxBytes);

 private:
  std::string readAt(std::uint64_t offset, std::uint64_t n, const char* what);
  std::string file_;
  std::ifstream in_;
  std::uint64_t fileSize_ = 0;
  std::uint64_t directoryOffset_ = 0;
  std::vector<Entry> entries_;
};

}  // namespace session::detail
}  // namespace viren
