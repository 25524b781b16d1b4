#include "DicomStructure.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "viren/io/HeaderText.h"

namespace fs = std::filesystem;

namespace viren::io::dicom {

namespace {

/// The value representations of PS3.5 table 6.2-1: two bytes that are none of them cannot start
/// an explicit-VR element, which is how a file's real encoding is told from the declared one.
bool isValidVr(char a, char b) {
  static const char* const kVrs[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FL", "FD",
                                     "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV", "OW",
                                     "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC",
                                     "UI", "UL", "UN", "UR", "US", "UT", "UV"};
  for (const char* vr : kVrs)
    if (vr[0] == a && vr[1] == b) return true;
  return false;
}

/// VRs whose explicit encoding has two reserved bytes and a 32-bit length (PS3.5 7.1.2); the
/// others have a 16-bit length right after the VR.
bool isLongVr(char a, char b) {
  static const char* const kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ",
                                      "UC", "UN", "UR", "UT", "SV", "UV"};
  for (const char* vr : kLong)
    if (vr[0] == a && vr[1] == b) return true;
  return false;
}

/// One pass over a file's elements through a 64 KB window (never the whole file in memory), with
/// each length checked against the bytes that remain before it is followed. Values are skipped,
/// except the transfer syntax and media storage SOP class of the file meta group.
class StructureWalker {
 public:
  explicit StructureWalker(const std::string& path) : path_(path) {}

  // Order: the 128-byte preamble and "DICM" (optional: older files and some PACS exports lack
  // it), the file meta group, then the data set in the encoding the transfer syntax declares
  // (or the one the first element shows, see below).
  StructureCheck run() {
    std::error_code ec;
    auto size = fs::file_size(path_, ec);
    if (ec) return fail("cannot get the file size");
    size_ = size;
    in_.open(path_, std::ios::binary);
    if (!in_) return fail("cannot open the file");
    if (size_ < 8) return fail("too short");

    bool preamble = false;
    if (size_ >= 132 && ensure(0, 132) && std::memcmp(at(128), "DICM", 4) == 0) {
      preamble = true;
      pos_ = 132;
    }
    // File meta information (group 0002, explicit little endian).
    if (!readMeta()) return result_;
    if (!preamble) {
      // Without preamble, demand a plausible start (the meta group or group 0008) and tags in
      // ascending order: random or zero-filled files then fail quickly.
      strictOrder_ = true;
      if (metaElements_ == 0) {
        if (!ensure(pos_, 4)) return fail("too short");
        if (le16(at(pos_)) != 0x0008) return fail("not DICOM");
      }
    }
    result_.dicom = true;

    const std::string& ts = result_.transferSyntax;
    bool explicitVr = true;
    // Implicit VR Little Endian; Explicit VR Big Endian (retired, still found in old archives);
    // every other syntax, compressed ones included, has an explicit little-endian data set.
    if (ts == "1.2.840.10008.1.2") {
      explicitVr = false;
    } else if (ts == "1.2.840.10008.1.2.2") {
      big_ = true;
      result_.bigEndian = true;
    } else if (ts == "1.2.840.10008.1.2.1.99" || ts == "1.2.840.10008.1.2.1.99.1") {
      // Deflated data set: cannot be checked without inflating; trust GDCM.
      result_.ok = true;
      result_.deflated = true;
      result_.hasPixelData = true;
      return result_;
    }
    // Some files declare one VR encoding and use the other; decide on the first element.
    if (pos_ + 6 <= size_ && ensure(pos_, 6)) {
      const char* p = reinterpret_cast<const char*>(at(pos_ + 4));
      std::uint16_t g = u16(at(pos_));
      if (g != 0xFFFE) explicitVr = isValidVr(p[0], p[1]);
    }
    if (!walkDataSet(0, size_, false, explicitVr)) {
      if (result_.error.empty()) result_.error = "truncated or malformed data set";
      return result_;
    }
    if (elements_ < 1) return fail("empty data set");
    result_.ok = true;
    return result_;
  }

 private:
  // Keeps the first error: the innermost failure is the one that names the real cause.
  StructureCheck& fail(const std::string& why) {
    result_.ok = false;
    if (result_.error.empty()) result_.error = why;
    return result_;
  }

