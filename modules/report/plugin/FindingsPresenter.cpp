#include "FindingsPresenter.h"

#include <QSettings>
#include <cmath>

#include "viren/core/Error.h"
#include "viren/core/Measurement.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Vec3.h"
#include "viren/core/Volume.h"
#include "viren/nav/PathFrames.h"

namespace viren {

namespace {

constexpr const char* kCategoriesKey = "findings/categories";

Vec3 unit(const Vec3& v) {
  const double n = norm(v);
  return n > 0 ? scale(v, 1 / n) : v;
}

QString mm(double v) { return QString::number(v, 'f', 1); }

}  // namespace

FindingsPresenter::FindingsPresenter(Study& study, NavigationPosition* position, QObject* parent)
    : QObject(parent), study_(study), position_(position) {
  // Findings, and the rulers a size is linked to, change the rows; label edits do not.
  auto relevant = [this](ItemId id) {
    auto it = study_.item(id);
    return !it || it->typeName() == "finding" || it->typeName() == "measurement";
  };
  connect(&study_, &Study::itemAdded, this, [this, relevant](ItemId id) {
    if (relevant(id)) emit changed();
  });
  connect(&study_, &Study::itemChanged, this, [this, relevant](ItemId id) {
    if (relevant(id)) emit changed();
  });
  connect(&study_, &Study::itemRemoved, this, [this](ItemId id) {
    if (id == selected_) setSelected(0);
    emit changed();
  });
  connect(&study_, &Study::activeVolumeChanged, this, [this] { emit changed(); });
  connect(&study_, &Study::cleared, this, [this] {
    setSelected(0);
    emit changed();
  });
}

QStringList FindingsPresenter::categories() {
  QStringList names;
  for (const QString& n : QSettings().value(kCategoriesKey).toStringList())
    if (!n.trimmed().isEmpty() && !names.contains(n.trimmed())) names << n.trimmed();
  if (names.isEmpty())
    for (const std::string& n : defaultFindingCategories()) names << QString::fromStdString(n);
  return names;
}

void FindingsPresenter::setCategories(const QStringList& names) {
  QStringList clean;
  for (const QString& n : names)
    if (!n.trimmed().isEmpty() && !clean.contains(n.trimmed())) clean << n.trimmed();
  QSettings settings;
  if (clean.isEmpty())
    settings.remove(kCategoriesKey);
  else
    settings.setValue(kCategoriesKey, clean);
}

FindingData FindingsPresenter::locate(const Vec3& pointMm, bool fromCamera) const {
  FindingData f;
  f.pointMm = pointMm;
  f.category = categories().front().toStdString();
  // The path flown, else the newest path of the active volume (or of none).
  std::shared_ptr<PathItem> path;
  if (position_ && position_->valid()) path = study_.itemAs<PathItem>(position_->pathId());
  if (!path)
    for (const auto& p : study_.itemsOf<PathItem>())
      if (study_.sourceVolumeOf(p->id()) == 0 || study_.belongsToActiveVolume(p->id())) path = p;
  std::unique_ptr<nav::PathFrames> frames;
  if (path) {
    try {
      frames = std::make_unique<nav::PathFrames>(path->data().pointsMm);
    } catch (const std::exception&) {
      frames.reset();  // fewer than two distinct points: no arc length
    }
  }
  double s = 0;
  if (frames) {
    s = frames->nearestS(nav::toGlm(pointMm));
    f.pathId = path->id();
    f.arcLengthMm = s;
    f.distanceFromStartMm = distance(path->data().pointsMm.front(), pointMm);
  }
  const bool flying = position_ && position_->valid();
  const double fov = flying ? position_->camera().fieldOfViewDeg : CameraPose{}.fieldOfViewDeg;
  if (fromCamera && flying) {
    f.hasCamera = true;
    f.camera = position_->camera();
    f.cameraArcLengthMm = position_->arcLengthMm();
  } else if (frames) {
    // On the path at the nearest point, looking at the finding, up as the path frame's.
    const nav::PathFrame at = frames->at(s);
    const Vec3 eye{at.position.x, at.position.y, at.position.z};
    const Vec3 tangent{at.tangent.x, at.tangent.y, at.tangent.z};
    Vec3 forward = sub(pointMm, eye);
    forward = norm(forward) > 1e-6 ? unit(forward) : tangent;
    Vec3 up{at.normal.x, at.normal.y, at.normal.z};
    up = sub(up, scale(forward, dot(up, forward)));
    if (norm(up) < 1e-6) up = sub(tangent, scale(forward, dot(tangent, forward)));
    f.hasCamera = norm(up) > 1e-6;
    if (f.hasCamera) {
      f.camera = {eye, forward, unit(up), fov};
      f.cameraArcLengthMm = s;
    }
  }
  if (auto v = study_.itemAs<VolumeItem>(study_.activeVolume())) {
    const ImageGeometry& g = v->volume()->geometry();
    const Index3 ijk = g.worldToNearestIndex(pointMm);
    if (g.contains(ijk)) f.sliceIndex = ijk;
  }
  return f;
}

ItemId FindingsPresenter::mark(const Vec3& pointMm, bool fromCamera,
                               const std::function<std::vector<KeyImage>(const Vec3&)>& keyImages) {
  if (!isFinite(pointMm))
    throw Error("the finding's point has a coordinate that is not a finite number");
  FindingData data = locate(pointMm, fromCamera);
  if (const std::string why = findingProblem(data); !why.empty()) throw Error(why);
  int n = 1;
  for (;; ++n) {
    const std::string candidate = "Finding " + std::to_string(n);
    bool used = false;
    for (const auto& f : study_.itemsOf<FindingItem>()) used |= f->name() == candidate;
    if (!used) break;
  }
  auto item = std::make_shared<FindingItem>(std::move(data));
  item->setName("Finding " + std::to_string(n));
  if (const ItemId v = study_.activeVolume()) item->setProvenance({{v}, "mark finding", {}});
  const ItemId id = study_.addItemUndoable(item, "Mark " + item->name());
  if (keyImages) {
    // The images belong to the item: an undo removes them with it, a redo brings them back.
    FindingData withImages = item->data();
    withImages.keyImages = keyImages(pointMm);
    item->setData(std::move(withImages));
    study_.notifyItemChanged(id);
  }
  setSelected(id);
  return id;
}

std::vector<std::shared_ptr<FindingItem>> FindingsPresenter::findings() const {
  return findingsInPathOrder(study_, study_.activeVolume());
}

std::vector<FindingRow> FindingsPresenter::rows() const {
  std::vector<FindingRow> out;
  int number = 0;
  for (const auto& f : findings()) {
    const FindingData& d = f->data();
    FindingRow r;
    r.id = f->id();
    r.number = ++number;
    r.category = QString::fromStdString(d.category);
    if (d.pathId != 0 && d.arcLengthMm >= 0) r.along = mm(d.arcLengthMm);
    const double size = findingSizeMm(study_, d);
    if (size > 0) r.size = mm(size) + (d.sizeRulerId != 0 ? tr(" (ruler)") : QString());
    r.confidence = d.confidence == FindingConfidence::Unspecified
                       ? QString()
                       : QString::fromStdString(confidenceName(d.confidence));
    r.note = QString::fromStdString(d.note);
    r.keyImages = static_cast<int>(d.keyImages.size());
    const auto c = findingCategoryColor(d.category);
    r.color = QColor(c[0], c[1], c[2]);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<RulerChoice> FindingsPresenter::rulers() const {
  std::vector<RulerChoice> out;
  for (const auto& m : study_.itemsOf<MeasurementItem>())
    if (m->data().kind == MeasurementKind::Ruler && m->data().pointsMm.size() == 2)
      out.push_back({m->id(), QString::fromStdString(m->name()),
                     rulerLengthMm(m->data().pointsMm[0], m->data().pointsMm[1])});
  return out;
}

void FindingsPresenter::edit(ItemId id, const FindingData& after, const QString& text) {
  study_.undoStack().push(
      std::make_unique<FindingEditCommand>(study_, id, after, text.toStdString()));
}

void FindingsPresenter::remove(ItemId id) {
  if (!study_.itemAs<FindingItem>(id)) throw Error("no finding with id " + std::to_string(id));
  study_.removeItemUndoable(id);
}

bool FindingsPresenter::flyTo(ItemId id) const {
  auto f = study_.itemAs<FindingItem>(id);
  if (!f || !position_ || f->data().pathId == 0) return false;
  const FindingData& d = f->data();
  if (d.hasCamera)
    position_->requestPose(d.pathId, d.cameraArcLengthMm >= 0 ? d.cameraArcLengthMm : d.arcLengthMm,
                           d.camera);
  else
    position_->requestMove(d.pathId, d.arcLengthMm);
  return true;
}

void FindingsPresenter::setSelected(ItemId id) {
  if (id == selected_) return;
  selected_ = id;
  emit selectionChanged(id);
}

}  // namespace viren
