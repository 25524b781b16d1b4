#include "logic/IoUtil.h"

#include "logic/GzipStream.h"
#include "viren/core/AtomicFile.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>

namespace viren::io {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------------------------

std::uint64_t fileSize(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("file not found: " + path);
  if (!fs::is_regular_file(path, ec)) throw IoError("not a regular file: " + path);
  const auto size = fs::file_size(path, ec);
  if (ec) throw IoError("cannot read the size of " + path + ": " + ec.message());
  return size;
}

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

std::string ByteSource::readString(std::uint64_t offset, std::size_t n) const {
  const std::uint64_t total = size();
  if (offset >= total) return {};
  n = static_cast<std::size_t>(std::min<std::uint64_t>(n, total - offset));
  std::string s(n, '\0');
  read(offset, s.data(), n);
  return s;
}

namespace {

class MemorySource : public ByteSource {
 public:
  MemorySource(std::shared_ptr<const std::string> bytes, std::string name)
      : bytes_(std::move(bytes)), name_(std::move(name)) {}
  std::uint64_t size() const override { return bytes_->size(); }
  void read(std::uint64_t offset, void* dst, std::size_t n) const override {
    if (offset > bytes_->size() || bytes_->size() - offset < n)
      throw IoError(name_ + ": read beyond the end of the data");
    if (n > 0) std::memcpy(dst, bytes_->data() + offset, n);
  }
  std::string name() const override { return name_; }

 private:
  std::shared_ptr<const std::string> bytes_;
  std::string name_;
};

class FileSource : public ByteSource {
 public:
  explicit FileSource(const std::string& path) : path_(path) {
    size_ = fileSize(path);
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw IoError("cannot open " + path);
  }
  ~FileSource() override {
    if (file_) std::fclose(file_);
  }
  std::uint64_t size() const override { return size_; }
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
// Compression
// ---------------------------------------------------------------------------------------------

bool isGzip(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

struct Inflater::State {
  z_stream zs{};
  std::string_view input;
  std::size_t consumed = 0;  // bytes of input handed to zlib so far
  std::string what;
  bool ended = false;  // final stream end reached
};

Inflater::Inflater(std::string_view compressed, std::string what) : s_(std::make_unique<State>()) {
  s_->input = compressed;
  s_->what = std::move(what);
  // 15 + 32: accept both zlib and gzip wrappers.
  if (inflateInit2(&s_->zs, 15 + 32) != Z_OK)
    throw IoError(s_->what + ": cannot initialise decompression");
}

Inflater::~Inflater() { inflateEnd(&s_->zs); }

bool Inflater::inflateTo(std::string& out, std::uint64_t target, const Progress::Range* progress) {
  State& s = *s_;
  constexpr std::size_t kMinChunk = 256u << 10;
  constexpr std::size_t kMaxChunk = 64u << 20;
  constexpr std::size_t kMaxInput = 1u << 30;  // avail_in is 32-bit: feed large input in pieces
  while (out.size() < target && !s.ended) {
    if (progress) {
      progress->throwIfCanceled();
      if (!s.input.empty())
        progress->setFraction(static_cast<double>(s.consumed - s.zs.avail_in) /
                              static_cast<double>(s.input.size()));
    }
    if (s.zs.avail_in == 0) {
      if (s.consumed >= s.input.size()) return false;  // the data ends before the target
      const std::size_t n = std::min(kMaxInput, s.input.size() - s.consumed);
      s.zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(s.input.data() + s.consumed));
      s.zs.avail_in = static_cast<uInt>(n);
      s.consumed += n;
    }
    // Grow geometrically, never beyond the target: memory follows the data that really arrives.
    const std::size_t old = out.size();
    const std::size_t chunk = static_cast<std::size_t>(
        std::min<std::uint64_t>(target - old, std::clamp(old, kMinChunk, kMaxChunk)));
    if (old + chunk > out.capacity())  // grow geometrically, but never past the target
      out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(
          target, std::max<std::uint64_t>(2 * out.capacity(), old + chunk))));
    out.resize(old + chunk);
    s.zs.next_out = reinterpret_cast<Bytef*>(out.data() + old);
    s.zs.avail_out = static_cast<uInt>(chunk);
    const int rc = inflate(&s.zs, Z_NO_FLUSH);
    out.resize(old + (chunk - s.zs.avail_out));
    if (rc == Z_STREAM_END) {
      // Another gzip member may follow (concatenated .gz files); anything else ends the data.
      const std::size_t pos = s.consumed - s.zs.avail_in;
      if (isGzip(s.input.substr(pos))) {
        if (inflateReset(&s.zs) != Z_OK) throw IoError(s.what + ": decompression failed");
      } else {
        s.ended = true;
      }
    } else if (rc == Z_BUF_ERROR) {
      if (s.zs.avail_in == 0 && s.consumed >= s.input.size()) return out.size() >= target;
      // otherwise no progress was possible only because output was full: loop again
    } else if (rc != Z_OK) {
      std::string reason = s.zs.msg ? s.zs.msg : "error " + std::to_string(rc);
      if (rc == Z_MEM_ERROR) throw IoError(s.what + ": not enough memory to decompress");
      throw IoError(s.what + ": compressed data is corrupt (" + reason + ")");
    }
  }
  return out.size() >= target;
}

std::string inflateExactly(std::string_view compressed, std::uint64_t expectedBytes,
                           const std::string& what, const Progress::Range* progress) {
  Inflater inf(compressed, what);
  std::string out;
  if (!inf.inflateTo(out, expectedBytes, progress))
    throw IoError(what + ": compressed data ends after " + std::to_string(out.size()) + " of " +
                  std::to_string(expectedBytes) +
                  " bytes the header declares (file truncated or corrupt)");
  return out;
}

std::string gzipCompress(std::string_view data, int level) { return gzipMembers(data, level); }

std::string zlibCompress(std::string_view data, int level) { return zlibCompressFast(data, level); }

// ---------------------------------------------------------------------------------------------
// Byte order
// ---------------------------------------------------------------------------------------------

bool hostIsLittleEndian() { return std::endian::native == std::endian::little; }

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

// ---------------------------------------------------------------------------------------------
// Text
// ---------------------------------------------------------------------------------------------

namespace {
bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}
}  // namespace

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && isSpace(s[b])) ++b;
  while (e > b && isSpace(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

std::string toLower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::vector<std::string> splitWhitespace(std::string_view s) {
  std::vector<std::string> parts;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isSpace(s[i])) ++i;
    const std::size_t b = i;
    while (i < s.size() && !isSpace(s[i])) ++i;
    if (i > b) parts.emplace_back(s.substr(b, i - b));
  }
  return parts;
}

