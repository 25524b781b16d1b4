#include "viren/coverage/Unfold.h"

#include <algorithm>
#include <functional>
#include <string>

#include "Parallel.h"
#include "viren/core/Error.h"
#include "viren/grid/LinearSampler.h"

namespace viren::coverage {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Vec3 unit(const Vec3& v) {
  const double n = norm(v);
  return n > 0 ? scale(v, 1 / n) : Vec3{0, 0, 0};
}

/// Casts rays from points in the lumen to the wall and shades the hits. Thread-safe (const).
class WallCaster {
 public:
  WallCaster(const Volume& ct, const UnfoldOptions& o)
      : sampler_(ct, ct.range().first), wall_(lumenWall(o.preset)), maxRayMm_(o.maxRayMm) {
    const auto& sp = ct.geometry().spacing;
    minSpacing_ = std::min({sp[0], sp[1], sp[2]});
    gradientMm_ = std::max({sp[0], sp[1], sp[2]});
    stepMm_ = o.stepMm > 0 ? o.stepMm : minSpacing_ / 2;
    // +1 on the wall's side of the level, -1 on the lumen's: a crossing is a sign change.
    sign_ = wall_.wallHu > wall_.lumenHu ? 1 : -1;
    // The endoscopic view's tissue colours (its transfer function near the wall's level).
    base_ = o.preset == LumenPreset::Air ? Vec3{0.90, 0.62, 0.55} : Vec3{0.95, 0.75, 0.65};
  }

  /// The wall's side of the level: >= 0 on the wall.
  double level(const Vec3& index) const {
    return sign_ * (sampler_.atIndex(index) - wall_.threshold());
  }

  /// Writes the shaded colour and the hit of the ray from `origin` along unit `dir` into
  /// rgb[0..2] and `hit` (NaN without a wall within the ray's length).
  void cast(const Vec3& origin, const Vec3& dir, std::uint8_t* rgb, Vec3& hit) const {
    rgb[0] = rgb[1] = rgb[2] = 0;
    hit = {kNaN, kNaN, kNaN};
    const Vec3 i0 = sampler_.index(origin), di = sampler_.indexOffset(dir);
    auto at = [&](double t) { return level(add(i0, scale(di, t))); };
    double tPrev = 0;
    if (at(0) >= 0) {
      // The ray starts in the wall (the path grazes it): the wall is right here.
      shade(origin, dir, rgb);
      hit = origin;
      return;
    }
    for (double t = stepMm_;; t += stepMm_) {
      const double tt = std::min(t, maxRayMm_);
      if (at(tt) >= 0) {
        // Bisection of [tPrev, tt]: the level's crossing to a 1/1024 of a step.
        double lo = tPrev, hi = tt;
        for (int k = 0; k < 10; ++k) {
          const double mid = (lo + hi) / 2;
          (at(mid) >= 0 ? hi : lo) = mid;
        }
        hit = add(origin, scale(dir, (lo + hi) / 2));
        shade(hit, dir, rgb);
        return;
      }
      if (tt >= maxRayMm_) return;
      tPrev = tt;
    }
  }

 private:
  /// Gradient normal (towards the lumen; central differences 1.5 of the largest voxel spacing
  /// wide, averaged over a cube, so that thick slices' staircase and the noise do not ripple the
  /// shading) lit by a headlight at the ray's origin: ambient 0.25, diffuse 0.7, specular 0.3 with
  /// power 20, as the endoscopic view's volume property.
  void shade(const Vec3& p, const Vec3& dir, std::uint8_t* rgb) const {
    const double h = 1.5 * gradientMm_;
    // The gradient averaged over the 8 corners of a cube of edge h around the hit point: a box
    // filter of the field's derivative, which the slices' staircase and the noise cannot ripple.
    Vec3 g{0, 0, 0};
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 q = add(p, Vec3{(corner & 1 ? 0.5 : -0.5) * h, (corner & 2 ? 0.5 : -0.5) * h,
                                 (corner & 4 ? 0.5 : -0.5) * h});
      for (int a = 0; a < 3; ++a) {
        Vec3 e{0, 0, 0};
        e[a] = h;
        g[a] += level(sampler_.index(add(q, e))) - level(sampler_.index(sub(q, e)));
      }
    }
    const Vec3 n = unit(scale(g, -1));
    // The light and the eye both sit at the ray's origin: n.l = n.h.
    double nl = norm(n) > 0 ? std::abs(dot(n, dir)) : 1.0;
    nl = std::clamp(nl, 0.0, 1.0);
    const double diffuse = 0.25 + 0.7 * nl, specular = 0.3 * std::pow(nl, 20);
    for (int c = 0; c < 3; ++c)
      rgb[c] = static_cast<std::uint8_t>(
          std::lround(255 * std::clamp(base_[c] * diffuse + specular, 0.0, 1.0)));
  }

