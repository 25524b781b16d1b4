#include "viren/ui/SliceViewerModel.h"

#include <algorithm>

#include "viren/core/Volume.h"

namespace viren {

SliceViewerModel::SliceViewerModel(QObject* parent) : QObject(parent) {
  // crosshairChanged carries a Vec3; queued connections need the type registered.
  qRegisterMetaType<viren::Vec3>("viren::Vec3");
}

// Window/level per volume, keyed by weak pointers so the list keeps no volume alive; entries
// of freed volumes are dropped first, so a new volume allocated at a freed one's address
// cannot inherit its window.
WindowLevel* SliceViewerModel::storedWindowLevel(const Volume* v) {
  std::erase_if(wlPerVolume_, [](const auto& e) { return e.first.expired(); });
  for (auto& [weak, wl] : wlPerVolume_)
    if (weak.lock().get() == v) return &wl;
  return nullptr;
}

void SliceViewerModel::setVolume(std::shared_ptr<const Volume> v, bool keepView) {
  // Same grid: the new volume is a derivation of the one shown (an enhanced copy), and
  // keepView keeps the user's place in it.
  const bool sameGrid = volume_ && v && volume_->geometry() == v->geometry();
  volume_ = std::move(v);
  if (volume_ && !(keepView && sameGrid)) {
    // Start on a voxel centre so each view shows whole slices (no blend of two neighbours).
    const auto& d = volume_->geometry().dimensions;
    crosshair_ = volume_->geometry().indexToWorld(
        {double((d[0] - 1) / 2), double((d[1] - 1) / 2), double((d[2] - 1) / 2)});
  }
  if (volume_) {
    // The window a volume was read with stays with it: switching between a CT and its MR, or
    // between a CT and its enhanced copy, does not carry one's window over to the other.
    if (const WindowLevel* stored = storedWindowLevel(volume_.get()))
      wl_ = *stored;
    else if (!(keepView && sameGrid))
      wl_ = defaultWindowLevel(*volume_);
    // Record the window now, so switching back to this volume restores it.
    if (!storedWindowLevel(volume_.get())) wlPerVolume_.push_back({volume_, wl_});
  }
  // Every signal fires: the views re-fit, re-centre and repaint on a new volume.
  emit volumeChanged();
  emit crosshairChanged(crosshair_);
  emit windowLevelChanged();
}

// World LPS mm. The crosshair never leaves the volume, so the three views always show a
// slice through it.
void SliceViewerModel::setCrosshair(const Vec3& world) {
  Vec3 p = world;
  if (volume_) {
    // Clamp to the world bounding box of the voxel centres.
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const Vec3& c : volume_->geometry().worldCorners())
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], c[a]);
        hi[a] = std::max(hi[a], c[a]);
      }
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a], lo[a], hi[a]);
  }
  // No signal when nothing moved: dragging along an edge would otherwise repaint all views.
  if (p == crosshair_) return;
  crosshair_ = p;
  emit crosshairChanged(crosshair_);
}

void SliceViewerModel::setWindowLevel(const WindowLevel& wl) {
  WindowLevel w = wl;
  // A zero window would divide by zero when mapping values to grey.
  w.window = std::max(w.window, 1e-3);
  if (w == wl_) return;
  wl_ = w;
  if (volume_) {
    if (WindowLevel* stored = storedWindowLevel(volume_.get()))
      *stored = w;
    else
      wlPerVolume_.push_back({volume_, w});
  }
  emit windowLevelChanged();
}

std::optional<WindowLevel> SliceViewerModel::windowLevelOf(const Volume* v) const {
  if (v && v == volume_.get()) return wl_;
  for (const auto& [weak, wl] : wlPerVolume_)
    if (!weak.expired() && weak.lock().get() == v) return wl;
  return std::nullopt;
}

void SliceViewerModel::setWindowLevelOf(const std::shared_ptr<const Volume>& v,
                                        const WindowLevel& wl) {
  if (!v) return;
  if (v == volume_) {
    setWindowLevel(wl);  // stores it too
    return;
  }
  WindowLevel w = wl;
  w.window = std::max(w.window, 1e-3);  // as setWindowLevel: never a zero window
  if (WindowLevel* stored = storedWindowLevel(v.get()))
    *stored = w;
  else
    wlPerVolume_.push_back({v, w});
}

void SliceViewerModel::setActiveTool(SliceTool* tool) {
  if (tool == tool_) return;
  tool_ = tool;
  emit activeToolChanged();
  emit displayChanged();
}

void SliceViewerModel::setLabelMaps(std::vector<std::shared_ptr<const LabelMapItem>> maps) {
  overlays_.labelMaps = std::move(maps);
  emit displayChanged();
}

void SliceViewerModel::setSeeds(std::vector<Vec3> seeds) {
  overlays_.seeds = std::move(seeds);
  emit displayChanged();
}

void SliceViewerModel::setThresholdPreview(bool on, double lower, double upper) {
  if (on == overlays_.thresholdPreview && lower == overlays_.lower && upper == overlays_.upper)
    return;
  overlays_.thresholdPreview = on;
  overlays_.lower = lower;
  overlays_.upper = upper;
  emit displayChanged();
}

// Overlays are keyed by id: a module updates its overlay by setting it again.
void SliceViewerModel::setWorldOverlay(WorldOverlay overlay) {
  auto& w = overlays_.world;
  auto it =
      std::find_if(w.begin(), w.end(), [&](const WorldOverlay& o) { return o.id == overlay.id; });
  if (it != w.end())
    *it = std::move(overlay);
  else
    w.push_back(std::move(overlay));
  emit displayChanged();
}

void SliceViewerModel::removeWorldOverlay(const QString& id) {
  auto& w = overlays_.world;
  auto it = std::find_if(w.begin(), w.end(), [&](const WorldOverlay& o) { return o.id == id; });
  if (it == w.end()) return;
  w.erase(it);
  emit displayChanged();
}

void SliceViewerModel::setLinearInterpolation(bool on) {
  if (on == linear_) return;
  linear_ = on;
  emit displayChanged();
}

void SliceViewerModel::setAnonymized(bool on) {
  if (on == anonymized_) return;
  anonymized_ = on;
  emit displayChanged();
}

// Study closed: no volume, overlays, tool or remembered windows survive into the next study.
void SliceViewerModel::reset() {
  overlays_ = SliceOverlays{};
  wlPerVolume_.clear();
  setActiveTool(nullptr);
  setVolume(nullptr);
  emit displayChanged();
}

}  // namespace viren