std::vector<std::string> split(std::string_view s, char separator) {
  std::vector<std::string> parts;
  std::size_t b = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == separator) {
      parts.emplace_back(s.substr(b, i - b));
      b = i + 1;
    }
  }
  return parts;
}

std::optional<double> parseDouble(std::string_view s) {
  std::string t = trim(s);
  std::string_view v(t);
  if (!v.empty() && v[0] == '+') v.remove_prefix(1);
  if (v.empty()) return std::nullopt;
  double d = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
  if (ptr != v.data() + v.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports over/underflow without a value; treat as infinity / zero.
    const bool negative = v[0] == '-';
    const bool tiny =
        v.find_first_of("eE") != std::string_view::npos && v.find("e-") != std::string_view::npos;
    if (tiny) return 0.0;
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  if (ec != std::errc()) return std::nullopt;
  return d;
}

std::optional<std::int64_t> parseInt(std::string_view s) {
  std::string t = trim(s);
  std::string_view v(t);
  if (!v.empty() && v[0] == '+') v.remove_prefix(1);
  if (v.empty()) return std::nullopt;
  std::int64_t n = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
  if (ec != std::errc() || ptr != v.data() + v.size()) return std::nullopt;
  return n;
}

std::string formatDouble(double v) {
  if (v == 0) return "0";  // also turns -0 into 0
  char buf[64];
  // Shortest representation that reads back exactly; locale independent (Qt sets LC_NUMERIC).
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  if (ec != std::errc()) return "0";
  return std::string(buf, ptr);
}

std::string humanBytes(double bytes) {
  static const char* units[] = {"bytes", "KB", "MB", "GB", "TB", "PB", "EB"};
  if (!(bytes >= 0) || !std::isfinite(bytes)) return "an impossible size";
  if (bytes < 1000) return std::to_string(static_cast<long long>(bytes)) + " bytes";
  int u = 0;
  while (bytes >= 1000 && u < 6) {
    bytes /= 1000;
    ++u;
  }
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), bytes, std::chars_format::fixed, 1);
  std::string num = ec == std::errc() ? std::string(buf, ptr) : "?";
  if (u == 6 && bytes >= 1000) num = "more than 1000.0";
  return num + " " + units[u];
}

