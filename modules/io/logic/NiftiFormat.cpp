#include "viren/io/NiftiFormat.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>

#include <nifti2_io.h>
#include "viren/io/ByteSource.h"

#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"
#include "viren/io/GzipStream.h"
#include "viren/io/HeaderGeometry.h"
#include "viren/io/HeaderText.h"
#include "viren/io/Inflate.h"
#include "viren/io/RawVoxels.h"

namespace viren::io {

namespace {

constexpr const char* kFormat = "NIfTI";
// sizeof_hdr, the first field of both header versions: it is both the magic that tells the
// versions apart and, read byte-swapped, the byte order of the file.
constexpr int kNifti1HeaderSize = 348;
constexpr int kNifti2HeaderSize = 540;

/// The fields of a NIfTI-1 or NIfTI-2 header VirEn uses, widened to common types.
struct NiftiHeader {
  int version = 1;
  bool swap = false;  ///< header (and data) byte order differs from the host's
  bool pair = false;  ///< "ni1"/"ni2": the voxels are in a separate .img file
  std::array<std::int64_t, 8> dim{};
  int datatype = 0;
  int bitpix = 0;
  std::array<double, 8> pixdim{};
  double voxOffset = 0;
  double slope = 0, inter = 0;
  int xyztUnits = 0;
  int qformCode = 0, sformCode = 0;
  double qb = 0, qc = 0, qd = 0, qx = 0, qy = 0, qz = 0;
  std::array<double, 12> srow{};
  std::string descrip, auxFile, intentName;
  int intentCode = 0;
};

// A fixed-size char field of the header: up to the first NUL, control bytes blanked, trimmed.
// Some writers leave bytes after the terminator, so nothing beyond it is kept.
std::string cString(std::string_view bytes, std::size_t offset, std::size_t n) {
  std::string s(bytes.substr(offset, n));
  const auto nul = s.find('\0');
  if (nul != std::string::npos) s.resize(nul);
  // Keep printable text only.
  std::string out;
  for (char c : s) out += (static_cast<unsigned char>(c) >= 32 && c != 127) ? c : ' ';
  return trim(out);
}

/// Which header the first 4 bytes announce: {version, swap}, or nullopt.
std::optional<std::pair<int, bool>> sniffVersion(std::string_view bytes) {
  if (bytes.size() < 4) return std::nullopt;
  std::int32_t n;
  std::memcpy(&n, bytes.data(), 4);
  std::int32_t swapped = n;
  swapBytes(&swapped, 1, 4);
  if (n == kNifti1HeaderSize) return std::make_pair(1, false);
  if (swapped == kNifti1HeaderSize) return std::make_pair(1, true);
  if (n == kNifti2HeaderSize) return std::make_pair(2, false);
  if (swapped == kNifti2HeaderSize) return std::make_pair(2, true);
  return std::nullopt;
}

// Reads the fields at the byte offsets of nifti1.h / nifti2.h. NIfTI-2 is not NIfTI-1 with
// wider fields: the order differs too (datatype comes before dim), hence two separate layouts.
// readValue bounds-checks every field, so a short buffer throws rather than reads past the end.
NiftiHeader parseHeader(std::string_view b) {
  const auto version = sniffVersion(b);
  if (!version)
    throw IoError("not a NIfTI file: the header does not start with sizeof_hdr 348 or 540");
  NiftiHeader h;
  h.version = version->first;
  h.swap = version->second;
  const bool s = h.swap;
  if (h.version == 1) {
    if (b.size() < kNifti1HeaderSize)
      throw IoError("NIfTI-1 header is truncated: " + std::to_string(b.size()) + " of 348 bytes");
    const std::string magic(b.substr(344, 4));
    // "n+1": header and voxels in one .nii; "ni1": a .hdr whose voxels lie in a .img beside it.
    // Without either magic the file is Analyze 7.5, whose orientation is undefined, so it is
    // refused rather than guessed.
    if (magic == std::string("n+1\0", 4)) {
      h.pair = false;
    } else if (magic == std::string("ni1\0", 4)) {
      h.pair = true;
    } else {
      throw IoError(
          "NIfTI-1 header has no NIfTI magic ('n+1' or 'ni1'): an Analyze 7.5 file "
          "or corrupt; not supported");
    }
    for (int i = 0; i < 8; ++i) h.dim[i] = readValue<std::int16_t>(b, 40 + 2 * i, s);
    h.datatype = readValue<std::int16_t>(b, 70, s);
    h.bitpix = readValue<std::int16_t>(b, 72, s);
    for (int i = 0; i < 8; ++i) h.pixdim[i] = readValue<float>(b, 76 + 4 * i, s);
    h.voxOffset = readValue<float>(b, 108, s);
    h.slope = readValue<float>(b, 112, s);
    h.inter = readValue<float>(b, 116, s);
    // xyzt_units is a single char in NIfTI-1 (and an int32 in NIfTI-2).
    h.xyztUnits = static_cast<unsigned char>(b[123]);
    h.descrip = cString(b, 148, 80);
    h.auxFile = cString(b, 228, 24);
    h.qformCode = readValue<std::int16_t>(b, 252, s);
    h.sformCode = readValue<std::int16_t>(b, 254, s);
    h.qb = readValue<float>(b, 256, s);
    h.qc = readValue<float>(b, 260, s);
    h.qd = readValue<float>(b, 264, s);
    h.qx = readValue<float>(b, 268, s);
    h.qy = readValue<float>(b, 272, s);
    h.qz = readValue<float>(b, 276, s);
    for (int i = 0; i < 12; ++i) h.srow[i] = readValue<float>(b, 280 + 4 * i, s);
    h.intentCode = readValue<std::int16_t>(b, 68, s);
    h.intentName = cString(b, 328, 16);
  } else {
    if (b.size() < kNifti2HeaderSize)
      throw IoError("NIfTI-2 header is truncated: " + std::to_string(b.size()) + " of 540 bytes");
    const std::string magic(b.substr(4, 4));
    if (magic == std::string("n+2\0", 4)) {
      h.pair = false;
    } else if (magic == std::string("ni2\0", 4)) {
      h.pair = true;
    } else {
      throw IoError("NIfTI-2 header has no NIfTI magic ('n+2' or 'ni2')");
    }
    h.datatype = readValue<std::int16_t>(b, 12, s);
    h.bitpix = readValue<std::int16_t>(b, 14, s);
    for (int i = 0; i < 8; ++i) h.dim[i] = readValue<std::int64_t>(b, 16 + 8 * i, s);
    for (int i = 0; i < 8; ++i) h.pixdim[i] = readValue<double>(b, 104 + 8 * i, s);
    h.voxOffset = static_cast<double>(readValue<std::int64_t>(b, 168, s));
    h.slope = readValue<double>(b, 176, s);
    h.inter = readValue<double>(b, 184, s);
    h.descrip = cString(b, 240, 80);
    h.auxFile = cString(b, 320, 24);
    h.qformCode = readValue<std::int32_t>(b, 344, s);
    h.sformCode = readValue<std::int32_t>(b, 348, s);
    h.qb = readValue<double>(b, 352, s);
    h.qc = readValue<double>(b, 360, s);
    h.qd = readValue<double>(b, 368, s);
    h.qx = readValue<double>(b, 376, s);
    h.qy = readValue<double>(b, 384, s);
    h.qz = readValue<double>(b, 392, s);
    for (int i = 0; i < 12; ++i) h.srow[i] = readValue<double>(b, 400 + 8 * i, s);
    h.xyztUnits = readValue<std::int32_t>(b, 500, s);
    h.intentCode = readValue<std::int32_t>(b, 504, s);
    h.intentName = cString(b, 508, 16);
  }
  return h;
}

// NIFTI_TYPE_* codes of the scalar types we read; complex, RGB and float128 are refused.
std::optional<StoredType> storedTypeOf(int datatype) {
  switch (datatype) {
    case 2:
      return StoredType::UInt8;
    case 4:
      return StoredType::Int16;
    case 8:
      return StoredType::Int32;
    case 16:
      return StoredType::Float32;
    case 64:
      return StoredType::Float64;
    case 256:
      return StoredType::Int8;
    case 512:
      return StoredType::UInt16;
    case 768:
      return StoredType::UInt32;
    case 1024:
      return StoredType::Int64;
    case 1280:
      return StoredType::UInt64;
    default:
      return std::nullopt;
  }
}

// Names of the codes we refuse, so the message tells the user what the file holds.
std::string datatypeName(int datatype) {
  switch (datatype) {
    case 1:
      return "binary (1 bit)";
    case 32:
      return "complex64";
    case 128:
      return "RGB24";
    case 1536:
      return "float128";
    case 1792:
      return "complex128";
    case 2048:
      return "complex256";
    case 2304:
      return "RGBA32";
    default:
      return "code " + std::to_string(datatype);
  }
}

/// 3x4 RAS affine of the qform (NIfTI method 2), by nifticlib's reference conversion of the
/// quaternion (a from b, c, d; a 180 degree rotation renormalised; qfac = pixdim[0] < 0 mirrors
/// the third axis). The steps are sanitised first: a pixdim that is not a finite positive number
/// is taken as 1 mm, as for the sform-less fallback (nifticlib alone would keep an infinite one).
std::array<double, 12> qformAffine(const NiftiHeader& h) {
  double step[3];
  for (int i = 0; i < 3; ++i) {
    const double p = h.pixdim[i + 1];
    step[i] = (std::isfinite(p) && p > 0) ? p : 1.0;
  }
  const double qfac = h.pixdim[0] < 0 ? -1.0 : 1.0;
  const nifti_dmat44 q =
      nifti_quatern_to_dmat44(h.qb, h.qc, h.qd, h.qx, h.qy, h.qz, step[0], step[1], step[2], qfac);
  std::array<double, 12> m{};
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 4; ++col) m[row * 4 + col] = q.m[row][col];
  return m;
}

/// 3x4 RAS affine of pixdim alone (NIfTI method 1).
/// Used only when neither sform nor qform is set (both codes 0): the spec then defines a
/// scaling without rotation or origin. The sign of pixdim is ignored, as nifticlib does.
std::array<double, 12> pixdimAffine(const NiftiHeader& h) {
  std::array<double, 12> m{};
  for (int i = 0; i < 3; ++i) {
    const double p = std::fabs(h.pixdim[i + 1]);
    m[i * 4 + i] = (std::isfinite(p) && p > 0) ? p : 1.0;
  }
  return m;
}

/// Geometry in LPS from a RAS affine; throws when the affine is unusable.
ImageGeometry geometryFromRas(std::array<double, 12> m, const std::array<std::int64_t, 3>& dims,
                              double unitScale, std::string* warning) {
  // NIfTI world coordinates are RAS; VirEn's are LPS: negating the x and y rows (including the
  // translation column) converts the whole affine.
  for (int c = 0; c < 4; ++c) {
    m[c] = -m[c];          // x: R -> L
    m[4 + c] = -m[4 + c];  // y: A -> P
  }
  // xyzt_units may declare metres or microns; VirEn works in mm.
  for (double& v : m) v *= unitScale;
  ImageGeometry g = geometryFromAffine(m, dims, "NIfTI header");
  checkAndCleanGeometry(g, "NIfTI header", warning);
  return g;
}

// A header interpreted and checked: where the voxels are, what they hold and where the
// geometry came from, all known before a byte of voxel data is read.
struct Layout {
  NiftiHeader header;
  ImageGeometry geometry;
  StoredType stored = StoredType::UInt8;
  std::uint64_t dataOffset = 0;
  std::uint64_t dataBytes = 0;
  std::string geometrySource;
  std::string warning;
};

/// Everything the header says about the voxels, checked before any allocation.
Layout interpret(std::string_view headerBytes) {
  Layout L;
  L.header = parseHeader(headerBytes);
  const NiftiHeader& h = L.header;

  const auto stored = storedTypeOf(h.datatype);
  if (!stored)
    throw IoError("NIfTI datatype " + datatypeName(h.datatype) +
                  " is not supported (VirEn reads scalar integer and float voxels)");
  L.stored = *stored;

  // Dimensions 4 to 7 (time, components) are accepted only with size 1: a Volume is one 3D
  // scalar field.
  const std::int64_t ndim = h.dim[0];
  if (ndim < 1 || ndim > 7)
    throw IoError("NIfTI header: dim[0] is " + std::to_string(ndim) + " (must be 1 to 7)");
  std::array<std::int64_t, 3> dims{1, 1, 1};
  for (int i = 1; i <= ndim; ++i) {
    if (h.dim[i] <= 0)
      throw IoError("NIfTI header: dim[" + std::to_string(i) + "] is " + std::to_string(h.dim[i]) +
                    "; every dimension must be at least 1");
    if (i <= 3) {
      dims[i - 1] = h.dim[i];
    } else if (h.dim[i] != 1) {
      throw IoError("NIfTI header: dim[" + std::to_string(i) + "] is " + std::to_string(h.dim[i]) +
                    " (" + (i == 4 ? "time points" : "components") +
                    "); VirEn reads single 3D volumes only");
    }
  }
  // Absolute limits only (-1): whether the file holds that many bytes is checked where the
  // source is known (raw, gzip or a paired .img).
  L.dataBytes = checkDeclaredSize(dims, storedTypeSize(L.stored), -1, "NIfTI header: 'dim'");

  // A single-file NIfTI has its voxels after the header and the 4-byte extension flag (348 + 4,
  // 540 + 4). vox_offset is a float in NIfTI-1, hence the finite/range check before converting.
  const double minOffset = h.pair ? 0.0 : (h.version == 1 ? 352.0 : 544.0);
  double off = h.voxOffset;
  if (!std::isfinite(off) || off < 0 || off > 1e12)
    throw IoError("NIfTI header: vox_offset " + formatDouble(off) + " is not a valid offset");
  if (off < minOffset) off = minOffset;  // some writers leave it 0
  L.dataOffset = static_cast<std::uint64_t>(std::floor(off));

  double unit = 1.0;
  // The low 3 bits of xyzt_units are the spatial unit (NIFTI_UNITS_METER 1, MM 2, MICRON 3).
  switch (h.xyztUnits & 7) {
    case 1:
      unit = 1000.0;
      break;  // metres
    case 3:
      unit = 0.001;
      break;  // microns
    default:
      break;  // mm or unknown
  }

  std::string why;
  // Precedence: the sform when its code is set, else the qform, else pixdim alone. A method that
  // turns out unusable falls through to the next one and the reason is kept as a warning rather
  // than failing the whole read.
  if (h.sformCode > 0) {
    try {
      L.geometry = geometryFromRas(h.srow, dims, unit, &L.warning);
      L.geometrySource = "sform";
    } catch (const IoError& e) {
      why = std::string("sform unusable (") + e.what() + ")";
    }
  }
  if (L.geometrySource.empty() && h.qformCode > 0) {
    try {
      L.geometry = geometryFromRas(qformAffine(h), dims, unit, &L.warning);
      L.geometrySource = "qform";
    } catch (const IoError& e) {
      why += std::string(why.empty() ? "" : "; ") + "qform unusable (" + e.what() + ")";
    }
  }
  if (L.geometrySource.empty()) {
    L.geometry = geometryFromRas(pixdimAffine(h), dims, unit, &L.warning);
    L.geometrySource = "pixdim";
  }
  if (!why.empty()) L.warning += std::string(L.warning.empty() ? "" : "; ") + why;
  return L;
}

// What the metadata records about a NIfTI file (shown by `info`). The qform/sform codes and
// scl_slope/scl_inter are recorded for display; the NRRD writer knows them as synthesised keys and
// drops them.
void fillMetadata(Volume& v, const Layout& L) {
  VolumeMetadata& md = v.metadata();
  const NiftiHeader& h = L.header;
  md.sourceFormat = kFormat;
  md.seriesDescription = h.descrip;
  md.extra["NIfTI version"] = std::to_string(h.version);
  md.extra["geometry from"] = L.geometrySource;
  md.extra["qform_code"] = std::to_string(h.qformCode);
  md.extra["sform_code"] = std::to_string(h.sformCode);
  if (!h.auxFile.empty()) md.extra["aux_file"] = h.auxFile;
  if (!h.intentName.empty()) md.extra["intent_name"] = h.intentName;
  if (h.intentCode != 0) md.extra["intent_code"] = std::to_string(h.intentCode);
  // Only a rescale that was applied (scl_slope 0 means "none" in the spec) is worth showing.
  if (std::isfinite(h.slope) && h.slope != 0 && !(h.slope == 1 && h.inter == 0)) {
    md.extra["scl_slope"] = formatDouble(h.slope);
    md.extra["scl_inter"] = formatDouble(h.inter);
  }
  if (!L.warning.empty()) md.extra["warning"] = L.warning;
}

// The header's byte order, found by sniffVersion, is also the data's: NIfTI has no separate
// endian field.
bool fileIsBigEndian(const NiftiHeader& h) { return h.swap == hostIsLittleEndian(); }

/// Reads the voxels of `L` from `src` and builds the volume.
Volume readVoxels(const ByteSource& src, const Layout& L, const Progress::Range& progress) {
  // Truncated files are refused before the volume is allocated.
  const std::uint64_t avail = src.size() > L.dataOffset ? src.size() - L.dataOffset : 0;
  if (avail < L.dataBytes)
    throw IoError("file is truncated: header declares " + std::to_string(L.dataBytes) +
                  " bytes of voxel data at offset " + std::to_string(L.dataOffset) +
                  ", file holds " + std::to_string(avail));
  Volume v = readRawVolume(src, L.dataOffset, L.geometry, L.stored, fileIsBigEndian(L.header),
                           L.header.slope, L.header.inter, progress);
  fillMetadata(v, L);
  return v;
}

/// Inflates the header of a gzip stream: 348 bytes, or 540 when sizeof_hdr says NIfTI-2.
std::string inflateHeader(InflateStream& z) {
  // A gzip stream cannot be sniffed before it is inflated: read the NIfTI-1 size first and the
  // remaining 192 bytes only when sizeof_hdr announces NIfTI-2 (in either byte order).
  std::string head(kNifti1HeaderSize, '\0');
  head.resize(static_cast<std::size_t>(z.read(head.data(), head.size())));
  if (head.size() == kNifti1HeaderSize) {
    const auto le = readValue<std::int32_t>(head, 0, !hostIsLittleEndian());
    const auto be = readValue<std::int32_t>(head, 0, hostIsLittleEndian());
    if (le == kNifti2HeaderSize || be == kNifti2HeaderSize) {
      std::string rest(kNifti2HeaderSize - kNifti1HeaderSize, '\0');
      rest.resize(static_cast<std::size_t>(z.read(rest.data(), rest.size())));
      head += rest;
    }
  }
  return head;
}

/// Reads the gzip image of `L` from `src`: `consumed` bytes of it (a header) are already read
/// from `z`; the rest up to the data offset is inflated and dropped, the voxels go straight
/// into the volume.
Volume readGzipVoxels(const ByteSource& src, InflateStream& z, std::uint64_t consumed,
                      const Layout& L, const Progress::Range& progress) {
  if (L.dataOffset < consumed) throw IoError("NIfTI header: vox_offset lies inside the header");
  // A gzip bomb guard: a header declaring more than DEFLATE can expand the file to is refused
  // before anything is inflated.
  checkCompressedSize(src.size(), L.dataOffset + L.dataBytes, "NIfTI gzip data");
  // Rescaled voxels may need a second pass (see readCompressedVolume): from the file's start,
  // skipping the header again.
  Volume v = storedIsVolumeType(L.stored, L.header.slope, L.header.inter)
                 ? readCompressedVolume(z, L.dataOffset - consumed, L.geometry, L.stored,
                                        fileIsBigEndian(L.header), L.header.slope, L.header.inter,
                                        progress, "NIfTI gzip data")
                 : readCompressedVolume(src, 0, src.size(), L.dataOffset, L.geometry, L.stored,
                                        fileIsBigEndian(L.header), L.header.slope, L.header.inter,
                                        progress, "NIfTI gzip data");
  fillMetadata(v, L);
  return v;
}

/// The image file of a .hdr header: .img or .img.gz beside it.
/// Both cases are tried: on a case-sensitive file system a pair may be named .HDR/.IMG.
std::string pairedImageOf(const std::string& headerPath) {
  std::string base = headerPath;
  if (hasExtension(base, ".gz")) base.resize(base.size() - 3);
  if (hasExtension(base, ".hdr")) base.resize(base.size() - 4);
  for (const char* ext : {".img", ".img.gz", ".IMG", ".IMG.GZ"}) {
    std::error_code ec;
    if (std::filesystem::exists(base + ext, ec)) return base + ext;
  }
  throw IoError("NIfTI pair: no image file " + base + ".img beside the header");
}

// The .img of a pair may itself be gzipped; the header says nothing about that, so the first
// two bytes decide.
Volume readPairImage(const Layout& L, const std::string& imagePath,
                     const Progress::Range& progress) {
  const std::string head = readFilePrefix(imagePath, 2);
  auto src = ByteSource::fromFile(imagePath);
  if (isGzip(head)) {
    InflateStream z(*src, 0, src->size(), "NIfTI gzip data");
    return readGzipVoxels(*src, z, 0, L, progress);
  }
  return readVoxels(*src, L, progress);
}

// The fuzzing entry point: the same paths as NiftiReader::read, over a buffer. The no-op
// deleter makes a non-owning shared_ptr, since the caller keeps `bytes` alive for the call.
Volume readFromMemory(const std::string& bytes, const std::string& pairedImagePath,
                      const Progress::Range& progress) {
  auto data = std::shared_ptr<const std::string>(&bytes, [](const std::string*) {});
  auto src = ByteSource::fromMemory(data);
  std::unique_ptr<InflateStream> z;
  Layout L;
  std::uint64_t consumed = 0;
  if (isGzip(bytes)) {
    z = std::make_unique<InflateStream>(*src, 0, src->size(), "NIfTI gzip data");
    const std::string head = inflateHeader(*z);
    consumed = head.size();
    L = interpret(head);
  } else {
    L = interpret(bytes);
  }
  if (L.header.pair) {
    if (pairedImagePath.empty())
      throw IoError("NIfTI header of a .hdr/.img pair: the image file is not available here");
    return readPairImage(L, pairedImagePath, progress);
  }
  if (z) return readGzipVoxels(*src, *z, consumed, L, progress);
  return readVoxels(*src, L, progress);
}

}  // namespace

