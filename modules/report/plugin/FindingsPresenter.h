#pragma once
/// \file FindingsPresenter.h
/// The workstation's side of the study's findings (Finding.h), without QtWidgets (tested
/// headless): marking one (where it lies along the path, its distance from the path's start,
/// the nearest voxel, the camera, the key images, one undo step), the rows of the Findings pane
/// in order along the path, edits as FindingEditCommands, deletion, the selection, and the
/// configurable list of categories (QSettings "findings/categories").

#include <QColor>
#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>
#include <vector>

#include "viren/core/Finding.h"

namespace viren {

class NavigationPosition;
class Study;

/// One row of the Findings pane (and a marker's number): in order along the path.
struct FindingRow {
  ItemId id = 0;
  int number = 0;  ///< 1-based, in path order
  QString category;
  QString along;  ///< arc length along the path, mm with one decimal ("" without a path)
  QString size;   ///< mm with one decimal ("" without one); "(ruler)" appended when linked
  QString confidence;
  QString note;
  int keyImages = 0;
  QColor color;  ///< the category's
};

/// A ruler of the study a finding's size may be linked to.
struct RulerChoice {
  ItemId id = 0;
  QString name;
  double lengthMm = 0;
};

class FindingsPresenter : public QObject {
  Q_OBJECT
 public:
  /// `position` (may be null) is the navigation's: the path flown and the camera a finding
  /// marked from the endoscopic view keeps.
  FindingsPresenter(Study& study, NavigationPosition* position, QObject* parent = nullptr);
  Study& study() const { return study_; }

  /// The categories offered (QSettings "findings/categories"; defaultFindingCategories() when
  /// unset or empty). setCategories drops empty and repeated names; an empty list resets.
  static QStringList categories();
  static void setCategories(const QStringList& names);

  /// What a finding marked at `pointMm` gets (nothing added): the path (the one flown, else the
  /// active volume's newest), the nearest path point's arc length, the straight distance from
  /// the path's first point, the nearest voxel of the active volume, and the camera: the
  /// navigation's as it is when `fromCamera`, else one on the path at the nearest point looking
  /// at the point. Category: the first of categories().
  FindingData locate(const Vec3& pointMm, bool fromCamera) const;
  /// Adds the finding located at `pointMm` as one undo step ("Mark Finding 3"), takes its key
  /// images with `keyImages` (called after the add, so the finding's markers are drawn in them)
  /// and selects it. Throws viren::Error for a point that is not finite.
  ItemId mark(const Vec3& pointMm, bool fromCamera,
              const std::function<std::vector<KeyImage>(const Vec3&)>& keyImages = {});

  /// The active volume's findings in path order.
  std::vector<std::shared_ptr<FindingItem>> findings() const;
  std::vector<FindingRow> rows() const;
  /// The study's rulers (complete ones), for a linked size.
  std::vector<RulerChoice> rulers() const;

  /// One FindingEditCommand (throws viren::Error for an invalid `after` or an unknown id).
  void edit(ItemId id, const FindingData& after, const QString& text);
  /// Removes the finding as one undo step.
  void remove(ItemId id);
  /// Asks the navigation to restore the finding's view (requestPose with its camera; without a
  /// camera requestMove to its arc length). Returns false when there is nothing to fly to (no
  /// navigation, no path).
  bool flyTo(ItemId id) const;

  ItemId selected() const { return selected_; }
  void setSelected(ItemId id);

 signals:
  /// The findings listed changed (added, edited, removed, undo, a study loaded or closed, a ruler
  /// a size is linked to).
  void changed();
  void selectionChanged(viren::ItemId id);

 private:
  Study& study_;
  NavigationPosition* position_;
  ItemId selected_ = 0;
};

}  // namespace viren
