/// \file VisibilityRenderer.cpp
/// The CPU triangle-id buffer: every triangle of the wall rasterised from a perspective camera
/// into a z-buffer (perspective-correct depth, pixel centres, top-left fill rule), triangles
/// clipped against the near plane; a uniform grid of the triangles (each in the cell of its
/// centroid, the cell's box grown to hold its triangles) skips the cells outside the frustum or
/// beyond the far distance, and the cells are drawn nearest first.

#include <algorithm>
#include <cmath>
#include <limits>

#include "viren/core/Error.h"
#include "viren/coverage/Coverage.h"

namespace viren::coverage {

struct VisibilityRenderer::Grid {
  struct Cell {
    Vec3 lo{0, 0, 0};
    Vec3 hi{0, 0, 0};
    std::uint32_t begin = 0;
    std::uint32_t end = 0;
  };
  std::vector<Cell> cells;          ///< non-empty cells only
  std::vector<std::int32_t> order;  ///< triangle ids, grouped by cell
  /// The triangles' corners (x, y, z of each, mm) in `order`: the render reads them in
  /// sequence instead of gathering vertices from all over the mesh (cache misses dominated).
  std::vector<std::array<float, 9>> corners;
};

namespace {

constexpr double kNearMm = 0.1;
constexpr double kPi = 3.14159265358979323846;

// The camera's orthonormal frame and projection.
struct View {
  Vec3 eye{0, 0, 0};
  Vec3 f{0, 0, 1};  ///< forward
  Vec3 u{0, 1, 0};  ///< up
  Vec3 r{1, 0, 0};  ///< right = f x u
  double tanH = 1;  ///< half-width of the image plane at distance 1
  double tanV = 1;
  int width = 0;
  int height = 0;
};

View makeView(const CameraPose& camera, int width, int height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw Error("the id buffer must be 1 to 16384 pixels wide and high");
  if (!(camera.fieldOfViewDeg > 0 && camera.fieldOfViewDeg < 179))
    throw Error("the field of view must be more than 0 and less than 179 degrees");
  if (!isFinite(camera.positionMm)) throw Error("the camera position is not finite");
  View v;
  v.eye = camera.positionMm;
  const double fl = norm(camera.forward);
  if (!(fl > 0) || !std::isfinite(fl)) throw Error("the camera has no view direction");
  v.f = scale(camera.forward, 1 / fl);
  Vec3 up = sub(camera.up, scale(v.f, dot(camera.up, v.f)));
  if (!(norm(up) > 1e-9 * std::max(1.0, norm(camera.up)))) {
    // Up parallel to the view: any perpendicular serves (the id set does not depend on roll
    // for a square image only up to the corners; callers pass a proper up).
    const Vec3 axis = std::abs(v.f[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    up = sub(axis, scale(v.f, dot(axis, v.f)));
  }
  v.u = scale(up, 1 / norm(up));
  v.r = cross(v.f, v.u);
  v.tanV = std::tan(camera.fieldOfViewDeg * kPi / 360);
  v.tanH = v.tanV * width / height;
  v.width = width;
  v.height = height;
  return v;
}

struct CamPoint {
  double x, y, z;
};

// Coarse occlusion: per tile of 8 x 8 pixels the farthest surface drawn (as the smallest 1/z;
// 0 while a pixel is empty), refreshed lazily where pixels were written; a cell whose box lies
// behind every pixel of the tiles its projection covers is skipped.
class OcclusionTiles {
 public:
  static constexpr int kTile = 8;
  OcclusionTiles(int width, int height, const std::vector<float>& invDepth)
      : width_(width),
        height_(height),
        tilesX_((width + kTile - 1) / kTile),
        minInvZ_(static_cast<std::size_t>(tilesX_) *
                     static_cast<std::size_t>((height + kTile - 1) / kTile),
                 0.0F),
        dirty_(minInvZ_.size(), 0),
        invDepth_(invDepth) {}

  void touch(int x, int y) {
    dirty_[static_cast<std::size_t>((y / kTile) * tilesX_ + x / kTile)] = 1;
  }

  /// Whether every pixel of the tiles over [x0, x1] x [y0, y1] holds a surface nearer than
  /// 1 / maxInvZ.
  bool hidden(int x0, int y0, int x1, int y1, double maxInvZ) {
    for (int ty = y0 / kTile; ty <= y1 / kTile; ++ty)
      for (int tx = x0 / kTile; tx <= x1 / kTile; ++tx) {
        const auto t = static_cast<std::size_t>(ty * tilesX_ + tx);
        if (dirty_[t] != 0) refresh(tx, ty, t);
        if (!(minInvZ_[t] > maxInvZ)) return false;
      }
    return true;
  }

 private:
  void refresh(int tx, int ty, std::size_t t) {
    float m = std::numeric_limits<float>::infinity();
    for (int y = ty * kTile; y < std::min(height_, (ty + 1) * kTile); ++y)
      for (int x = tx * kTile; x < std::min(width_, (tx + 1) * kTile); ++x)
        m = std::min(m, invDepth_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                                  static_cast<std::size_t>(x)]);
    minInvZ_[t] = m;
    dirty_[t] = 0;
  }

  int width_, height_, tilesX_;
  std::vector<float> minInvZ_;
  std::vector<std::uint8_t> dirty_;
  const std::vector<float>& invDepth_;
};

// Rasterises one triangle of camera-space points (all z >= near) into the buffers.
class Rasteriser {
 public:
  Rasteriser(const View& v, double farMm, std::vector<float>& invDepth,
             std::vector<std::int32_t>& ids, OcclusionTiles& tiles)
      : v_(v), minInvZ_(1 / farMm), invDepth_(invDepth), ids_(ids), tiles_(tiles) {}

  void triangle(const CamPoint& a, const CamPoint& b, const CamPoint& c, std::int32_t id) {
    Screen p[3] = {project(a), project(b), project(c)};
    double area = edge(p[0], p[1], p[2].x, p[2].y);
    if (!(std::abs(area) > 0) || !std::isfinite(area)) return;
    if (area < 0) {
      std::swap(p[1], p[2]);
      area = -area;
    }
    const double minX = std::min({p[0].x, p[1].x, p[2].x});
    const double maxX = std::max({p[0].x, p[1].x, p[2].x});
    const double minY = std::min({p[0].y, p[1].y, p[2].y});
    const double maxY = std::max({p[0].y, p[1].y, p[2].y});
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::max(minX - 0.5, -1.0))));
    const int x1 =
        std::min(v_.width - 1,
                 static_cast<int>(std::floor(std::min(maxX - 0.5, static_cast<double>(v_.width)))));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::max(minY - 0.5, -1.0))));
    const int y1 = std::min(
        v_.height - 1,
        static_cast<int>(std::floor(std::min(maxY - 0.5, static_cast<double>(v_.height)))));
    if (x0 > x1 || y0 > y1) return;
    // Edge i is opposite vertex i; its function is that vertex's barycentric weight times area.
    const Screen* e0[3] = {&p[1], &p[2], &p[0]};
    const Screen* e1[3] = {&p[2], &p[0], &p[1]};
    double dx[3];
    bool topLeft[3];
    for (int i = 0; i < 3; ++i) {
      const double ex = e1[i]->x - e0[i]->x, ey = e1[i]->y - e0[i]->y;
      dx[i] = -ey;  // d(edge)/d(pixel x); rows are evaluated afresh
      topLeft[i] = (ey == 0 && ex > 0) || ey < 0;
    }
    const double inv = 1 / area;
    const double iz0 = p[0].iz * inv, iz1 = p[1].iz * inv, iz2 = p[2].iz * inv;
    for (int y = y0; y <= y1; ++y) {
      const double py = y + 0.5, px = x0 + 0.5;
      double w[3];
      for (int i = 0; i < 3; ++i) w[i] = edge(*e0[i], *e1[i], px, py);
      std::size_t index = static_cast<std::size_t>(y) * static_cast<std::size_t>(v_.width) +
                          static_cast<std::size_t>(x0);
      for (int x = x0; x <= x1; ++x, ++index) {
        if (inside(w[0], topLeft[0]) && inside(w[1], topLeft[1]) && inside(w[2], topLeft[2])) {
          const double iz = w[0] * iz0 + w[1] * iz1 + w[2] * iz2;
          if (iz >= minInvZ_ && iz > invDepth_[index]) {
            invDepth_[index] = static_cast<float>(iz);
            ids_[index] = id;
            tiles_.touch(x, y);
          }
        }
        w[0] += dx[0];
        w[1] += dx[1];
        w[2] += dx[2];
      }
    }
  }

 private:
  struct Screen {
    double x, y, iz;
  };
  Screen project(const CamPoint& c) const {
    const double iz = 1 / c.z;
    return {(c.x * iz / v_.tanH + 1) * 0.5 * v_.width, (1 - c.y * iz / v_.tanV) * 0.5 * v_.height,
            iz};
  }
  static double edge(const Screen& a, const Screen& b, double px, double py) {
    return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
  }
  static bool inside(double w, bool topLeft) { return w > 0 || (w == 0 && topLeft); }

  const View& v_;
  double minInvZ_;
  std::vector<float>& invDepth_;
  std::vector<std::int32_t>& ids_;
  OcclusionTiles& tiles_;
};