  // Buffered random access: a window of the file around pos.
  // Pointers from at() are valid only until the next ensure(), which may refill the buffer; the
  // code re-fetches them after every ensure() call.
  bool ensure(std::uint64_t pos, std::size_t n) {
    if (pos + n > size_) return false;
    if (pos >= base_ && pos + n <= base_ + buf_.size()) return true;
    std::size_t want = std::max<std::size_t>(n, 64 * 1024);
    want = static_cast<std::size_t>(std::min<std::uint64_t>(want, size_ - pos));
    buf_.resize(want);
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(reinterpret_cast<char*>(buf_.data()), static_cast<std::streamsize>(want));
    if (static_cast<std::size_t>(in_.gcount()) != want) {
      buf_.clear();
      return false;
    }
    base_ = pos;
    return true;
  }
  const unsigned char* at(std::uint64_t pos) const { return buf_.data() + (pos - base_); }
  static std::uint16_t le16(const unsigned char* p) {
    return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
  }
  static std::uint32_t le32(const unsigned char* p) {
    return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
           (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
  }
  // Data-set values in the declared byte order; the file meta group is always little endian
  // (le16/le32), whatever the transfer syntax says.
  std::uint16_t u16(const unsigned char* p) const {
    return big_ ? static_cast<std::uint16_t>((p[0] << 8) | p[1]) : le16(p);
  }
  std::uint32_t u32(const unsigned char* p) const {
    return big_ ? (static_cast<std::uint32_t>(p[0]) << 24) |
                      (static_cast<std::uint32_t>(p[1]) << 16) |
                      (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3])
                : le32(p);
  }

  // Reads group 0002 only, keeping the transfer syntax (0002,0010) and whether the media
  // storage SOP class (0002,0002) is a DICOMDIR; stops at the first element of another group.
  bool readMeta() {
    while (pos_ + 8 <= size_) {
      if (!ensure(pos_, 8)) return false;
      const unsigned char* p = at(pos_);
      std::uint16_t g = le16(p), e = le16(p + 2);
      if (g != 0x0002) break;
      std::uint64_t len;
      std::uint64_t header;
      const char a = static_cast<char>(p[4]), b = static_cast<char>(p[5]);
      if (isValidVr(a, b)) {
        if (isLongVr(a, b)) {
          if (!ensure(pos_, 12)) return failMeta();
          len = le32(at(pos_ + 8));
          header = 12;
        } else {
          len = le16(p + 6);
          header = 8;
        }
      } else {  // implicit VR meta (broken writers)
        len = le32(p + 4);
        header = 8;
      }
      if (len == 0xFFFFFFFFu || pos_ + header + len > size_) return failMeta();
      // UIDs are at most 64 characters: a longer value is not a UID, and the bound keeps a crafted
      // length from making us copy a large value.
      if ((e == 0x0010 || e == 0x0002) && len <= 256) {
        if (!ensure(pos_ + header, static_cast<std::size_t>(len))) return failMeta();
        std::string v(reinterpret_cast<const char*>(at(pos_ + header)),
                      static_cast<std::size_t>(len));
        if (e == 0x0010) result_.transferSyntax = trimPadding(v);
        if (e == 0x0002 && trimPadding(v) == "1.2.840.10008.1.3.10") result_.directory = true;
      }
      pos_ += header + len;
      ++metaElements_;
    }
    return true;
  }
  // A broken meta group still looks like DICOM (dicom = true), so the caller reports it as a
  // corrupt DICOM file rather than as "not DICOM".
  bool failMeta() {
    result_.dicom = true;
    fail("truncated file meta information");
    return false;
  }

