#include "logic/DicomSeriesReader.h"

#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmPhotometricInterpretation.h>
#include <gdcmPixelFormat.h>
#include <gdcmReader.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <new>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>

#include "viren/core/Error.h"

namespace fs = std::filesystem;

namespace viren::io {

namespace {

// ---------------------------------------------------------------------------------------------
// Small helpers
// ---------------------------------------------------------------------------------------------

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\0' || s[b] == '\t' || s[b] == '\r' || s[b] == '\n'))
    ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\0' || s[e - 1] == '\t' || s[e - 1] == '\r' ||
                   s[e - 1] == '\n'))
    --e;
  return std::string(s.substr(b, e - b));
}

std::string toLower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string fmt(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// Locale-independent number parsing (a Qt application sets the C locale from the environment,
/// where strtod would stop at a decimal point).
std::optional<double> parseDouble(const std::string& text) {
  std::string t = trim(text);
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  if (t.empty()) return std::nullopt;
  double v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> parseInt(const std::string& text) {
  std::string t = trim(text);
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  if (t.empty()) return std::nullopt;
  long long v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
  return v;
}

/// Splits a multi-valued DICOM string ("a\b\c") into numbers; nullopt when any part is not one.
std::optional<std::vector<double>> parseDoubles(const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\\', start);
    if (end == std::string::npos) end = text.size();
    auto v = parseDouble(text.substr(start, end - start));
    if (!v) return std::nullopt;
    out.push_back(*v);
    start = end + 1;
  }
  return out;
}

std::string latin1ToUtf8(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (unsigned char c : s) {
    if (c < 0x80) {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back(static_cast<char>(0xC0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    }
  }
  return out;
}

bool isIntegral(double v) { return std::fabs(v - std::round(v)) < 1e-9 && std::fabs(v) < 1e9; }

using V3 = std::array<double, 3>;
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 scale(const V3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double norm(const V3& a) { return std::sqrt(dot(a, a)); }

void silenceGdcm() {
  static std::once_flag once;
  std::call_once(once, [] {
    // GDCM prints warnings and errors on stderr; the reader turns failures into IoErrors.
    gdcm::Trace::DebugOff();
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
  });
}

// ---------------------------------------------------------------------------------------------
// Structural check of a DICOM file. Debian's GDCM is built with assertions: a file truncated
// inside its data set aborts the process in gdcm::Reader. So before GDCM sees a file, walk its
// elements and check every length against the file size.
// ---------------------------------------------------------------------------------------------

struct StructureCheck {
  bool dicom = false;         ///< looks like DICOM (preamble, or a plausible first element)
  bool ok = false;            ///< well formed and complete
  bool hasPixelData = false;  ///< a top-level pixel data element
  bool directory = false;     ///< a DICOMDIR (Media Storage Directory Storage)
  bool bigEndian = false;
  bool pixelDataTruncated = false;   ///< everything before the pixel data is intact
  std::int64_t pixelDataBytes = -1;  ///< length of native pixel data, -1 when encapsulated
  std::uint64_t pixelDataStart = 0;  ///< file offset of the top-level pixel data element
  bool deflated = false;             ///< deflated data set (not checked)
  std::string transferSyntax;
  std::string error;
};

bool isValidVr(char a, char b) {
  static const char* const kVrs[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FL", "FD",
                                     "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV", "OW",
                                     "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC",
                                     "UI", "UL", "UN", "UR", "US", "UT", "UV"};
  for (const char* vr : kVrs)
    if (vr[0] == a && vr[1] == b) return true;
  return false;
}

bool isLongVr(char a, char b) {
  static const char* const kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ",
                                      "UC", "UN", "UR", "UT", "SV", "UV"};
  for (const char* vr : kLong)
    if (vr[0] == a && vr[1] == b) return true;
  return false;
}

class StructureWalker {
 public:
  explicit StructureWalker(const std::string& path) : path_(path) {}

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
  StructureCheck& fail(const std::string& why) {
    result_.ok = false;
    if (result_.error.empty()) result_.error = why;
    return result_;
  }

  // Buffered random access: a window of the file around pos.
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
  std::uint16_t u16(const unsigned char* p) const {
    return big_ ? static_cast<std::uint16_t>((p[0] << 8) | p[1]) : le16(p);
  }
  std::uint32_t u32(const unsigned char* p) const {
    return big_ ? (static_cast<std::uint32_t>(p[0]) << 24) |
                      (static_cast<std::uint32_t>(p[1]) << 16) |
                      (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3])
                : le32(p);
  }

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
      if ((e == 0x0010 || e == 0x0002) && len <= 256) {
        if (!ensure(pos_ + header, static_cast<std::size_t>(len))) return failMeta();
        std::string v(reinterpret_cast<const char*>(at(pos_ + header)),
                      static_cast<std::size_t>(len));
        if (e == 0x0010) result_.transferSyntax = trim(v);
        if (e == 0x0002 && trim(v) == "1.2.840.10008.1.3.10") result_.directory = true;
      }
      pos_ += header + len;
      ++metaElements_;
    }
    return true;
  }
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
      if (depth == 0 && pixelData && !result_.hasPixelData) {
        result_.hasPixelData = true;
        result_.pixelDataStart = elementStart;
      }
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

StructureCheck checkStructure(const std::string& path) { return StructureWalker(path).run(); }

/// A cheap first look at a file (one read of its first 132 bytes): false when it cannot be
/// DICOM. It may be when it has the "DICM" magic at byte 128, or when it starts without preamble
/// with a plausible first element of group 0002 (file meta) or 0008 (a valid explicit VR, or an
/// implicit-VR length that fits the file). Every file checkStructure accepts passes; almost no
/// other file does, so a folder of thousands of other files costs one small read per file.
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

// ---------------------------------------------------------------------------------------------
// Attribute access on a gdcm::DataSet
// ---------------------------------------------------------------------------------------------

std::string getString(const gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e) {
  const gdcm::Tag tag(g, e);
  if (!ds.FindDataElement(tag)) return {};
  const gdcm::DataElement& de = ds.GetDataElement(tag);
  const gdcm::ByteValue* bv = de.GetByteValue();
  if (!bv || bv->GetLength() == 0) return {};
  return trim(std::string_view(bv->GetPointer(), bv->GetLength()));
}

std::optional<int> getUS(const gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e,
                         bool bigEndian) {
  const gdcm::Tag tag(g, e);
  if (!ds.FindDataElement(tag)) return std::nullopt;
  const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
  if (!bv || bv->GetLength() < 2) return std::nullopt;
  const auto* p = reinterpret_cast<const unsigned char*>(bv->GetPointer());
  return bigEndian ? (p[0] << 8) | p[1] : p[0] | (p[1] << 8);
}

std::optional<double> getDS(const gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e) {
  auto s = getString(ds, g, e);
  if (s.empty()) return std::nullopt;
  auto v = parseDoubles(s);
  if (!v || v->empty()) return std::nullopt;
  return (*v)[0];
}

std::optional<std::vector<double>> getDSs(const gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e,
                                          std::size_t count) {
  auto s = getString(ds, g, e);
  if (s.empty()) return std::nullopt;
  auto v = parseDoubles(s);
  if (!v || v->size() < count) return std::nullopt;
  return v;
}

/// Rescale slope/intercept of a data set (1/0 when absent; slope 0 is taken as 1).
std::pair<double, double> rescaleOf(const gdcm::DataSet& ds) {
  double slope = getDS(ds, 0x0028, 0x1053).value_or(1.0);
  double intercept = getDS(ds, 0x0028, 0x1052).value_or(0.0);
  if (slope == 0.0) slope = 1.0;
  return {slope, intercept};
}

/// Everything the scan keeps of one file: the slice facts and the grouping attributes.
struct ProbedFile {
  DicomSliceInfo slice;
  std::string seriesUid, studyUid, frameOfReference, seriesNumber, description, modality;
  std::string patientName, patientId, studyDate, studyDescription, manufacturer;
};

std::string decodeText(const std::string& s, const std::string& charset) {
  bool ascii = std::all_of(s.begin(), s.end(), [](char c) { return (c & 0x80) == 0; });
  if (ascii) return s;
  if (charset.find("192") != std::string::npos) return s;  // ISO_IR 192 = UTF-8
  if (charset.empty() || charset.find("IR 100") != std::string::npos ||
      charset.find("IR_100") != std::string::npos)
    return latin1ToUtf8(s);
  return s;
}

enum class ProbeStatus { NotDicom, Unreadable, NotImage, Image };

ProbeStatus probeFile(const std::string& path, ProbedFile& out) {
  StructureCheck sc = checkStructure(path);
  if (!sc.dicom) return ProbeStatus::NotDicom;
  if (!sc.ok && !sc.pixelDataTruncated) return ProbeStatus::Unreadable;
  if (sc.directory) return ProbeStatus::NotImage;
  if (!sc.hasPixelData) return ProbeStatus::NotImage;

  // GDCM parses only the bytes before the pixel data: they were checked element by element, so
  // GDCM never meets a truncated element, and the pixel data is not read while scanning.
  gdcm::Reader reader;
  std::ifstream file;
  std::istringstream header;
  if (sc.deflated) {
    reader.SetFileName(path.c_str());
  } else {
    file.open(path, std::ios::binary);
    std::string bytes(static_cast<std::size_t>(sc.pixelDataStart), '\0');
    file.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (static_cast<std::uint64_t>(file.gcount()) != sc.pixelDataStart)
      return ProbeStatus::Unreadable;
    header.str(std::move(bytes));
    reader.SetStream(header);
  }
  try {
    if (!(sc.deflated ? reader.ReadUpToTag(gdcm::Tag(0x7FE0, 0x0010), {gdcm::Tag(0x7FE0, 0x0010)})
                      : reader.Read()))
      return ProbeStatus::Unreadable;
  } catch (const std::exception&) {
    return ProbeStatus::Unreadable;
  }
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  const bool be = sc.bigEndian;
  DicomSliceInfo& s = out.slice;
  s.path = path;
  s.complete = sc.ok;
  s.pixelDataBytes = sc.pixelDataBytes;
  s.rows = getUS(ds, 0x0028, 0x0010, be).value_or(0);
  s.columns = getUS(ds, 0x0028, 0x0011, be).value_or(0);
  if (s.rows <= 0 || s.columns <= 0) return ProbeStatus::NotImage;
  s.samplesPerPixel = getUS(ds, 0x0028, 0x0002, be).value_or(1);
  s.bitsAllocated = getUS(ds, 0x0028, 0x0100, be).value_or(16);
  s.photometric = getString(ds, 0x0028, 0x0004);
  s.frames = static_cast<int>(parseInt(getString(ds, 0x0028, 0x0008)).value_or(1));
  if (s.frames < 1) s.frames = 1;
  if (auto ipp = getDSs(ds, 0x0020, 0x0032, 3)) {
    s.hasPosition = true;
    s.position = {(*ipp)[0], (*ipp)[1], (*ipp)[2]};
  }
  if (auto iop = getDSs(ds, 0x0020, 0x0037, 6)) {
    s.hasOrientation = true;
    for (int i = 0; i < 6; ++i) s.orientation[i] = (*iop)[i];
  }
  auto ps = getDSs(ds, 0x0028, 0x0030, 2);
  if (!ps) ps = getDSs(ds, 0x0018, 0x1164, 2);  // Imager Pixel Spacing
  if (ps && (*ps)[0] > 0 && (*ps)[1] > 0) {
    s.hasPixelSpacing = true;
    s.rowSpacing = (*ps)[0];
    s.columnSpacing = (*ps)[1];
  }
  s.sliceThickness = getDS(ds, 0x0018, 0x0050).value_or(0.0);
  s.spacingBetweenSlices = getDS(ds, 0x0018, 0x0088).value_or(0.0);
  if (auto in = parseInt(getString(ds, 0x0020, 0x0013))) {
    s.hasInstanceNumber = true;
    s.instanceNumber = static_cast<int>(*in);
  }
  std::tie(s.slope, s.intercept) = rescaleOf(ds);

  const std::string charset = getString(ds, 0x0008, 0x0005);
  out.seriesUid = getString(ds, 0x0020, 0x000E);
  out.studyUid = getString(ds, 0x0020, 0x000D);
  out.frameOfReference = getString(ds, 0x0020, 0x0052);
  out.seriesNumber = getString(ds, 0x0020, 0x0011);
  out.description = decodeText(getString(ds, 0x0008, 0x103E), charset);
  out.modality = getString(ds, 0x0008, 0x0060);
  std::string pn = decodeText(getString(ds, 0x0010, 0x0010), charset);
  std::replace(pn.begin(), pn.end(), '^', ' ');
  out.patientName = trim(pn);
  out.patientId = decodeText(getString(ds, 0x0010, 0x0020), charset);
  out.studyDate = getString(ds, 0x0008, 0x0020);
  out.studyDescription = decodeText(getString(ds, 0x0008, 0x1030), charset);
  out.manufacturer = decodeText(getString(ds, 0x0008, 0x0070), charset);
  return ProbeStatus::Image;
}

/// The grouping key of a file: its Series Instance UID, or what is present when that is empty.
std::string groupingKey(const ProbedFile& f, bool& synthesized) {
  if (!f.seriesUid.empty()) {
    synthesized = false;
    return f.seriesUid;
  }
  synthesized = true;
  std::ostringstream key;
  key << "generated:" << f.studyUid << '|' << f.seriesNumber << '|' << f.description << '|'
      << f.frameOfReference << '|';
  if (f.slice.hasOrientation)
    for (double v : f.slice.orientation) key << fmt(v, 3) << ',';
  key << '|' << f.slice.rows << 'x' << f.slice.columns << '|';
  if (f.slice.hasPixelSpacing)
    key << fmt(f.slice.rowSpacing, 4) << ',' << fmt(f.slice.columnSpacing, 4);
  return key.str();
}

bool isDicomdirName(const fs::path& p) { return toLower(p.filename().string()) == "dicomdir"; }

/// Regular files under dir (sorted), DICOMDIR excluded. Listing a huge folder takes a while and
/// cannot say how far it is: a busy stage with the count so far; canceled within 256 entries.
std::vector<std::string> listFiles(const fs::path& dir, bool recursive,
                                   const Progress::Range& progress) {
  std::vector<std::string> files;
  std::error_code ec;
  std::size_t entries = 0;
  auto add = [&](const fs::directory_entry& entry) {
    if ((++entries & 255) == 0) {
      progress.throwIfCanceled();
      if ((entries & 4095) == 0)
        progress.setBusy("Listing the files of " + dir.string() + " (" +
                         std::to_string(files.size()) + " so far)");
    }
    std::error_code e2;
    if (entry.is_regular_file(e2) && !isDicomdirName(entry.path()))
      files.push_back(entry.path().string());
  };
  if (recursive) {
    fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec),
        end;
    for (; !ec && it != end; it.increment(ec)) add(*it);
  } else {
    fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end;
    for (; !ec && it != end; it.increment(ec)) add(*it);
  }
  std::sort(files.begin(), files.end());
  return files;
}

