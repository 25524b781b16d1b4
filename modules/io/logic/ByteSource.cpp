#include "viren/io/ByteSource.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include "viren/core/AtomicFile.h"
#include "viren/io/HeaderText.h"

namespace viren::io {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------------------------

// Distinguishes "not found" from "not a regular file" (a folder, a device) in the message.
std::uint64_t fileSize(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("file not found: " + path);
  if (!fs::is_regular_file(path, ec)) throw IoError("not a regular file: " + path);
  const auto size = fs::file_size(path, ec);
  if (ec) throw IoError("cannot read the size of " + path + ": " + ec.message());
  return size;
}

// The size limit is checked before allocating, so a huge file gives a message, not bad_alloc.
std::string readFile(const std::string& path, std::uint64_t maxBytes) {
  const std::uint64_t size = fileSize(path);
  if (size > maxBytes)
    throw IoError(path + " is " + humanBytes(static_cast<double>(size)) +
                  ", more than the limit of " + humanBytes(static_cast<double>(maxBytes)));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open " + path);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(bytes.data(), static_cast<std::streamsize>(size)))
    throw IoError("cannot read " + path);
  return bytes;
}

// For canRead sniffing: never throws, and an unreadable file just yields fewer (or no) bytes,
// which then match no format.
std::string readFilePrefix(const std::string& path, std::size_t maxBytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::string bytes(maxBytes, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(maxBytes));
  bytes.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return bytes;
}

void writeFile(const std::string& path, std::string_view bytes) {
  writeFileAtomically(path, bytes);
}

// A plain suffix test, so compound extensions (".nii.gz") work where fs::path::extension would
// only see ".gz".
bool hasExtension(const std::string& path, std::string_view extension) {
  if (path.size() < extension.size()) return false;
  return toLower(std::string_view(path).substr(path.size() - extension.size())) ==
         toLower(extension);
}

std::string parentDirectory(const std::string& path) {
  return fs::path(path).parent_path().string();
}

std::string resolveRelative(const std::string& baseDir, const std::string& name) {
  fs::path p(name);
  if (p.is_absolute() || baseDir.empty()) return p.string();
  return (fs::path(baseDir) / p).string();
}

// Clipped to the end instead of throwing: the header scanners read fixed chunks and stop at
// a short one.
std::string ByteSource::readString(std::uint64_t offset, std::size_t n) const {
  const std::uint64_t total = size();
  if (offset >= total) return {};
  n = static_cast<std::size_t>(std::min<std::uint64_t>(n, total - offset));
  std::string s(n, '\0');
  read(offset, s.data(), n);
  return s;
}

namespace {

/// The fuzzers' and the in-memory readers' source: the bytes are shared, never copied.
class MemorySource : public ByteSource {
 public:
  MemorySource(std::shared_ptr<const std::string> bytes, std::string name)
      : bytes_(std::move(bytes)), name_(std::move(name)) {}
  std::uint64_t size() const override { return bytes_->size(); }
  void read(std::uint64_t offset, void* dst, std::size_t n) const override {
    // Written as a subtraction so that offset + n cannot wrap for a crafted offset.
    if (offset > bytes_->size() || bytes_->size() - offset < n)
      throw IoError(name_ + ": read beyond the end of the data");
    if (n > 0) std::memcpy(dst, bytes_->data() + offset, n);
  }
  std::string name() const override { return name_; }

 private:
  std::shared_ptr<const std::string> bytes_;
  std::string name_;
};

/// stdio with fseeko: 64-bit offsets on every platform we build for, and one buffered read per
/// call straight into the caller's memory (the volume), without iostream's extra copy.
class FileSource : public ByteSource {
 public:
  // The size is taken once at open: reads are bounds-checked against it, and a file that shrinks
  // afterwards fails in fread with a message rather than returning short data.
  explicit FileSource(const std::string& path) : path_(path) {
    size_ = fileSize(path);
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw IoError("cannot open " + path);
  }
  ~FileSource() override {
    if (file_) std::fclose(file_);
  }
  std::uint64_t size() const override { return size_; }
  // Seek and read share the FILE's position, so one FileSource must not be read from two threads
  // at once; the readers use each source from one thread only.
  void read(std::uint64_t offset, void* dst, std::size_t n) const override {
    if (offset > size_ || size_ - offset < n) throw IoError(path_ + ": read beyond the end");
    if (n == 0) return;
    if (fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0 ||
        std::fread(dst, 1, n, file_) != n)
      throw IoError("cannot read " + path_ + " (file changed while reading?)");
  }
  std::string name() const override { return path_; }

 private:
  std::string path_;
  std::uint64_t size_ = 0;
  std::FILE* file_ = nullptr;
};

}  // namespace

std::unique_ptr<ByteSource> ByteSource::fromMemory(std::shared_ptr<const std::string> bytes,
                                                   std::string name) {
  return std::make_unique<MemorySource>(std::move(bytes), std::move(name));
}

std::unique_ptr<ByteSource> ByteSource::fromFile(const std::string& path) {
  return std::make_unique<FileSource>(path);
}

// ---------------------------------------------------------------------------------------------
// Byte order
// ---------------------------------------------------------------------------------------------

bool hostIsLittleEndian() { return std::endian::native == std::endian::little; }

// memcpy around the bswap builtins: the data need not be aligned for the element type, and
// the compiler turns the copies into plain loads and stores.
void swapBytes(void* data, std::size_t count, int elementSize) {
  auto* p = static_cast<unsigned char*>(data);
  switch (elementSize) {
    case 1:
      return;
    case 2:
      for (std::size_t i = 0; i < count; ++i, p += 2) std::swap(p[0], p[1]);
      return;
    case 4:
      for (std::size_t i = 0; i < count; ++i, p += 4) {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        v = __builtin_bswap32(v);
        std::memcpy(p, &v, 4);
      }
      return;
    case 8:
      for (std::size_t i = 0; i < count; ++i, p += 8) {
        std::uint64_t v;
        std::memcpy(&v, p, 8);
        v = __builtin_bswap64(v);
        std::memcpy(p, &v, 8);
      }
      return;
    default:
      for (std::size_t i = 0; i < count; ++i, p += elementSize) std::reverse(p, p + elementSize);
  }
}

}  // namespace viren::io