std::string printable(std::string_view s, std::size_t maxChars) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < maxChars; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  }
  if (s.size() > maxChars) out += "...";
  return out;
}

std::vector<double> parseNumbers(std::string_view s, std::size_t n, const std::string& field) {
  const auto parts = splitWhitespace(s);
  if (parts.size() != n)
    throw IoError(field + " needs " + std::to_string(n) + " numbers, found " +
                  std::to_string(parts.size()) + " ('" + trim(printable(s, 200)) + "')");
  std::vector<double> out;
  out.reserve(n);
  for (const auto& p : parts) {
    auto d = parseDouble(p);
    if (!d) throw IoError(field + ": '" + printable(p, 60) + "' is not a number");
    out.push_back(*d);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Header limits
// ---------------------------------------------------------------------------------------------

std::uint64_t checkDeclaredSize(const std::array<std::int64_t, 3>& dims, int bytesPerVoxel,
                                std::int64_t availableBytes, const std::string& field) {
  const std::string dimText =
      std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " + std::to_string(dims[2]);
  for (auto d : dims)
    if (d <= 0)
      throw IoError(field + " declares " + dimText + " voxels; every dimension must be at least 1");
  if (bytesPerVoxel <= 0) throw IoError(field + ": invalid voxel size");
  const double voxels =
      static_cast<double>(dims[0]) * static_cast<double>(dims[1]) * static_cast<double>(dims[2]);
  const double bytes = voxels * bytesPerVoxel;
  if (voxels > static_cast<double>(kMaxVoxelCount) || bytes > static_cast<double>(kMaxVoxelBytes))
    throw IoError(field + " declares " + dimText + " voxels (" + humanBytes(bytes) +
                  "); refusing volumes above 2^31 voxels or 16 GiB");
  const std::uint64_t exact =
      static_cast<std::uint64_t>(dims[0]) * static_cast<std::uint64_t>(dims[1]) *
      static_cast<std::uint64_t>(dims[2]) * static_cast<std::uint64_t>(bytesPerVoxel);
  if (availableBytes >= 0 && static_cast<std::uint64_t>(availableBytes) < exact)
    throw IoError("file is truncated: header declares " + std::to_string(exact) +
                  " bytes of voxel data (" + dimText + " voxels), file holds " +
                  std::to_string(availableBytes));
  return exact;
}

// ---------------------------------------------------------------------------------------------
// Stored types
// ---------------------------------------------------------------------------------------------

int storedTypeSize(StoredType t) {
  switch (t) {
    case StoredType::UInt8:
    case StoredType::Int8:
      return 1;
    case StoredType::UInt16:
    case StoredType::Int16:
      return 2;
    case StoredType::UInt32:
    case StoredType::Int32:
    case StoredType::Float32:
      return 4;
    case StoredType::UInt64:
    case StoredType::Int64:
    case StoredType::Float64:
      return 8;
  }
  return 1;
}

std::string storedTypeName(StoredType t) {
  switch (t) {
    case StoredType::UInt8:
      return "uint8";
    case StoredType::Int8:
      return "int8";
    case StoredType::UInt16:
      return "uint16";
    case StoredType::Int16:
      return "int16";
    case StoredType::UInt32:
      return "uint32";
    case StoredType::Int32:
      return "int32";
    case StoredType::UInt64:
      return "uint64";
    case StoredType::Int64:
      return "int64";
    case StoredType::Float32:
      return "float32";
    case StoredType::Float64:
      return "float64";
  }
  return "?";
}

StoredType toStoredType(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
      return StoredType::UInt8;
    case ScalarType::Int8:
      return StoredType::Int8;
    case ScalarType::UInt16:
      return StoredType::UInt16;
    case ScalarType::Int16:
      return StoredType::Int16;
    case ScalarType::UInt32:
      return StoredType::UInt32;
    case ScalarType::Int32:
      return StoredType::Int32;
    case ScalarType::Float32:
      return StoredType::Float32;
    case ScalarType::Float64:
      return StoredType::Float64;
  }
  return StoredType::Float64;
}

/// The ScalarType of a stored type when VirEn has one.
std::optional<ScalarType> toScalarIfExact(StoredType t) {
  switch (t) {
    case StoredType::UInt8:
      return ScalarType::UInt8;
    case StoredType::Int8:
      return ScalarType::Int8;
    case StoredType::UInt16:
      return ScalarType::UInt16;
    case StoredType::Int16:
      return ScalarType::Int16;
    case StoredType::UInt32:
      return ScalarType::UInt32;
    case StoredType::Int32:
      return ScalarType::Int32;
    case StoredType::Float32:
      return ScalarType::Float32;
    case StoredType::Float64:
      return ScalarType::Float64;
    case StoredType::UInt64:
    case StoredType::Int64:
      break;
  }
  return std::nullopt;
}

namespace {

template <typename F>
decltype(auto) dispatchStored(StoredType t, const void* data, F&& f) {
  switch (t) {
    case StoredType::UInt8:
      return f(static_cast<const std::uint8_t*>(data));
    case StoredType::Int8:
      return f(static_cast<const std::int8_t*>(data));
    case StoredType::UInt16:
      return f(static_cast<const std::uint16_t*>(data));
    case StoredType::Int16:
      return f(static_cast<const std::int16_t*>(data));
    case StoredType::UInt32:
      return f(static_cast<const std::uint32_t*>(data));
    case StoredType::Int32:
      return f(static_cast<const std::int32_t*>(data));
    case StoredType::UInt64:
      return f(static_cast<const std::uint64_t*>(data));
    case StoredType::Int64:
      return f(static_cast<const std::int64_t*>(data));
    case StoredType::Float32:
      return f(static_cast<const float*>(data));
    case StoredType::Float64:
      break;
  }
  return f(static_cast<const double*>(data));
}

/// Range of values a ScalarType holds exactly.
std::pair<double, double> scalarLimits(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
      return {0, 255};
    case ScalarType::Int8:
      return {-128, 127};
    case ScalarType::UInt16:
      return {0, 65535};
    case ScalarType::Int16:
      return {-32768, 32767};
    case ScalarType::UInt32:
      return {0, 4294967295.0};
    case ScalarType::Int32:
      return {-2147483648.0, 2147483647.0};
    case ScalarType::Float32:
    case ScalarType::Float64:
      break;
  }
  return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
}

bool isIntegral(double v) { return std::isfinite(v) && std::floor(v) == v && std::fabs(v) < 9e15; }

struct MinMax {
  double lo = 0, hi = 0;
};

template <typename T>
MinMax minMaxOf(const T* p, std::size_t n) {
  MinMax m;
  if (n == 0) return m;
  T lo = p[0], hi = p[0];
  for (std::size_t i = 1; i < n; ++i) {
    lo = std::min(lo, p[i]);
    hi = std::max(hi, p[i]);
  }
  m.lo = static_cast<double>(lo);
  m.hi = static_cast<double>(hi);
  return m;
}

/// Copies with value = slope * stored + intercept into the destination type. Integer
/// destinations are only chosen when every result fits, so the casts are defined.
template <typename S, typename D>
void convertInto(const S* src, D* dst, std::size_t n, double slope, double intercept,
                 bool identity) {
  if (identity) {
    for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<D>(src[i]);
  } else {
    for (std::size_t i = 0; i < n; ++i)
      dst[i] = static_cast<D>(slope * static_cast<double>(src[i]) + intercept);
  }
}

}  // namespace