// ---------------------------------------------------------------------------------------------
// Decoding
// ---------------------------------------------------------------------------------------------

enum class Target { Int16, Float32 };

template <typename S>
bool convertSlice(const S* src, std::size_t n, Target target, void* dst, double slope,
                  double intercept, bool invert, std::int64_t minv, std::int64_t maxv) {
  if (target == Target::Int16) {
    if constexpr (std::is_floating_point_v<S>) {
      return false;
    } else {
      if (!isIntegral(slope) || !isIntegral(intercept)) return false;
      const auto is = static_cast<std::int64_t>(std::llround(slope));
      const auto ii = static_cast<std::int64_t>(std::llround(intercept));
      auto* out = static_cast<std::int16_t*>(dst);
      for (std::size_t q = 0; q < n; ++q) {
        std::int64_t raw = static_cast<std::int64_t>(src[q]);
        if (invert) raw = minv + maxv - raw;
        const std::int64_t v = raw * is + ii;
        if (v < -32768 || v > 32767) return false;
        out[q] = static_cast<std::int16_t>(v);
      }
      return true;
    }
  }
  auto* out = static_cast<float*>(dst);
  for (std::size_t q = 0; q < n; ++q) {
    double raw = static_cast<double>(src[q]);
    if constexpr (!std::is_floating_point_v<S>) {
      if (invert) raw = static_cast<double>(minv + maxv) - raw;
    }
    out[q] = static_cast<float>(raw * slope + intercept);
  }
  return true;
}

