#include "MeasurementPresenter.h"

#include <cmath>

#include "viren/core/Error.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/StudyCommands.h"
#include "viren/core/Volume.h"
#include "viren/measure/RoiStatistics.h"
#include "viren/nav/PathFrames.h"

namespace viren {

namespace {
bool isRoi(MeasurementKind k) {
  return k == MeasurementKind::ClosedContour || k == MeasurementKind::Ellipse;
}
QString number(double v, int decimals) { return QString::number(v, 'f', decimals); }
}  // namespace

MeasurementPresenter::MeasurementPresenter(Study& study, QObject* parent)
    : QObject(parent), study_(study) {
  // Measurements, paths (the distance column) and volumes (an ROI's HU mean) change what is
  // drawn and listed; label edits and seeds do not, and painting sends many of them.
  auto relevant = [this](ItemId id) {
    auto it = study_.item(id);
    return !it || it->typeName() == "measurement" || it->typeName() == "path" ||
           it->typeName() == "volume";
  };
  connect(&study_, &Study::itemAdded, this, [this, relevant](ItemId id) {
    if (relevant(id)) emit changed();
  });
  connect(&study_, &Study::itemChanged, this, [this, relevant](ItemId id) {
    if (relevant(id)) emit changed();
  });
  connect(&study_, &Study::itemRemoved, this, [this](ItemId id) {
    if (id == dragId_) dragId_ = 0;
    if (id == selected_) setSelected(0);
    emit changed();
  });
  connect(&study_, &Study::activeVolumeChanged, this, [this] { emit changed(); });
  connect(&study_, &Study::cleared, this, [this] {
    placement_.reset();
    dragId_ = 0;
    setSelected(0);
    emit changed();
  });
}

std::shared_ptr<MeasurementItem> MeasurementPresenter::item(ItemId id) const {
  return study_.itemAs<MeasurementItem>(id);
}

const Volume* MeasurementPresenter::activeVolume() const {
  auto v = study_.itemAs<VolumeItem>(study_.activeVolume());
  return v ? v->volume().get() : nullptr;
}

QString MeasurementPresenter::kindTitle(MeasurementKind kind) {
  switch (kind) {
    case MeasurementKind::Point:
      return tr("Point");
    case MeasurementKind::Ruler:
      return tr("Ruler");
    case MeasurementKind::Angle:
      return tr("Angle");
    case MeasurementKind::Curve:
      return tr("Curve");
    case MeasurementKind::ClosedContour:
      return tr("Contour ROI");
    case MeasurementKind::Ellipse:
      return tr("Ellipse ROI");
  }
  return {};
}

QString MeasurementPresenter::nextName(MeasurementKind kind) const {
  const QString base = kindTitle(kind);
  int n = 1;
  for (;; ++n) {
    const std::string candidate = QString("%1 %2").arg(base).arg(n).toStdString();
    bool used = false;
    for (const auto& m : study_.itemsOf<MeasurementItem>()) used |= m->name() == candidate;
    if (!used) break;
  }
  return QString("%1 %2").arg(base).arg(n);
}

QString MeasurementPresenter::valueLabel(const MeasurementData& d) const {
  const auto v = measurementValue(d);
  if (!v) return {};
  if (v->unit == "deg") return number(v->value, 1) + QString::fromUtf8("°");
  if (v->unit == "mm2") {
    QString s = number(v->value, 1) + QString::fromUtf8(" mm²");
    // The HU mean of what the ROI covers on the volume shown; nothing when it covers no voxel
    // centre (a tiny ROI) or the volume is absent.
    if (const Volume* vol = activeVolume(); vol && isRoi(d.kind)) {
      try {
        const auto st = measure::roiStatistics(*vol, d);
        if (st.voxelCount > 0) s += QString::fromUtf8(" · %1 HU").arg(number(st.mean, 0));
      } catch (const std::exception&) {
        // A degenerate ROI (zero area while being drawn) has no statistics: the area shows.
      }
    }
    return s;
  }
  return number(v->value, 1) + " mm";
}

std::vector<DrawnMeasurement> MeasurementPresenter::drawn() const {
  std::vector<DrawnMeasurement> out;
  for (const auto& m : study_.itemsOf<MeasurementItem>()) {
    if (!m->data().visible) continue;
    DrawnMeasurement d{
        m->id(), m->id() == dragId_ ? dragData_ : m->data(), {}, m->id() == selected_};
    d.label = valueLabel(d.data);
    out.push_back(std::move(d));
  }
  if (placement_) out.push_back({0, *placement_, valueLabel(*placement_), true});
  return out;
}

double MeasurementPresenter::pathDistanceMm(const Vec3& p, ItemId pathId) const {
  const auto paths = study_.itemsOf<PathItem>();
  std::shared_ptr<PathItem> path = paths.empty() ? nullptr : paths.back();
  if (pathId) path = study_.itemAs<PathItem>(pathId);
  if (!path || path->data().pointsMm.size() < 2) return std::nan("");
  try {
    return nav::PathFrames(path->data().pointsMm).nearestS(nav::toGlm(p));
  } catch (const std::exception&) {
    return std::nan("");  // a path of one distinct point has no arc length
  }
}

std::vector<Vec3> MeasurementPresenter::pathBetween(double s0, double s1) const {
  const auto paths = study_.itemsOf<PathItem>();
  if (paths.empty()) return {};
  const std::vector<Vec3>& pts = paths.back()->data().pointsMm;
  if (s0 > s1) std::swap(s0, s1);
  std::vector<Vec3> out;
  double s = 0;  // arc length at pts[i], as PathFrames measures it
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double len = distance(pts[i], pts[i + 1]);
    const double next = s + len;
    if (len > 0 && next >= s0 && s <= s1) {
      auto at = [&](double t) {
        return add(pts[i], scale(sub(pts[i + 1], pts[i]), (t - s) / len));
      };
      if (out.empty()) out.push_back(at(std::max(s0, s)));
      out.push_back(at(std::min(s1, next)));
    }
    s = next;
  }
  return out;
}

