#pragma once
// A straight tube along z with one narrowing, for the measurement panes' tests: the CT (lumen
// -1000 HU, a 3 mm wall of 60 HU, tissue 40 HU), its 0/1 lumen and the path along its axis.
// Radius 6 mm (diameter 12, area 36 pi = 113.1 mm2), narrowed smoothly to 3 mm at z = 10 mm
// (s = 50 mm on the path, which runs from z = -40 to z = 40: 80 mm): a 50 % diameter and 75 %
// area stenosis.
#include <cmath>
#include <cstdint>
#include <memory>

#include "viren/core/ImageGeometry.h"
#include "viren/core/PathItem.h"
#include "viren/core/Volume.h"

namespace viren::test {

struct StenosisTube {
  static constexpr double kRadiusMm = 6, kNarrowRadiusMm = 3, kNarrowS = 50, kLengthMm = 80;
  std::shared_ptr<Volume> ct, lumen;

  static double radiusAt(double z) {
    const double d = (z - (kNarrowS - 40)) / 5;
    return kRadiusMm - (kRadiusMm - kNarrowRadiusMm) * std::exp(-d * d);
  }

  StenosisTube() {
    ImageGeometry g;
    g.dimensions = {88, 88, 96};  // +-34.8 mm across: room for a 60 mm wide CPR
    g.spacing = {0.8, 0.8, 1.0};
    for (int a = 0; a < 3; ++a) g.origin[a] = -(g.dimensions[a] - 1) * g.spacing[a] / 2;
    ct = std::make_shared<Volume>(g, ScalarType::Int16);
    lumen = std::make_shared<Volume>(g, ScalarType::UInt8);
    std::int64_t i = 0;
    for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
      for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
        for (std::int64_t x = 0; x < g.dimensions[0]; ++x, ++i) {
          const Vec3 p = g.indexToWorld({double(x), double(j), double(k)});
          const double r = std::hypot(p[0], p[1]), R = radiusAt(p[2]);
          const bool in = r <= R;
          ct->dataAs<std::int16_t>()[i] = static_cast<std::int16_t>(in           ? -1000
                                                                    : r <= R + 3 ? 60
                                                                                 : 40);
          lumen->dataAs<std::uint8_t>()[i] = in ? 1 : 0;
        }
  }

  static PathData path() {
    PathData d;
    for (double z = -40; z <= 40.001; z += 1) d.pointsMm.push_back({0, 0, z});
    return d;
  }
};

}  // namespace viren::test
