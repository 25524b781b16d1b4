#pragma once
/// \file SliceRenderer.h
/// Draws an axial, coronal or sagittal slice through a volume in world coordinates, apart from
/// any widget (so tests render it offscreen). Radiological convention: the patient's right is on
/// the screen's left; anterior is up in axial views; superior is up in coronal and sagittal
/// views; anterior is left in sagittal views.

#include <QImage>
#include <QPointF>
#include <QSize>
#include <QString>

#include "viren/core/ImageGeometry.h"
#include "viren/ui/WindowLevel.h"

class QPainter;

namespace viren {

class Volume;
class SliceViewerModel;

enum class SliceOrientation { Axial = 0, Coronal = 1, Sagittal = 2 };
QString orientationName(SliceOrientation o);

/// Per-view camera: zoom relative to "fit the volume" and pan in mm.
struct SliceCamera {
  double zoomFactor = 1.0;    ///< 1 = the volume fits the view
  double panU = 0, panV = 0;  ///< offset of the view centre from the volume centre (mm)
};

/// The complete mapping between view pixels and world LPS mm for one view.
struct SliceFrame {
  Vec3 right, down, normal;  ///< world directions of screen +x, screen +y, and the plane normal
  double centerU = 0, centerV = 0;  ///< plane coordinates (mm) of the view centre
  double slice = 0;                 ///< plane coordinate along `normal` (mm)
  double pixelsPerMm = 1;
  QSize size;

  Vec3 screenToWorld(const QPointF& p) const;
  QPointF worldToScreen(const Vec3& w) const;
};

class SliceRenderer {
 public:
  /// Screen axes of an orientation, in world LPS.
  static void basis(SliceOrientation o, Vec3& right, Vec3& down, Vec3& normal);
  /// Frame for a view of `size` pixels showing the model's volume at its crosshair.
  static SliceFrame frame(const SliceViewerModel& m, SliceOrientation o, const SliceCamera& cam,
                          QSize size);
  /// Grey-level image of the slice (black outside the volume).
  static QImage renderSlice(const Volume& v, const SliceFrame& f, const WindowLevel& wl,
                            bool linear);
  /// Blends label maps and the threshold preview over `img` (rendered for frame `f`).
  static void blendOverlays(QImage& img, const Volume& v, const SliceFrame& f,
                            const struct SliceOverlays& overlays);
  /// Colour of the live threshold overlay.
  static QColor thresholdColor() { return QColor(60, 200, 255); }
  /// Crosshair, seed markers, the model's world overlays, orientation labels and slice/window
  /// text.
  static void drawOverlays(QPainter& p, const SliceFrame& f, const SliceViewerModel& m,
                           SliceOrientation o);
  /// One world overlay projected onto the plane of `f`: full within `halfSlabMm` of it, faded
  /// up to the overlay's fadeMm (see WorldOverlay).
  static void drawWorldOverlay(QPainter& p, const SliceFrame& f, const struct WorldOverlay& ov,
                               double halfSlabMm);
  /// Step (mm) between slices along the view normal: the spacing of the grid axis closest to it.
  static double sliceStep(const Volume& v, SliceOrientation o);
  /// Slice number (1-based) and count along the grid axis closest to the view normal.
  static std::pair<int, int> sliceNumber(const Volume& v, SliceOrientation o, const Vec3& world);
  /// Colour of each orientation's crosshair line (Slicer's: axial red, coronal green, sagittal
  /// yellow).
  static QColor orientationColor(SliceOrientation o);
};

}  // namespace viren
