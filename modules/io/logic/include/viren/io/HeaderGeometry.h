#pragma once
/// \file HeaderGeometry.h
/// Geometry read from a volume header, checked and cleaned before a Volume is built: the one
/// place where NRRD `space directions`, NIfTI's qform/sform affine and MetaImage's
/// TransformMatrix become an ImageGeometry (world LPS mm, unit direction columns, positive
/// spacing; see core ImageGeometry.h).
///
/// Every function throws viren::IoError with a message meant for the user.

#include <array>
#include <cstdint>
#include <string>

#include "viren/core/ImageGeometry.h"

namespace viren::io {

/// Checks a geometry read from a header: finite origin, spacing in (1e-9, 1e9) mm, a direction
/// with non-degenerate columns. Normalises the direction columns and, when they are not
/// orthogonal (sheared headers), replaces them with the nearest orthonormal set; `warning`
/// then receives a note. Throws IoError naming `format` when the geometry is unusable.
void checkAndCleanGeometry(ImageGeometry& g, const std::string& format, std::string* warning);

/// Splits a 3x4 index-to-world affine (columns = axis steps, last column = origin) into origin,
/// spacing (column lengths) and direction (unit columns). Throws IoError when a column is zero.
ImageGeometry geometryFromAffine(const std::array<double, 12>& rowMajor3x4,
                                 const std::array<std::int64_t, 3>& dims,
                                 const std::string& format);

}  // namespace viren::io