std::vector<MeasurementRow> MeasurementPresenter::rows() const {
  std::vector<MeasurementRow> out;
  // The path's frames once for all rows.
  std::optional<nav::PathFrames> frames;
  const auto paths = study_.itemsOf<PathItem>();
  if (!paths.empty()) try {
      frames.emplace(paths.back()->data().pointsMm);
    } catch (const std::exception&) {
    }
  for (const auto& m : study_.itemsOf<MeasurementItem>()) {
    const MeasurementData& d = m->data();
    MeasurementRow r;
    r.id = m->id();
    r.name = QString::fromStdString(m->name());
    r.kind = kindTitle(d.kind);
    if (const auto v = measurementValue(d)) {
      r.value = QString::number(v->value, 'f', v->unit == "mm2" ? 1 : 2);
      r.unit = QString::fromStdString(v->unit);
    }
    if (isRoi(d.kind)) {
      // The ROI's value column is its area; the HU mean goes with it (as in its label).
      const QString label = valueLabel(d);
      const int dot = label.indexOf(QString::fromUtf8("·"));
      if (dot >= 0) r.value += " (" + label.mid(dot + 2) + ")";
    }
    if (const auto loc = measurementLocation(d)) {
      r.location = QString("%1, %2, %3")
                       .arg(number((*loc)[0], 1), number((*loc)[1], 1), number((*loc)[2], 1));
      if (frames) r.pathDistanceMm = frames->nearestS(nav::toGlm(*loc));
    }
    r.color = QColor(d.color[0], d.color[1], d.color[2]);
    r.visible = d.visible;
    r.locked = d.locked;
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<NamedMeasurement> MeasurementPresenter::measurements() const {
  std::vector<NamedMeasurement> out;
  for (const auto& m : study_.itemsOf<MeasurementItem>()) out.push_back({m->name(), m->data()});
  return out;
}

void MeasurementPresenter::setSelected(ItemId id) {
  if (id == selected_) return;
  selected_ = id;
  emit selectionChanged(id);
  emit changed();
}

void MeasurementPresenter::startPlacement(MeasurementKind kind, const Vec3& first) {
  cancelDrag();
  placement_ = MeasurementData{};
  placement_->kind = kind;
  placement_->pointsMm = {first};
  if (placement_->pointsMm.size() >= maximumPoints(kind)) {
    commitPlacement();
    return;
  }
  emit previewChanged();
}

bool MeasurementPresenter::addPlacementPoint(const Vec3& p) {
  if (!placement_) return false;
  placement_->pointsMm.push_back(p);
  if (placement_->pointsMm.size() >= maximumPoints(placement_->kind)) {
    commitPlacement();
    return true;
  }
  emit previewChanged();
  return false;
}

bool MeasurementPresenter::finishPlacement() {
  if (!placement_) return false;
  if (measurementProblem(*placement_).empty()) {
    commitPlacement();
    return true;
  }
  cancelPlacement();
  return false;
}

void MeasurementPresenter::cancelPlacement() {
  if (!placement_) return;
  placement_.reset();
  emit previewChanged();
}

// The whole placement is one undo step: the item is added with all its points.
void MeasurementPresenter::commitPlacement() {
  MeasurementData d = std::move(*placement_);
  placement_.reset();
  if (!measurementProblem(d).empty()) {  // e.g. an ellipse with an axis of zero length
    emit changed();
    return;
  }
  auto m = std::make_shared<MeasurementItem>(std::move(d));
  const QString name = nextName(m->data().kind);
  m->setName(name.toStdString());
  // Measured on the volume shown, as a loaded markups file's measurements are (MarkupsItems.h).
  if (const ItemId v = study_.activeVolume()) m->setProvenance({{v}, "measure", {}});
  const ItemId id = study_.addItemUndoable(m, tr("Place %1").arg(name).toStdString());
  setSelected(id);
  emit changed();
}

bool MeasurementPresenter::beginDrag(ItemId id, std::size_t handle) {
  auto m = item(id);
  if (!m || m->data().locked || !m->data().visible || handle >= m->data().pointsMm.size())
    return false;
  dragId_ = id;
  dragHandle_ = handle;
  dragData_ = m->data();
  setSelected(id);
  return true;
}

void MeasurementPresenter::dragTo(const Vec3& p) {
  if (!dragId_) return;
  dragData_.pointsMm[dragHandle_] = p;
  emit previewChanged();
}

void MeasurementPresenter::endDrag() {
  if (!dragId_) return;
  const ItemId id = dragId_;
  dragId_ = 0;
  auto m = item(id);
  if (m && !(m->data() == dragData_))
    edit(id, dragData_, tr("Move %1").arg(QString::fromStdString(m->name())));
  emit changed();
}

void MeasurementPresenter::cancelDrag() {
  if (!dragId_) return;
  dragId_ = 0;
  emit previewChanged();
}

void MeasurementPresenter::edit(ItemId id, const MeasurementData& after, const QString& text) {
  study_.undoStack().push(
      std::make_unique<MeasurementEditCommand>(study_, id, after, text.toStdString()));
}

void MeasurementPresenter::remove(ItemId id) {
  auto m = item(id);
  if (!m) return;
  if (m->data().locked)
    throw Error("\"" + m->name() + "\" is locked: unlock it before deleting it");
  study_.removeItemUndoable(id);
}

void MeasurementPresenter::rename(ItemId id, const QString& name) {
  auto m = item(id);
  const std::string n = name.trimmed().toStdString();
  if (!m || n.empty() || n == m->name()) return;
  study_.renameItemUndoable(id, n);
}

std::vector<ItemId> MeasurementPresenter::addAll(const std::vector<NamedMeasurement>& items,
                                                 const QString& text) {
  auto cmd = std::make_unique<CompoundCommand>(text.toStdString());
  std::vector<std::shared_ptr<MeasurementItem>> added;
  for (const NamedMeasurement& n : items) {
    auto m = std::make_shared<MeasurementItem>(n.data);
    m->setName(n.name.empty() ? nextName(n.data.kind).toStdString() : n.name);
    cmd->append(makeAddItemCommand(study_, m, "Add " + m->name()));
    added.push_back(m);
  }
  if (added.empty()) return {};
  study_.undoStack().push(std::move(cmd));
  std::vector<ItemId> ids;
  for (const auto& m : added) ids.push_back(m->id());
  return ids;
}

}  // namespace viren
