#include "viren/io/NrrdFormat.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"
#include "viren/io/ByteSource.h"
#include "viren/io/GzipStream.h"
#include "viren/io/HeaderGeometry.h"
#include "viren/io/HeaderText.h"
#include "viren/io/Inflate.h"
#include "viren/io/RawVoxels.h"

namespace viren::io {

namespace {

// Recorded as VolumeMetadata::sourceFormat of every volume this reader returns.
constexpr const char* kFormat = "NRRD";

/// Finds the end of the text header: the first empty line. Returns the header text (without the
/// blank line) and the offset where attached data starts (the file size when there is none).
std::pair<std::string, std::uint64_t> readHeaderText(const ByteSource& src) {
  // The header is read in growing chunks (4 KB doubling up to 1 MB) so that a small .nhdr costs
  // one read, while a header that never ends stops at kMaxHeaderBytes instead of reading a
  // multi-GB file into memory.
  std::string text;
  std::uint64_t pos = 0;
  std::size_t searchFrom = 0;
  const std::uint64_t total = src.size();
  std::size_t chunk = 4096;
  while (true) {
    const std::string more = src.readString(pos, chunk);
    pos += more.size();
    text += more;
    // Refuse other files before searching megabytes of them for a blank line.
    if (text.size() >= 7 || pos >= total)
      if (text.compare(0, 7, "NRRD000") != 0)
        throw IoError("not a NRRD file: it does not start with the NRRD000X magic");
    // A line that is empty, or holds only '\r', ends the header.
    for (std::size_t i = searchFrom; i < text.size(); ++i) {
      if (text[i] != '\n') continue;
      std::size_t next = i + 1;
      if (next < text.size() && text[next] == '\n') return {text.substr(0, i + 1), next + 1};
      if (next + 1 < text.size() && text[next] == '\r' && text[next + 1] == '\n')
        return {text.substr(0, i + 1), next + 2};
    }
    // Re-scan the last two bytes next round: a "\n\r\n" terminator may straddle two chunks.
    searchFrom = text.size() > 2 ? text.size() - 2 : 0;
    // No blank line before the end of file: a header-only .nhdr (data in a detached file).
    if (pos >= total) return {text, total};
    if (text.size() >= kMaxHeaderBytes)
      throw IoError("NRRD header: no blank line within the first " +
                    humanBytes(static_cast<double>(kMaxHeaderBytes)) +
                    " (not a NRRD header, or a corrupt one)");
    chunk = std::min<std::size_t>(chunk * 2, 1u << 20);
  }
}

// Maps every spelling of `type:` that the NRRD0005 spec lists (C names with or without
// signed/int, and the <stdint.h> names) to a StoredType; nullopt for anything else.
std::optional<StoredType> parseType(std::string t) {
  t = toLower(trim(t));
  // Collapse runs of spaces ("unsigned  short").
  std::string c;
  for (char ch : t)
    if (!(ch == ' ' && !c.empty() && c.back() == ' ')) c += ch;
  // Function-local static: built once, on first use, thread-safe since C++11.
  static const std::map<std::string, StoredType> types = {
      {"signed char", StoredType::Int8},
      {"int8", StoredType::Int8},
      {"int8_t", StoredType::Int8},
      {"uchar", StoredType::UInt8},
      {"unsigned char", StoredType::UInt8},
      {"uint8", StoredType::UInt8},
      {"uint8_t", StoredType::UInt8},
      {"short", StoredType::Int16},
      {"short int", StoredType::Int16},
      {"signed short", StoredType::Int16},
      {"signed short int", StoredType::Int16},
      {"int16", StoredType::Int16},
      {"int16_t", StoredType::Int16},
      {"ushort", StoredType::UInt16},
      {"unsigned short", StoredType::UInt16},
      {"unsigned short int", StoredType::UInt16},
      {"uint16", StoredType::UInt16},
      {"uint16_t", StoredType::UInt16},
      {"int", StoredType::Int32},
      {"signed int", StoredType::Int32},
      {"int32", StoredType::Int32},
      {"int32_t", StoredType::Int32},
      {"uint", StoredType::UInt32},
      {"unsigned int", StoredType::UInt32},
      {"uint32", StoredType::UInt32},
      {"uint32_t", StoredType::UInt32},
      {"longlong", StoredType::Int64},
      {"long long", StoredType::Int64},
      {"long long int", StoredType::Int64},
      {"signed long long", StoredType::Int64},
      {"signed long long int", StoredType::Int64},
      {"int64", StoredType::Int64},
      {"int64_t", StoredType::Int64},
      {"ulonglong", StoredType::UInt64},
      {"unsigned long long", StoredType::UInt64},
      {"unsigned long long int", StoredType::UInt64},
      {"uint64", StoredType::UInt64},
      {"uint64_t", StoredType::UInt64},
      {"float", StoredType::Float32},
      {"double", StoredType::Float64},
  };
  auto it = types.find(c);
  if (it == types.end()) return std::nullopt;
  return it->second;
}

/// One entry of `space directions` / `space origin`: a vector, or "none".
struct OptVec {
  bool none = false;
  std::vector<double> v;
};

/// Parses "(1,0,0) none (0,1.5,0)" into entries. Throws on malformed vectors.
std::vector<OptVec> parseVectors(const std::string& value, const std::string& field) {
  // Entries are separated by white space; inside a vector, the numbers by commas (parseDouble
  // trims each part, so "(1, 0, 0)" reads too).
  std::vector<OptVec> out;
  std::size_t i = 0;
  while (i < value.size()) {
    while (i < value.size() && (value[i] == ' ' || value[i] == '\t')) ++i;
    if (i >= value.size()) break;
    if (value[i] == '(') {
      const std::size_t close = value.find(')', i);
      if (close == std::string::npos)
        throw IoError("NRRD header: '" + field + "' has a vector without a closing ')'");
      OptVec ov;
      for (const auto& part : split(std::string_view(value).substr(i + 1, close - i - 1), ',')) {
        auto d = parseDouble(part);
        if (!d)
          throw IoError("NRRD header: '" + field + "' holds '" + printable(trim(part), 40) +
                        "', not a number");
        ov.v.push_back(*d);
      }
      out.push_back(std::move(ov));
      i = close + 1;
    } else {
      std::size_t e = i;
      while (e < value.size() && value[e] != ' ' && value[e] != '\t') ++e;
      const std::string word = toLower(value.substr(i, e - i));
      if (word != "none")
        throw IoError("NRRD header: '" + field + "' holds '" + printable(word, 40) +
                      "' where a vector like (1,0,0) or 'none' belongs");
      out.push_back(OptVec{true, {}});
      i = e;
    }
    // A header has at most `dimension` (<= 16) entries; the cap stops a crafted line from building
    // a huge vector before the count is compared with the dimension.
    if (out.size() > 64) throw IoError("NRRD header: '" + field + "' holds too many vectors");
  }
  return out;
}

/// How coordinates of a NRRD `space` map to LPS: sign per world axis.
struct SpaceInfo {
  std::array<double, 3> sign{1, 1, 1};
  int dimension = 3;
  bool known = true;  // an anatomical space (false: scanner-xyz / 3D-*-handed / bare dimension)
};

// VirEn's world is LPS: a RAS file's x and y are negated (sign per row of every direction and
// of the origin), LAS flips y only. Non-anatomical spaces are kept as they are and flagged, so
// the caller can warn that the coordinates were taken as LPS.
SpaceInfo parseSpace(const std::string& value) {
  const std::string s = toLower(trim(value));
  SpaceInfo info;
  if (s == "left-posterior-superior" || s == "lps") return info;
  if (s == "right-anterior-superior" || s == "ras") {
    info.sign = {-1, -1, 1};
    return info;
  }
  if (s == "left-anterior-superior" || s == "las") {
    info.sign = {1, -1, 1};
    return info;
  }
  if (s == "scanner-xyz" || s == "3d-right-handed" || s == "3d-left-handed") {
    info.known = false;
    return info;
  }
  // Time-varying spaces imply a fourth, temporal world axis, which a Volume cannot carry.
  if (s == "right-anterior-superior-time" || s == "left-anterior-superior-time" ||
      s == "left-posterior-superior-time" || s == "rast" || s == "last" || s == "lpst" ||
      s == "scanner-xyz-time" || s == "3d-right-handed-time" || s == "3d-left-handed-time")
    throw IoError("NRRD header: space '" + trim(value) +
                  "' is a time-varying space; VirEn reads 3D volumes only");
  throw IoError("NRRD header: unknown space '" + printable(trim(value), 60) + "'");
}

// Fields ("name: value") and key/value pairs ("key:=value") are distinct in NRRD; the spec
// makes field names case-insensitive, key names case-sensitive.
struct NrrdHeader {
  std::map<std::string, std::string> fields;  // lower-case field name -> value
  std::vector<std::pair<std::string, std::string>> keyValues;
};

// Splits the header text into fields and key/value pairs. Comment lines (#) are skipped; a
// repeated field keeps its last value.
NrrdHeader parseHeader(const std::string& text) {
  NrrdHeader h;
  const auto lines = split(text, '\n');
  if (lines.empty() || lines[0].rfind("NRRD000", 0) != 0)
    throw IoError("not a NRRD file: it does not start with the NRRD000X magic");
  const std::string magic = trim(lines[0]);
  // The version digit is not checked against what we implement: files of every version the spec
  // defines parse with the same fields, and older versions only lack some.
  if (magic.size() != 8 || magic[7] < '1' || magic[7] > '9')
    throw IoError("NRRD header: unknown magic '" + printable(magic, 20) + "'");
  for (std::size_t n = 1; n < lines.size(); ++n) {
    std::string line = lines[n];
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    // A line is a key/value pair only when ":=" is its first colon; "space origin: (1,2,3)" may not
    // hold ":=" but a field value could, e.g. "content: a:=b".
    const auto kv = line.find(":=");
    const auto colon = line.find(':');
    if (kv != std::string::npos && kv == colon) {
      // Bounded (count and length) because the pairs end up in VolumeMetadata::extra and in the
      // files written from the volume; a crafted header must not grow them without limit.
      if (h.keyValues.size() < 500)
        h.keyValues.emplace_back(line.substr(0, kv).substr(0, 200),
                                 line.substr(kv + 2).substr(0, 2000));
      continue;
    }
    if (colon == std::string::npos)
      throw IoError("NRRD header line " + std::to_string(n + 1) + " is not 'field: value': '" +
                    printable(line, 60) + "'");
    std::string key = toLower(trim(line.substr(0, colon)));
    std::string value = trim(line.substr(colon + 1));
    if (key == "data file" || key == "datafile") {
      // "LIST" takes the remaining lines as file names: not supported (we read one file).
      key = "data file";
    }
    h.fields[key] = value;
  }
  return h;
}

// The value of a field by its lower-case name, or nullptr when the header lacks it.
const std::string* field(const NrrdHeader& h, const std::string& name) {
  auto it = h.fields.find(name);
  return it == h.fields.end() ? nullptr : &it->second;
}

// Reads a required integer field and checks it against [lo, hi], with a message naming the
// field.
std::int64_t requireInt(const NrrdHeader& h, const std::string& name, std::int64_t lo,
                        std::int64_t hi) {
  const std::string* v = field(h, name);
  if (!v) throw IoError("NRRD header: the required field '" + name + "' is missing");
  auto n = parseInt(*v);
  if (!n || *n < lo || *n > hi)
    throw IoError("NRRD header: '" + name + "' is '" + printable(*v, 40) + "', expected a whole " +
                  "number from " + std::to_string(lo) + " to " + std::to_string(hi));
  return *n;
}

/// Skips `lines` newline-terminated lines from `pos`; returns the new position.
/// `line skip` counts lines of the data file before the data (and before `byte skip`). Scanned
/// in 64 KB reads so that a large skip never holds the file in memory.
std::uint64_t skipLines(const ByteSource& src, std::uint64_t pos, std::int64_t lines) {
  constexpr std::size_t kChunk = 1u << 16;
  while (lines > 0) {
    const std::string buf = src.readString(pos, kChunk);
    if (buf.empty()) throw IoError("NRRD: 'line skip' goes past the end of the data file");
    std::size_t i = 0;
    for (; i < buf.size() && lines > 0; ++i)
      if (buf[i] == '\n') --lines;
    pos += i;
  }
  return pos;
}

// Decodes `encoding: hex`: two hex digits per byte, white space allowed anywhere between
// digits, anything else is an error.
std::string decodeHex(std::string_view text, std::uint64_t bytes) {
  // Checked before the output is allocated: the declared size comes from the header and must
  // not make us allocate more than the text can possibly fill.
  if (bytes > text.size() / 2)
    throw IoError("NRRD: hex data holds at most " + std::to_string(text.size() / 2) +
                  " bytes but the header declares " + std::to_string(bytes));
  std::string out(static_cast<std::size_t>(bytes), '\0');
  std::size_t pos = 0;
  auto hexValue = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::uint64_t i = 0; i < bytes; ++i) {
    int nib[2];
    for (int k = 0; k < 2; ++k) {
      while (pos < text.size() && hexValue(text[pos]) < 0) {
        const char c = text[pos];
        if (!(c == ' ' || c == '\t' || c == '\r' || c == '\n'))
          throw IoError("NRRD: hex data holds the character '" +
                        printable(std::string_view(&c, 1), 1) + "'");
        ++pos;
      }
      if (pos >= text.size())
        throw IoError("NRRD: hex data ends after " + std::to_string(i) + " of " +
                      std::to_string(bytes) + " bytes");
      nib[k] = hexValue(text[pos++]);
    }
    out[static_cast<std::size_t>(i)] = static_cast<char>(nib[0] * 16 + nib[1]);
  }
  return out;
}

// Parses a NRRD header and its data into a Volume. `headerPath` is the file the header came
// from (detached data files are resolved relative to it); `dataFilesAllowed` is false for
// headers held in memory, which then may not name a data file.
Volume readNrrd(const ByteSource& src, const std::string& headerPath, bool dataFilesAllowed,
                const ReadOptions& options, const Progress::Range& progress) {
  const auto [headerText, attachedOffset] = readHeaderText(src);
  const NrrdHeader h = parseHeader(headerText);

  // --- type, dimension, sizes -------------------------------------------------------------
  const std::string* typeText = field(h, "type");
  if (!typeText) throw IoError("NRRD header: the required field 'type' is missing");
  if (toLower(*typeText) == "block")
    throw IoError("NRRD header: type 'block' (opaque data) is not a voxel type");
  const auto stored = parseType(*typeText);
  if (!stored) throw IoError("NRRD header: unknown type '" + printable(*typeText, 40) + "'");
  const int typeSize = storedTypeSize(*stored);

  // 16 is teem's NRRD_DIM_MAX; the upper bound keeps the per-axis loops below bounded.
  const auto dimension = static_cast<int>(requireInt(h, "dimension", 1, 16));
  if (dimension < 3)
    throw IoError("NRRD header: dimension " + std::to_string(dimension) +
                  "; VirEn reads 3D volumes only");
  const std::string* sizesText = field(h, "sizes");
  if (!sizesText) throw IoError("NRRD header: the required field 'sizes' is missing");
  const auto sizeParts = splitWhitespace(*sizesText);
  if (static_cast<int>(sizeParts.size()) != dimension)
    throw IoError("NRRD header: 'sizes' lists " + std::to_string(sizeParts.size()) +
                  " numbers for dimension " + std::to_string(dimension));
  std::vector<std::int64_t> sizes;
  for (const auto& p : sizeParts) {
    auto n = parseInt(p);
    if (!n) throw IoError("NRRD header: 'sizes' holds '" + printable(p, 40) + "', not a number");
    if (*n <= 0)
      throw IoError("NRRD header: 'sizes' declares an axis of " + std::to_string(*n) +
                    " samples; every axis must have at least 1");
    sizes.push_back(*n);
  }

  // --- space ------------------------------------------------------------------------------
  SpaceInfo space;
  bool haveSpace = false;
  if (const std::string* s = field(h, "space")) {
    space = parseSpace(*s);
    haveSpace = true;
  }
  if (const std::string* sd = field(h, "space dimension")) {
    auto n = parseInt(*sd);
    if (!n || *n != 3)
      throw IoError("NRRD header: 'space dimension' is '" + printable(*sd, 20) +
                    "'; VirEn reads volumes in 3D space only");
    if (!haveSpace) space.known = false;
    haveSpace = true;
  }

  std::vector<OptVec> directions;
  if (const std::string* d = field(h, "space directions")) {
    if (!haveSpace)
      throw IoError("NRRD header: 'space directions' given without 'space' or 'space dimension'");
    directions = parseVectors(*d, "space directions");
    if (static_cast<int>(directions.size()) != dimension)
      throw IoError("NRRD header: 'space directions' lists " + std::to_string(directions.size()) +
                    " entries for dimension " + std::to_string(dimension));
    for (const auto& v : directions)
      if (!v.none && v.v.size() != 3)
        throw IoError("NRRD header: a 'space directions' vector has " + std::to_string(v.v.size()) +
                      " components, expected 3");
  }

  // --- which axes are spatial --------------------------------------------------------------
  std::vector<int> spatial;
  // Which of the `dimension` axes are the three spatial ones: those with a direction vector, or,
  // without `space directions`, a 3D file, or a 4D file whose extra axis has size 1 (first or
  // last, as a one-component list axis or a single time point is written).
  if (!directions.empty()) {
    for (int a = 0; a < dimension; ++a)
      if (!directions[a].none) spatial.push_back(a);
    if (spatial.size() != 3)
      throw IoError("NRRD header: " + std::to_string(spatial.size()) +
                    " axes have space directions; VirEn reads volumes with 3 spatial axes");
  } else if (dimension == 3) {
    spatial = {0, 1, 2};
  } else if (dimension == 4 && sizes[0] == 1) {
    spatial = {1, 2, 3};
  } else if (dimension == 4 && sizes[3] == 1) {
    spatial = {0, 1, 2};
  } else {
    throw IoError("NRRD header: dimension " + std::to_string(dimension) +
                  " without space directions; VirEn reads single-component 3D volumes");
  }
  // Every non-spatial axis must have one sample: a Volume holds one scalar per voxel, and
  // silently dropping components or time points would show the user a different image.
  for (int a = 0; a < dimension; ++a) {
    if (std::find(spatial.begin(), spatial.end(), a) != spatial.end()) continue;
    if (sizes[a] != 1)
      throw IoError("NRRD header: axis " + std::to_string(a) + " has " + std::to_string(sizes[a]) +
                    " samples (several components or time points); VirEn reads single-component "
                    "3D volumes");
  }
  const std::array<std::int64_t, 3> dims{sizes[spatial[0]], sizes[spatial[1]], sizes[spatial[2]]};

  // --- geometry ------------------------------------------------------------------------------
  ImageGeometry g;
  std::string unknownSpacing;  // 'spacings' of nan (the warning below)
  // Geometry in world LPS mm. The direction vector of an axis holds both the step direction
  // and the spacing: its length is the spacing and its unit vector a column of the direction
  // matrix, with the space's sign applied per world row.
  g.dimensions = dims;
  if (!directions.empty()) {
    for (int c = 0; c < 3; ++c) {
      const auto& v = directions[spatial[c]].v;
      const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (!std::isfinite(len) || !(len > 0))
        throw IoError("NRRD header: the space direction of axis " + std::to_string(spatial[c]) +
                      " is zero or not finite");
      g.spacing[c] = len;
      for (int r = 0; r < 3; ++r) g.direction[r * 3 + c] = space.sign[r] * v[r] / len;
    }
  } else if (const std::string* sp = field(h, "spacings")) {
    // Legacy files give only per-axis spacings: the axes are then taken as aligned with the world
    // axes (identity direction).
    const auto parts = splitWhitespace(*sp);
    if (static_cast<int>(parts.size()) != dimension)
      throw IoError("NRRD header: 'spacings' lists " + std::to_string(parts.size()) +
                    " numbers for dimension " + std::to_string(dimension));
    for (int c = 0; c < 3; ++c) {
      auto s = parseDouble(parts[spatial[c]]);
      if (!s)
        throw IoError("NRRD header: 'spacings' holds '" + printable(parts[spatial[c]], 40) +
                      "', not a number");
      double value = *s;
      if (std::isnan(value)) {  // nan: spacing unknown
        value = 1.0;
        unknownSpacing += std::string(unknownSpacing.empty() ? "" : "; ") + "spacing of axis " +
                          std::to_string(spatial[c]) + " unknown (nan): taken as 1 mm";
      }
      if (value == 0 || !std::isfinite(value))
        throw IoError("NRRD header: 'spacings' gives axis " + std::to_string(spatial[c]) +
                      " a spacing of " + printable(parts[spatial[c]], 40));
      g.spacing[c] = std::fabs(value);
      // A negative spacing mirrors the axis.
      g.direction[c * 3 + c] = value < 0 ? -1.0 : 1.0;
    }
  }
  if (const std::string* o = field(h, "space origin")) {
    const auto vs = parseVectors(*o, "space origin");
    if (vs.size() != 1 || vs[0].none || vs[0].v.size() != 3)
      throw IoError("NRRD header: 'space origin' must be one vector of 3 numbers, e.g. (0,0,0)");
    for (int r = 0; r < 3; ++r) g.origin[r] = space.sign[r] * vs[0].v[r];
  }
  std::string warning;
  // Rejects unusable geometry and orthonormalises sheared directions (HeaderGeometry.h).
  checkAndCleanGeometry(g, "NRRD header", &warning);
  if (!unknownSpacing.empty()) warning += (warning.empty() ? "" : "; ") + unknownSpacing;

  // --- encoding, endian, skips ------------------------------------------------------------
  const std::string* encText = field(h, "encoding");
  if (!encText) throw IoError("NRRD header: the required field 'encoding' is missing");
  const std::string enc = toLower(*encText);
  enum class Enc { Raw, Gzip, Ascii, Hex } encoding;
  if (enc == "raw") {
    encoding = Enc::Raw;
  } else if (enc == "gzip" || enc == "gz") {
    encoding = Enc::Gzip;
  } else if (enc == "ascii" || enc == "text" || enc == "txt") {
    encoding = Enc::Ascii;
  } else if (enc == "hex") {
    encoding = Enc::Hex;
  } else if (enc == "bzip2" || enc == "bz2") {
    throw IoError(
        "NRRD: bzip2 encoding is not supported; re-save the file with gzip or raw "
        "encoding (e.g. 'unu save -e gzip')");
  } else {
    throw IoError("NRRD header: unknown encoding '" + printable(*encText, 40) + "'");
  }

  // The default only matters where byte order does not: single-byte types or ASCII text.
  bool bigEndian = !hostIsLittleEndian();
  if (const std::string* e = field(h, "endian")) {
    const std::string el = toLower(*e);
    if (el == "big") {
      bigEndian = true;
    } else if (el == "little") {
      bigEndian = false;
    } else {
      throw IoError("NRRD header: 'endian' is '" + printable(*e, 20) + "', expected little or big");
    }
  } else if (typeSize > 1 && encoding != Enc::Ascii) {
    bigEndian = false;  // the spec requires the field; files without it come from little-endian
    warning += std::string(warning.empty() ? "" : "; ") + "no 'endian' field: assumed little";
  }

  std::int64_t byteSkip = 0, lineSkip = 0;
  // `byte skip: -1` means "the data are the last bytes of the file" (raw encoding only); the
  // upper bound (1 TB) keeps later offset arithmetic far from overflow.
  if (field(h, "byte skip")) byteSkip = requireInt(h, "byte skip", -1, 1LL << 40);
  if (field(h, "line skip")) lineSkip = requireInt(h, "line skip", 0, 1LL << 40);

  // --- where the data lives ----------------------------------------------------------------
  // Attached data start after the blank line of the header; detached data (a .nhdr) at the start
  // of the named file, which must outlive `data`: `detached` owns it.
  std::unique_ptr<ByteSource> detached;
  const ByteSource* data = &src;
  std::uint64_t start = attachedOffset;
  std::string dataPath;
  if (const std::string* df = field(h, "data file")) {
    const auto parts = splitWhitespace(*df);
    if (parts.empty()) throw IoError("NRRD header: 'data file' is empty");
    // One file name (it may hold spaces); "LIST" and "name%03d.raw 1 10 1" name several files.
    if (toLower(parts[0]) == "list" || df->find('%') != std::string::npos)
      throw IoError("NRRD header: data split over several files ('data file: " +
                    printable(*df, 60) + "') is not supported");
    if (!dataFilesAllowed || headerPath.empty())
      throw IoError("NRRD header: detached data file '" + printable(*df, 200) +
                    "' cannot be read here (header read from memory)");
    // Resolved against the header's folder; a name leading outside it is refused
    // (ExternalDataRefused) unless ReadOptions allows external data, so a downloaded header cannot
    // make us read an arbitrary file.
    dataPath = resolveDataFile(headerPath, *df, options);
    detached = ByteSource::fromFile(dataPath);
    data = detached.get();
    start = 0;
  }
  start = skipLines(*data, start, lineSkip);
  const std::uint64_t available = data->size() - std::min(data->size(), start);

  Volume volume;
  if (encoding == Enc::Raw) {
    // Raw data are checked against the bytes the file really holds before anything is allocated,
    // so a header declaring a huge volume over a small file fails with a message, not bad_alloc.
    std::int64_t avail = static_cast<std::int64_t>(available);
    if (byteSkip > 0) avail = std::max<std::int64_t>(avail - byteSkip, 0);
    const std::uint64_t bytes = checkDeclaredSize(dims, typeSize, avail, "NRRD header: 'sizes'");
    if (byteSkip == -1) {
      start = data->size() - bytes;  // data are the last bytes of the file
    } else {
      start += static_cast<std::uint64_t>(byteSkip);
    }
    volume = readRawVolume(*data, start, g, *stored, bigEndian, 1.0, 0.0, progress);
  } else {
    // Compressed or text data: their decoded size cannot be known from the file size, so only
    // the absolute limits apply here; the gzip path checks the compression ratio itself.
    const std::uint64_t bytes = checkDeclaredSize(dims, typeSize, -1, "NRRD header: 'sizes'");
    if (byteSkip == -1)
      throw IoError("NRRD header: 'byte skip: -1' is only allowed with raw encoding");
    if (encoding == Enc::Gzip) {
      // Streamed from the file straight into the volume; the byte skip is inflated and dropped.
      volume = readCompressedVolume(*data, start, available, static_cast<std::uint64_t>(byteSkip),
                                    g, *stored, bigEndian, 1.0, 0.0, progress, "NRRD gzip data");
    } else {  // ascii or hex text, held while it is parsed
      // Text data are held whole (the region plus the decoded voxels): refuse before allocating
      // when the machine cannot hold both.
      checkMemoryFor(available + bytes, "the NRRD text data");
      const std::string region = data->readString(start, static_cast<std::size_t>(available));
      if (static_cast<std::uint64_t>(byteSkip) > region.size())
        throw IoError("NRRD: 'byte skip' goes past the end of the data");
      const std::string_view text = std::string_view(region).substr(byteSkip);
      std::string voxels;
      if (encoding == Enc::Hex) {
        voxels = decodeHex(text, bytes);
      } else {
        voxels = parseAsciiVoxels(text, static_cast<std::uint64_t>(g.voxelCount()), *stored,
                                  "NRRD ASCII data");
        bigEndian = !hostIsLittleEndian();  // parsed into host order
      }
      volume = makeVolume(g, *stored, bigEndian, voxels);
    }
  }

  // --- metadata -----------------------------------------------------------------------------
  // Everything the header says beyond the geometry goes to metadata: `content` as the series
  // description, the key/value pairs as extra (a `modality` key fills the modality too), and
  // warnings collected above so the GUI can show them after the volume opens.
  VolumeMetadata& md = volume.metadata();
  md.sourceFormat = kFormat;
  if (const std::string* c = field(h, "content")) md.seriesDescription = *c;
  if (const std::string* s = field(h, "space")) md.extra["NRRD space"] = *s;
  if (!space.known)
    warning += std::string(warning.empty() ? "" : "; ") +
               "space is not anatomical: coordinates taken as LPS";
  if (!dataPath.empty()) md.extra["data file"] = dataPath;
  if (!headerPath.empty() && dataFilesAllowed) md.sourceFiles.push_back(headerPath);
  if (!dataPath.empty()) md.sourceFiles.push_back(dataPath);
  for (const auto& [k, v] : h.keyValues) {
    if (toLower(k) == "modality") md.modality = v;
    md.extra[k] = v;
  }
  if (!warning.empty()) md.extra["warning"] = warning;
  return volume;
}

}  // namespace