int NiftiReader::canRead(const std::string& path) const {
  // Content first: a parsable header (inflated when gzipped) scores 2 whatever the name. Only
  // 64 KB of the file and at most one header of inflated data are touched, so sniffing a large
  // or hostile file costs little.
  const bool byName =
      hasExtension(path, ".nii") || hasExtension(path, ".nii.gz") || hasExtension(path, ".hdr");
  try {
    std::string head = readFilePrefix(path, 1u << 16);
    if (isGzip(head)) {
      Inflater inf(head, "NIfTI");
      std::string out;
      inf.inflateTo(out, kNifti2HeaderSize);
      head = out;
    }
    parseHeader(head);
    return 2;
  } catch (const std::exception&) {
    return byName ? 1 : 0;
  }
}

Volume NiftiReader::read(const std::string& path, const Progress::Range& progress,
                         const ReadOptions& options) const {
  return guardReader("NIfTI " + path, [&] {
    // The larger header size is read, enough for either version; a gzipped file is then streamed
    // from the start, so its header is inflated rather than taken from these bytes.
    const std::string head = readFilePrefix(path, kNifti2HeaderSize);
    Volume v;
    if (isGzip(head)) {
      auto src = ByteSource::fromFile(path);
      InflateStream z(*src, 0, src->size(), "NIfTI gzip data");
      const std::string header = inflateHeader(z);
      const Layout L = interpret(header);
      if (L.header.pair) {
        // The image beside the header, refused when a link leads it out of the folder.
        const std::string image = resolveDataFile(
            path, std::filesystem::path(pairedImageOf(path)).filename().string(), options);
        v = readPairImage(L, image, progress);
        v.metadata().sourceFiles = {path, image};
      } else {
        v = readGzipVoxels(*src, z, header.size(), L, progress);
        v.metadata().sourceFiles = {path};
      }
    } else {
      if (head.empty()) throw IoError("NIfTI: " + path + " is empty or cannot be read");
      const Layout L = interpret(head);
      if (L.header.pair) {
        // The image beside the header, refused when a link leads it out of the folder.
        const std::string image = resolveDataFile(
            path, std::filesystem::path(pairedImageOf(path)).filename().string(), options);
        v = readPairImage(L, image, progress);
        v.metadata().sourceFiles = {path, image};
      } else {
        auto src = ByteSource::fromFile(path);
        v = readVoxels(*src, L, progress);
      }
    }
    v.metadata().sourcePath = path;
    return v;
  });
}

Volume NiftiReader::readFromBuffer(const std::string& bytes, const std::string& pairedImagePath,
                                   const Progress::Range& progress) {
  return guardReader("NIfTI", [&] { return readFromMemory(bytes, pairedImagePath, progress); });
}

}  // namespace viren::io
