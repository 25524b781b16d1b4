#include "SessionArchive.h"

#include <zlib.h>

#include <QDateTime>
#include <algorithm>
#include <set>

#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"

namespace viren::session::detail {

namespace {

constexpr std::uint32_t kLocalSig = 0x04034b50;
constexpr std::uint32_t kCentralSig = 0x02014b50;
constexpr std::uint32_t kEndSig = 0x06054b50;
constexpr std::uint64_t kLocalHeaderSize = 30;
constexpr std::uint64_t kCentralHeaderSize = 46;
constexpr std::uint64_t kEndSize = 22;
constexpr std::uint16_t kUtf8Flag = 0x0800;

void put16(std::string& s, std::uint32_t v) {
  s.push_back(static_cast<char>(v & 0xff));
  s.push_back(static_cast<char>((v >> 8) & 0xff));
}
void put32(std::string& s, std::uint32_t v) {
  put16(s, v & 0xffff);
  put16(s, v >> 16);
}
std::uint32_t get16(const std::string& s, std::size_t at) {
  return static_cast<std::uint8_t>(s[at]) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(s[at + 1])) << 8);
}
std::uint32_t get32(const std::string& s, std::size_t at) {
  return get16(s, at) | (get16(s, at + 2) << 16);
}

// The entry time in MS-DOS form (local time, 2-second resolution): what unzip lists.
std::pair<std::uint16_t, std::uint16_t> dosNow() {
  const QDateTime now = QDateTime::currentDateTime();
  const QDate d = now.date();
  const QTime t = now.time();
  const int year = std::clamp(d.year(), 1980, 2107);
  const auto time =
      static_cast<std::uint16_t>((t.hour() << 11) | (t.minute() << 5) | (t.second() / 2));
  const auto date = static_cast<std::uint16_t>(((year - 1980) << 9) | (d.month() << 5) | d.day());
  return {time, date};
}

}  // namespace

std::uint32_t crc32Of(std::string_view bytes) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  const auto* p = reinterpret_cast<const Bytef*>(bytes.data());
  std::size_t left = bytes.size();
  // zlib takes uInt lengths: feed large buffers in pieces.
  while (left > 0) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(left, 1u << 30));
    crc = ::crc32(crc, p, n);
    p += n;
    left -= n;
  }
  return static_cast<std::uint32_t>(crc);
}

std::string entryNameProblem(const std::string& name) {
  if (name.empty()) return "an empty entry name";
  if (name.size() > 1024) return "an entry name longer than 1024 characters";
  if (name.front() == '/') return "an absolute entry name '" + name + "'";
  for (char c : name)
    if (c == '\\' || c == '\0' || static_cast<unsigned char>(c) < 0x20)
      return "an entry name with a backslash or control character";
  // Each path component: ".." would climb out of wherever the entry is extracted.
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t end = std::min(name.find('/', start), name.size());
    const std::string part = name.substr(start, end - start);
    if (part == ".." || part == ".") return "an entry name with '.' or '..' ('" + name + "')";
    if (part.empty() && end != name.size()) return "an entry name with an empty component";
    start = end + 1;
  }
  return {};
}

void ZipWriter::add(const std::string& name, std::string_view bytes) {
  if (const std::string p = entryNameProblem(name); !p.empty())
    throw IoError("cannot write the session: " + p);
  if (bytes.size() >= 0xffffffffull || offset_ >= 0xffffffffull)
    throw IoError("cannot write the session: '" + name +
                  "' would make the archive larger than 4 GB (not supported)");
  const std::uint32_t crc = crc32Of(bytes);
  const auto [time, date] = dosNow();
  std::string h;
  put32(h, kLocalSig);
  put16(h, 20);  // version needed: 2.0
  put16(h, kUtf8Flag);
  put16(h, 0);  // stored
  put16(h, time);
  put16(h, date);
  put32(h, crc);
  put32(h, static_cast<std::uint32_t>(bytes.size()));
  put32(h, static_cast<std::uint32_t>(bytes.size()));
  put16(h, static_cast<std::uint32_t>(name.size()));
  put16(h, 0);  // extra
  h += name;
  out_.write(h);
  out_.write(bytes);
  entries_.push_back({name, crc, bytes.size(), offset_});
  offset_ += h.size() + bytes.size();
}

