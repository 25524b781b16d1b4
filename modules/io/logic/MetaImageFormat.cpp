#include "viren/io/MetaImageFormat.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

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

constexpr const char* kFormat = "MetaImage";

struct MetaHeader {
  std::map<std::string, std::string> fields;                 ///< lower-case key -> value
  std::vector<std::pair<std::string, std::string>> ordered;  ///< as written, for metadata
  std::uint64_t dataOffset = 0;  ///< first byte after the ElementDataFile line
};

/// Reads "Key = Value" lines up to and including ElementDataFile (MetaIO stops there).
MetaHeader readHeader(const ByteSource& src) {
  // Reads 4 KB at a time and splits lines itself rather than loading the file: the voxels of a
  // .mha follow the header directly, so only the header's bytes should be read here. `lineEnd`
  // is the file offset just after the current line, which for ElementDataFile is where local
  // data start.
  MetaHeader h;
  std::uint64_t pos = 0;
  std::string pending;
  std::size_t scanned = 0;  // bytes of `pending` known to hold no newline
  const std::uint64_t total = src.size();
  while (true) {
    const auto nl = pending.find('\n', scanned);
    if (nl == std::string::npos) {
      scanned = pending.size();
      if (pos >= total) {
        if (pending.empty()) break;
        pending += '\n';  // last line without a newline
        continue;
      }
      // A binary file without an ElementDataFile line would otherwise be scanned to its end.
      if (pos > kMaxHeaderBytes)
        throw IoError("MetaImage header: no ElementDataFile line within the first " +
                      humanBytes(static_cast<double>(kMaxHeaderBytes)));
      const std::string more = src.readString(pos, 4096);
      pos += more.size();
      pending += more;
      continue;
    }
    std::string line = pending.substr(0, nl);
    const std::uint64_t lineEnd = pos - (pending.size() - nl - 1);
    pending.erase(0, nl + 1);
    scanned = 0;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto eq = t.find('=');
    if (eq == std::string::npos)
      throw IoError("MetaImage header line is not 'Key = Value': '" + printable(t, 60) +
                    "' (data before the ElementDataFile line?)");
    const std::string key = trim(t.substr(0, eq));
    const std::string value = trim(t.substr(eq + 1));
    if (key.empty())
      throw IoError("MetaImage header line without a key: '" + printable(t, 60) + "'");
    const std::string lk = toLower(key);
    // Keys are looked up case-insensitively; `ordered` keeps the spelling as written for the
    // metadata, bounded like the NRRD key/value pairs.
    h.fields[lk] = value;
    if (h.ordered.size() < 500) h.ordered.emplace_back(key.substr(0, 200), value.substr(0, 2000));
    if (lk == "elementdatafile") {
      h.dataOffset = std::min(lineEnd, total);
      return h;
    }
  }
  throw IoError("MetaImage header: the required field 'ElementDataFile' is missing");
}

const std::string* field(const MetaHeader& h, const std::string& lowerKey) {
  auto it = h.fields.find(lowerKey);
  return it == h.fields.end() ? nullptr : &it->second;
}

// MetaIO writes "True"/"False"; T, 1 and yes are accepted too. Anything else reads as false.
bool parseBool(const std::string& value) {
  const std::string v = toLower(value);
  return v == "true" || v == "t" || v == "1" || v == "yes";
}

// MET_LONG and MET_ULONG are 4-byte types in MetaIO's type table, not the platform's long.
std::optional<StoredType> elementType(const std::string& value) {
  static const std::map<std::string, StoredType> types = {
      {"MET_UCHAR", StoredType::UInt8},     {"MET_CHAR", StoredType::Int8},
      {"MET_SHORT", StoredType::Int16},     {"MET_USHORT", StoredType::UInt16},
      {"MET_INT", StoredType::Int32},       {"MET_UINT", StoredType::UInt32},
      {"MET_LONG", StoredType::Int32},      {"MET_ULONG", StoredType::UInt32},
      {"MET_LONG_LONG", StoredType::Int64}, {"MET_ULONG_LONG", StoredType::UInt64},
      {"MET_FLOAT", StoredType::Float32},   {"MET_DOUBLE", StoredType::Float64},
  };
  std::string v = value;
  for (char& c : v)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  auto it = types.find(v);
  if (it == types.end()) return std::nullopt;
  return it->second;
}