// The triangle's camera-space points clipped against z >= near, drawn as one or two triangles.
void drawClipped(Rasteriser& raster, const CamPoint (&c)[3], std::int32_t id) {
  CamPoint poly[4];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const CamPoint& a = c[i];
    const CamPoint& b = c[(i + 1) % 3];
    const bool ina = a.z >= kNearMm, inb = b.z >= kNearMm;
    if (ina) poly[n++] = a;
    if (ina != inb) {
      const double t = (kNearMm - a.z) / (b.z - a.z);
      poly[n++] = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), kNearMm};
    }
  }
  if (n >= 3) raster.triangle(poly[0], poly[1], poly[2], id);
  if (n == 4) raster.triangle(poly[0], poly[2], poly[3], id);
}

// Whether the cell's box, wholly in front of the near plane, projects onto tiles that already
// hold nearer surfaces at every pixel.
bool occluded(const View& v, const Vec3& lo, const Vec3& hi, OcclusionTiles& tiles) {
  double minZ = std::numeric_limits<double>::infinity();
  double x0 = minZ, y0 = minZ, x1 = -minZ, y1 = -minZ;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p{(corner & 1) != 0 ? hi[0] : lo[0], (corner & 2) != 0 ? hi[1] : lo[1],
                 (corner & 4) != 0 ? hi[2] : lo[2]};
    const Vec3 d = sub(p, v.eye);
    const double z = dot(d, v.f);
    if (z < kNearMm) return false;
    minZ = std::min(minZ, z);
    const double sx = (dot(d, v.r) / z / v.tanH + 1) * 0.5 * v.width;
    const double sy = (1 - dot(d, v.u) / z / v.tanV) * 0.5 * v.height;
    x0 = std::min(x0, sx);
    x1 = std::max(x1, sx);
    y0 = std::min(y0, sy);
    y1 = std::max(y1, sy);
  }
  const int px0 = std::max(0, static_cast<int>(std::floor(std::max(x0, -1.0))));
  const int px1 = std::min(v.width - 1, static_cast<int>(std::floor(std::min(x1, 1e9))));
  const int py0 = std::max(0, static_cast<int>(std::floor(std::max(y0, -1.0))));
  const int py1 = std::min(v.height - 1, static_cast<int>(std::floor(std::min(y1, 1e9))));
  if (px0 > px1 || py0 > py1) return true;  // projects beside the image
  return tiles.hidden(px0, py0, px1, py1, 1 / minZ);
}

}  // namespace

