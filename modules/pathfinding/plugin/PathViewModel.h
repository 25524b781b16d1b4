#pragma once
/// \file PathViewModel.h
/// What the centerline presenter (PathPresenter) needs of the workstation's views, and nothing
/// of QtWidgets: the crosshair, markers drawn over the slice views, and the slot that runs a
/// background job. The workstation's implementation (SliceViewerPathModel) forwards to the
/// SliceViewerModel and UiContext::runJob; a test gives a fake one and runs the presenter
/// without a display (as ITK-SNAP's presenter models sit between its logic and its widgets).

#include <QColor>
#include <QString>
#include <vector>

#include "viren/core/ImageGeometry.h"

namespace viren {

class BackgroundJob;

/// A point set or polyline in world LPS mm drawn over the slice views (what the slice viewer's
/// WorldOverlay draws; the same fields).
struct PathMarker {
  QString id;                ///< setting a marker with the same id replaces it
  std::vector<Vec3> points;  ///< world LPS mm
  bool polyline = false;     ///< false: a dot at each point; true: a line through them
  QColor color;
  double pointSize = 3;  ///< dot diameter in screen pixels
  double lineWidth = 2;  ///< line width in screen pixels
  double fadeMm = 0;     ///< distance from the slice up to which faded parts show
  QString label;         ///< text beside the first point ("S", "T"), may be empty
};

class PathViewModel {
 public:
  virtual ~PathViewModel() = default;
  /// The slice views' crosshair (world LPS mm).
  virtual Vec3 crosshair() const = 0;
  virtual void setMarker(PathMarker marker) = 0;
  /// Removes marker `id` (nothing happens when there is none).
  virtual void removeMarker(const QString& id) = 0;
  /// Starts `job` and takes ownership; may refuse it (BackgroundJob::refuse) when other work
  /// runs.
  virtual void runJob(BackgroundJob* job) = 0;
};

}  // namespace viren