// The ElementType written for each ScalarType; the fall-back only silences the
// missing-return warning.
std::string metTypeName(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
      return "MET_UCHAR";
    case ScalarType::Int8:
      return "MET_CHAR";
    case ScalarType::UInt16:
      return "MET_USHORT";
    case ScalarType::Int16:
      return "MET_SHORT";
    case ScalarType::UInt32:
      return "MET_UINT";
    case ScalarType::Int32:
      return "MET_INT";
    case ScalarType::Float32:
      return "MET_FLOAT";
    case ScalarType::Float64:
      return "MET_DOUBLE";
  }
  return "MET_SHORT";
}

/// The first of several keys that is present.
/// MetaIO accepts several synonyms for some fields (ElementSpacing/ElementSize, Offset/Origin/
/// Position, TransformMatrix/Rotation/Orientation); `which` receives the one found, for
/// messages.
const std::string* anyField(const MetaHeader& h, std::initializer_list<const char*> keys,
                            std::string* which = nullptr) {
  for (const char* k : keys)
    if (const std::string* v = field(h, k)) {
      if (which) *which = k;
      return v;
    }
  return nullptr;
}

// Parses a MetaImage header and its data. `headerPath` locates a separate ElementDataFile;
// `dataFilesAllowed` is false for headers held in memory.
Volume readMeta(const ByteSource& src, const std::string& headerPath, bool dataFilesAllowed,
                const ReadOptions& options, const Progress::Range& progress) {
  const MetaHeader h = readHeader(src);

  if (const std::string* ot = field(h, "objecttype"))
    if (toLower(*ot) != "image")
      throw IoError("MetaImage: ObjectType is '" + printable(*ot, 40) + "', not Image");

  const std::string* nd = field(h, "ndims");
  if (!nd) throw IoError("MetaImage header: the required field 'NDims' is missing");
  const auto ndims = parseInt(*nd);
  if (!ndims || *ndims < 1 || *ndims > 16)
    throw IoError("MetaImage header: NDims is '" + printable(*nd, 20) + "'");
  // A fourth axis is accepted only with size 1 (checked below): a Volume is one 3D scalar field.
  if (*ndims != 3 && *ndims != 4)
    throw IoError("MetaImage header: NDims " + std::to_string(*ndims) +
                  "; VirEn reads 3D volumes only");
  const auto n = static_cast<std::size_t>(*ndims);

  const std::string* ds = field(h, "dimsize");
  if (!ds) throw IoError("MetaImage header: the required field 'DimSize' is missing");
  const auto dimParts = splitWhitespace(*ds);
  if (dimParts.size() != n)
    throw IoError("MetaImage header: DimSize lists " + std::to_string(dimParts.size()) +
                  " numbers for NDims " + std::to_string(n));
  std::vector<std::int64_t> sizes;
  for (const auto& p : dimParts) {
    auto v = parseInt(p);
    if (!v) throw IoError("MetaImage header: DimSize holds '" + printable(p, 40) + "'");
    if (*v <= 0)
      throw IoError("MetaImage header: DimSize declares an axis of " + std::to_string(*v) +
                    " voxels; every axis must have at least 1");
    sizes.push_back(*v);
  }
  if (n == 4 && sizes[3] != 1)
    throw IoError("MetaImage header: the fourth axis has " + std::to_string(sizes[3]) +
                  " samples; VirEn reads single 3D volumes only");
  const std::array<std::int64_t, 3> dims{sizes[0], sizes[1], sizes[2]};

  const std::string* et = field(h, "elementtype");
  if (!et) throw IoError("MetaImage header: the required field 'ElementType' is missing");
  const auto stored = elementType(*et);
  if (!stored)
    throw IoError("MetaImage header: ElementType '" + printable(*et, 40) +
                  "' is not supported (scalar MET_UCHAR ... MET_DOUBLE only)");
  if (const std::string* ch = field(h, "elementnumberofchannels")) {
    auto c = parseInt(*ch);
    if (!c || *c != 1)
      throw IoError("MetaImage header: ElementNumberOfChannels is " + printable(*ch, 20) +
                    "; VirEn reads single-component volumes only");
  }
  const int typeSize = storedTypeSize(*stored);

  // --- geometry ------------------------------------------------------------------------------
  ImageGeometry g;
  g.dimensions = dims;
  std::string which;
  // World LPS mm: MetaIO (ITK) coordinates are LPS already, so no sign change is needed. A
  // negative spacing is kept as a mirrored direction column with a positive spacing.
  if (const std::string* sp = anyField(h, {"elementspacing", "elementsize"}, &which)) {
    const auto v = parseNumbers(*sp, n, "MetaImage header: " + which);
    for (int c = 0; c < 3; ++c) {
      if (v[c] == 0 || !std::isfinite(v[c]))
        throw IoError("MetaImage header: " + which + " gives axis " + std::to_string(c) +
                      " a spacing of " + formatDouble(v[c]));
      g.spacing[c] = std::fabs(v[c]);
      if (v[c] < 0)
        for (int r = 0; r < 3; ++r) g.direction[r * 3 + c] = -g.direction[r * 3 + c];
    }
  }
  if (const std::string* o = anyField(h, {"offset", "origin", "position"}, &which)) {
    const auto v = parseNumbers(*o, n, "MetaImage header: " + which);
    for (int r = 0; r < 3; ++r) g.origin[r] = v[r];
  }
  if (const std::string* m = anyField(h, {"transformmatrix", "rotation", "orientation"}, &which)) {
    const auto v = parseNumbers(*m, n * n, "MetaImage header: " + which);
    // As ITK's MetaImageIO: numbers i*n .. i*n+n-1 are the direction of grid axis i.
    Mat3 d{};
    for (int axis = 0; axis < 3; ++axis)
      for (int r = 0; r < 3; ++r) d[r * 3 + axis] = v[axis * n + r];
    // Keep the mirroring a negative ElementSpacing put in.
    for (int c = 0; c < 3; ++c)
      if (g.direction[c * 3 + c] < 0)
        for (int r = 0; r < 3; ++r) d[r * 3 + c] = -d[r * 3 + c];
    g.direction = d;
  }
  std::string warning;
  // Rejects unusable geometry and orthonormalises a sheared TransformMatrix (HeaderGeometry.h).
  checkAndCleanGeometry(g, "MetaImage header", &warning);

  // --- data ----------------------------------------------------------------------------------
  // Defaults as MetaIO's: little-endian, binary, uncompressed.
  bool bigEndian = false;
  if (const std::string* msb = anyField(h, {"binarydatabyteordermsb", "elementbyteordermsb"}))
    bigEndian = parseBool(*msb);
  const bool binary = field(h, "binarydata") ? parseBool(*field(h, "binarydata")) : true;
  const bool compressed =
      field(h, "compresseddata") ? parseBool(*field(h, "compresseddata")) : false;
  // HeaderSize: bytes to skip at the start of the data; -1 means the data are the last bytes
  // of the file (raw data only, as for NRRD's byte skip -1).
  std::int64_t headerSize = 0;
  if (const std::string* hs = field(h, "headersize")) {
    auto v = parseInt(*hs);
    if (!v || *v < -1)
      throw IoError("MetaImage header: HeaderSize is '" + printable(*hs, 20) + "'");
    headerSize = *v;
  }
  std::int64_t compressedSize = -1;
  if (const std::string* cs = field(h, "compresseddatasize")) {
    auto v = parseInt(*cs);
    if (!v || *v < 0)
      throw IoError("MetaImage header: CompressedDataSize is '" + printable(*cs, 20) + "'");
    compressedSize = *v;
  }

  // readHeader returned only after finding ElementDataFile, so the field is present.
  const std::string& dataFile = *field(h, "elementdatafile");
  std::unique_ptr<ByteSource> separate;
  const ByteSource* data = &src;
  std::uint64_t start = h.dataOffset;
  std::string dataPath;
  if (toLower(dataFile) != "local") {
    const auto parts = splitWhitespace(dataFile);
    if (dataFile.empty()) throw IoError("MetaImage header: ElementDataFile is empty");
    if (toLower(parts[0]) == "list" || dataFile.find('%') != std::string::npos)
      throw IoError("MetaImage: data split over several files ('ElementDataFile = " +
                    printable(dataFile, 60) + "') is not supported");
    if (!dataFilesAllowed || headerPath.empty())
      throw IoError("MetaImage: separate data file '" + printable(dataFile, 200) +
                    "' cannot be read here (header read from memory)");
    // A data file outside the header's folder is refused unless ReadOptions allows it.
    dataPath = resolveDataFile(headerPath, dataFile, options);
    separate = ByteSource::fromFile(dataPath);
    data = separate.get();
    start = 0;
  }
  if (headerSize > 0) start = static_cast<std::uint64_t>(headerSize);
  const std::uint64_t available = data->size() > start ? data->size() - start : 0;

  Volume volume;
  // Raw data: checked against the bytes the file holds before anything is allocated.
  if (!compressed && binary) {
    const std::uint64_t bytes =
        checkDeclaredSize(dims, typeSize,
                          headerSize == -1 ? static_cast<std::int64_t>(data->size())
                                           : static_cast<std::int64_t>(available),
                          "MetaImage header: 'DimSize'");
    if (headerSize == -1) start = data->size() - bytes;  // data are the last bytes
    volume = readRawVolume(*data, start, g, *stored, bigEndian, 1.0, 0.0, progress);
  } else {
    const std::uint64_t bytes =
        checkDeclaredSize(dims, typeSize, -1, "MetaImage header: 'DimSize'");
    if (headerSize == -1)
      throw IoError("MetaImage: HeaderSize = -1 is only allowed for uncompressed binary data");
    std::uint64_t len = available;
    // CompressedDataSize, when present, bounds the zlib stream; the ratio check in
    // readCompressedVolume refuses a stream too small for the declared volume.
    if (compressed && compressedSize >= 0)
      len = std::min<std::uint64_t>(len, static_cast<std::uint64_t>(compressedSize));
    if (compressed) {
      // Streamed from the file straight into the volume.
      volume = readCompressedVolume(*data, start, len, 0, g, *stored, bigEndian, 1.0, 0.0, progress,
                                    "MetaImage compressed data");
    } else {
      // ASCII data are held whole while parsed: refuse before allocating when both the text and the
      // voxels cannot fit.
      checkMemoryFor(len + bytes, "the MetaImage text data");
      const std::string region = data->readString(start, static_cast<std::size_t>(len));
      std::string voxels = parseAsciiVoxels(region, static_cast<std::uint64_t>(g.voxelCount()),
                                            *stored, "MetaImage ASCII data");
      bigEndian = !hostIsLittleEndian();
      volume = makeVolume(g, *stored, bigEndian, voxels);
    }
  }

  VolumeMetadata& md = volume.metadata();
  md.sourceFormat = kFormat;
  if (const std::string* name = field(h, "name")) md.seriesDescription = *name;
  if (const std::string* mod = field(h, "modality")) {
    std::string m = *mod;
    if (m.rfind("MET_MOD_", 0) == 0) m = m.substr(8);
    if (m != "UNKNOWN") md.modality = m;
  }
  // Fields that describe the file layout are not copied to metadata: they would be stale as
  // soon as the volume is written in another format or layout.
  static const char* structural[] = {"objecttype",
                                     "ndims",
                                     "dimsize",
                                     "elementtype",
                                     "elementdatafile",
                                     "binarydata",
                                     "elementspacing",
                                     "offset",
                                     "transformmatrix",
                                     "compresseddata",
                                     "compresseddatasize",
                                     "headersize",
                                     "binarydatabyteordermsb",
                                     "elementbyteordermsb"};
  for (const auto& [k, v] : h.ordered) {
    const std::string lk = toLower(k);
    if (std::find(std::begin(structural), std::end(structural), lk) == std::end(structural))
      md.extra[k] = v;
  }
  if (!dataPath.empty()) md.extra["ElementDataFile"] = dataPath;
  if (!headerPath.empty() && dataFilesAllowed) md.sourceFiles.push_back(headerPath);
  if (!dataPath.empty()) md.sourceFiles.push_back(dataPath);
  if (!warning.empty()) md.extra["warning"] = warning;
  return volume;
}