  grid::LinearSampler sampler_;
  LumenWall wall_;
  double maxRayMm_ = 60, stepMm_ = 0.5, minSpacing_ = 1, gradientMm_ = 1, sign_ = 1;
  Vec3 base_{1, 1, 1};
};

/// Runs row(r) for r in [0, rows) on `threads` (1 .. 16) threads (Parallel.h).
void forRows(int rows, int threads, const Progress::Range& progress,
             const std::function<void(int)>& row) {
  parallelFor(static_cast<std::size_t>(std::max(rows, 0)),
              static_cast<unsigned>(std::clamp(threads, 1, 16)), progress,
              [&](std::size_t r, unsigned) { row(static_cast<int>(r)); });
}

void checkOptions(const Volume& ct, const UnfoldOptions& o) {
  if (!ct.data() || ct.geometry().voxelCount() <= 0) throw Error("unfold: the volume is empty");
  if (!(o.maxRayMm > 0 && o.maxRayMm <= 10000))
    throw Error("unfold: ray length must be 0 to 10000 mm");
  if (!(o.stepMm >= 0 && o.stepMm <= 100)) throw Error("unfold: the ray step must be 0 to 100 mm");
}

UnfoldImage blank(int width, int height) {
  UnfoldImage img;
  img.width = width;
  img.height = height;
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  img.rgb.assign(n * 3, 0);
  img.hitMm.assign(n, Vec3{kNaN, kNaN, kNaN});
  return img;
}

}  // namespace

double UnfoldImage::hitFraction() const {
  if (hitMm.empty()) return 0;
  const auto n =
      std::count_if(hitMm.begin(), hitMm.end(), [](const Vec3& p) { return !std::isnan(p[0]); });
  return static_cast<double>(n) / static_cast<double>(hitMm.size());
}

UnfoldImage unfoldCylindrical(const Volume& ct, const nav::PathFrames& path, int width, int height,
                              const UnfoldOptions& options, Progress::Range progress) {
  checkOptions(ct, options);
  if (width < 4 || width > 8192) throw Error("unfold: the width must be 4 to 8192 columns");
  if (height < 2 || height > 32768) throw Error("unfold: the height must be 2 to 32768 rows");
  if (static_cast<double>(width) * height > 64e6)
    throw Error("unfold: more than 64 million pixels");
  UnfoldImage img = blank(width, height);
  img.rowS.resize(static_cast<std::size_t>(height));
  const double length = path.length();
  for (int r = 0; r < height; ++r)
    img.rowS[static_cast<std::size_t>(r)] = length * r / (height - 1);
  // The column's directions in the frame: cos and sin once for all rows.
  std::vector<double> cosT(static_cast<std::size_t>(width)), sinT(cosT.size());
  for (int c = 0; c < width; ++c) {
    const double theta = 2 * M_PI * c / width;
    cosT[static_cast<std::size_t>(c)] = std::cos(theta);
    sinT[static_cast<std::size_t>(c)] = std::sin(theta);
  }
  const WallCaster caster(ct, options);
  forRows(height, options.threads, progress, [&](int r) {
    const nav::PathFrame f = path.at(img.rowS[static_cast<std::size_t>(r)]);
    const Vec3 p = nav::fromGlm(f.position), n = nav::fromGlm(f.normal),
               b = nav::fromGlm(glm::cross(f.tangent, f.normal));
    for (int c = 0; c < width; ++c) {
      const auto k = static_cast<std::size_t>(r) * static_cast<std::size_t>(width) +
                     static_cast<std::size_t>(c);
      const Vec3 d = unit(add(scale(n, cosT[static_cast<std::size_t>(c)]),
                              scale(b, sinT[static_cast<std::size_t>(c)])));
      caster.cast(p, d, &img.rgb[k * 3], img.hitMm[k]);
    }
  });
  return img;
}