void ZipWriter::finish() {
  if (entries_.size() > 0xffff) throw IoError("cannot write the session: more than 65535 entries");
  const auto [time, date] = dosNow();
  std::string cd;
  for (const Written& e : entries_) {
    put32(cd, kCentralSig);
    put16(cd, (3 << 8) | 20);  // made by: Unix, 2.0
    put16(cd, 20);
    put16(cd, kUtf8Flag);
    put16(cd, 0);
    put16(cd, time);
    put16(cd, date);
    put32(cd, e.crc);
    put32(cd, static_cast<std::uint32_t>(e.size));
    put32(cd, static_cast<std::uint32_t>(e.size));
    put16(cd, static_cast<std::uint32_t>(e.name.size()));
    put16(cd, 0);               // extra
    put16(cd, 0);               // comment
    put16(cd, 0);               // disk
    put16(cd, 0);               // internal attributes
    put32(cd, 0100644u << 16);  // external: a regular file, rw-r--r--
    put32(cd, static_cast<std::uint32_t>(e.offset));
    cd += e.name;
  }
  if (offset_ + cd.size() >= 0xffffffffull)
    throw IoError("cannot write the session: the archive would be larger than 4 GB");
  std::string end;
  put32(end, kEndSig);
  put16(end, 0);
  put16(end, 0);
  put16(end, static_cast<std::uint32_t>(entries_.size()));
  put16(end, static_cast<std::uint32_t>(entries_.size()));
  put32(end, static_cast<std::uint32_t>(cd.size()));
  put32(end, static_cast<std::uint32_t>(offset_));
  put16(end, 0);  // comment
  out_.write(cd);
  out_.write(end);
  offset_ += cd.size() + end.size();
}

ZipReader::ZipReader(const std::string& file) : file_(file) {
  in_.open(file, std::ios::binary);
  if (!in_) throw IoError("cannot open " + file);
  in_.seekg(0, std::ios::end);
  const std::streamoff size = in_.tellg();
  if (size < 0) throw IoError("cannot read " + file);
  fileSize_ = static_cast<std::uint64_t>(size);
  if (fileSize_ < kEndSize) throw IoError(file + " is not a zip archive (too short)");
  // The end record is the last 22 bytes plus a comment of up to 65535 bytes.
  const std::uint64_t tail = std::min<std::uint64_t>(fileSize_, kEndSize + 0xffff);
  const std::string t = readAt(fileSize_ - tail, tail, "the end of the archive");
  std::size_t at = std::string::npos;
  for (std::size_t i = t.size() - kEndSize + 1; i-- > 0;) {
    if (get32(t, i) == kEndSig && i + kEndSize + get16(t, i + 20) == t.size()) {
      at = i;
      break;
    }
  }
  if (at == std::string::npos)
    throw IoError(file + " is not a zip archive (no end of central directory; truncated?)");
  if (get16(t, at + 4) != 0 || get16(t, at + 6) != 0 || get16(t, at + 8) != get16(t, at + 10))
    throw IoError(file + ": multi-disk zip archives are not supported");
  const std::uint32_t count = get16(t, at + 10);
  const std::uint64_t cdSize = get32(t, at + 12);
  const std::uint64_t cdOffset = get32(t, at + 16);
  if (count == 0xffff || cdSize == 0xffffffffu || cdOffset == 0xffffffffu)
    throw IoError(file + ": ZIP64 archives are not supported");
  const std::uint64_t endOffset = fileSize_ - tail + at;
  if (cdOffset > endOffset || cdSize > endOffset - cdOffset)
    throw IoError(file + ": corrupt zip archive (the central directory lies outside the file)");
  if (cdSize < count * kCentralHeaderSize)
    throw IoError(file + ": corrupt zip archive (the central directory is too small for " +
                  std::to_string(count) + " entries)");
  directoryOffset_ = cdOffset;
  const std::string cd = readAt(cdOffset, cdSize, "the central directory");
  std::size_t p = 0;
  std::set<std::string> names;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (p + kCentralHeaderSize > cd.size() || get32(cd, p) != kCentralSig)
      throw IoError(file + ": corrupt zip archive (central directory entry " + std::to_string(i) +
                    ")");
    const std::uint32_t flags = get16(cd, p + 8);
    Entry e;
    e.method = static_cast<std::uint16_t>(get16(cd, p + 10));
    e.crc = get32(cd, p + 16);
    e.compressedSize = get32(cd, p + 20);
    e.size = get32(cd, p + 24);
    const std::uint32_t nameLen = get16(cd, p + 28), extraLen = get16(cd, p + 30),
                        commentLen = get16(cd, p + 32);
    e.localOffset = get32(cd, p + 42);
    const std::uint64_t recordEnd = p + kCentralHeaderSize + nameLen + extraLen + commentLen;
    if (recordEnd > cd.size())
      throw IoError(file + ": corrupt zip archive (central directory entry " + std::to_string(i) +
                    " runs past the directory)");
    e.name = cd.substr(p + kCentralHeaderSize, nameLen);
    if (flags & 0x1) throw IoError(file + ": encrypted zip entries are not supported");
    if (e.method != 0 && e.method != 8)
      throw IoError(file + ": entry '" + e.name + "' uses compression method " +
                    std::to_string(e.method) + " (only stored and deflated are read)");
    if (e.compressedSize == 0xffffffffu || e.size == 0xffffffffu || e.localOffset == 0xffffffffu)
      throw IoError(file + ": ZIP64 archives are not supported");
    if (const std::string np = entryNameProblem(e.name); !np.empty())
      throw IoError(file + ": refused " + np);
    if (!names.insert(e.name).second)
      throw IoError(file + ": corrupt zip archive (entry '" + e.name + "' appears twice)");
    // The data must end before the directory starts.
    if (e.localOffset + kLocalHeaderSize + nameLen + e.compressedSize > cdOffset)
      throw IoError(file + ": corrupt zip archive (entry '" + e.name +
                    "' lies outside the data area; truncated?)");
    if (e.method == 0 && e.compressedSize != e.size)
      throw IoError(file + ": corrupt zip archive (stored entry '" + e.name +
                    "' has two different sizes)");
    // Deflate cannot expand data more than about 1032:1: a larger claim is a lie.
    if (e.method == 8 && e.size > e.compressedSize * 1032 + 1024)
      throw IoError(file + ": corrupt zip archive (entry '" + e.name +
                    "' claims an impossible size)");
    entries_.push_back(std::move(e));
    p = recordEnd;
  }
}