/// Decodes one slice into dst (columns*rows voxels of `target`). Returns false when the values
/// do not fit `target` == Int16 (the caller then reads the series again as float32).
bool decodeSlice(const DicomSliceInfo& s, Target target, void* dst, std::vector<char>& buf) {
  const std::string& path = s.path;
  StructureCheck sc = checkStructure(path);
  if (!sc.ok) throw IoError("DICOM file '" + path + "' is truncated or corrupt (" + sc.error + ")");
  gdcm::ImageReader reader;
  reader.SetFileName(path.c_str());
  if (!reader.Read())
    throw IoError("cannot read DICOM file '" + path +
                  "' (corrupt pixel data or unsupported transfer syntax " + sc.transferSyntax +
                  ")");
  const gdcm::Image& img = reader.GetImage();
  const gdcm::PixelFormat pf = img.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1)
    throw IoError("DICOM file '" + path + "' is a colour image (" +
                  std::to_string(pf.GetSamplesPerPixel()) +
                  " samples per pixel); colour images are not supported");
  const unsigned int* dims = img.GetDimensions();
  const unsigned frames = img.GetNumberOfDimensions() > 2 ? dims[2] : 1;
  if (static_cast<int>(dims[0]) != s.columns || static_cast<int>(dims[1]) != s.rows || frames != 1)
    throw IoError("DICOM file '" + path + "' changed or has an unexpected size");
  const std::size_t n = static_cast<std::size_t>(s.columns) * static_cast<std::size_t>(s.rows);
  const unsigned long len = img.GetBufferLength();
  if (len != n * pf.GetPixelSize())
    throw IoError("DICOM file '" + path + "': decoded pixel data has " + std::to_string(len) +
                  " bytes, expected " + std::to_string(n * pf.GetPixelSize()));
  buf.resize(len);  // reused from slice to slice: no allocation and page faults per file
  if (!img.GetBuffer(buf.data()))
    throw IoError("cannot decode the pixel data of DICOM file '" + path +
                  "' (truncated or corrupt)");
  auto [slope, intercept] = rescaleOf(reader.GetFile().GetDataSet());
  const bool invert =
      img.GetPhotometricInterpretation() == gdcm::PhotometricInterpretation::MONOCHROME1;
  const std::int64_t minv = pf.GetMin(), maxv = pf.GetMax();
  const char* p = buf.data();
  switch (pf.GetScalarType()) {
    case gdcm::PixelFormat::UINT8:
      return convertSlice(reinterpret_cast<const std::uint8_t*>(p), n, target, dst, slope,
                          intercept, invert, minv, maxv);
    case gdcm::PixelFormat::INT8:
      return convertSlice(reinterpret_cast<const std::int8_t*>(p), n, target, dst, slope, intercept,
                          invert, minv, maxv);
    case gdcm::PixelFormat::UINT12:
    case gdcm::PixelFormat::UINT16:
      return convertSlice(reinterpret_cast<const std::uint16_t*>(p), n, target, dst, slope,
                          intercept, invert, minv, maxv);
    case gdcm::PixelFormat::INT12:
    case gdcm::PixelFormat::INT16:
      return convertSlice(reinterpret_cast<const std::int16_t*>(p), n, target, dst, slope,
                          intercept, invert, minv, maxv);
    case gdcm::PixelFormat::UINT32:
      return convertSlice(reinterpret_cast<const std::uint32_t*>(p), n, target, dst, slope,
                          intercept, invert, minv, maxv);
    case gdcm::PixelFormat::INT32:
      return convertSlice(reinterpret_cast<const std::int32_t*>(p), n, target, dst, slope,
                          intercept, invert, minv, maxv);
    case gdcm::PixelFormat::FLOAT32:
      return convertSlice(reinterpret_cast<const float*>(p), n, target, dst, slope, intercept,
                          false, 0, 0);
    case gdcm::PixelFormat::FLOAT64:
      return convertSlice(reinterpret_cast<const double*>(p), n, target, dst, slope, intercept,
                          false, 0, 0);
    default:
      break;
  }
  throw IoError("DICOM file '" + path + "' has an unsupported pixel format (" +
                std::string(pf.GetScalarTypeAsString()) + ", " +
                std::to_string(pf.GetBitsAllocated()) + " bits allocated)");
}

