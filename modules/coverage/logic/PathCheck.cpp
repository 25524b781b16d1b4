/// \file PathCheck.cpp
/// requirePathInside (Coverage.h).

#include <cmath>
#include <cstdio>
#include <string>

#include "viren/core/Error.h"
#include "viren/coverage/Coverage.h"
#include "viren/grid/LinearSampler.h"

namespace viren::coverage {

namespace {

std::string pointText(const Vec3& p) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.1f, %.1f, %.1f)", p[0], p[1], p[2]);
  return b;
}

}  // namespace

void requirePathInside(const Volume& volume, const std::vector<Vec3>& pathMm, bool inObject) {
  const ImageGeometry& g = volume.geometry();
  const grid::LinearSampler sampler(volume, 0);
  for (std::size_t k = 0; k < pathMm.size(); ++k) {
    const Vec3 i = g.worldToIndex(pathMm[k]);
    bool inside = true;
    for (int a = 0; a < 3; ++a)
      inside = inside && std::isfinite(i[a]) && i[a] >= -0.5 && i[a] <= g.dimensions[a] - 0.5;
    if (!inside)
      throw Error("the path's point " + std::to_string(k) + " " + pointText(pathMm[k]) +
                  " lies outside the volume: is it the path of this study?");
    if (inObject && sampler.at(pathMm[k]) < 0.5)
      throw Error("the path leaves the mask's object at its point " + std::to_string(k) + " " +
                  pointText(pathMm[k]) + ": is it the path of this mask (and of this label)?");
  }
}

}  // namespace viren::coverage
