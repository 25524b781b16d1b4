#include "viren/core/DerivedItems.h"

#include "viren/core/ByteScan.h"

namespace viren {

// Voxel count times the voxel volume in mm^3; 1 ml = 1000 mm^3.
double LumenItem::volumeMl() const {
  if (!lumen_ || lumen_->scalarType() != ScalarType::UInt8) return 0;
  const auto& g = lumen_->geometry();
  const std::int64_t n =
      countNonZeroBytes(static_cast<const std::uint8_t*>(lumen_->data()), g.voxelCount());
  return static_cast<double>(n) * g.spacing[0] * g.spacing[1] * g.spacing[2] / 1000.0;
}

}  // namespace viren
