#include "Phantoms.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "viren/core/Error.h"

namespace viren {

std::vector<std::string> phantomKinds() { return {"head", "tube"}; }

namespace {
double sq(double x) { return x * x; }

/// Tissue value at a point (mm, relative to the phantom centre, LPS axes).
double headValue(const Vec3& p) {
  const double x = p[0], y = p[1], z = p[2];
  // Outer head ellipsoid (semi-axes 70 x 85 x 60 mm), skull 6 mm thick.
  const double outer = sq(x / 70) + sq(y / 85) + sq(z / 60);
  if (outer > 1) return -1000;
  const double inner = sq(x / 64) + sq(y / 79) + sq(z / 54);
  double v = 40;  // scalp / face soft tissue
  if (inner > 1) v = 1000;  // skull
  else if (z > -5) v = 30;  // brain above the skull base
  // Two maxillary sinuses (anterior, inferior, either side of the midline).
  for (double side : {-1.0, 1.0})
    if (sq((x - side * 22) / 13) + sq((y + 45) / 15) + sq((z + 25) / 14) <= 1) v = -1000;
  // Nasal airway: a tube along y in the midline, from the front of the face backwards.
  if (sq(x / 6) + sq((z + 22) / 8) <= 1 && y < -20) v = -1000;
  return v;
}

/// A tube of radius 6 mm along a gentle S curve in z, in soft tissue.
double tubeValue(const Vec3& p, double halfZ) {
  const double t = p[2] / halfZ;  // -1..1
  const double cx = 18 * std::sin(t * M_PI), cy = 10 * std::sin(t * M_PI * 0.5);
  const double r2 = sq(p[0] - cx) + sq(p[1] - cy);
  if (r2 <= sq(6)) return -1000;
  if (r2 <= sq(9)) return 60;  // wall
  return 40;
}
}  // namespace

Volume makePhantom(const PhantomOptions& o) {
  for (int a = 0; a < 3; ++a) {
    if (o.dimensions[a] < 2 || o.dimensions[a] > 2048)
      throw Error("phantom dimensions must be between 2 and 2048 per axis");
    if (!(o.spacing[a] > 0.01 && o.spacing[a] < 100))
      throw Error("phantom spacing must be between 0.01 and 100 mm");
  }
  bool known = false;
  for (const auto& k : phantomKinds()) known |= k == o.kind;
  if (!known) throw Error("unknown phantom '" + o.kind + "' (have: head, tube)");

  ImageGeometry g;
  g.dimensions = o.dimensions;
  g.spacing = o.spacing;
  if (o.oblique) {
    const double a = 20.0 * M_PI / 180.0;
    g.direction = {-std::cos(a), -std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1};
  }
  // Centre the grid on `origin` (the phantom's centre).
  g.origin = {0, 0, 0};
  const Vec3 c = g.worldCenter();
  g.origin = {o.origin[0] - c[0], o.origin[1] - c[1], o.origin[2] - c[2]};

  Volume v(g, ScalarType::Int16);
  auto* p = v.dataAs<std::int16_t>();
  const auto& d = g.dimensions;
  const double halfZ = (d[2] - 1) * g.spacing[2] / 2;
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> noise(0.0, o.noiseHu);
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j)
      for (std::int64_t i = 0; i < d[0]; ++i) {
        const Vec3 w = g.indexToWorld({double(i), double(j), double(k)});
        const Vec3 rel{w[0] - o.origin[0], w[1] - o.origin[1], w[2] - o.origin[2]};
        double val = o.kind == "head" ? headValue(rel) : tubeValue(rel, halfZ);
        if (o.noiseHu > 0) val += noise(rng);
        p[i + d[0] * (j + d[1] * k)] =
            static_cast<std::int16_t>(std::lround(std::clamp(val, -1024.0, 3071.0)));
      }
  v.metadata().modality = "CT";
  v.metadata().seriesDescription = "Synthetic " + o.kind + " phantom";
  v.metadata().sourceFormat = "phantom";
  return v;
}

}  // namespace viren
