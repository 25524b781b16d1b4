#include "viren/io/RawVoxels.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "viren/io/GzipStream.h"
#include "viren/io/HeaderText.h"

namespace viren::io {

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
  // In double first: three int64 dimensions from a crafted header overflow any integer product,
  // and a wrapped product could pass the limits below.
  const double voxels =
      static_cast<double>(dims[0]) * static_cast<double>(dims[1]) * static_cast<double>(dims[2]);
  const double bytes = voxels * bytesPerVoxel;
  if (voxels > static_cast<double>(kMaxVoxelCount) || bytes > static_cast<double>(kMaxVoxelBytes))
    throw IoError(field + " declares " + dimText + " voxels (" + humanBytes(bytes) +
                  "); refusing volumes above 2^31 voxels or 16 GiB");
  // Now known to be below 2^31 voxels and 16 GiB, so the integer product cannot wrap.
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

// The returns after the switches below are unreachable for valid enumerators; they keep the
// compiler's missing-return warning quiet without a default case, which would hide a new
// enumerator from -Wswitch.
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
// Calls `f` with `data` as a pointer to the C++ type of a stored type, so that loops over
// voxels are instantiated per type instead of switching per voxel.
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
/// In double: every 32-bit limit is exactly representable, so the comparisons in chooseTarget
/// are exact.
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

// Below 2^53 (about 9.007e15) every integer is exact in a double; beyond it "integral" says
// nothing, so such slopes are treated as fractional.
bool isIntegral(double v) { return std::isfinite(v) && std::floor(v) == v && std::fabs(v) < 9e15; }

struct MinMax {
  double lo = 0, hi = 0;
};

template <typename T>
// Min and max in the stored type itself: comparing int64 values as doubles would merge
// values beyond 2^53.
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

// Decides what can be decided from the header alone. A slope of 0 or a non-finite slope means
// "no rescale" (the NIfTI convention); a non-finite intercept with a usable slope is dropped.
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
  // Float data keep their type (a rescale of float32 stays float32), and so does any type VirEn
  // has when nothing is rescaled.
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
  // The stored type first (no change when the rescaled values still fit it), then int16 and
  // int32; byte types are not tried.
  const std::vector<ScalarType> candidates =
      c.same ? std::vector<ScalarType>{*c.same, ScalarType::Int16, ScalarType::Int32}
             : std::vector<ScalarType>{ScalarType::Int32, ScalarType::UInt32};
  if (integralScale)
    for (auto t : candidates)
      if (fits(t)) return t;
  return wide ? ScalarType::Float64 : ScalarType::Float32;
}

/// Converts `n` stored values (host order) into `dst` of the target type.
/// Two nested dispatches instantiate convertInto for every stored/target type pair.
void convertStored(StoredType stored, const void* src, ScalarType target, void* dst, std::size_t n,
                   const Conversion& c) {
  dispatchStored(stored, src, [&](const auto* s) {
    dispatchScalar(target, dst,
                   [&](auto* d) { convertInto(s, d, n, c.slope, c.intercept, c.identity); });
  });
}

}  // namespace

// The in-memory path (text encodings, compressed data that need a conversion): the caller's buffer
// is swapped in place to spare a copy, which is why `bytes` is not const.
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
  // Defensive: storage that did not come out at the requested size is refused, not written.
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

// The common case (stored type = volume type, no rescale) reads in 32 MB chunks straight into
// the voxel buffer: no second copy of the data, and cancel is checked between chunks.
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
  // True when the file's byte order differs from the host's.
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

// The test readRawVolume and readCompressedVolume use to pick the direct path.
bool storedIsVolumeType(StoredType stored, double slope, double intercept) {
  const Conversion c = planConversion(stored, slope, intercept);
  return !c.needsRange && c.same && c.target == *c.same && c.identity;
}

// Progress: the range pass (when needed) takes the first 45 % of the bar, the conversion the
// rest; both read the same bytes, but the conversion also writes the volume.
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
  // Allocated only after the range pass, when the target type (and so its size) is known.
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
// Stores one ASCII value in the stored type. Integers saturate at the type's limits and NaN
// becomes 0, since the plain cast of such a value would be undefined behaviour.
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

// Tokens are split by white space or commas; text after the last value needed is ignored.
std::string parseAsciiVoxels(std::string_view text, std::uint64_t count, StoredType stored,
                             const std::string& format) {
  // Every value needs at least one character: refuse before allocating for a short text.
  if (count > text.size())
    throw IoError(format + ": ASCII data holds at most " + std::to_string(text.size()) +
                  " characters but the header declares " + std::to_string(count) + " values");
  const int size = storedTypeSize(stored);
  std::string out(static_cast<std::size_t>(count) * size, '\0');
  std::size_t pos = 0;
  auto sep = [](char c) { return isWhitespace(c) || c == ','; };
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

// A full copy of the voxels: for encoders that need the bytes in memory (NiftiWriter::encode,
// tests); the writers stream through writeVoxelsLittleEndian instead.
std::string volumeBytesLittleEndian(const Volume& v) {
  std::string bytes(static_cast<const char*>(v.data()), static_cast<std::size_t>(v.byteSize()));
  if (!hostIsLittleEndian())
    swapBytes(bytes.data(), static_cast<std::size_t>(v.geometry().voxelCount()),
              scalarTypeSize(v.scalarType()));
  return bytes;
}

}  // namespace viren::io
