#include "viren/ui/SliceRenderer.h"

#include "viren/ui/PatientOverlay.h"

#include <QFont>
#include <QPainter>
#include <algorithm>
#include <cmath>

#include "viren/core/LabelMap.h"
#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"
#include "viren/ui/SliceViewerModel.h"

namespace viren {

QString orientationName(SliceOrientation o) {
  switch (o) {
    case SliceOrientation::Axial:
      return QStringLiteral("Axial");
    case SliceOrientation::Coronal:
      return QStringLiteral("Coronal");
    case SliceOrientation::Sagittal:
      return QStringLiteral("Sagittal");
  }
  return {};
}

// One colour per orientation, used both for a view's own caption and for the crosshair line
// that marks that view's plane in the other two views, so the user can tell which is which.
QColor SliceRenderer::orientationColor(SliceOrientation o) {
  switch (o) {
    case SliceOrientation::Axial:
      return QColor(240, 80, 80);
    case SliceOrientation::Coronal:
      return QColor(80, 200, 80);
    case SliceOrientation::Sagittal:
      return QColor(230, 210, 60);
  }
  return Qt::white;
}

// Screen pixels to world LPS mm: (u, v) are the in-plane coordinates along `right` and
// `down`, measured from the view centre; `slice` is the plane's offset along `normal`.
Vec3 SliceFrame::screenToWorld(const QPointF& p) const {
  const double u = centerU + (p.x() - size.width() / 2.0) / pixelsPerMm;
  const double v = centerV + (p.y() - size.height() / 2.0) / pixelsPerMm;
  Vec3 w;
  for (int a = 0; a < 3; ++a) w[a] = u * right[a] + v * down[a] + slice * normal[a];
  return w;
}

// The inverse projection; the component along `normal` is dropped (orthogonal projection
// onto the slice plane), which is what overlays slightly off the plane rely on.
QPointF SliceFrame::worldToScreen(const Vec3& w) const {
  return {size.width() / 2.0 + (dot(w, right) - centerU) * pixelsPerMm,
          size.height() / 2.0 + (dot(w, down) - centerV) * pixelsPerMm};
}

// Fixed world axes, not the volume's axes: the views are patient-aligned (radiological
// convention), so an oblique acquisition is resampled rather than shown in its own tilt.
void SliceRenderer::basis(SliceOrientation o, Vec3& right, Vec3& down, Vec3& normal) {
  switch (o) {
    case SliceOrientation::Axial:  // looking from the feet: L on screen right, P at the bottom
      right = {1, 0, 0};
      down = {0, 1, 0};
      normal = {0, 0, 1};
      break;
    case SliceOrientation::Coronal:  // looking from the front: L right, I at the bottom
      right = {1, 0, 0};
      down = {0, 0, -1};
      normal = {0, 1, 0};
      break;
    case SliceOrientation::Sagittal:  // looking from the left: P right, I at the bottom
      right = {0, 1, 0};
      down = {0, 0, -1};
      normal = {1, 0, 0};
      break;
  }
}

// Fits the volume's projected bounding box (all eight world corners, so oblique volumes fit
// too) into the view, then applies the camera's zoom factor and pan (both in mm).
SliceFrame SliceRenderer::frame(const SliceViewerModel& m, SliceOrientation o,
                                const SliceCamera& cam, QSize size) {
  SliceFrame f;
  basis(o, f.right, f.down, f.normal);
  f.size = size;
  // The slice shown always passes through the crosshair: that is what links the three views.
  f.slice = dot(m.crosshair(), f.normal);
  if (!m.volume()) return f;
  const ImageGeometry& g = m.volume()->geometry();
  double loU = 1e300, hiU = -1e300, loV = 1e300, hiV = -1e300;
  for (const Vec3& c : g.worldCorners()) {
    loU = std::min(loU, dot(c, f.right));
    hiU = std::max(hiU, dot(c, f.right));
    loV = std::min(loV, dot(c, f.down));
    hiV = std::max(hiV, dot(c, f.down));
  }
  // Add half a voxel on each side so edge voxels are fully shown.
  const double margin = 0.5 * std::max({g.spacing[0], g.spacing[1], g.spacing[2]});
  const double extU = hiU - loU + 2 * margin, extV = hiV - loV + 2 * margin;
  const double fit = std::min(size.width() / extU, size.height() / extV);
  // Floor against a zero-sized widget, which would make every later division infinite.
  f.pixelsPerMm = std::max(1e-6, fit * cam.zoomFactor);
  f.centerU = (loU + hiU) / 2 + cam.panU;
  f.centerV = (loV + hiV) / 2 + cam.panV;
  return f;
}

// Resamples the volume on the view's pixel grid. Because world-to-index is affine, the
// continuous index of each pixel is an incremental sum (i0 + x*dx + y*dy) instead of a full
// matrix product per pixel.
QImage SliceRenderer::renderSlice(const Volume& v, const SliceFrame& f, const WindowLevel& wl,
                                  bool linear) {
  const int W = f.size.width(), H = f.size.height();
  QImage img(std::max(W, 1), std::max(H, 1), QImage::Format_RGB32);
  img.fill(Qt::black);
  if (W <= 0 || H <= 0 || !v.data()) return img;
  const ImageGeometry& g = v.geometry();
  // Continuous index of the centre of pixel (0,0) and its increments along screen x and y.
  const Vec3 i0 = g.worldToIndex(f.screenToWorld({0.5, 0.5}));
  const Vec3 ix = g.worldToIndex(f.screenToWorld({1.5, 0.5}));
  const Vec3 iy = g.worldToIndex(f.screenToWorld({0.5, 1.5}));
  const Vec3 dx{ix[0] - i0[0], ix[1] - i0[1], ix[2] - i0[2]};
  const Vec3 dy{iy[0] - i0[0], iy[1] - i0[1], iy[2] - i0[2]};
  // Window/level in the volume's units (HU for CT): values below level - window/2 are black,
  // above level + window/2 white.
  const double lo = wl.level - wl.window / 2, scale = 255.0 / wl.window;
  for (int y = 0; y < H; ++y) {
    auto* line = reinterpret_cast<QRgb*>(img.scanLine(y));
    Vec3 idx{i0[0] + y * dy[0], i0[1] + y * dy[1], i0[2] + y * dy[2]};
    for (int x = 0; x < W; ++x, idx[0] += dx[0], idx[1] += dx[1], idx[2] += dx[2]) {
      // Pixels outside the volume stay black (the image was filled with black above).
      if (!g.containsContinuous(idx)) continue;
      const double val = linear ? v.sampleLinear(idx, 0) : v.sampleNearest(idx, 0);
      const int grey = static_cast<int>(std::clamp((val - lo) * scale, 0.0, 255.0));
      line[x] = qRgb(grey, grey, grey);
    }
  }
  return img;
}

// Label maps and the threshold preview, blended over the grey image. Each label map has its
// own geometry (it need not share the volume's grid), so each gets its own incremental index
// walk and a 256-entry colour table built once per frame rather than per pixel.
void SliceRenderer::blendOverlays(QImage& img, const Volume& v, const SliceFrame& f,
                                  const SliceOverlays& ov) {
  if (ov.labelMaps.empty() && !ov.thresholdPreview) return;
  const int W = img.width(), H = img.height();
  struct MapState {
    const LabelMapItem* item;
    Vec3 i0, dx, dy;
    std::array<QRgb, 256> lut;
    std::array<bool, 256> shown;
  };
  std::vector<MapState> maps;
  for (const auto& lm : ov.labelMaps) {
    const ImageGeometry& g = lm->volume()->geometry();
    MapState m{lm.get(), g.worldToIndex(f.screenToWorld({0.5, 0.5})), {}, {}, {}, {}};
    const Vec3 ix = g.worldToIndex(f.screenToWorld({1.5, 0.5}));
    const Vec3 iy = g.worldToIndex(f.screenToWorld({0.5, 1.5}));
    for (int a = 0; a < 3; ++a) {
      m.dx[a] = ix[a] - m.i0[a];
      m.dy[a] = iy[a] - m.i0[a];
    }
    m.shown.fill(false);
    for (int val = 1; val < 256; ++val) {
      const Label* l = lm->label(static_cast<std::uint8_t>(val));
      // A value the map has no label for is still drawn: hiding it would hide painted voxels.
      m.shown[val] = !l || l->visible;
      // Unnamed values get a colour from a fixed palette; hue steps of 47 degrees keep
      // neighbouring values well apart.
      const QColor c = l ? QColor(l->color[0], l->color[1], l->color[2])
                         : QColor::fromHsv((val * 47) % 360, 200, 230);
      m.lut[val] = c.rgb();
    }
    maps.push_back(m);
  }
  const ImageGeometry& g = v.geometry();
  const Vec3 v0 = g.worldToIndex(f.screenToWorld({0.5, 0.5}));
  const Vec3 vx = g.worldToIndex(f.screenToWorld({1.5, 0.5}));
  const Vec3 vy = g.worldToIndex(f.screenToWorld({0.5, 1.5}));
  const QRgb tc = thresholdColor().rgb();
  auto blend = [](QRgb base, QRgb over, double a) {
    return qRgb(static_cast<int>(qRed(base) * (1 - a) + qRed(over) * a),
                static_cast<int>(qGreen(base) * (1 - a) + qGreen(over) * a),
                static_cast<int>(qBlue(base) * (1 - a) + qBlue(over) * a));
  };
  for (int y = 0; y < H; ++y) {
    auto* line = reinterpret_cast<QRgb*>(img.scanLine(y));
    for (int x = 0; x < W; ++x) {
      if (ov.thresholdPreview) {
        const Vec3 idx{v0[0] + x * (vx[0] - v0[0]) + y * (vy[0] - v0[0]),
                       v0[1] + x * (vx[1] - v0[1]) + y * (vy[1] - v0[1]),
                       v0[2] + x * (vx[2] - v0[2]) + y * (vy[2] - v0[2])};
        if (g.containsContinuous(idx)) {
          const double val = v.sampleNearest(idx, 0);
          // The preview shows which voxels a threshold segmentation would take (inclusive bounds,
          // as the segmentation uses them), nearest-neighbour so it matches voxel by voxel.
          if (val >= ov.lower && val <= ov.upper) line[x] = blend(line[x], tc, 0.45);
        }
      }
      for (const MapState& m : maps) {
        const Vec3 idx{m.i0[0] + x * m.dx[0] + y * m.dy[0], m.i0[1] + x * m.dx[1] + y * m.dy[1],
                       m.i0[2] + x * m.dx[2] + y * m.dy[2]};
        const ImageGeometry& lg = m.item->volume()->geometry();
        if (!lg.containsContinuous(idx)) continue;
        // Nearest, never linear: interpolating label values would invent labels between two others.
        const std::uint8_t val = static_cast<std::uint8_t>(m.item->volume()->sampleNearest(idx, 0));
        if (val && m.shown[val]) line[x] = blend(line[x], m.lut[val], m.item->opacity());
      }
    }
  }
}

// The world distance between two slices of this view: the spacing of the volume axis most
// parallel to the view's normal, shortened by the cosine for a tilted volume. The floor keeps
// the step non-zero for an axis that is (nearly) in-plane.
double SliceRenderer::sliceStep(const Volume& v, SliceOrientation o) {
  Vec3 r, d, n;
  basis(o, r, d, n);
  const ImageGeometry& g = v.geometry();
  int best = 0;
  double bestDot = -1;
  for (int c = 0; c < 3; ++c) {
    const double a = std::abs(dot(g.axisDirection(c), n));
    if (a > bestDot) {
      bestDot = a;
      best = c;
    }
  }
  return g.spacing[best] * std::max(bestDot, 1e-3);
}

// "Slice k of n" for the caption (1-based), counted along the volume axis closest to the
// view's normal, clamped so a crosshair just outside the volume reads as the edge slice.
std::pair<int, int> SliceRenderer::sliceNumber(const Volume& v, SliceOrientation o,
                                               const Vec3& world) {
  Vec3 r, d, n;
  basis(o, r, d, n);
  const ImageGeometry& g = v.geometry();
  int axis = 0;
  double bestDot = -1;
  for (int c = 0; c < 3; ++c) {
    const double a = std::abs(dot(g.axisDirection(c), n));
    if (a > bestDot) {
      bestDot = a;
      axis = c;
    }
  }
  const Vec3 idx = g.worldToIndex(world);
  const int count = static_cast<int>(g.dimensions[axis]);
  const int k = std::clamp(static_cast<int>(std::lround(idx[axis])), 0, count - 1);
  return {k + 1, count};
}

// Draws a module's world-space overlay (a path, markers) on a slice: what lies within the slab
// of +-halfSlabMm around the plane is drawn in full, what lies within fadeMm is drawn faded,
// so a 3D path can be followed across slices without cluttering distant ones.
void SliceRenderer::drawWorldOverlay(QPainter& p, const SliceFrame& f, const WorldOverlay& ov,
                                     double halfSlabMm) {
  if (ov.points.empty()) return;
  const double fade = std::max(ov.fadeMm, halfSlabMm);
  QColor faded = ov.color;
  faded.setAlphaF(0.35 * ov.color.alphaF());
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  // Signed distance in mm from the slice plane.
  auto distance = [&](const Vec3& w) { return dot(w, f.normal) - f.slice; };
  if (ov.polyline && ov.points.size() > 1) {
    const QPen fullPen(ov.color, ov.lineWidth, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin);
    const QPen fadedPen(faded, std::max(1.0, 0.6 * ov.lineWidth), Qt::SolidLine, Qt::RoundCap);
    for (std::size_t i = 0; i + 1 < ov.points.size(); ++i) {
      const Vec3 &a = ov.points[i], &b = ov.points[i + 1];
      const double da = distance(a), db = distance(b);
      // Parameter interval of the segment inside the slab |d| <= halfSlabMm.
      double t0 = 0, t1 = 1;
      // A segment parallel to the plane is either wholly inside the slab or wholly outside
      // (t0 > t1 marks an empty interval); this also avoids dividing by zero below.
      if (da == db) {
        if (std::abs(da) > halfSlabMm) {
          t0 = 1;
          t1 = 0;
        }
      } else {
        double lo = (-halfSlabMm - da) / (db - da), hi = (halfSlabMm - da) / (db - da);
        if (lo > hi) std::swap(lo, hi);
        t0 = std::max(0.0, lo);
        t1 = std::min(1.0, hi);
      }
      const QPointF sa = f.worldToScreen(a), sb = f.worldToScreen(b);
      if (t0 > 0 || t1 < 1) {  // part of the segment lies outside the slab
        // A segment that passes through the plane between two far-away points is still drawn
        // faded, otherwise a steep path would show gaps where it pierces the slice.
        const bool crosses = (da > 0) != (db > 0);
        if (std::min(std::abs(da), std::abs(db)) <= fade || crosses) {
          p.setPen(fadedPen);
          p.drawLine(sa, sb);
        }
      }
      if (t0 <= t1) {
        p.setPen(fullPen);
        p.drawLine(sa + (sb - sa) * t0, sa + (sb - sa) * t1);
      }
    }
  } else {
    const double r = ov.pointSize / 2;
    p.setPen(Qt::NoPen);
    for (const Vec3& w : ov.points) {
      const double d = std::abs(distance(w));
      if (d > fade) continue;
      p.setBrush(d <= halfSlabMm ? ov.color : faded);
      p.drawEllipse(f.worldToScreen(w), r, r);
    }
  }
  if (!ov.label.isEmpty() && std::abs(distance(ov.points.front())) <= fade) {
    QFont font = p.font();
    font.setPixelSize(13);
    font.setBold(true);
    p.setFont(font);
    p.setPen(std::abs(distance(ov.points.front())) <= halfSlabMm ? ov.color : faded);
    p.drawText(f.worldToScreen(ov.points.front()) + QPointF(ov.pointSize / 2 + 3, -3), ov.label);
  }
  p.restore();
}

// Vector overlays painted over the rendered image: crosshair, seeds, module overlays,
// orientation letters and the caption text.
void SliceRenderer::drawOverlays(QPainter& p, const SliceFrame& f, const SliceViewerModel& m,
                                 SliceOrientation o) {
  if (!m.volume()) return;
  const QPointF c = f.worldToScreen(m.crosshair());
  const int W = f.size.width(), H = f.size.height();
  // The crosshair lines leave a gap of 8 px around the centre, so the voxel under the
  // crosshair stays visible.
  const double gap = 8;
  p.setRenderHint(QPainter::Antialiasing, false);
  // The vertical line is the plane whose normal is `right`, the horizontal one the plane whose
  // normal is `down`: colour them like the views that show those planes.
  auto colorOfNormal = [](const Vec3& n) {
    if (std::abs(n[2]) > 0.5) return orientationColor(SliceOrientation::Axial);
    if (std::abs(n[1]) > 0.5) return orientationColor(SliceOrientation::Coronal);
    return orientationColor(SliceOrientation::Sagittal);
  };
  p.setPen(QPen(colorOfNormal(f.right), 1));
  p.drawLine(QPointF(c.x(), 0), QPointF(c.x(), c.y() - gap));
  p.drawLine(QPointF(c.x(), c.y() + gap), QPointF(c.x(), H));
  p.setPen(QPen(colorOfNormal(f.down), 1));
  p.drawLine(QPointF(0, c.y()), QPointF(c.x() - gap, c.y()));
  p.drawLine(QPointF(c.x() + gap, c.y()), QPointF(W, c.y()));

  // Seeds: a filled marker on the slice that holds them, a ring within three slices of it.
  const double halfStep = 0.5 * sliceStep(*m.volume(), o);
  for (const Vec3& sd : m.overlays().seeds) {
    const double dn = std::abs(dot(sd, f.normal) - f.slice);
    if (dn > 6 * halfStep) continue;
    const QPointF sp = f.worldToScreen(sd);
    p.setRenderHint(QPainter::Antialiasing, true);
    p.setPen(QPen(QColor(255, 60, 200), 2));
    p.setBrush(dn <= halfStep ? QBrush(QColor(255, 60, 200)) : Qt::NoBrush);
    p.drawEllipse(sp, 4.5, 4.5);
    p.setBrush(Qt::NoBrush);
    p.setRenderHint(QPainter::Antialiasing, false);
  }

  // Modules' world overlays: full inside the slab of half a slice step, faded up to fadeMm.
  for (const WorldOverlay& ov : m.overlays().world) drawWorldOverlay(p, f, ov, halfStep);

  // Orientation labels at the edge midpoints.
  // LPS: the positive end of world x, y, z is Left, Posterior, Superior; the label of a screen
  // edge is the world direction (dominant axis) that points towards it.
  static const char* posLabel[3] = {"L", "P", "S"};
  static const char* negLabel[3] = {"R", "A", "I"};
  auto label = [&](const Vec3& dir, bool positive) {
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(dir[a]) > std::abs(dir[axis])) axis = a;
    const bool pos = (dir[axis] > 0) == positive;
    return QString::fromLatin1(pos ? posLabel[axis] : negLabel[axis]);
  };
  QFont font = p.font();
  font.setPixelSize(14);
  font.setBold(true);
  p.setFont(font);
  p.setPen(QColor(255, 220, 120));
  const QFontMetrics fm(font);
  p.drawText(QPointF(6, H / 2.0 + fm.ascent() / 2.0), label(f.right, false));
  const QString rightText = label(f.right, true);
  p.drawText(QPointF(W - 6 - fm.horizontalAdvance(rightText), H / 2.0 + fm.ascent() / 2.0),
             rightText);
  const QString topText = label(f.down, false);
  p.drawText(QPointF(W / 2.0 - fm.horizontalAdvance(topText) / 2.0, fm.ascent() + 4), topText);
  const QString bottomText = label(f.down, true);
  p.drawText(QPointF(W / 2.0 - fm.horizontalAdvance(bottomText) / 2.0, H - 6), bottomText);

  // Slice and window text.
  font.setBold(false);
  font.setPixelSize(12);
  p.setFont(font);
  const QFontMetrics fm2(font);
  const auto [k, count] = sliceNumber(*m.volume(), o, m.crosshair());
  // Slice and window text in the bottom-left corner, clear of the orientation labels.
  p.setPen(orientationColor(o));
  p.drawText(QPointF(6, H - 8 - fm2.height()), QString("%1  %2/%3  %4 mm")
                                                   .arg(orientationName(o))
                                                   .arg(k)
                                                   .arg(count)
                                                   .arg(f.slice, 0, 'f', 1));
  p.setPen(QColor(200, 200, 200));
  const WindowLevel& wl = m.windowLevel();
  p.drawText(QPointF(6, H - 6),
             QString("W %1  L %2").arg(wl.window, 0, 'f', 0).arg(wl.level, 0, 'f', 0));
  // Whose images these are, in the top corners (hidden when the display is anonymized).
  // Drawn last so the patient text sits above every overlay.
  drawCornerText(p, f.size, patientCornerText(m.volume()->metadata(), m.anonymized()));
}

}  // namespace viren
