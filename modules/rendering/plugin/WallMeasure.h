#pragma once
/// \file WallMeasure.h
/// Measuring on the lumen wall in 3D (issue 13): the wall point under a pixel of the endoscopic
/// view (the first opaque sample along the view ray in volume mode, the surface pick in surface
/// mode), and the 3D actors that draw the study's measurements (rulers between wall points, and
/// every other measurement kind) in the endoscopic view and the overview. The measurements are
/// the study's MeasurementItems, so a ruler placed in 3D is also listed in the Measurements pane
/// and drawn in the slice views, and one placed in a slice shows in 3D.

#include <QObject>
#include <functional>
#include <optional>
#include <vector>

#include <vtkSmartPointer.h>

#include "viren/core/Vec3.h"

class vtkActor;
class vtkPolyData;
class vtkRenderer;

namespace viren {

class Study;
class Volume;

/// The first point along origin + t dir (t from 0 to maxMm, `dir` need not be unit) where the
/// trilinearly interpolated value is opaque, `opacity(value) >= 0.5`, as the ray caster's
/// transfer function makes the wall: marched at `stepMm`, then refined by bisection between the
/// last transparent and the first opaque sample to 1e-3 mm. nullopt when the ray leaves the grid
/// or reaches maxMm without meeting the wall (or starts inside it: the camera is in the wall).
std::optional<Vec3> firstOpaquePoint(const Volume& volume,
                                     const std::function<double(double)>& opacity,
                                     const Vec3& origin, const Vec3& dir, double stepMm,
                                     double maxMm);

/// The study's visible measurements as VTK lines and points (world mm, each in its colour),
/// plus a pending first wall point; kept up to date from the study's signals and added to each
/// renderer given. `changed` asks the owner for a new frame.
class MeasurementActors : public QObject {
  Q_OBJECT
 public:
  MeasurementActors(Study& study, std::vector<vtkRenderer*> renderers, QObject* parent = nullptr);
  ~MeasurementActors() override;
  /// The first end of a ruler being placed in 3D (nullopt: none).
  void setPending(const std::optional<Vec3>& p);
  const std::optional<Vec3>& pending() const { return pending_; }
  /// The lines and points drawn (tests read their bounds).
  vtkPolyData* data() const;
  void rebuild();

 signals:
  void changed();

 protected:
  /// Installed on a view that places rulers: Esc drops the pending point (taking the key from
  /// the workstation's Esc shortcut only while there is one).
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  Study& study_;
  std::optional<Vec3> pending_;
  vtkSmartPointer<vtkPolyData> data_;
  std::vector<vtkSmartPointer<vtkActor>> actors_;
};

}  // namespace viren
