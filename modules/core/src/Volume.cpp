#include "viren/core/Volume.h"

#include "viren/core/LargeBuffer.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <new>
#include <type_traits>

#include <sys/mman.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkType.h>

#include "viren/core/Error.h"

namespace viren {

// The names used in file headers and messages (NRRD-style "int16", "float32").
std::string scalarTypeName(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
      return "uint8";
    case ScalarType::Int8:
      return "int8";
    case ScalarType::UInt16:
      return "uint16";
    case ScalarType::Int16:
      return "int16";
    case ScalarType::UInt32:
      return "uint32";
    case ScalarType::Int32:
      return "int32";
    case ScalarType::Float32:
      return "float32";
    case ScalarType::Float64:
      return "float64";
  }
  return "unknown";
}

int scalarTypeSize(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
    case ScalarType::Int8:
      return 1;
    case ScalarType::UInt16:
    case ScalarType::Int16:
      return 2;
    case ScalarType::UInt32:
    case ScalarType::Int32:
    case ScalarType::Float32:
      return 4;
    case ScalarType::Float64:
      return 8;
  }
  return 1;
}

// The voxels live in a vtkImageData, so every ScalarType must map to exactly one VTK type;
// the mapping back (fromVtkScalarType) accepts a few more VTK spellings.
int toVtkScalarType(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
      return VTK_UNSIGNED_CHAR;
    case ScalarType::Int8:
      return VTK_SIGNED_CHAR;
    case ScalarType::UInt16:
      return VTK_UNSIGNED_SHORT;
    case ScalarType::Int16:
      return VTK_SHORT;
    case ScalarType::UInt32:
      return VTK_UNSIGNED_INT;
    case ScalarType::Int32:
      return VTK_INT;
    case ScalarType::Float32:
      return VTK_FLOAT;
    case ScalarType::Float64:
      return VTK_DOUBLE;
  }
  return VTK_SHORT;
}

ScalarType fromVtkScalarType(int vtkType) {
  switch (vtkType) {
    case VTK_UNSIGNED_CHAR:
      return ScalarType::UInt8;
    // VTK_CHAR is plain `char`, whose signedness depends on the platform; it is taken as Int8.
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return ScalarType::Int8;
    case VTK_UNSIGNED_SHORT:
      return ScalarType::UInt16;
    case VTK_SHORT:
      return ScalarType::Int16;
    case VTK_UNSIGNED_INT:
      return ScalarType::UInt32;
    case VTK_INT:
      return ScalarType::Int32;
    case VTK_FLOAT:
      return ScalarType::Float32;
    case VTK_DOUBLE:
      return ScalarType::Float64;
    default:
      break;
  }
  // 64-bit integer and multi-component types have no ScalarType; refuse them with a message
  // rather than reinterpret their bytes.
  throw Error("unsupported voxel type (VTK type " + std::to_string(vtkType) + ")");
}