/// Decodes all slices (in order) into `base`, on up to `threads` threads. Returns false when
/// Int16 does not fit. Rethrows the first error (IoError, Canceled).
bool decodeAll(const std::vector<const DicomSliceInfo*>& order, Target target, char* base,
               std::size_t sliceBytes, const Progress::Range& progress, unsigned threads) {
  const std::size_t n = order.size();
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false}, doesNotFit{false};
  std::exception_ptr error;
  std::mutex mutex;
  auto work = [&] {
    std::vector<char> scratch;
    while (!stop.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= n) return;
      try {
        progress.throwIfCanceled();
        const DicomSliceInfo& s = *order[k];
        bool ok;
        try {
          ok = decodeSlice(s, target, base + k * sliceBytes, scratch);
        } catch (const Error&) {
          throw;
        } catch (const std::bad_alloc&) {
          throw IoError("not enough memory to decode DICOM file '" + s.path + "'");
        } catch (const std::exception& e) {
          throw IoError("cannot decode DICOM file '" + s.path + "': " + e.what());
        }
        if (!ok) {
          doesNotFit = true;
          stop = true;
          return;
        }
        const std::size_t d = done.fetch_add(1) + 1;
        progress.setFraction(static_cast<double>(d) / static_cast<double>(n));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  threads = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), n));
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
  return !doesNotFit.load();
}

