#include "viren/core/DerivedItems.h"

#include "viren/core/ByteScan.h"
#include "viren/core/Study.h"

namespace viren {

// Voxel count times the voxel volume in mm^3; 1 ml = 1000 mm^3.
double LumenItem::volumeMl() const {
  if (!lumen_ || lumen_->scalarType() != ScalarType::UInt8) return 0;
  const auto& g = lumen_->geometry();
  const std::int64_t n =
      countNonZeroBytes(static_cast<const std::uint8_t*>(lumen_->data()), g.voxelCount());
  return static_cast<double>(n) * g.spacing[0] * g.spacing[1] * g.spacing[2] / 1000.0;
}

std::shared_ptr<CoverageItem> coverageOfSurface(const Study& study, ItemId surface) {
  auto s = surface ? study.itemAs<SurfaceItem>(surface) : nullptr;
  if (!s || !s->mesh()) return nullptr;
  const auto polys = static_cast<std::size_t>(s->mesh()->GetNumberOfPolys());
  const auto items = study.itemsOf<CoverageItem>();
  for (auto it = items.rbegin(); it != items.rend(); ++it)
    if ((*it)->surfaceId() == surface && (*it)->triangleCount() == polys) return *it;
  return nullptr;
}

}  // namespace viren