namespace {
/// Allocates zeroed voxel memory. Large buffers are 2 MiB aligned and marked for transparent huge
/// pages: first-touch page faults dominate loading a CT on virtual machines (measured: 400 ms of
/// a 500 ms DICOM load for 100 MB with 4 KiB pages).
vtkSmartPointer<vtkDataArray> allocateScalars(ScalarType type, std::int64_t count) {
  vtkSmartPointer<vtkDataArray> array;
  array.TakeReference(vtkDataArray::CreateDataArray(toVtkScalarType(type)));
  array->SetNumberOfComponents(1);
  const std::size_t bytes = static_cast<std::size_t>(count) * scalarTypeSize(type);
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  // Below 8 MiB huge pages do not pay off; VTK's own allocation is used.
  if (bytes < 4 * kHuge) {
    array->SetNumberOfTuples(count);
    std::memset(array->GetVoidPointer(0), 0, bytes);
    return array;
  }
  void* mem = allocateZeroedLarge(bytes);
  // save = 0 hands ownership to VTK; VTK_DATA_ARRAY_FREE makes it release the block with
  // free(), which matches posix_memalign/calloc in allocateZeroedLarge.
  array->SetVoidArray(mem, count, 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
  return array;
}
}  // namespace

Volume::Volume() : image_(vtkSmartPointer<vtkImageData>::New()) {}

Volume::Volume(const ImageGeometry& geometry, ScalarType type)
    : geometry_(geometry), type_(type), image_(vtkSmartPointer<vtkImageData>::New()) {
  // A volume always has voxel memory; only the default constructor makes an empty one.
  if (geometry.voxelCount() <= 0) throw Error("cannot create a volume with an empty grid");
  image_->SetDimensions(static_cast<int>(geometry.dimensions[0]),
                        static_cast<int>(geometry.dimensions[1]),
                        static_cast<int>(geometry.dimensions[2]));
  image_->GetPointData()->SetScalars(allocateScalars(type, geometry.voxelCount()));
  syncImageGeometry();
}

// Re-places the voxel grid in the world (origin, spacing, direction) without touching the
// voxels, so the grid's dimensions must stay the same.
void Volume::setGeometry(const ImageGeometry& g) {
  if (g.dimensions != geometry_.dimensions)
    throw Error("setGeometry: dimensions differ from the voxel grid");
  geometry_ = g;
  syncImageGeometry();
}

// ImageGeometry is the truth; the vtkImageData copy is kept in step so VTK filters and
// renderers that read the image directly see the same placement, direction matrix included.
void Volume::syncImageGeometry() {
  image_->SetOrigin(geometry_.origin.data());
  image_->SetSpacing(geometry_.spacing.data());
  image_->SetDirectionMatrix(geometry_.direction.data());
}

// Null for an empty (default-constructed) volume; GetScalarPointer would be invalid there.
void* Volume::data() { return image_->GetNumberOfPoints() ? image_->GetScalarPointer() : nullptr; }
const void* Volume::data() const {
  return image_->GetNumberOfPoints() ? image_->GetScalarPointer() : nullptr;
}

std::size_t Volume::byteSize() const {
  return static_cast<std::size_t>(geometry_.voxelCount()) * scalarTypeSize(type_);
}

// Voxels are stored x fastest, then y, then z (VTK's order); the index is not checked.
double Volume::valueAt(std::int64_t i, std::int64_t j, std::int64_t k) const {
  const auto& d = geometry_.dimensions;
  const std::int64_t off = i + d[0] * (j + d[1] * k);
  return dispatchScalar(type_, const_cast<void*>(data()),
                        [off](auto* p) { return static_cast<double>(p[off]); });
}

double Volume::sampleNearest(const Vec3& index, double outside) const {
  const auto& d = geometry_.dimensions;
  // Continuous index: integer values are voxel centres, so rounding picks the nearest voxel.
  const std::int64_t i = std::llround(index[0]), j = std::llround(index[1]),
                     k = std::llround(index[2]);
  if (i < 0 || j < 0 || k < 0 || i >= d[0] || j >= d[1] || k >= d[2]) return outside;
  return valueAt(i, j, k);
}

double Volume::sampleLinear(const Vec3& index, double outside) const {
  const auto& d = geometry_.dimensions;
  if (!geometry_.containsContinuous(index)) return outside;
  // Clamp to the voxel-centre box so edge voxels extend half a voxel outward.
  double x = std::clamp(index[0], 0.0, double(d[0] - 1));
  double y = std::clamp(index[1], 0.0, double(d[1] - 1));
  double z = std::clamp(index[2], 0.0, double(d[2] - 1));
  const std::int64_t i0 = static_cast<std::int64_t>(std::floor(x));
  const std::int64_t j0 = static_cast<std::int64_t>(std::floor(y));
  const std::int64_t k0 = static_cast<std::int64_t>(std::floor(z));
  // On the last voxel (and for a single-voxel axis) the upper neighbour is the voxel itself,
  // so no read goes past the end of the buffer.
  const std::int64_t i1 = std::min(i0 + 1, d[0] - 1), j1 = std::min(j0 + 1, d[1] - 1),
                     k1 = std::min(k0 + 1, d[2] - 1);
  const double fx = x - i0, fy = y - j0, fz = z - k0;
  return dispatchScalar(type_, const_cast<void*>(data()), [&](auto* p) {
    auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
      return static_cast<double>(p[i + d[0] * (j + d[1] * k)]);
    };
    const double c00 = at(i0, j0, k0) * (1 - fx) + at(i1, j0, k0) * fx;
    const double c10 = at(i0, j1, k0) * (1 - fx) + at(i1, j1, k0) * fx;
    const double c01 = at(i0, j0, k1) * (1 - fx) + at(i1, j0, k1) * fx;
    const double c11 = at(i0, j1, k1) * (1 - fx) + at(i1, j1, k1) * fx;
    const double c0 = c00 * (1 - fy) + c10 * fy;
    const double c1 = c01 * (1 - fy) + c11 * fy;
    return c0 * (1 - fz) + c1 * fz;
  });
}