FaceAxes cubeFaceAxes(const nav::PathFrame& frame, CubeFace face) {
  const Vec3 t = nav::fromGlm(frame.tangent), n = nav::fromGlm(frame.normal),
             b = nav::fromGlm(glm::cross(frame.tangent, frame.normal));
  FaceAxes a;
  switch (face) {
    case CubeFace::Front:
      a = {t, n, {}};
      break;
    case CubeFace::Right:
      a = {b, n, {}};
      break;
    case CubeFace::Back:
      a = {scale(t, -1), n, {}};
      break;
    case CubeFace::Left:
      a = {scale(b, -1), n, {}};
      break;
    case CubeFace::Up:
      a = {n, scale(t, -1), {}};
      break;
    case CubeFace::Down:
      a = {scale(n, -1), t, {}};
      break;
  }
  a.right = cross(a.forward, a.up);
  return a;
}

std::array<int, 2> cubeFaceCell(CubeFace face) {
  switch (face) {
    case CubeFace::Up:
      return {1, 0};
    case CubeFace::Left:
      return {0, 1};
    case CubeFace::Front:
      return {1, 1};
    case CubeFace::Right:
      return {2, 1};
    case CubeFace::Back:
      return {3, 1};
    case CubeFace::Down:
      return {1, 2};
  }
  return {1, 1};
}

bool cubeRay(const nav::PathFrame& frame, int faceSize, int x, int y, CubeFace& face,
             Vec3& direction) {
  if (faceSize <= 0 || x < 0 || y < 0 || x >= 4 * faceSize || y >= 3 * faceSize) return false;
  const int col = x / faceSize, row = y / faceSize;
  bool found = false;
  for (CubeFace f : {CubeFace::Front, CubeFace::Back, CubeFace::Left, CubeFace::Right, CubeFace::Up,
                     CubeFace::Down}) {
    const auto cell = cubeFaceCell(f);
    if (cell[0] == col && cell[1] == row) {
      face = f;
      found = true;
    }
  }
  if (!found) return false;
  // A 90 degree pinhole: the face's plane at distance 1 spans -1 .. 1 both ways.
  const double u = 2 * ((x - col * faceSize) + 0.5) / faceSize - 1;
  const double v = 1 - 2 * ((y - row * faceSize) + 0.5) / faceSize;
  const FaceAxes a = cubeFaceAxes(frame, face);
  direction = unit(add(a.forward, add(scale(a.right, u), scale(a.up, v))));
  return true;
}

UnfoldImage unfoldCube(const Volume& ct, const nav::PathFrames& path, double sMm, int faceSize,
                       const UnfoldOptions& options, Progress::Range progress) {
  checkOptions(ct, options);
  if (faceSize < 4 || faceSize > 4096)
    throw Error("unfold: the cube's face must be 4 to 4096 pixels");
  const int width = 4 * faceSize, height = 3 * faceSize;
  UnfoldImage img = blank(width, height);
  const nav::PathFrame frame = path.at(std::clamp(sMm, 0.0, path.length()));
  const Vec3 origin = nav::fromGlm(frame.position);
  const WallCaster caster(ct, options);
  forRows(height, options.threads, progress, [&](int y) {
    for (int x = 0; x < width; ++x) {
      CubeFace face = CubeFace::Front;
      Vec3 d{0, 0, 0};
      if (!cubeRay(frame, faceSize, x, y, face, d)) continue;
      const auto k = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                     static_cast<std::size_t>(x);
      caster.cast(origin, d, &img.rgb[k * 3], img.hitMm[k]);
    }
  });
  return img;
}

}  // namespace viren::coverage