void checkAndCleanGeometry(ImageGeometry& g, const std::string& format, std::string* warning) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(g.origin[a]) || std::fabs(g.origin[a]) > 1e12)
      throw IoError(format + ": the origin is not a finite position");
    const double s = g.spacing[a];
    if (!std::isfinite(s) || s < 1e-9 || s > 1e9)
      throw IoError(format + ": voxel spacing " + formatDouble(s) + " of axis " +
                    std::to_string(a) + " is not a usable size in mm");
  }
  Mat3& d = g.direction;
  for (double v : d)
    if (!std::isfinite(v)) throw IoError(format + ": the direction matrix is not finite");
  for (int c = 0; c < 3; ++c) {
    const double n = std::sqrt(d[c] * d[c] + d[3 + c] * d[3 + c] + d[6 + c] * d[6 + c]);
    if (!(n > 1e-12))
      throw IoError(format + ": direction of axis " + std::to_string(c) + " is zero");
    for (int r = 0; r < 3; ++r) d[r * 3 + c] /= n;
  }
  const double det = d[0] * (d[4] * d[8] - d[5] * d[7]) - d[1] * (d[3] * d[8] - d[5] * d[6]) +
                     d[2] * (d[3] * d[7] - d[4] * d[6]);
  if (!(std::fabs(det) > 1e-6))
    throw IoError(format + ": the axis directions are parallel (the direction matrix is singular)");
  double worst = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      worst = std::max(worst, std::fabs(d[a] * d[b] + d[3 + a] * d[3 + b] + d[6 + a] * d[6 + b]));
  if (worst < 1e-12) return;
  // Nearest orthonormal matrix (polar decomposition by Newton iteration: X <- (X + X^-T) / 2).
  Mat3 x = d;
  for (int it = 0; it < 60; ++it) {
    const double dt = x[0] * (x[4] * x[8] - x[5] * x[7]) - x[1] * (x[3] * x[8] - x[5] * x[6]) +
                      x[2] * (x[3] * x[7] - x[4] * x[6]);
    if (!(std::fabs(dt) > 1e-300)) break;
    // inverse transpose = cofactor matrix / det
    Mat3 cof{x[4] * x[8] - x[5] * x[7], x[5] * x[6] - x[3] * x[8], x[3] * x[7] - x[4] * x[6],
             x[2] * x[7] - x[1] * x[8], x[0] * x[8] - x[2] * x[6], x[1] * x[6] - x[0] * x[7],
             x[1] * x[5] - x[2] * x[4], x[2] * x[3] - x[0] * x[5], x[0] * x[4] - x[1] * x[3]};
    double change = 0;
    for (int i = 0; i < 9; ++i) {
      const double nx = 0.5 * (x[i] + cof[i] / dt);
      change = std::max(change, std::fabs(nx - x[i]));
      x[i] = nx;
    }
    if (change < 1e-15) break;
  }
  d = x;
  if (worst > 1e-4 && warning)
    *warning = "the axis directions were not perpendicular (largest cosine " + formatDouble(worst) +
               "); replaced by the nearest orthonormal directions";
}

