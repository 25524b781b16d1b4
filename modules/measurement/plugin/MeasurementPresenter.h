#pragma once
/// \file MeasurementPresenter.h
/// The workstation's side of the study's measurements, without QtWidgets (tested headless): what
/// the slice views draw (every visible measurement with its value label), the rows of the
/// Measurements pane, the measurement being placed and the handle being dragged. A placement and
/// a drag live here until they end, so that each becomes exactly one undo step (an add, or a
/// MeasurementEditCommand) however many clicks and mouse moves it took; meanwhile what is drawn
/// shows them live.

#include <QColor>
#include <QObject>
#include <QString>
#include <limits>
#include <optional>
#include <vector>

#include "viren/core/Measurement.h"

namespace viren {

class Study;
class Volume;

/// One row of the Measurements pane.
struct MeasurementRow {
  ItemId id = 0;
  QString name, kind, value, unit;
  QString location;  ///< "x, y, z" world LPS mm
  /// Arc length (mm) of the path point nearest the measurement's location, NaN without a path.
  double pathDistanceMm = std::numeric_limits<double>::quiet_NaN();
  QColor color;
  bool visible = true, locked = false;
};

/// A measurement as the views draw it: the study's data, or the live edit of a drag.
struct DrawnMeasurement {
  ItemId id = 0;  ///< 0: the one being placed
  MeasurementData data;
  QString label;  ///< the value beside it ("12.4 mm", "90.0°", "314 mm² · 32 HU")
  bool selected = false;
};

class MeasurementPresenter : public QObject {
  Q_OBJECT
 public:
  explicit MeasurementPresenter(Study& study, QObject* parent = nullptr);
  Study& study() const { return study_; }

  /// The value text of `d` for labels and the table: length in mm, angle in degrees, area in mm2
  /// and, for an ROI on the active volume, the HU mean of the voxels it covers (RoiStatistics).
  /// Empty for a point or an incomplete measurement.
  QString valueLabel(const MeasurementData& d) const;
  /// Every visible measurement, the live edit of a drag in place of the stored data, then the
  /// placement in progress (id 0; without the rubber-band point, which the tool draws).
  std::vector<DrawnMeasurement> drawn() const;
  std::vector<MeasurementRow> rows() const;
  /// The study's measurements with their names (CSV, copy as text, markups export).
  std::vector<NamedMeasurement> measurements() const;

  ItemId selected() const { return selected_; }
  void setSelected(ItemId id);

  // --- placing: clicks add points; the last one needed (or finishPlacement) adds the item ---
  bool placing() const { return placement_.has_value(); }
  const MeasurementData& placement() const { return *placement_; }
  /// Starts a measurement of `kind` at `first` (a Point is complete at once and added).
  void startPlacement(MeasurementKind kind, const Vec3& first);
  /// Adds a point; returns true when that completed the measurement (then it is in the study).
  bool addPlacementPoint(const Vec3& p);
  /// Ends an open curve or contour: adds it when it has its minimum points, else cancels.
  bool finishPlacement();
  void cancelPlacement();

  // --- dragging a handle of a visible, unlocked measurement ---
  bool beginDrag(ItemId id, std::size_t handle);
  bool dragging() const { return dragId_ != 0; }
  void dragTo(const Vec3& p);
  /// One MeasurementEditCommand from the state before the drag (nothing when it did not move).
  void endDrag();
  void cancelDrag();

  // --- edits through the undo stack ---
  void remove(ItemId id);
  void rename(ItemId id, const QString& name);
  void edit(ItemId id, const MeasurementData& after, const QString& text);
  /// Adds measurements read from a file as one undo step; returns the ids added.
  std::vector<ItemId> addAll(const std::vector<NamedMeasurement>& items, const QString& text);

  /// Arc length (mm) of the nearest point of path item `pathId` (0: the study's latest path),
  /// NaN without one.
  double pathDistanceMm(const Vec3& p, ItemId pathId = 0) const;
  /// The study's latest path between arc lengths `s0` and `s1` (either order) as a polyline
  /// following it (the points at s0 and s1 interpolated, the path's own points between); empty
  /// without a path.
  std::vector<Vec3> pathBetween(double s0, double s1) const;
  /// "Ruler 3": the kind's name with the next free number.
  QString nextName(MeasurementKind kind) const;
  static QString kindTitle(MeasurementKind kind);

 signals:
  /// What is listed changed (a measurement, the selection, the path, the volume): the table
  /// and what is drawn follow.
  void changed();
  /// Only what is drawn changed: the placement in progress or the handle being dragged (many
  /// times a second; the table's rows stay as they are until the edit ends).
  void previewChanged();
  void selectionChanged(viren::ItemId id);

 private:
  std::shared_ptr<MeasurementItem> item(ItemId id) const;
  const Volume* activeVolume() const;
  void commitPlacement();
  Study& study_;
  ItemId selected_ = 0;
  std::optional<MeasurementData> placement_;
  ItemId dragId_ = 0;
  std::size_t dragHandle_ = 0;
  MeasurementData dragData_;
};

}  // namespace viren
