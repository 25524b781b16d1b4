#include "SliceViewerPathModel.h"

#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

Vec3 SliceViewerPathModel::crosshair() const { return ui_.viewer.crosshair(); }

void SliceViewerPathModel::setMarker(PathMarker m) {
  WorldOverlay o;
  o.id = m.id;
  o.points = std::move(m.points);
  o.polyline = m.polyline;
  o.color = m.color;
  o.pointSize = m.pointSize;
  o.lineWidth = m.lineWidth;
  o.fadeMm = m.fadeMm;
  o.label = m.label;
  ui_.viewer.setWorldOverlay(std::move(o));
}

void SliceViewerPathModel::removeMarker(const QString& id) { ui_.viewer.removeWorldOverlay(id); }

void SliceViewerPathModel::runJob(BackgroundJob* job) { ui_.runJob(job); }

}  // namespace viren