std::string seriesName(const DicomSeriesInfo& s) {
  if (!s.description.empty()) return "'" + s.description + "'";
  if (!s.seriesNumber.empty()) return "number " + s.seriesNumber;
  return "in " + s.folder;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// DicomSeriesInfo / DicomSeriesReader
// ---------------------------------------------------------------------------------------------

std::string DicomSeriesInfo::label() const {
  std::ostringstream o;
  if (!seriesNumber.empty()) o << '#' << seriesNumber << ' ';
  o << (modality.empty() ? "?" : modality) << " \"" << description << "\", " << fileCount()
    << (fileCount() == 1 ? " file, " : " files, ") << dimensions[0] << " x " << dimensions[1];
  return o.str();
}

DicomSeriesReader::DicomSeriesReader() {
  silenceGdcm();
  const unsigned hw = std::thread::hardware_concurrency();
  maxThreads_ = std::clamp(hw == 0 ? 1u : hw, 1u, 4u);
}

bool DicomSeriesReader::isDicomFile(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  StructureCheck sc = checkStructure(path);
  return sc.dicom && sc.ok && !sc.directory && sc.hasPixelData;
}

int DicomSeriesReader::canRead(const std::string& path) const {
  try {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      // A quick look only: canRead has no progress or cancel and may run before any progress
      // bar is shown. Up to kQuickLookFiles files (kQuickLookEntries entries) are sniffed: a
      // DICOM file among them is a sure answer; a folder seen to its end without one is not
      // DICOM; a larger folder may be, and read() searches all of it (progress and cancel).
      constexpr int kQuickLookFiles = 256, kQuickLookEntries = 2048;
      int files = 0, entries = 0;
      fs::recursive_directory_iterator it(path, fs::directory_options::skip_permission_denied, ec),
          end;
      for (; !ec && it != end; it.increment(ec)) {
        if (++entries > kQuickLookEntries || files >= kQuickLookFiles) return 1;
        std::error_code e2;
        if (!it->is_regular_file(e2) || isDicomdirName(it->path())) continue;
        ++files;
        const std::string file = it->path().string();
        if (mayBeDicom(file) && isDicomFile(file)) return 2;
      }
      return 0;
    }
    return mayBeDicom(path) && isDicomFile(path) ? 2 : 0;
  } catch (...) {
    return 0;
  }
}

std::vector<DicomSeriesInfo> DicomSeriesReader::scanFolder(const std::string& dir,
                                                           const Progress::Range& progress) const {
  return scan(dir, true, progress);
}