ImageGeometry geometryFromAffine(const std::array<double, 12>& m,
                                 const std::array<std::int64_t, 3>& dims,
                                 const std::string& format) {
  ImageGeometry g;
  g.dimensions = dims;
  for (int c = 0; c < 3; ++c) {
    const double x = m[c], y = m[4 + c], z = m[8 + c];
    const double n = std::sqrt(x * x + y * y + z * z);
    if (!std::isfinite(n) || !(n > 0))
      throw IoError(format + ": the voxel-to-world matrix has a zero or invalid column " +
                    std::to_string(c));
    g.spacing[c] = n;
    g.direction[c] = x / n;
    g.direction[3 + c] = y / n;
    g.direction[6 + c] = z / n;
  }
  g.origin = {m[3], m[7], m[11]};
  return g;
}

namespace {

/// How stored values become a volume's: the normalised slope/intercept and, when the target type
/// depends on the data (integral stored types that are rescaled or 64 bits wide), that the
/// minimum and maximum are needed to choose it.
struct Conversion {
  bool identity = true;
  double slope = 1, intercept = 0;
  std::optional<ScalarType> same;  // the ScalarType of the stored type
  bool needsRange = false;
  ScalarType target = ScalarType::Float32;  // final when !needsRange
};

Conversion planConversion(StoredType stored, double slope, double intercept) {
  Conversion c;
  if (std::isfinite(slope) && slope != 0) {
    if (!std::isfinite(intercept)) intercept = 0;
    c.identity = slope == 1 && intercept == 0;
  }
  if (!c.identity) {
    c.slope = slope;
    c.intercept = intercept;
  }
  c.same = toScalarIfExact(stored);
  const bool floatStored = stored == StoredType::Float32 || stored == StoredType::Float64;
  if (floatStored || (c.identity && c.same)) {
    c.target = *c.same;
  } else if (!isIntegral(c.slope) || !isIntegral(c.intercept)) {
    // A fractional rescale always gives floats: no need to look at the values first.
    c.target = stored == StoredType::Int64 || stored == StoredType::UInt64 ? ScalarType::Float64
                                                                           : ScalarType::Float32;
  } else {
    c.needsRange = true;
  }
  return c;
}

/// The target of a data-dependent conversion for stored values in [mm.lo, mm.hi]: the stored
/// type when it holds every result, then the smallest signed integer type, else float (float64
/// for 64-bit integers).
ScalarType chooseTarget(StoredType stored, const Conversion& c, const MinMax& mm) {
  const bool wide = stored == StoredType::Int64 || stored == StoredType::UInt64;
  const bool integralScale = isIntegral(c.slope) && isIntegral(c.intercept);
  const double a = c.slope * mm.lo + c.intercept, b = c.slope * mm.hi + c.intercept;
  const double lo = std::min(a, b), hi = std::max(a, b);
  auto fits = [&](ScalarType t) {
    const auto [tl, th] = scalarLimits(t);
    return lo >= tl && hi <= th;
  };
  // Prefer the stored type, then the smallest signed type; 64-bit integers go to 32 bits.
  const std::vector<ScalarType> candidates =
      c.same ? std::vector<ScalarType>{*c.same, ScalarType::Int16, ScalarType::Int32}
             : std::vector<ScalarType>{ScalarType::Int32, ScalarType::UInt32};
  if (integralScale)
    for (auto t : candidates)
      if (fits(t)) return t;
  return wide ? ScalarType::Float64 : ScalarType::Float32;
}

/// Converts `n` stored values (host order) into `dst` of the target type.
void convertStored(StoredType stored, const void* src, ScalarType target, void* dst, std::size_t n,
                   const Conversion& c) {
  dispatchStored(stored, src, [&](const auto* s) {
    dispatchScalar(target, dst,
                   [&](auto* d) { convertInto(s, d, n, c.slope, c.intercept, c.identity); });
  });
}

}  // namespace

