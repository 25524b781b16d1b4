// The real chest CT (../shared/data/chest_airway_ct): the trachea is found on the top axial
// slice automatically, grown below -930 HU, and must not leak into the lungs.
#include <gtest/gtest.h>

#include <iostream>

#include "SegTestHelpers.h"
#include "TestData.h"
#include "viren/io/NiftiFormat.h"
#include "viren/seg/Morphology.h"
#include "viren/seg/RegionGrower.h"

using namespace viren;
using namespace viren::seg;

namespace {

struct Blob {
  std::int64_t size = 0;
  double ci = 0, cj = 0;
  double meanHu = 0;
  bool touchesBorder = false;
  std::int64_t seedI = 0, seedJ = 0;  // the blob voxel nearest to its centroid
};

/// Dark (below `below` HU) 4-connected blobs of axial slice k, not touching the slice border
/// (the air around the patient does), biggest first.
std::vector<Blob> darkBlobs(const Volume& ct, std::int64_t k, double below) {
  const auto& d = ct.geometry().dimensions;
  const std::int64_t nx = d[0], ny = d[1];
  std::vector<std::uint8_t> s(static_cast<std::size_t>(nx * ny));
  for (std::int64_t j = 0; j < ny; ++j)
    for (std::int64_t i = 0; i < nx; ++i) s[i + nx * j] = ct.valueAt(i, j, k) < below ? 2 : 0;
  std::vector<Blob> blobs;
  for (std::int64_t n = 0; n < nx * ny; ++n) {
    if (s[n] != 2) continue;
    floodFill(s.data(), {nx, ny, 1}, {n}, 2, 3, 6);
    Blob b;
    for (std::int64_t m = 0; m < nx * ny; ++m)
      if (s[m] == 3) {
        const std::int64_t i = m % nx, j = m / nx;
        ++b.size;
        b.ci += i;
        b.cj += j;
        b.meanHu += ct.valueAt(i, j, k);
        b.touchesBorder |= i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
      }
    b.ci /= b.size;
    b.cj /= b.size;
    b.meanHu /= b.size;
    double best = 1e30;
    for (std::int64_t m = 0; m < nx * ny; ++m)
      if (s[m] == 3) {
        const double di = m % nx - b.ci, dj = m / nx - b.cj;
        if (di * di + dj * dj < best) {
          best = di * di + dj * dj;
          b.seedI = m % nx;
          b.seedJ = m / nx;
        }
        s[m] = 1;
      }
    blobs.push_back(b);
  }
  return blobs;
}

}  // namespace

TEST(RealAirway, TracheaFromTopSliceWithoutLeakIntoLungs) {
  VIREN_REQUIRE_SHARED_DATA(path, "chest_airway_ct/chest_ct.nii.gz");
  const Volume ct = io::NiftiReader().read(path.string(), nullProgress().range());
  const ImageGeometry& g = ct.geometry();
  ASSERT_EQ(g.gridAxisClosestTo(2), 2) << "expected an axial scan";
  const std::int64_t top = g.direction[8] > 0 ? g.dimensions[2] - 1 : 0;  // most superior slice

  // The trachea: the darkest blob below -930 HU inside the body (not touching the slice border,
  // where the air around the patient is), at least 50 mm^2, within 60 mm of the slice centre.
  const double pixelArea = g.spacing[0] * g.spacing[1];
  const double ci = (g.dimensions[0] - 1) / 2.0, cj = (g.dimensions[1] - 1) / 2.0;
  const Blob* trachea = nullptr;
  const auto blobs = darkBlobs(ct, top, -930);
  double bestDist = 0;
  int candidates = 0;
  for (const auto& b : blobs) {
    const double dd = std::hypot((b.ci - ci) * g.spacing[0], (b.cj - cj) * g.spacing[1]);
    if (b.touchesBorder || b.size * pixelArea < 50 || dd > 60) continue;
    ++candidates;
    if (!trachea || b.meanHu < trachea->meanHu) {
      trachea = &b;
      bestDist = dd;
    }
  }
  ASSERT_NE(trachea, nullptr) << "no dark blob inside the body on the top slice";
  const Vec3 seed = g.indexToWorld({double(trachea->seedI), double(trachea->seedJ), double(top)});
  std::cout << "[ chest_airway_ct ] top slice k=" << top << ": trachea blob " << trachea->size
            << " voxels (" << trachea->size * pixelArea << " mm^2, mean " << trachea->meanHu
            << " HU, darkest of " << candidates << " candidates of " << blobs.size() << " blobs), "
            << bestDist << " mm from the slice centre; seed voxel (" << trachea->seedI << ", "
            << trachea->seedJ << ", " << top << ") = world (" << seed[0] << ", " << seed[1] << ", "
            << seed[2] << ") mm, " << ct.valueAt(trachea->seedI, trachea->seedJ, top) << " HU\n";
  // The trachea's cross-section: 1.5 to 6 cm^2 in adults.
  EXPECT_GT(trachea->size * pixelArea, 100.0);
  EXPECT_LT(trachea->size * pixelArea, 600.0);

  GrowOptions o;
  o.lower = -1100;
  o.upper = -930;
  const Volume mask = growConnectedThreshold(ct, {seed}, o);
  const std::int64_t n = countVoxels(mask);
  const double ml = volumeMl(mask);
  std::cout << "[ chest_airway_ct ] connected threshold [-1100, -930], 6-connected: " << n
            << " voxels, " << ml << " ml\n";
  EXPECT_GT(ml, 10.0);
  EXPECT_LT(ml, 150.0);  // the lungs would be litres
  // On the top slice the mask is the trachea blob only (inside the mediastinum).
  const auto* m = mask.dataAs<std::uint8_t>();
  const auto& d = g.dimensions;
  std::int64_t onTop = 0;
  for (std::int64_t j = 0; j < d[1]; ++j)
    for (std::int64_t i = 0; i < d[0]; ++i)
      if (m[i + d[0] * (j + d[1] * top)]) {
        ++onTop;
        EXPECT_LT(std::hypot((i - trachea->ci) * g.spacing[0], (j - trachea->cj) * g.spacing[1]),
                  20.0);
      }
  EXPECT_EQ(onTop, trachea->size);
  // Left-right extent (reported): the bronchial tree reaches into both lungs but fills neither.
  std::int64_t iMin = d[0], iMax = -1;
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i)
        if (m[i + d[0] * (j + d[1] * k)]) {
          iMin = std::min(iMin, i);
          iMax = std::max(iMax, i);
        }
  const double widthMm = (iMax - iMin + 1) * g.spacing[0];
  std::cout << "[ chest_airway_ct ] mask left-right extent " << widthMm << " mm of "
            << d[0] * g.spacing[0] << " mm\n";

  // 26-connectivity and confidence connected from the same seed stay out of the lungs too.
  o.connectivity = 26;
  const double ml26 = volumeMl(growConnectedThreshold(ct, {seed}, o));
  const ConfidenceResult c = growConfidenceConnected(ct, {seed}, 2.5, 4, 1, 6);
  const double mlc = volumeMl(c.mask);
  std::cout << "[ chest_airway_ct ] 26-connected: " << ml26 << " ml; confidence connected: ["
            << c.lower << ", " << c.upper << "] after " << c.iterationsRun << " iterations, "
            << countVoxels(c.mask) << " voxels, " << mlc << " ml\n";
  EXPECT_LT(ml26, 150.0);
  EXPECT_GT(mlc, 5.0);
  EXPECT_LT(mlc, 150.0);
}