/// MetaIO AnatomicalOrientation: for each grid axis the patient side it comes FROM (identity in
/// LPS is "RAI"), as ITK writes it. Each world axis is used once.
/// Greedy assignment: the largest remaining direction component picks its grid axis and world
/// axis first, so an oblique matrix still gets a valid three-letter code.
std::string anatomicalOrientation(const Mat3& d) {
  const char from[3][2] = {{'R', 'L'}, {'A', 'P'}, {'I', 'S'}};  // [world axis][positive?0:1]
  std::string code = "???";
  bool usedRow[3] = {false, false, false}, doneAxis[3] = {false, false, false};
  for (int step = 0; step < 3; ++step) {
    int bestAxis = -1, bestRow = -1;
    double best = -1;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r)
        if (!doneAxis[c] && !usedRow[r] && std::fabs(d[r * 3 + c]) > best) {
          best = std::fabs(d[r * 3 + c]);
          bestAxis = c;
          bestRow = r;
        }
    doneAxis[bestAxis] = true;
    usedRow[bestRow] = true;
    code[bestAxis] = from[bestRow][d[bestRow * 3 + bestAxis] >= 0 ? 0 : 1];
  }
  return code;
}

}  // namespace

// Content beats name: "ObjectType = Image" or an NDims line in the first 4 KB marks a
// MetaImage header whatever the extension.
int MetaImageReader::canRead(const std::string& path) const {
  const std::string head = readFilePrefix(path, 4096);
  for (const auto& raw : split(head, '\n')) {
    const std::string line = trim(raw);
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = toLower(trim(line.substr(0, eq)));
    const std::string value = toLower(trim(line.substr(eq + 1)));
    if ((key == "objecttype" && value == "image") || key == "ndims") return 2;
  }
  return hasExtension(path, ".mha") || hasExtension(path, ".mhd") ? 1 : 0;
}