VisibilityRenderer::VisibilityRenderer(std::shared_ptr<const WallMesh> wall)
    : wall_(std::move(wall)) {
  if (!wall_ || wall_->size() == 0) throw Error("the wall has no triangles to render");
  const WallMesh& w = *wall_;
  const std::size_t n = w.size();
  if (n >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw Error("the wall has too many triangles");
  // Cells of about 64 triangles on a surface: edge h with area / h^2 = n / 64.
  Vec3 lo = w.centroids[0], hi = lo;
  for (const Vec3& c : w.centroids)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  double h = 8 * std::sqrt(w.totalAreaMm2 / static_cast<double>(n));
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, hi[a] - lo[a]);
  h = std::max({h, extent / 2000000.0, 1e-6});  // cell indices stay within 21 bits
  std::vector<std::pair<std::uint64_t, std::int32_t>> keyed(n);
  for (std::size_t t = 0; t < n; ++t) {
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const auto i = static_cast<std::uint64_t>(std::max(0.0, (w.centroids[t][a] - lo[a]) / h));
      key = (key << 21) | std::min<std::uint64_t>(i, (1U << 21) - 1);
    }
    keyed[t] = {key, static_cast<std::int32_t>(t)};
  }
  std::sort(keyed.begin(), keyed.end());
  auto grid = std::make_shared<Grid>();
  grid->order.resize(n);
  grid->corners.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    grid->order[i] = keyed[i].second;
    for (int j = 0; j < 3; ++j)
      for (int a = 0; a < 3; ++a)
        grid->corners[i][static_cast<std::size_t>(3 * j + a)] = static_cast<float>(
            w.vertices[static_cast<std::size_t>(w.triangles[keyed[i].second][j])][a]);
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      Grid::Cell cell;
      cell.begin = cell.end = static_cast<std::uint32_t>(i);
      cell.lo = w.vertices[static_cast<std::size_t>(w.triangles[keyed[i].second][0])];
      cell.hi = cell.lo;
      grid->cells.push_back(cell);
    }
    Grid::Cell& cell = grid->cells.back();
    cell.end = static_cast<std::uint32_t>(i + 1);
    for (const std::int32_t v : w.triangles[static_cast<std::size_t>(keyed[i].second)])
      for (int a = 0; a < 3; ++a) {
        cell.lo[a] = std::min(cell.lo[a], w.vertices[static_cast<std::size_t>(v)][a]);
        cell.hi[a] = std::max(cell.hi[a], w.vertices[static_cast<std::size_t>(v)][a]);
      }
  }
  grid_ = std::move(grid);
}

