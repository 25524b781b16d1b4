#include "viren/core/Finding.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "viren/core/Error.h"
#include "viren/core/Measurement.h"
#include "viren/core/Study.h"

namespace viren {

std::string confidenceName(FindingConfidence c) {
  switch (c) {
    case FindingConfidence::Low:
      return "low";
    case FindingConfidence::Medium:
      return "medium";
    case FindingConfidence::High:
      return "high";
    case FindingConfidence::Unspecified:
      break;
  }
  return "unspecified";
}

FindingConfidence confidenceFromName(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  for (auto c : {FindingConfidence::Low, FindingConfidence::Medium, FindingConfidence::High})
    if (n == confidenceName(c)) return c;
  return FindingConfidence::Unspecified;
}

std::vector<std::string> defaultFindingCategories() {
  return {"polyp", "mass", "stenosis", "diverticulum", "other"};
}

std::array<std::uint8_t, 3> findingCategoryColor(const std::string& category) {
  static const std::vector<std::pair<std::string, std::array<std::uint8_t, 3>>> fixed = {
      {"polyp", {255, 80, 80}},
      {"mass", {255, 150, 40}},
      {"stenosis", {80, 160, 255}},
      {"diverticulum", {190, 110, 255}},
      {"other", {120, 230, 120}}};
  for (const auto& [name, color] : fixed)
    if (name == category) return color;
  // FNV-1a of the name: the same category keeps its colour across runs and machines.
  std::uint32_t h = 2166136261u;
  for (unsigned char ch : category) h = (h ^ ch) * 16777619u;
  return {static_cast<std::uint8_t>(96 + h % 160), static_cast<std::uint8_t>(96 + (h >> 8) % 160),
          static_cast<std::uint8_t>(96 + (h >> 16) % 160)};
}

std::string findingProblem(const FindingData& f) {
  if (f.category.empty()) return "a finding needs a category";
  if (!isFinite(f.pointMm))
    return "the finding's point has a coordinate that is not a finite number";
  if (f.hasCamera && (!isFinite(f.camera.positionMm) || !isFinite(f.camera.forward) ||
                      !isFinite(f.camera.up) || !std::isfinite(f.camera.fieldOfViewDeg)))
    return "the finding's camera pose is not finite";
  if (!std::isfinite(f.sizeMm) || f.sizeMm < 0)
    return "a finding's size must be a finite number of mm, 0 or more";
  if (!std::isfinite(f.arcLengthMm) || !std::isfinite(f.distanceFromStartMm) ||
      !std::isfinite(f.cameraArcLengthMm))
    return "the finding's distances along the path are not finite";
  return {};
}

double findingSizeMm(const Study& study, const FindingData& f) {
  if (f.sizeRulerId != 0)
    if (auto m = study.itemAs<MeasurementItem>(f.sizeRulerId))
      if (m->data().kind == MeasurementKind::Ruler && m->data().pointsMm.size() == 2)
        return rulerLengthMm(m->data().pointsMm[0], m->data().pointsMm[1]);
  return f.sizeMm;
}

std::vector<std::shared_ptr<FindingItem>> findingsInPathOrder(const Study& study, ItemId volume) {
  std::vector<std::shared_ptr<FindingItem>> out;
  for (auto& f : study.itemsOf<FindingItem>())
    if (volume == 0 || study.sourceVolumeOf(f->id()) == volume) out.push_back(f);
  // Stable: findings without a path (arc length -1) keep their study order, after the others.
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const double sa = a->data().arcLengthMm, sb = b->data().arcLengthMm;
    const bool ha = a->data().pathId != 0 && sa >= 0, hb = b->data().pathId != 0 && sb >= 0;
    if (ha != hb) return ha;
    return ha && sa < sb;
  });
  return out;
}

FindingAhead nextFindingAlongPath(const Study& study, ItemId volume, ItemId path, double sMm,
                                  int direction, double skipMm) {
  FindingAhead best;
  const auto all = findingsInPathOrder(study, volume);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const FindingData& d = all[i]->data();
    if (path == 0 || d.pathId != path || d.arcLengthMm < 0) continue;
    const double ahead = (direction >= 0 ? 1.0 : -1.0) * (d.arcLengthMm - sMm);
    if (ahead <= skipMm) continue;
    if (!best.finding || ahead < best.distanceMm) best = {all[i], static_cast<int>(i) + 1, ahead};
  }
  return best;
}

FindingEditCommand::FindingEditCommand(Study& study, ItemId finding, FindingData after,
                                       std::string text)
    : study_(study), id_(finding), after_(std::move(after)), text_(std::move(text)) {
  auto item = study_.itemAs<FindingItem>(id_);
  if (!item) throw Error("no finding with id " + std::to_string(id_));
  before_ = item->data();
  if (const std::string why = findingProblem(after_); !why.empty()) throw Error(why);
}

// Looked up by id on each redo/undo: the item may have been removed and put back meanwhile.
void FindingEditCommand::apply(const FindingData& d) {
  auto item = study_.itemAs<FindingItem>(id_);
  if (!item) throw Error("the finding of this edit is no longer in the study");
  item->setData(d);
  study_.notifyItemChanged(id_);
}

void FindingEditCommand::redo() { apply(after_); }
void FindingEditCommand::undo() { apply(before_); }

}  // namespace viren