Volume makeVolume(const ImageGeometry& g, StoredType stored, bool bigEndian, std::string& bytes,
                  double slope, double intercept) {
  const std::uint64_t n = static_cast<std::uint64_t>(g.voxelCount());
  const int size = storedTypeSize(stored);
  if (bytes.size() < n * static_cast<std::uint64_t>(size))
    throw IoError("internal: voxel buffer smaller than the volume");
  if (bigEndian == hostIsLittleEndian()) swapBytes(bytes.data(), n, size);
  Conversion c = planConversion(stored, slope, intercept);
  if (c.needsRange)
    c.target = chooseTarget(stored, c, dispatchStored(stored, bytes.data(), [&](const auto* p) {
                              return minMaxOf(p, n);
                            }));
  Volume v(g, c.target);
  if (v.byteSize() != n * static_cast<std::uint64_t>(scalarTypeSize(c.target)))
    throw IoError("not enough memory for a volume of " +
                  humanBytes(static_cast<double>(n) * scalarTypeSize(c.target)));
  if (c.same && c.target == *c.same && c.identity) {
    std::memcpy(v.data(), bytes.data(), static_cast<std::size_t>(v.byteSize()));
  } else {
    convertStored(stored, bytes.data(), c.target, v.data(), static_cast<std::size_t>(n), c);
  }
  v.invalidateRange();
  return v;
}