  /// Reads one element header at pos_. Returns false at a structural error.
  bool readHeader(bool explicitVr, std::uint16_t& g, std::uint16_t& e, char vr[2],
                  std::uint32_t& len) {
    if (!ensure(pos_, 8)) return false;
    const unsigned char* p = at(pos_);
    g = u16(p);
    e = u16(p + 2);
    vr[0] = vr[1] = 0;
    if (g == 0xFFFE) {  // item and delimiters carry no VR
      len = u32(p + 4);
      pos_ += 8;
      return true;
    }
    if (!explicitVr) {
      len = u32(p + 4);
      pos_ += 8;
      return true;
    }
    vr[0] = static_cast<char>(p[4]);
    vr[1] = static_cast<char>(p[5]);
    if (!isValidVr(vr[0], vr[1])) return false;
    if (isLongVr(vr[0], vr[1])) {
      if (!ensure(pos_, 12)) return false;
      len = u32(at(pos_ + 8));
      pos_ += 12;
    } else {
      len = u16(p + 6);
      pos_ += 8;
    }
    return true;
  }

  /// At a top-level element cut short: when it is the pixel data, everything before is intact.
  void notePixelDataCut() {
    if (ensure(pos_, 4) && u16(at(pos_)) == 0x7FE0 && u16(at(pos_ + 2)) == 0x0010) {
      result_.hasPixelData = true;
      result_.pixelDataStart = pos_;
      result_.pixelDataTruncated = true;
    }
  }

  /// Elements until `end` (defined length) or an item delimitation item (undefined length).
  bool walkDataSet(int depth, std::uint64_t end, bool undefinedLength, bool explicitVr) {
    // Real files nest sequences a few levels deep; a crafted file nesting thousands would
    // otherwise exhaust the stack.
    if (depth > 32) return false;
    while (true) {
      if (!undefinedLength && pos_ == end) return true;
      if (!undefinedLength && depth == 0 && end - pos_ < 8) {
        // Trailing bytes after the last element: accept zero padding only.
        std::size_t n = static_cast<std::size_t>(end - pos_);
        if (!ensure(pos_, n)) return false;
        for (std::size_t i = 0; i < n; ++i)
          if (at(pos_)[i] != 0) {
            notePixelDataCut();
            return false;
          }
        pos_ = end;
        return true;
      }
      std::uint16_t g, e;
      char vr[2];
      std::uint32_t len;
      const std::uint64_t elementStart = pos_;
      if (!readHeader(explicitVr, g, e, vr, len)) {
        if (depth == 0) notePixelDataCut();
        return false;
      }
      if (g == 0xFFFE) {
        // Some writers leave a sequence delimiter at the top level after a sequence of defined
        // length.
        if (e == 0xE00D && undefinedLength) return true;  // end of item
        if (e == 0xE0DD && depth == 0) continue;          // stray delimiter: tolerated
        return false;
      }
      if (depth == 0 && strictOrder_) {
        const std::uint32_t tag = (static_cast<std::uint32_t>(g) << 16) | e;
        if (elements_ > 0 && tag <= lastTag_) return false;
        lastTag_ = tag;
      }
      ++elements_;
      const bool pixelData = g == 0x7FE0 && (e == 0x0010 || e == 0x0008 || e == 0x0009);
      if (depth == 0 && g == 0x0028 && e == 0x0010) result_.hasRows = true;
      if (depth == 0 && pixelData && !result_.hasPixelData) {
        result_.hasPixelData = true;
        result_.pixelDataStart = elementStart;
      }
      // Undefined length: only pixel data (fragments), sequences and UN elements (which hold an
      // implicit-VR sequence, PS3.5 6.2.2) may have one; anything else is malformed.
      if (len == 0xFFFFFFFFu) {
        if (pixelData) {
          if (!walkFragments()) {
            if (depth == 0) result_.pixelDataTruncated = true;
            return false;
          }
        } else if (!explicitVr || (vr[0] == 'S' && vr[1] == 'Q')) {
          if (!walkSequence(depth + 1, 0, true, explicitVr)) return false;
        } else if (vr[0] == 'U' && vr[1] == 'N') {
          if (!walkSequence(depth + 1, 0, true, false)) return false;
        } else {
          return false;
        }
        continue;
      }
      if (pos_ + len > end) {
        if (depth == 0 && pixelData) result_.pixelDataTruncated = true;
        return false;
      }
      // The stored length of native pixel data, which DicomSeriesReader compares with rows x
      // columns x bits allocated before decoding.
      if (depth == 0 && pixelData) result_.pixelDataBytes = len;
      bool sequence = explicitVr && vr[0] == 'S' && vr[1] == 'Q';
      if (!sequence && !explicitVr && !pixelData && len >= 8 && ensure(pos_, 4)) {
        // Implicit VR: a value that starts with an item tag is a sequence.
        sequence = u16(at(pos_)) == 0xFFFE && u16(at(pos_ + 2)) == 0xE000;
      }
      if (sequence && len > 0) {
        if (!walkSequence(depth + 1, pos_ + len, false, explicitVr)) return false;
      } else {
        pos_ += len;
      }
    }
  }