std::vector<DicomSeriesInfo> DicomSeriesReader::scan(const std::string& dir, bool recursive,
                                                     const Progress::Range& progress) const {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError("not a folder: " + dir);
  progress.setBusy("Listing the files of " + dir);
  const std::vector<std::string> files = listFiles(dir, recursive, progress);

  // Every file is looked at, to the end of the folder (a series may come after any number of
  // other files); a file that cannot be DICOM costs one read of 132 bytes.
  std::vector<DicomSeriesInfo> series;
  std::map<std::string, std::size_t> index;
  int unreadable = 0;
  std::size_t dicomFiles = 0;
  progress.setFraction(0.0);
  for (std::size_t f = 0; f < files.size(); ++f) {
    progress.throwIfCanceled();
    ProbedFile probe;
    const ProbeStatus st =
        mayBeDicom(files[f]) ? probeFile(files[f], probe) : ProbeStatus::NotDicom;
    dicomFiles += st == ProbeStatus::Image;
    if (st == ProbeStatus::Unreadable) ++unreadable;
    if (st == ProbeStatus::Image) {
      bool synthesized = false;
      const std::string key = groupingKey(probe, synthesized);
      auto it = index.find(key);
      if (it == index.end()) {
        DicomSeriesInfo info;
        info.uid = key;
        info.uidSynthesized = synthesized;
        info.description = probe.description;
        info.modality = probe.modality;
        info.seriesNumber = probe.seriesNumber;
        info.patientName = probe.patientName;
        info.patientId = probe.patientId;
        info.studyDate = probe.studyDate;
        info.studyDescription = probe.studyDescription;
        info.studyInstanceUid = probe.studyUid;
        info.manufacturer = probe.manufacturer;
        info.folder = dir;
        info.dimensions = {probe.slice.columns, probe.slice.rows, 0};
        it = index.emplace(key, series.size()).first;
        series.push_back(std::move(info));
      }
      DicomSeriesInfo& s = series[it->second];
      s.slices.push_back(std::move(probe.slice));
      s.dimensions[2] = static_cast<std::int64_t>(s.slices.size());
    }
    if ((f & 15) == 0 || f + 1 == files.size())
      progress.setMessage("DICOM search: " + std::to_string(f + 1) + " of " +
                          std::to_string(files.size()) + " files looked at, " +
                          std::to_string(dicomFiles) + " images");
    progress.setFraction(static_cast<double>(f + 1) / static_cast<double>(files.size()));
  }
  if (series.empty()) {
    std::string msg = "no DICOM files found in " + dir + " (" + std::to_string(files.size()) +
                      (files.size() == 1 ? " file" : " files") + " looked at";
    if (unreadable > 0)
      msg += ", " + std::to_string(unreadable) + " truncated or corrupt DICOM file" +
             (unreadable == 1 ? "" : "s") + " skipped";
    throw IoError(msg + ")");
  }
  for (auto& s : series) s.skippedFiles = unreadable;
  std::stable_sort(series.begin(), series.end(),
                   [](const DicomSeriesInfo& a, const DicomSeriesInfo& b) {
                     return a.fileCount() > b.fileCount();
                   });
  return series;
}

Volume DicomSeriesReader::read(const std::string& path, const Progress::Range& progress,
                               const ReadOptions& /*options*/) const {
  std::error_code ec;
  std::vector<DicomSeriesInfo> series;
  std::size_t chosen = 0;
  // The scan's share of the bar: parsing the headers costs about a third of reading a series,
  // and a folder with many other files is all scan.
  constexpr double kScan = 0.3;
  if (fs::is_directory(path, ec)) {
    series = scan(path, true, progress.sub(0.0, kScan));
  } else if (fs::is_regular_file(path, ec)) {
    if (!isDicomFile(path)) throw IoError("not a DICOM file (or truncated): " + path);
    fs::path parent = fs::path(path).parent_path();
    if (parent.empty()) parent = ".";
    series = scan(parent.string(), false, progress.sub(0.0, kScan));
    const fs::path self = fs::weakly_canonical(path, ec);
    bool found = false;
    for (std::size_t s = 0; s < series.size() && !found; ++s)
      for (const auto& slice : series[s].slices)
        if (fs::weakly_canonical(slice.path, ec) == self) {
          chosen = s;
          found = true;
          break;
        }
    if (!found) throw IoError("DICOM file '" + path + "' holds no readable image");
  } else {
    throw IoError("no such file or folder: " + path);
  }

  Volume v = readSeries(series[chosen], progress.sub(kScan, 1.0));
  std::string others;
  for (std::size_t s = 0; s < series.size(); ++s) {
    if (s == chosen) continue;
    if (!others.empty()) others += "; ";
    others += series[s].label();
  }
  if (!others.empty()) v.metadata().extra["other_series"] = others;
  v.metadata().sourcePath = path;
  return v;
}