Volume readRawVolume(const ByteSource& src, std::uint64_t offset, const ImageGeometry& g,
                     StoredType stored, bool bigEndian, double slope, double intercept,
                     const Progress::Range& progress) {
  const std::uint64_t n = static_cast<std::uint64_t>(g.voxelCount());
  const int size = storedTypeSize(stored);
  const std::uint64_t total = n * static_cast<std::uint64_t>(size);
  if (offset > src.size() || src.size() - offset < total)
    throw IoError("file is truncated: header declares " + std::to_string(total) +
                  " bytes of voxel data, file holds " +
                  std::to_string(offset > src.size() ? 0 : src.size() - offset));
  const bool swap = bigEndian == hostIsLittleEndian();
  if (storedIsVolumeType(stored, slope, intercept)) {
    // Straight into the volume.
    checkMemoryFor(total, "the volume (" + src.name() + ")");
    Volume v(g, *toScalarIfExact(stored));
    if (v.byteSize() != total)
      throw IoError("not enough memory for a volume of " + humanBytes(static_cast<double>(total)));
    constexpr std::size_t kChunk = 32u << 20;
    auto* dst = static_cast<char*>(v.data());
    for (std::uint64_t pos = 0; pos < total;) {
      progress.throwIfCanceled();
      const std::size_t len =
          static_cast<std::size_t>(std::min<std::uint64_t>(kChunk, total - pos));
      src.read(offset + pos, dst + pos, len);
      pos += len;
      progress.setFraction(static_cast<double>(pos) / static_cast<double>(total));
    }
    if (swap) swapBytes(v.data(), n, size);
    v.invalidateRange();
    return v;
  }
  // A conversion: through a fixed buffer, the file read twice when the type depends on the
  // range (from the page cache the second time).
  struct RawStream : VoxelStream {
    const ByteSource& src;
    std::uint64_t start, pos;
    RawStream(const ByteSource& s, std::uint64_t o) : src(s), start(o), pos(o) {}
    void read(void* dst, std::size_t n) override {
      src.read(pos, dst, n);
      pos += n;
    }
    void restart() override { pos = start; }
  } in(src, offset);
  return convertVolume(in, g, stored, bigEndian, slope, intercept, progress);
}

bool storedIsVolumeType(StoredType stored, double slope, double intercept) {
  const Conversion c = planConversion(stored, slope, intercept);
  return !c.needsRange && c.same && c.target == *c.same && c.identity;
}

Volume convertVolume(VoxelStream& in, const ImageGeometry& g, StoredType stored, bool bigEndian,
                     double slope, double intercept, const Progress::Range& progress) {
  const std::uint64_t n = static_cast<std::uint64_t>(g.voxelCount());
  const int size = storedTypeSize(stored);
  const bool swap = bigEndian == hostIsLittleEndian();
  Conversion c = planConversion(stored, slope, intercept);
  const std::size_t chunkVoxels = (8u << 20) / static_cast<std::size_t>(size);
  std::vector<char> buffer(chunkVoxels * static_cast<std::size_t>(size));
  auto forEachChunk = [&](double from, double to, auto&& f) {
    for (std::uint64_t i = 0; i < n;) {
      progress.throwIfCanceled();
      const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(chunkVoxels, n - i));
      in.read(buffer.data(), k * static_cast<std::size_t>(size));
      if (swap) swapBytes(buffer.data(), k, size);
      f(i, k);
      i += k;
      progress.setFraction(from + (to - from) * static_cast<double>(i) / static_cast<double>(n));
    }
  };
  if (c.needsRange) {
    MinMax mm;
    bool first = true;
    forEachChunk(0.0, 0.45, [&](std::uint64_t, std::size_t k) {
      const MinMax m =
          dispatchStored(stored, buffer.data(), [&](const auto* p) { return minMaxOf(p, k); });
      mm.lo = first ? m.lo : std::min(mm.lo, m.lo);
      mm.hi = first ? m.hi : std::max(mm.hi, m.hi);
      first = false;
    });
    c.target = chooseTarget(stored, c, mm);
    in.restart();
  }
  const int tsize = scalarTypeSize(c.target);
  const std::uint64_t targetBytes = n * static_cast<std::uint64_t>(tsize);
  checkMemoryFor(targetBytes, "the volume");
  Volume v(g, c.target);
  if (v.byteSize() != targetBytes)
    throw IoError("not enough memory for a volume of " +
                  humanBytes(static_cast<double>(targetBytes)));
  auto* out = static_cast<char*>(v.data());
  forEachChunk(c.needsRange ? 0.45 : 0.0, 1.0, [&](std::uint64_t i, std::size_t k) {
    convertStored(stored, buffer.data(), c.target, out + i * static_cast<std::uint64_t>(tsize), k,
                  c);
  });
  v.invalidateRange();
  return v;
}

