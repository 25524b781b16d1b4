// The slice views' key images of a finding (MainWindow.h, registerSliceKeyImages): rendered
// from the shared viewer state for a plane through the finding's point, not grabbed from the
// widgets, so they exist whatever the layout shows and whatever slice the views are on.
#include <QPainter>

#include "MainWindow.h"
#include "viren/core/Volume.h"
#include "viren/ui/SliceRenderer.h"
#include "viren/ui/SliceViewerModel.h"

namespace viren {

namespace {

/// The slice of orientation `o` through `pointMm`, the whole volume fitted into `size`, with
/// the label maps and world overlays, and a ring in the orientation's colour on the point.
QImage sliceThrough(const SliceViewerModel& viewer, SliceOrientation o, const Vec3& pointMm,
                    QSize size) {
  const std::shared_ptr<const Volume> volume = viewer.volume();
  if (!volume || size.isEmpty()) return {};
  SliceFrame f = SliceRenderer::frame(viewer, o, SliceCamera{}, size);
  f.slice = dot(pointMm, f.normal);
  QImage image =
      SliceRenderer::renderSlice(*volume, f, viewer.windowLevel(), viewer.linearInterpolation());
  SliceRenderer::blendOverlays(image, *volume, f, viewer.overlays());
  QPainter p(&image);
  p.setRenderHint(QPainter::Antialiasing);
  const double halfSlab = 0.5 * SliceRenderer::sliceStep(*volume, o);
  for (const WorldOverlay& ov : viewer.overlays().world)
    SliceRenderer::drawWorldOverlay(p, f, ov, halfSlab);
  const QPointF at = f.worldToScreen(pointMm);
  p.setPen(QPen(SliceRenderer::orientationColor(o), 2));
  p.setBrush(Qt::NoBrush);
  p.drawEllipse(at, 9, 9);
  return image;
}

}  // namespace

void registerSliceKeyImages(KeyImageSourceRegistry& registry, SliceViewerModel& viewer) {
  const char* views[3] = {"axial", "coronal", "sagittal"};
  for (int o = 0; o < 3; ++o) {
    const auto orientation = static_cast<SliceOrientation>(o);
    SliceViewerModel* model = &viewer;
    registry.add("workstation", std::make_unique<KeyImageSource>(KeyImageSource{
                                    views[o], orientationName(orientation), 10 * (o + 1),
                                    [model, orientation](const Vec3& pointMm, QSize size) {
                                      return sliceThrough(*model, orientation, pointMm, size);
                                    }}));
  }
}

}  // namespace viren