Volume MetaImageReader::read(const std::string& path, const Progress::Range& progress,
                             const ReadOptions& options) const {
  return guardReader("MetaImage " + path, [&] {
    auto src = ByteSource::fromFile(path);
    Volume v = readMeta(*src, path, true, options, progress);
    v.metadata().sourcePath = path;
    return v;
  });
}

// The fuzzing entry point. The no-op deleter gives a non-owning view of the caller's buffer;
// a separate data file is looked up as if the header lay in `baseDirForDetachedData`.
Volume MetaImageReader::readFromBuffer(const std::string& bytes,
                                       const std::string& baseDirForDetachedData,
                                       const Progress::Range& progress) {
  return guardReader("MetaImage", [&] {
    auto view = std::shared_ptr<const std::string>(&bytes, [](const std::string*) {});
    auto src = ByteSource::fromMemory(view);
    const std::string header =
        baseDirForDetachedData.empty() ? std::string() : baseDirForDetachedData + "/memory.mhd";
    return readMeta(*src, header, !header.empty(), ReadOptions{}, progress);
  });
}

// The header ITK and 3D Slicer read. ElementDataFile must be the last line: MetaIO stops
// parsing there. `compressedSize` < 0 means uncompressed data.
std::string MetaImageWriter::header(const Volume& volume, const std::string& dataFile,
                                    long long compressedSize) {
  const ImageGeometry& g = volume.geometry();
  auto three = [](const Vec3& v) {
    return formatDouble(v[0]) + " " + formatDouble(v[1]) + " " + formatDouble(v[2]);
  };
  std::string h = "ObjectType = Image\nNDims = 3\nBinaryData = True\n";
  h += "BinaryDataByteOrderMSB = False\n";
  h += std::string("CompressedData = ") + (compressedSize >= 0 ? "True" : "False") + "\n";
  if (compressedSize >= 0) h += "CompressedDataSize = " + std::to_string(compressedSize) + "\n";
  // As ITK writes it: the direction of grid axis i, then of axis i+1 (D column by column).
  h += "TransformMatrix =";
  for (int axis = 0; axis < 3; ++axis)
    for (int r = 0; r < 3; ++r) h += " " + formatDouble(g.direction[r * 3 + axis]);
  h += "\n";
  h += "Offset = " + three(g.origin) + "\n";
  h += "CenterOfRotation = 0 0 0\n";
  h += "AnatomicalOrientation = " + anatomicalOrientation(g.direction) + "\n";
  // Offset is the centre of the first voxel in world LPS mm; the spacing is always positive,
  // any mirroring lives in TransformMatrix.
  h += "ElementSpacing = " + three(g.spacing) + "\n";
  h += "DimSize = " + std::to_string(g.dimensions[0]) + " " + std::to_string(g.dimensions[1]) +
       " " + std::to_string(g.dimensions[2]) + "\n";
  const std::string& mod = volume.metadata().modality;
  // MetaIO knows only these MET_MOD_ values; other modalities are left out rather than
  // written as an unknown enumerator.
  if (mod == "CT" || mod == "MR" || mod == "NM" || mod == "US")
    h += "Modality = MET_MOD_" + mod + "\n";
  h += "ElementType = " + metTypeName(volume.scalarType()) + "\n";
  h += "ElementDataFile = " + dataFile + "\n";
  return h;
}

