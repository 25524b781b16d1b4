#include "MeasurementOverlays.h"

#include "MeasurementPresenter.h"
#include "viren/ui/SliceViewerModel.h"

namespace viren {

QString MeasurementOverlays::idPrefix() { return QStringLiteral("measurement."); }

MeasurementOverlays::MeasurementOverlays(MeasurementPresenter& presenter, SliceViewerModel& viewer,
                                         QObject* parent)
    : QObject(parent), presenter_(presenter), viewer_(viewer) {
  connect(&presenter_, &MeasurementPresenter::changed, this, &MeasurementOverlays::refresh);
  connect(&presenter_, &MeasurementPresenter::previewChanged, this, &MeasurementOverlays::refresh);
  // A new volume resets nothing here, but closing a study clears the viewer's overlays.
  connect(&viewer_, &SliceViewerModel::volumeChanged, this, &MeasurementOverlays::refresh);
  refresh();
}

void MeasurementOverlays::refresh() {
  QStringList ids;
  for (const DrawnMeasurement& d : presenter_.drawn()) {
    // The placement in progress is drawn by the tool (with its rubber band) in its own view;
    // its points already placed show in the other views.
    const QString base = idPrefix() + (d.id ? QString::number(d.id) : QStringLiteral("new"));
    const QColor color(d.data.color[0], d.data.color[1], d.data.color[2]);
    const auto& pts = d.data.pointsMm;
    if (pts.empty()) continue;
    std::vector<Vec3> line;
    switch (d.data.kind) {
      case MeasurementKind::Point:
        break;
      case MeasurementKind::Ellipse: {
        const EllipseGeometry g = ellipseGeometry(pts);
        if (g.valid) line = ellipsePolygon(g, 64);
        if (!line.empty()) line.push_back(line.front());
        break;
      }
      case MeasurementKind::ClosedContour:
        line = pts;
        if (line.size() > 2) line.push_back(line.front());
        break;
      default:
        line = pts;
    }
    if (line.size() > 1) {
      WorldOverlay o;
      o.id = base + ".line";
      o.points = std::move(line);
      o.polyline = true;
      o.color = color;
      o.lineWidth = d.selected ? 2.5 : 1.5;
      viewer_.setWorldOverlay(std::move(o));
      ids << base + ".line";
    }
    // Handles with the value beside the one the label belongs to: a ruler's or curve's last
    // point, an angle's vertex, an ROI's first point (its area), a point's own.
    WorldOverlay h;
    h.id = base + ".handles";
    h.color = color;
    h.pointSize = d.selected ? 8 : 6;
    std::size_t anchor = 0;
    if (d.data.kind == MeasurementKind::Ruler || d.data.kind == MeasurementKind::Curve)
      anchor = pts.size() - 1;
    else if (d.data.kind == MeasurementKind::Angle && pts.size() > 1)
      anchor = 1;
    h.points.push_back(pts[anchor]);
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (i != anchor) h.points.push_back(pts[i]);
    h.label = d.label;  // empty for a point: it has no value
    viewer_.setWorldOverlay(std::move(h));
    ids << base + ".handles";
  }
  for (const QString& old : ids_)
    if (!ids.contains(old)) viewer_.removeWorldOverlay(old);
  ids_ = ids;
}

}  // namespace viren