// The magic wins over the extension (2 > 1) so that the format registry picks NRRD for a
// misnamed file too.
int NrrdReader::canRead(const std::string& path) const {
  const std::string head = readFilePrefix(path, 8);
  if (head.rfind("NRRD000", 0) == 0) return 2;
  return hasExtension(path, ".nrrd") || hasExtension(path, ".nhdr") ? 1 : 0;
}

// guardReader turns bad_alloc and std exceptions into IoError, so callers only see
// viren::Error (IoError or Canceled).
Volume NrrdReader::read(const std::string& path, const Progress::Range& progress,
                        const ReadOptions& options) const {
  return guardReader("NRRD " + path, [&] {
    auto src = ByteSource::fromFile(path);
    Volume v = readNrrd(*src, path, true, options, progress);
    v.metadata().sourcePath = path;
    return v;
  });
}

Volume NrrdReader::readFromBuffer(const std::string& bytes,
                                  const std::string& baseDirForDetachedData,
                                  const Progress::Range& progress) {
  return guardReader("NRRD", [&] {
    // Non-owning view: the buffer outlives the call.
    auto view = std::shared_ptr<const std::string>(&bytes, [](const std::string*) {});
    auto src = ByteSource::fromMemory(view);
    // A header read from memory stands for a file in that folder (the fuzzer's detached files).
    const std::string header =
        baseDirForDetachedData.empty() ? std::string() : baseDirForDetachedData + "/memory.nhdr";
    return readNrrd(*src, header, !header.empty(), ReadOptions{}, progress);
  });
}

}  // namespace viren::io