// Without an explicit choice a .mha is compressed and a .mhd's data file is not (.raw).
// Must name exactly the files write() creates: callers check them against the inputs.
std::vector<std::string> MetaImageWriter::filesWritten(const std::string& path) const {
  const bool detached = hasExtension(path, ".mhd");
  if (!detached) return {path};
  const bool compress = compress_.value_or(!detached);
  const std::filesystem::path p(path);
  return {path, (p.parent_path() / (p.stem().string() + (compress ? ".zraw" : ".raw"))).string()};
}

// Written through AtomicFiles: a failed or canceled write leaves existing files intact.
void MetaImageWriter::write(const Volume& volume, const std::string& path,
                            const Progress::Range& progress) const {
  if (!volume.data()) throw IoError("MetaImage: cannot write an empty volume");
  progress.setMessage("Writing " + path);
  const bool detached = hasExtension(path, ".mhd");
  const bool compress = compress_.value_or(!detached);
  const auto files = filesWritten(path);
  // The data file goes first and each file is renamed into place only when complete.
  AtomicFile data(files.back());
  std::unique_ptr<AtomicFile> head;
  if (detached) head = std::make_unique<AtomicFile>(path);
  const std::string dataName =
      detached ? std::filesystem::path(files.back()).filename().string() : "LOCAL";
  if (compress) {
    // CompressedDataSize precedes the data: one zlib stream (libdeflate) in memory first.
    const std::string voxels =
        hostIsLittleEndian()
            ? zlibCompress(std::string_view(static_cast<const char*>(volume.data()),
                                            static_cast<std::size_t>(volume.byteSize())))
            : zlibCompress(volumeBytesLittleEndian(volume));  // no copy on little-endian hosts
    progress.throwIfCanceled();
    const std::string h = header(volume, dataName, static_cast<long long>(voxels.size()));
    (head ? *head : data).write(h);
    data.write(voxels);
  } else {
    (head ? *head : data).write(header(volume, dataName, -1));
    writeVoxelsLittleEndian(volume, data, false, progress);
  }
  AtomicFile::commitTogether({&data, head.get()});
  progress.setFraction(1.0);
}

}  // namespace viren::io