std::string ZipReader::readAt(std::uint64_t offset, std::uint64_t n, const char* what) {
  if (offset > fileSize_ || n > fileSize_ - offset)
    throw IoError(file_ + ": truncated zip archive (" + what + " runs past the end)");
  std::string s(n, '\0');
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  in_.read(s.data(), static_cast<std::streamsize>(n));
  if (static_cast<std::uint64_t>(in_.gcount()) != n)
    throw IoError(file_ + ": cannot read " + what + " (truncated?)");
  return s;
}

const ZipReader::Entry* ZipReader::find(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

std::string ZipReader::read(const std::string& name, std::uint64_t maxBytes) {
  const Entry* e = find(name);
  if (!e) throw IoError(file_ + ": the archive has no entry '" + name + "'");
  return read(*e, maxBytes);
}

std::string ZipReader::read(const Entry& e, std::uint64_t maxBytes) {
  if (e.size > maxBytes)
    throw IoError(file_ + ": entry '" + e.name + "' is " + std::to_string(e.size) +
                  " bytes, more than the " + std::to_string(maxBytes) + " allowed for it");
  const std::string h = readAt(e.localOffset, kLocalHeaderSize, "a local header");
  if (get32(h, 0) != kLocalSig)
    throw IoError(file_ + ": corrupt zip archive (no local header for '" + e.name + "')");
  const std::uint64_t nameLen = get16(h, 26), extraLen = get16(h, 28);
  const std::uint64_t dataAt = e.localOffset + kLocalHeaderSize + nameLen + extraLen;
  if (nameLen != e.name.size() ||
      readAt(e.localOffset + kLocalHeaderSize, nameLen, "an entry name") != e.name)
    throw IoError(file_ + ": corrupt zip archive (the local header of '" + e.name +
                  "' names another file)");
  if (dataAt + e.compressedSize > directoryOffset_)
    throw IoError(file_ + ": corrupt zip archive (entry '" + e.name + "' overlaps the directory)");
  std::string raw = readAt(dataAt, e.compressedSize, "entry data");
  std::string out;
  if (e.method == 0) {
    out = std::move(raw);
  } else {
    out.resize(e.size);
    z_stream z{};
    if (inflateInit2(&z, -MAX_WBITS) != Z_OK) throw IoError("cannot start zlib's inflate");
    z.next_in = reinterpret_cast<Bytef*>(raw.data());
    z.avail_in = static_cast<uInt>(raw.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    const int rc = inflate(&z, Z_FINISH);
    const std::uint64_t produced = z.total_out;
    inflateEnd(&z);
    if (rc != Z_STREAM_END || produced != e.size)
      throw IoError(file_ + ": corrupt zip archive (entry '" + e.name +
                    "' does not inflate to its size)");
  }
  if (crc32Of(out) != e.crc)
    throw IoError(file_ + ": corrupt zip archive (CRC mismatch in entry '" + e.name + "')");
  return out;
}

}  // namespace viren::session::detail