namespace {
// One lock for every volume's range cache: computing a range is rare, and a per-volume mutex
// would make Volume immovable.
std::mutex& rangeMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

// Called after voxel edits; the next range() call rescans the whole volume.
void Volume::invalidateRange() {
  std::lock_guard<std::mutex> lock(rangeMutex());
  rangeValid_ = false;
}

// The lock is held during the scan, so concurrent callers wait for one computation instead
// of each scanning the volume; the cache members are mutable.
std::pair<double, double> Volume::range() const {
  std::lock_guard<std::mutex> lock(rangeMutex());
  if (rangeValid_) return range_;
  const std::int64_t n = geometry_.voxelCount();
  if (n <= 0 || !data()) return {0, 0};
  range_ = dispatchScalar(type_, const_cast<void*>(data()), [n](auto* p) {
    using T = std::remove_pointer_t<decltype(p)>;
    if constexpr (std::is_floating_point_v<T>) {
      // Finite values only: a NaN would make every comparison false, an infinity the range.
      T mn = std::numeric_limits<T>::infinity(), mx = -mn;
      for (std::int64_t i = 0; i < n; ++i) {
        const T v = p[i];
        if (!std::isfinite(v)) continue;
        mn = std::min(mn, v);
        mx = std::max(mx, v);
      }
      if (mn > mx) return std::pair<double, double>(0, 0);
      return std::pair<double, double>(static_cast<double>(mn), static_cast<double>(mx));
    } else {
      // A plain reduction (vectorised), not std::minmax_element (a branchy scan: 28 % of
      // reading a 200 MB gzip CT).
      T mn = p[0], mx = p[0];
      for (std::int64_t i = 1; i < n; ++i) {
        mn = std::min(mn, p[i]);
        mx = std::max(mx, p[i]);
      }
      return std::pair<double, double>(static_cast<double>(mn), static_cast<double>(mx));
    }
  });
  rangeValid_ = true;
  return range_;
}

// Integer voxels are always finite; only float volumes (filter results, float NRRDs) are
// scanned, so the filters and `viren-cli info` can report NaN or infinite voxels.
std::int64_t Volume::nonFiniteCount() const {
  const std::int64_t n = geometry_.voxelCount();
  if (n <= 0 || !data() || (type_ != ScalarType::Float32 && type_ != ScalarType::Float64)) return 0;
  return dispatchScalar(type_, const_cast<void*>(data()), [n](auto* p) -> std::int64_t {
    std::int64_t c = 0;
    for (std::int64_t i = 0; i < n; ++i) c += !std::isfinite(static_cast<double>(p[i]));
    return c;
  });
}

// DeepCopy copies the voxels and VTK's geometry; the cached range is carried over, since the
// voxels are the same.
Volume Volume::clone() const {
  Volume v;
  v.geometry_ = geometry_;
  v.type_ = type_;
  v.image_->DeepCopy(image_);
  v.metadata_ = metadata_;
  // range() may be filling the cache on another thread at this moment.
  std::lock_guard<std::mutex> lock(rangeMutex());
  v.rangeValid_ = rangeValid_;
  v.range_ = range_;
  return v;
}

// The bounding box in voxel indices of a mask's object; used to crop a mask before expensive
// per-voxel work (the navigation's clearance distance transform) so it runs on that box only.
std::optional<IndexBox> objectBox(const Volume& mask, std::int64_t margin) {
  const auto& d = mask.geometry().dimensions;
  // Starts as an inverted (empty) box; hi[0] < 0 afterwards means no object voxel was found.
  IndexBox b{{d[0], d[1], d[2]}, {-1, -1, -1}};
  if (!mask.data()) return std::nullopt;
  dispatchScalar(mask.scalarType(), const_cast<void*>(mask.data()), [&](auto* v) {
    std::int64_t n = 0;
    for (std::int64_t k = 0; k < d[2]; ++k)
      for (std::int64_t j = 0; j < d[1]; ++j)
        for (std::int64_t i = 0; i < d[0]; ++i, ++n)
          if (isObjectValue(v[n])) {
            b.lo = {std::min(b.lo[0], i), std::min(b.lo[1], j), std::min(b.lo[2], k)};
            b.hi = {std::max(b.hi[0], i), std::max(b.hi[1], j), std::max(b.hi[2], k)};
          }
  });
  if (b.hi[0] < 0) return std::nullopt;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::max<std::int64_t>(0, b.lo[a] - margin);
    b.hi[a] = std::min<std::int64_t>(d[a] - 1, b.hi[a] + margin);
  }
  return b;
}

// Copies the box out as a 0/1 uint8 mask whatever the input's type, so later grid
// algorithms need only one voxel type. Moving the origin to the box's first voxel (direction
// and spacing kept) keeps every voxel at the same world position.
Volume cropObjectMask(const Volume& mask, const IndexBox& b) {
  const ImageGeometry& g = mask.geometry();
  const auto& d = g.dimensions;
  ImageGeometry c = g;
  for (int a = 0; a < 3; ++a) c.dimensions[a] = b.hi[a] - b.lo[a] + 1;
  c.origin = g.indexToWorld({double(b.lo[0]), double(b.lo[1]), double(b.lo[2])});
  Volume out(c, ScalarType::UInt8);
  auto* o = out.dataAs<std::uint8_t>();
  dispatchScalar(mask.scalarType(), const_cast<void*>(mask.data()), [&](auto* v) {
    std::size_t n = 0;
    for (std::int64_t k = b.lo[2]; k <= b.hi[2]; ++k)
      for (std::int64_t j = b.lo[1]; j <= b.hi[1]; ++j)
        for (std::int64_t i = b.lo[0]; i <= b.hi[0]; ++i, ++n)
          o[n] = isObjectValue(v[i + d[0] * (j + d[1] * k)]);
  });
  return out;
}

}  // namespace viren
