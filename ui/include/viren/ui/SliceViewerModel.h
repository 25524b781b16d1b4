#pragma once
/// \file SliceViewerModel.h
/// State the linked slice views share: the displayed volume, the crosshair (world LPS mm) and
/// window/level. Views observe it; a click in one view moves the crosshair in all.

#include <QColor>
#include <QObject>
#include <QString>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "viren/core/ImageGeometry.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/Registry.h"
#include "viren/ui/WindowLevel.h"

namespace viren {

class Volume;
class SliceTool;
class LabelMapItem;

/// Points or a polyline in world LPS mm that modules draw over the slices (skeletons, paths,
/// markers), projected onto each view's plane. What lies within half a slice step of the plane
/// (the slab the view shows) is drawn at full opacity; what lies farther but within `fadeMm`
/// is drawn at 35 % opacity (polylines thinner); the rest is omitted. A polyline segment that
/// crosses the slab is drawn fully over the part inside it.
struct WorldOverlay {
  QString id;                ///< owner's key: setting an overlay with the same id replaces it
  std::vector<Vec3> points;  ///< world LPS mm
  bool polyline = false;     ///< false: a filled dot at each point; true: a line through them
  QColor color = Qt::yellow;
  double pointSize = 3;  ///< dot diameter in screen pixels (point sets; label offset)
  double lineWidth = 2;  ///< line width in screen pixels (polylines)
  double fadeMm = 0;     ///< distance from the plane (mm) up to which faded parts show
  QString label;         ///< text drawn beside the first point (e.g. "S"), may be empty
};

/// What is drawn over the grey levels: label maps, a live threshold range, seed markers, and
/// modules' world-space point sets and polylines.
struct SliceOverlays {
  std::vector<std::shared_ptr<const LabelMapItem>> labelMaps;
  bool thresholdPreview = false;  ///< colour voxels whose value lies in [lower, upper]
  double lower = 0, upper = 0;
  std::vector<Vec3> seeds;          ///< world mm
  std::vector<WorldOverlay> world;  ///< drawn in order, after the seeds
};

/// An entry of the slice views' right-click menu (a right click without a window/level drag),
/// which a plugin registers under its module name ("Mark finding here"): `trigger` gets the
/// world point clicked (LPS mm, on the view's plane).
struct SliceMenuEntry {
  QString text;
  std::function<void(const Vec3& worldMm)> trigger;
};
using SliceMenuRegistry = Registry<SliceMenuEntry>;

class SliceViewerModel : public QObject {
  Q_OBJECT
 public:
  explicit SliceViewerModel(QObject* parent = nullptr);

  /// Shows `v` (may be null); resets the crosshair to its centre unless `keepView` and the
  /// geometry is the same. Window/level is kept per volume: a volume shown before gets the one
  /// it had; a new one its default, or the current one when `keepView` on the same grid (an
  /// enhanced copy of the volume shown).
  void setVolume(std::shared_ptr<const Volume> v, bool keepView = false);
  const std::shared_ptr<const Volume>& volume() const { return volume_; }

  const Vec3& crosshair() const { return crosshair_; }
  /// Moves the crosshair, clamped to the volume's world bounding box.
  void setCrosshair(const Vec3& world);

  const WindowLevel& windowLevel() const { return wl_; }
  void setWindowLevel(const WindowLevel& wl);
  /// The window/level kept for `v` (the one it is shown with again), if it was shown.
  std::optional<WindowLevel> windowLevelOf(const Volume* v) const;
  /// Sets the window/level kept for `v` (a session restored); applied now when `v` is shown.
  void setWindowLevelOf(const std::shared_ptr<const Volume>& v, const WindowLevel& wl);

  /// The tool that gets the slice views' left-button events (null: crosshair navigation).
  SliceTool* activeTool() const { return tool_; }
  void setActiveTool(SliceTool* tool);

  const SliceOverlays& overlays() const { return overlays_; }
  void setLabelMaps(std::vector<std::shared_ptr<const LabelMapItem>> maps);
  void setSeeds(std::vector<Vec3> seeds);
  /// Live threshold overlay; `on` false hides it.
  void setThresholdPreview(bool on, double lower = 0, double upper = 0);
  /// Adds a world overlay, or replaces the one with the same id.
  void setWorldOverlay(WorldOverlay overlay);
  /// Removes the world overlay `id` (nothing happens when there is none).
  void removeWorldOverlay(const QString& id);
  /// Redraw after label voxels changed in place.
  void labelsChanged() { emit displayChanged(); }

  bool linearInterpolation() const { return linear_; }
  void setLinearInterpolation(bool on);

  /// Anonymized display: the views hide the patient's identity (PatientOverlay.h).
  bool anonymized() const { return anonymized_; }
  void setAnonymized(bool on);

  /// Closing a study: no volume, no overlays, no remembered window/level.
  void reset();

  /// The endoscope camera's place along the path, shared by the panes of every plugin
  /// (NavigationPosition.h): the navigation publishes it, the others follow it.
  NavigationPosition& navigation() { return navigation_; }
  /// The slice views' right-click menu entries (SliceMenuEntry); none: no menu.
  SliceMenuRegistry& contextMenu() { return contextMenu_; }

 signals:
  void volumeChanged();
  void crosshairChanged(const viren::Vec3& world);
  void windowLevelChanged();
  void displayChanged();  ///< interpolation or other display options
  void activeToolChanged();

 private:
  std::shared_ptr<const Volume> volume_;
  Vec3 crosshair_{0, 0, 0};
  WindowLevel wl_;
  bool linear_ = true;
  bool anonymized_ = false;
  SliceTool* tool_ = nullptr;
  SliceOverlays overlays_;
  NavigationPosition navigation_;
  SliceMenuRegistry contextMenu_;
  /// Window/level per volume shown (weak: a volume closed is forgotten with it).
  std::vector<std::pair<std::weak_ptr<const Volume>, WindowLevel>> wlPerVolume_;
  WindowLevel* storedWindowLevel(const Volume* v);
};

}  // namespace viren