Volume DicomSeriesReader::readSeries(const DicomSeriesInfo& series,
                                     const Progress::Range& progress) const {
  if (series.slices.empty()) throw IoError("DICOM series " + seriesName(series) + " has no files");
  const std::string name = seriesName(series);
  const DicomSliceInfo& ref = series.slices.front();
  std::vector<std::string> warnings;

  // Consistency of the slices.
  for (const auto& s : series.slices) {
    if (s.samplesPerPixel != 1)
      throw IoError("DICOM series " + name + " is a colour series (" +
                    std::to_string(s.samplesPerPixel) + " samples per pixel, " + s.photometric +
                    "); colour images are not supported");
    if (s.frames > 1)
      throw IoError("DICOM series " + name + " holds multi-frame files (" +
                    std::to_string(s.frames) + " frames in '" + s.path +
                    "'); multi-frame DICOM is not supported yet");
    if (s.rows != ref.rows || s.columns != ref.columns)
      throw IoError("the slices of DICOM series " + name + " have different sizes: " +
                    std::to_string(ref.columns) + " x " + std::to_string(ref.rows) + " in '" +
                    ref.path + "', " + std::to_string(s.columns) + " x " + std::to_string(s.rows) +
                    " in '" + s.path + "'");
    if (s.hasOrientation != ref.hasOrientation)
      throw IoError("the slices of DICOM series " + name +
                    " have different orientations (some without Image Orientation)");
    for (int q = 0; q < 6; ++q)
      if (std::fabs(s.orientation[q] - ref.orientation[q]) > 1e-4)
        throw IoError("the slices of DICOM series " + name +
                      " have different orientations (Image Orientation Patient of '" + s.path +
                      "' differs from '" + ref.path + "')");
    if (s.hasPixelSpacing != ref.hasPixelSpacing ||
        std::fabs(s.rowSpacing - ref.rowSpacing) > 1e-4 * std::max(1.0, ref.rowSpacing) ||
        std::fabs(s.columnSpacing - ref.columnSpacing) > 1e-4 * std::max(1.0, ref.columnSpacing))
      throw IoError("the slices of DICOM series " + name + " have different pixel spacings (" +
                    fmt(ref.rowSpacing, 4) + "\\" + fmt(ref.columnSpacing, 4) + " in '" + ref.path +
                    "', " + fmt(s.rowSpacing, 4) + "\\" + fmt(s.columnSpacing, 4) + " in '" +
                    s.path + "')");
  }
  if (!ref.hasPixelSpacing) warnings.push_back("Pixel Spacing missing: 1 mm assumed");
  // Truncated or short pixel data: refuse before allocating anything.
  for (const auto& s : series.slices) {
    if (!s.complete)
      throw IoError("DICOM file '" + s.path + "' of series " + name +
                    " is truncated (its pixel data is incomplete)");
    const std::int64_t expected =
        (static_cast<std::int64_t>(s.rows) * s.columns * s.bitsAllocated * s.samplesPerPixel + 7) /
        8;
    if (s.pixelDataBytes >= 0 && s.pixelDataBytes < expected)
      throw IoError("DICOM file '" + s.path + "' of series " + name +
                    " is corrupt: its pixel data has " + std::to_string(s.pixelDataBytes) +
                    " bytes, " + std::to_string(s.columns) + " x " + std::to_string(s.rows) +
                    " pixels need " + std::to_string(expected));
  }

  // Axes from Image Orientation (Patient).
  V3 row{ref.orientation[0], ref.orientation[1], ref.orientation[2]};
  V3 col{ref.orientation[3], ref.orientation[4], ref.orientation[5]};
  if (norm(row) < 1e-6 || norm(col) < 1e-6)
    throw IoError("DICOM series " + name + " has an invalid Image Orientation (Patient)");
  row = scale(row, 1.0 / norm(row));
  col = scale(col, 1.0 / norm(col));
  if (std::fabs(dot(row, col)) > 1e-3)
    throw IoError("DICOM series " + name +
                  " has an Image Orientation (Patient) whose directions are not perpendicular");
  col = sub(col, scale(row, dot(row, col)));
  col = scale(col, 1.0 / norm(col));
  const V3 normal = cross(row, col);

  // Order the slices.
  const bool allPositions = std::all_of(series.slices.begin(), series.slices.end(),
                                        [](const DicomSliceInfo& s) { return s.hasPosition; });
  std::vector<const DicomSliceInfo*> order;
  for (const auto& s : series.slices) order.push_back(&s);
  auto byInstanceThenPath = [](const DicomSliceInfo* a, const DicomSliceInfo* b) {
    if (a->hasInstanceNumber && b->hasInstanceNumber && a->instanceNumber != b->instanceNumber)
      return a->instanceNumber < b->instanceNumber;
    return a->path < b->path;
  };
  double sliceSpacing = 1.0;
  if (allPositions) {
    auto proj = [&](const DicomSliceInfo* s) { return dot(s->position, normal); };
    std::sort(order.begin(), order.end(), [&](const DicomSliceInfo* a, const DicomSliceInfo* b) {
      const double pa = proj(a), pb = proj(b);
      if (pa != pb) return pa < pb;
      return byInstanceThenPath(a, b);
    });
    // Duplicate positions: keep the first (lowest Instance Number), warn.
    std::vector<const DicomSliceInfo*> unique;
    std::size_t duplicates = 0;
    for (const auto* s : order) {
      if (!unique.empty() && proj(s) - proj(unique.back()) < 1e-3) {
        ++duplicates;
        continue;
      }
      unique.push_back(s);
    }
    if (duplicates > 0)
      warnings.push_back(std::to_string(duplicates) +
                         " slice(s) at an already used position ignored (kept the lowest "
                         "Instance Number)");
    order = std::move(unique);

    if (order.size() >= 2) {
      // Gantry tilt / shear: positions must lie along the slice normal.
      const V3 p0 = order.front()->position;
      double worstAngle = 0.0;
      bool tilted = false;
      for (const auto* s : order) {
        const V3 d = sub(s->position, p0);
        const double along = dot(d, normal);
        const double lateral = norm(sub(d, scale(normal, along)));
        if (lateral > 0.05 + 0.002 * std::fabs(along)) {
          tilted = true;
          worstAngle = std::max(worstAngle,
                                std::atan2(lateral, std::fabs(along)) * 180.0 / std::numbers::pi);
        }
      }
      if (tilted)
        throw IoError("the slice positions of DICOM series " + name +
                      " are not along the slice normal (gantry tilt or shear of about " +
                      fmt(worstAngle, 1) + " degrees); tilted series are not supported");
      // Spacing consistency.
      double gmin = 1e300, gmax = -1e300;
      for (std::size_t k = 0; k + 1 < order.size(); ++k) {
        const double g = proj(order[k + 1]) - proj(order[k]);
        gmin = std::min(gmin, g);
        gmax = std::max(gmax, g);
      }
      const double mean =
          (proj(order.back()) - proj(order.front())) / static_cast<double>(order.size() - 1);
      if (gmax - gmin > 0.01 * mean + 0.01)
        throw IoError("inconsistent slice spacing in DICOM series " + name +
                      ": the gaps between consecutive slice positions range from " + fmt(gmin) +
                      " to " + fmt(gmax) +
                      " mm (missing slices or several acquisitions in one series?)");
      sliceSpacing = mean;
    }
  } else {
    if (series.slices.size() > 1)
      warnings.push_back(
          "Image Position (Patient) missing: slices ordered by Instance Number, spacing from "
          "the header");
    std::sort(order.begin(), order.end(), byInstanceThenPath);
  }
  if (order.size() == 1 || !allPositions) {
    const double th = ref.spacingBetweenSlices > 0 ? ref.spacingBetweenSlices
                      : ref.sliceThickness > 0     ? ref.sliceThickness
                                                   : 1.0;
    sliceSpacing = order.size() == 1 && ref.sliceThickness > 0 ? ref.sliceThickness : th;
  }

  // Absurd sizes are refused before allocating (the same voxel limit as the other readers:
  // 2^31 voxels).
  const std::size_t sliceVoxels =
      static_cast<std::size_t>(ref.columns) * static_cast<std::size_t>(ref.rows);
  const std::uint64_t totalVoxels = static_cast<std::uint64_t>(sliceVoxels) * order.size();
  if (totalVoxels > (std::uint64_t(1) << 31))
    throw IoError("DICOM series " + name + " is too large (" + std::to_string(ref.columns) + " x " +
                  std::to_string(ref.rows) + " x " + std::to_string(order.size()) + ")");

  ImageGeometry g;
  g.dimensions = {ref.columns, ref.rows, static_cast<std::int64_t>(order.size())};
  g.origin = order.front()->hasPosition ? order.front()->position : Vec3{0, 0, 0};
  g.spacing = {ref.columnSpacing, ref.rowSpacing, sliceSpacing};
  g.direction = {row[0], col[0], normal[0], row[1], col[1], normal[1], row[2], col[2], normal[2]};
  if (std::string why = g.validate(); !why.empty())
    throw IoError("DICOM series " + name + " has an invalid geometry: " + why);

  // Voxel type: int16 when every slice has an integral rescale and all values fit.
  const bool int16Candidate = std::all_of(order.begin(), order.end(), [](const DicomSliceInfo* s) {
    return isIntegral(s->slope) && isIntegral(s->intercept) && s->bitsAllocated <= 16;
  });

  auto allocate = [&](ScalarType t) {
    try {
      return Volume(g, t);
    } catch (const std::bad_alloc&) {
      throw IoError("not enough memory for DICOM series " + name + " (" +
                    std::to_string(ref.columns) + " x " + std::to_string(ref.rows) + " x " +
                    std::to_string(order.size()) + ")");
    }
  };
  progress.setMessage("Reading DICOM series " + name);
  Volume volume;
  bool done = false;
  if (int16Candidate) {
    volume = allocate(ScalarType::Int16);
    done = decodeAll(order, Target::Int16, static_cast<char*>(volume.data()), sliceVoxels * 2,
                     progress, maxThreads_);
  }
  if (!done) {
    volume = Volume();  // release the int16 attempt first
    volume = allocate(ScalarType::Float32);
    decodeAll(order, Target::Float32, static_cast<char*>(volume.data()), sliceVoxels * 4, progress,
              maxThreads_);
  }
  volume.invalidateRange();

  VolumeMetadata& md = volume.metadata();
  md.modality = series.modality;
  md.seriesDescription = series.description;
  md.patientName = series.patientName;
  md.studyDate = series.studyDate;
  md.sourceFormat = "DICOM";
  md.sourcePath = series.folder;
  // Every slice file, so that no output replaces one of them (checkOutputsAgainstInputs).
  md.sourceFiles.reserve(series.slices.size());
  for (const auto& sl : series.slices) md.sourceFiles.push_back(sl.path);
  auto put = [&](const char* key, const std::string& value) {
    if (!value.empty()) md.extra[key] = value;
  };
  put("series_instance_uid", series.uidSynthesized ? std::string() : series.uid);
  put("series_number", series.seriesNumber);
  put("study_instance_uid", series.studyInstanceUid);
  put("study_description", series.studyDescription);
  put("patient_id", series.patientId);
  put("manufacturer", series.manufacturer);
  if (ref.sliceThickness > 0) put("slice_thickness", fmt(ref.sliceThickness));
  put("number_of_files", std::to_string(series.fileCount()));
  if (series.skippedFiles > 0)
    put("skipped_files", std::to_string(series.skippedFiles) +
                             " truncated or corrupt DICOM file(s) in the folder were skipped");
  std::string w;
  for (const auto& x : warnings) w += (w.empty() ? "" : "; ") + x;
  put("warning", w);
  return volume;
}

}  // namespace viren::io
