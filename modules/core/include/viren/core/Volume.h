#pragma once
/// \file Volume.h
/// A scalar volume in world geometry. Voxels live in a vtkImageData (so VTK filters and renderers
/// can use them directly); the ImageGeometry is authoritative and kept in sync with it.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include "viren/core/ImageGeometry.h"

namespace viren {

/// Voxel scalar types VirEn reads and writes.
enum class ScalarType { UInt8, Int8, UInt16, Int16, UInt32, Int32, Float32, Float64 };

/// Name as used in `viren-cli info` ("uint8", "int16", "float32", ...).
std::string scalarTypeName(ScalarType t);
/// Size in bytes of one voxel.
int scalarTypeSize(ScalarType t);
/// VTK scalar type constant (VTK_SHORT, ...).
int toVtkScalarType(ScalarType t);
/// Inverse of toVtkScalarType; throws viren::Error for types VirEn does not handle.
ScalarType fromVtkScalarType(int vtkType);

/// Descriptive metadata of a volume (from the file header or DICOM tags).
struct VolumeMetadata {
  std::string modality;           ///< "CT", "MR", ... (empty when unknown)
  std::string seriesDescription;  ///< DICOM Series Description or file description
  // Patient and study identity (DICOM where present; empty otherwise), shown in the views'
  // corner overlays and the window title unless the display is anonymized.
  std::string patientName;                   ///< (0010,0010), as stored ("DOE^JANE")
  std::string patientId;                     ///< (0010,0020)
  std::string patientBirthDate;              ///< (0010,0030), YYYYMMDD
  std::string patientSex;                    ///< (0010,0040), M / F / O
  std::string studyDate;                     ///< (0008,0020), YYYYMMDD
  std::string studyDescription;              ///< (0008,1030)
  std::string seriesNumber;                  ///< (0020,0011)
  std::string institutionName;               ///< (0008,0080)
  std::string sourcePath;                    ///< file or folder it was read from
  std::vector<std::string> sourceFiles;      ///< every file read (header, data file, slices)
  std::string sourceFormat;                  ///< "DICOM", "NIfTI", "NRRD", "MetaImage", "VTI"
  std::map<std::string, std::string> extra;  ///< other key/value pairs worth showing
};

/// A single-component scalar volume. Values are in physical units (HU for CT): readers apply
/// rescale slope/intercept before handing a Volume out.
class Volume {
 public:
  Volume();
  /// Allocates a zero-filled volume of the given type and geometry.
  Volume(const ImageGeometry& geometry, ScalarType type);

  const ImageGeometry& geometry() const { return geometry_; }
  /// Changes origin/spacing/direction (dimensions must stay the same).
  void setGeometry(const ImageGeometry& g);
  ScalarType scalarType() const { return type_; }

  /// The voxels, x fastest (index = i + nx*(j + ny*k)).
  vtkImageData* image() const { return image_; }
  void* data();
  const void* data() const;
  std::size_t byteSize() const;

  /// Typed access; T must match scalarType().
  template <typename T>
  T* dataAs() {
    return static_cast<T*>(data());
  }
  template <typename T>
  const T* dataAs() const {
    return static_cast<const T*>(data());
  }

  /// Value of voxel (i, j, k) converted to double; the index must be inside.
  double valueAt(std::int64_t i, std::int64_t j, std::int64_t k) const;
  /// Trilinear sample at a continuous index; returns `outside` beyond the grid.
  double sampleLinear(const Vec3& index, double outside) const;
  /// Nearest-voxel sample at a continuous index; returns `outside` beyond the grid.
  double sampleNearest(const Vec3& index, double outside) const;

  /// Minimum and maximum voxel value (computed once, cached; call invalidateRange() after edits).
  /// Safe to call from several threads. Float volumes: the range of the finite values (NaN and
  /// infinite voxels are left out; {0, 0} when no voxel is finite).
  std::pair<double, double> range() const;
  /// Number of NaN or infinite voxels (always 0 for integer types; counted on each call).
  std::int64_t nonFiniteCount() const;
  void invalidateRange();

  VolumeMetadata& metadata() { return metadata_; }
  const VolumeMetadata& metadata() const { return metadata_; }

  /// Deep copy (voxels included).
  Volume clone() const;

 private:
  void syncImageGeometry();

  ImageGeometry geometry_;
  ScalarType type_ = ScalarType::Int16;
  vtkSmartPointer<vtkImageData> image_;
  VolumeMetadata metadata_;
  mutable bool rangeValid_ = false;
  mutable std::pair<double, double> range_{0, 0};
};

/// Whether a mask voxel of any scalar type counts as object: nonzero (NaN does not).
template <class T>
constexpr bool isObjectValue(T v) {
  const double x = static_cast<double>(v);
  return x > 0 || x < 0;
}

/// Calls f(ptr) with ptr typed to the volume's scalar type (e.g. `dispatch(v, [&](auto* p){...})`).
template <typename F>
decltype(auto) dispatchScalar(ScalarType t, void* data, F&& f) {
  switch (t) {
    case ScalarType::UInt8:
      return f(static_cast<std::uint8_t*>(data));
    case ScalarType::Int8:
      return f(static_cast<std::int8_t*>(data));
    case ScalarType::UInt16:
      return f(static_cast<std::uint16_t*>(data));
    case ScalarType::Int16:
      return f(static_cast<std::int16_t*>(data));
    case ScalarType::UInt32:
      return f(static_cast<std::uint32_t*>(data));
    case ScalarType::Int32:
      return f(static_cast<std::int32_t*>(data));
    case ScalarType::Float32:
      return f(static_cast<float*>(data));
    case ScalarType::Float64:
      break;
  }
  return f(static_cast<double*>(data));
}

/// An inclusive voxel index box.
struct IndexBox {
  Index3 lo{0, 0, 0}, hi{-1, -1, -1};
};
/// The box of a mask's object voxels (isObjectValue), grown by `margin` voxels per side and
/// clamped to the grid; nullopt when there are none.
std::optional<IndexBox> objectBox(const Volume& mask, std::int64_t margin = 0);
/// The 0/1 uint8 object mask of the voxels in `box`, its geometry moved to the box's first voxel
/// (so world positions are unchanged).
Volume cropObjectMask(const Volume& mask, const IndexBox& box);

}  // namespace viren