IdBuffer VisibilityRenderer::render(const CameraPose& camera, int width, int height,
                                    double farMm) const {
  const View v = makeView(camera, width, height);
  if (!(farMm > kNearMm)) throw Error("the far distance must be more than 0.1 mm");
  IdBuffer out;
  out.width = width;
  out.height = height;
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  out.ids.assign(pixels, -1);
  std::vector<float> invDepth(pixels, 0.0F);

  // The frustum's side planes through the eye (normals pointing inside) and the near plane.
  const Vec3 planes[4] = {add(v.r, scale(v.f, v.tanH)), add(scale(v.r, -1), scale(v.f, v.tanH)),
                          add(v.u, scale(v.f, v.tanV)), add(scale(v.u, -1), scale(v.f, v.tanV))};
  std::vector<std::pair<double, std::uint32_t>> visible;
  visible.reserve(grid_->cells.size() / 4 + 1);
  const double far2 = farMm * farMm;
  for (std::uint32_t i = 0; i < grid_->cells.size(); ++i) {
    const Grid::Cell& c = grid_->cells[i];
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = std::max({c.lo[a] - v.eye[a], 0.0, v.eye[a] - c.hi[a]});
      d2 += d * d;
    }
    if (d2 > far2) continue;
    auto farthestAlong = [&](const Vec3& n) {
      double s = 0;
      for (int a = 0; a < 3; ++a) s += n[a] * ((n[a] >= 0 ? c.hi[a] : c.lo[a]) - v.eye[a]);
      return s;
    };
    if (farthestAlong(v.f) < kNearMm) continue;
    bool out4 = false;
    for (const Vec3& p : planes)
      if (farthestAlong(p) < 0) {
        out4 = true;
        break;
      }
    if (!out4) visible.emplace_back(d2, i);
  }
  std::sort(visible.begin(), visible.end());

  OcclusionTiles tiles(width, height, invDepth);
  Rasteriser raster(v, farMm, invDepth, out.ids, tiles);
  for (const auto& [d2, ci] : visible) {
    const Grid::Cell& c = grid_->cells[ci];
    if (occluded(v, c.lo, c.hi, tiles)) continue;
    for (std::uint32_t k = c.begin; k < c.end; ++k) {
      const std::int32_t t = grid_->order[k];
      const std::array<float, 9>& corner = grid_->corners[k];
      CamPoint p[3];
      int behind = 0, beyond = 0, left = 0, right = 0, below = 0, above = 0;
      for (int j = 0; j < 3; ++j) {
        const Vec3 d{corner[static_cast<std::size_t>(3 * j)] - v.eye[0],
                     corner[static_cast<std::size_t>(3 * j + 1)] - v.eye[1],
                     corner[static_cast<std::size_t>(3 * j + 2)] - v.eye[2]};
        p[j] = {dot(d, v.r), dot(d, v.u), dot(d, v.f)};
        behind += p[j].z < kNearMm;
        beyond += p[j].z > farMm;
        left += p[j].x < -p[j].z * v.tanH;
        right += p[j].x > p[j].z * v.tanH;
        below += p[j].y < -p[j].z * v.tanV;
        above += p[j].y > p[j].z * v.tanV;
      }
      if (behind == 3 || beyond == 3 || left == 3 || right == 3 || below == 3 || above == 3)
        continue;
      if (behind == 0)
        raster.triangle(p[0], p[1], p[2], t);
      else
        drawClipped(raster, p, t);
    }
  }
  out.depthMm.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i)
    out.depthMm[i] = out.ids[i] >= 0 ? 1.0F / invDepth[i] : std::numeric_limits<float>::infinity();
  return out;
}