namespace {

template <typename T>
void storeNumber(double d, char* dst) {
  T v;
  if constexpr (std::is_floating_point_v<T>) {
    v = static_cast<T>(d);
  } else {
    // Clamp before converting: out-of-range float-to-int conversion is undefined.
    constexpr double lo = static_cast<double>(std::numeric_limits<T>::lowest());
    constexpr double hi = static_cast<double>(std::numeric_limits<T>::max());
    if (std::isnan(d)) d = 0;
    if (d <= lo) {
      v = std::numeric_limits<T>::lowest();
    } else if (d >= hi) {
      v = std::numeric_limits<T>::max();
    } else {
      v = static_cast<T>(d);
    }
  }
  std::memcpy(dst, &v, sizeof(T));
}

}  // namespace

std::string parseAsciiVoxels(std::string_view text, std::uint64_t count, StoredType stored,
                             const std::string& format) {
  // Every value needs at least one character: refuse before allocating for a short text.
  if (count > text.size())
    throw IoError(format + ": ASCII data holds at most " + std::to_string(text.size()) +
                  " characters but the header declares " + std::to_string(count) + " values");
  const int size = storedTypeSize(stored);
  std::string out(static_cast<std::size_t>(count) * size, '\0');
  std::size_t pos = 0;
  auto sep = [](char c) { return isSpace(c) || c == ','; };
  for (std::uint64_t i = 0; i < count; ++i) {
    while (pos < text.size() && sep(text[pos])) ++pos;
    if (pos >= text.size())
      throw IoError(format + ": ASCII data ends after " + std::to_string(i) + " of " +
                    std::to_string(count) + " values");
    const std::size_t b = pos;
    while (pos < text.size() && !sep(text[pos])) ++pos;
    const auto d = parseDouble(text.substr(b, pos - b));
    if (!d)
      throw IoError(format + ": ASCII value " + std::to_string(i) + " ('" +
                    printable(text.substr(b, pos - b), 40) + "') is not a number");
    char* dst = out.data() + i * size;
    switch (stored) {
      case StoredType::UInt8:
        storeNumber<std::uint8_t>(*d, dst);
        break;
      case StoredType::Int8:
        storeNumber<std::int8_t>(*d, dst);
        break;
      case StoredType::UInt16:
        storeNumber<std::uint16_t>(*d, dst);
        break;
      case StoredType::Int16:
        storeNumber<std::int16_t>(*d, dst);
        break;
      case StoredType::UInt32:
        storeNumber<std::uint32_t>(*d, dst);
        break;
      case StoredType::Int32:
        storeNumber<std::int32_t>(*d, dst);
        break;
      case StoredType::UInt64:
        storeNumber<std::uint64_t>(*d, dst);
        break;
      case StoredType::Int64:
        storeNumber<std::int64_t>(*d, dst);
        break;
      case StoredType::Float32:
        storeNumber<float>(*d, dst);
        break;
      case StoredType::Float64:
        storeNumber<double>(*d, dst);
        break;
    }
  }
  return out;
}

std::string volumeBytesLittleEndian(const Volume& v) {
  std::string bytes(static_cast<const char*>(v.data()), static_cast<std::size_t>(v.byteSize()));
  if (!hostIsLittleEndian())
    swapBytes(bytes.data(), static_cast<std::size_t>(v.geometry().voxelCount()),
              scalarTypeSize(v.scalarType()));
  return bytes;
}

}  // namespace viren::io
