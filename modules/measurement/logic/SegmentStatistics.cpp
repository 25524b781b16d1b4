#include "viren/measure/SegmentStatistics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "viren/core/Error.h"
#include "viren/surface/Surface.h"

namespace viren::measure {

namespace {

// Running sums per label value, filled in one pass over the voxels (Welford for the HU, so that a
// label of millions of voxels around 1000 HU keeps its SD's digits).
struct Accumulator {
  std::int64_t count = 0;
  std::int64_t finite = 0;
  double mean = 0, m2 = 0;
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void add(double value) {
    ++finite;
    const double delta = value - mean;
    mean += delta / static_cast<double>(finite);
    m2 += delta * (value - mean);
    min = std::min(min, value);
    max = std::max(max, value);
  }
};

}  // namespace

std::vector<SegmentStatistics> segmentStatistics(const Volume& labels, const Volume* intensity,
                                                 const Progress::Range& progress) {
  if (labels.scalarType() != ScalarType::UInt8)
    throw Error("segment statistics need a uint8 label map, not " +
                scalarTypeName(labels.scalarType()));
  const ImageGeometry& g = labels.geometry();
  if (intensity &&
      (intensity->geometry().dimensions != g.dimensions || !intensity->geometry().approxEquals(g)))
    throw Error("the intensity volume is not on the label map's grid");

  std::array<Accumulator, 256> acc{};
  const std::uint8_t* p = labels.dataAs<std::uint8_t>();
  const auto& d = g.dimensions;
  progress.setMessage("segment statistics: counting voxels");
  std::int64_t index = 0;
  for (std::int64_t k = 0; k < d[2]; ++k) {
    progress.throwIfCanceled();
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i, ++index) {
        const std::uint8_t value = p[index];
        if (value == 0) continue;
        Accumulator& a = acc[value];
        ++a.count;
        if (intensity) {
          const double hu = intensity->valueAt(i, j, k);
          // NaN voxels of a float volume carry no HU; they still belong to the label's volume.
          if (std::isfinite(hu)) a.add(hu);
        }
      }
    progress.sub(0, 0.2).setFraction(static_cast<double>(k + 1) / static_cast<double>(d[2]));
  }

  std::vector<int> present;
  for (int v = 1; v < 256; ++v)
    if (acc[v].count > 0) present.push_back(v);
  if (present.empty()) throw Error("the label map has no labelled voxels");

  const double voxelMl = g.spacing[0] * g.spacing[1] * g.spacing[2] / 1000.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<SegmentStatistics> out;
  for (std::size_t s = 0; s < present.size(); ++s) {
    const int v = present[s];
    const Accumulator& a = acc[v];
    SegmentStatistics st;
    st.label = v;
    st.voxelCount = a.count;
    st.volumeMl = static_cast<double>(a.count) * voxelMl;
    st.hasIntensity = intensity != nullptr;
    if (intensity) {
      const bool any = a.finite > 0;
      st.mean = any ? a.mean : nan;
      st.sd = any ? std::sqrt(a.m2 / static_cast<double>(a.finite)) : nan;
      st.min = any ? a.min : nan;
      st.max = any ? a.max : nan;
    }
    // The default surface options: the mesh the Surface export makes of this label.
    surface::SurfaceOptions o;
    o.label = v;
    progress.setMessage("segment statistics: surface of label " + std::to_string(v));
    const double f0 = 0.2 + 0.8 * static_cast<double>(s) / static_cast<double>(present.size());
    const double f1 = 0.2 + 0.8 * static_cast<double>(s + 1) / static_cast<double>(present.size());
    st.surfaceAreaMm2 = surface::extractSurface(labels, o, progress.sub(f0, f1)).areaMm2;
    out.push_back(st);
  }
  progress.setFraction(1);
  return out;
}

}  // namespace viren::measure