std::vector<std::int32_t> VisibilityRenderer::visibleTriangles(const CameraPose& camera, int width,
                                                               int height,
                                                               const ViewCriteria& criteria) const {
  if (!(criteria.maxAngleDeg >= 0 && criteria.maxAngleDeg <= 90))
    throw Error("the largest viewing angle must be 0 to 90 degrees");
  if (!(criteria.maxDistanceMm > kNearMm)) throw Error("the viewing distance must be above 0.1 mm");
  const IdBuffer buffer = render(camera, width, height, criteria.maxDistanceMm);
  const View v = makeView(camera, width, height);
  std::vector<std::int32_t> ids;
  ids.reserve(buffer.ids.size() / 4);
  const double max2 = criteria.maxDistanceMm * criteria.maxDistanceMm;
  for (int y = 0; y < height; ++y) {
    const double sy = (1 - 2 * (y + 0.5) / height) * v.tanV;
    std::int32_t last = -1;
    for (int x = 0; x < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(x);
      // Neighbouring pixels mostly show one triangle: taken once per run.
      if (buffer.ids[i] < 0 || buffer.ids[i] == last) continue;
      const double sx = (2 * (x + 0.5) / width - 1) * v.tanH;
      const double z = buffer.depthMm[i];
      if (z * z * (1 + sx * sx + sy * sy) <= max2) {
        ids.push_back(buffer.ids[i]);
        last = buffer.ids[i];
      }
    }
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  // Facing: the angle between the normal (either side) and the direction from the triangle's
  // centroid to the camera.
  const double cosMax = std::cos(criteria.maxAngleDeg * kPi / 180);
  const WallMesh& w = *wall_;
  std::vector<std::int32_t> seen;
  seen.reserve(ids.size());
  for (const std::int32_t t : ids) {
    const Vec3 toEye = sub(v.eye, w.centroids[static_cast<std::size_t>(t)]);
    const double len = norm(toEye);
    if (len > 0 && std::abs(dot(w.normals[static_cast<std::size_t>(t)], toEye)) >= cosMax * len)
      seen.push_back(t);
  }
  return seen;
}

}  // namespace viren::coverage