  // Items of a sequence until `end` or the sequence delimitation item. Each item is a nested
  // data set walked by walkDataSet, with the same depth limit.
  bool walkSequence(int depth, std::uint64_t end, bool undefinedLength, bool explicitVr) {
    if (depth > 32) return false;
    while (true) {
      if (!undefinedLength && pos_ == end) return true;
      std::uint16_t g, e;
      char vr[2];
      std::uint32_t len;
      if (!readHeader(false, g, e, vr, len)) return false;  // items carry no VR
      if (g != 0xFFFE) return false;
      if (e == 0xE0DD) return undefinedLength;  // sequence delimitation
      if (e != 0xE000) return false;
      if (len == 0xFFFFFFFFu) {
        if (!walkDataSet(depth + 1, undefinedLength ? size_ : end, true, explicitVr)) return false;
      } else {
        std::uint64_t itemEnd = pos_ + len;
        if (itemEnd > (undefinedLength ? size_ : end)) return false;
        if (!walkDataSet(depth + 1, itemEnd, false, explicitVr)) return false;
      }
      if (!undefinedLength && pos_ > end) return false;
    }
  }

  /// Encapsulated (compressed) pixel data: items of fragments up to the sequence delimiter.
  bool walkFragments() {
    while (true) {
      if (!ensure(pos_, 8)) return false;
      const unsigned char* p = at(pos_);
      std::uint16_t g = u16(p), e = u16(p + 2);
      std::uint32_t len = u32(p + 4);
      pos_ += 8;
      if (g != 0xFFFE) return false;
      if (e == 0xE0DD) return true;
      if (e != 0xE000 || len == 0xFFFFFFFFu || pos_ + len > size_) return false;
      pos_ += len;
    }
  }

  std::string path_;
  std::ifstream in_;
  std::vector<unsigned char> buf_;
  std::uint64_t base_ = 0;
  std::uint64_t size_ = 0;
  std::uint64_t pos_ = 0;
  bool big_ = false;
  int metaElements_ = 0;
  int elements_ = 0;
  bool strictOrder_ = false;
  std::uint32_t lastTag_ = 0;
  StructureCheck result_;
};

}  // namespace

// A fresh walker per file: it holds its own stream and buffer, so the checks that
// DicomSeriesReader runs on several decoding threads at once never share state.
StructureCheck checkStructure(const std::string& path) { return StructureWalker(path).run(); }

// Implicit VR little endian files have no preamble and no VR: only the first tag's group and
// its 32-bit length can be judged, so a length that fits the file is the test there.
bool mayBeDicom(const std::string& path) {
  unsigned char b[132];
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  const std::size_t n = std::fread(b, 1, sizeof b, f);
  std::fclose(f);
  if (n == sizeof b && std::memcmp(b + 128, "DICM", 4) == 0) return true;
  if (n < 8) return false;
  const unsigned group = b[0] | (b[1] << 8);
  if (group != 0x0002 && group != 0x0008) return false;
  if (isValidVr(static_cast<char>(b[4]), static_cast<char>(b[5]))) return true;  // explicit VR
  // Implicit VR: the 32-bit length after the tag must fit the file.
  const std::uint64_t length =
      static_cast<std::uint64_t>(b[4]) | (static_cast<std::uint64_t>(b[5]) << 8) |
      (static_cast<std::uint64_t>(b[6]) << 16) | (static_cast<std::uint64_t>(b[7]) << 24);
  std::error_code ec;
  const std::uintmax_t size = n < sizeof b ? n : fs::file_size(path, ec);
  return !ec && length + 8 <= size;
}

}  // namespace viren::io::dicom
