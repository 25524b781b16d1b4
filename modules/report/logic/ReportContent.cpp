// The report's content: gathered from the study (GUI thread), then built anywhere (the lumen
// profile and its plot, the formatted tables).

#include <QDateTime>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ReportPrivate.h"
#include "viren/core/Error.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/path/Centerline.h"
#include "viren/report/Report.h"

namespace viren::report {

namespace {

// Object voxels (`label`, or every nonzero voxel for 0) times the voxel volume, in ml.
double maskVolumeMl(const Volume& mask, int label) {
  const auto& g = mask.geometry();
  const std::int64_t n = g.dimensions[0] * g.dimensions[1] * g.dimensions[2];
  std::int64_t count = 0;
  if (mask.scalarType() == ScalarType::UInt8) {
    const auto* v = mask.dataAs<std::uint8_t>();
    for (std::int64_t i = 0; i < n; ++i) count += label == 0 ? v[i] != 0 : v[i] == label;
  } else {
    for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
      for (std::int64_t j = 0; j < g.dimensions[1]; ++j)
        for (std::int64_t i = 0; i < g.dimensions[0]; ++i) {
          const double x = mask.valueAt(i, j, k);
          count += label == 0 ? (x != 0 && !std::isnan(x)) : x == label;
        }
  }
  return count * g.spacing[0] * g.spacing[1] * g.spacing[2] / 1000.0;
}

bool onVolume(const Study& study, ItemId item, ItemId volume) {
  const ItemId v = study.sourceVolumeOf(item);
  return v == volume || v == 0;
}

// DICOM dates (YYYYMMDD) as YYYY-MM-DD; other text as it is.
std::string isoDate(const std::string& d) {
  if (d.size() == 8 && std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return d.substr(0, 4) + "-" + d.substr(4, 2) + "-" + d.substr(6, 2);
  return d;
}

// "DOE^JANE" as "DOE JANE" (the component separator is not for reading).
std::string personName(std::string n) {
  std::replace(n.begin(), n.end(), '^', ' ');
  while (!n.empty() && n.back() == ' ') n.pop_back();
  return n;
}

std::string orUnknown(const std::string& s) { return s.empty() ? "-" : s; }

}  // namespace

std::string oneDecimal(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", std::abs(v) < 0.05 ? 0.0 : v);
  return buf;
}

ReportInput gatherInput(const Study& study, ItemId volume) {
  if (volume == 0) volume = study.activeVolume();
  if (volume == 0) {
    const auto volumes = study.itemsOf<VolumeItem>();
    if (!volumes.empty()) volume = volumes.front()->id();
  }
  const auto vi = study.itemAs<VolumeItem>(volume);
  if (!vi || !vi->volume()) throw Error("the report needs a volume: the study has none");
  ReportInput in;
  in.ct = vi->volume();
  in.metadata = vi->volume()->metadata();

  for (const auto& p : study.itemsOf<PathItem>()) {
    if (!onVolume(study, p->id(), volume) || p->data().pointsMm.size() < 2) continue;
    in.hasPath = true;
    in.path = p->data();
    if (auto l = study.itemAs<LumenItem>(p->data().lumenId)) in.lumen = l->lumen();
    if (auto s = study.itemAs<SurfaceItem>(p->data().surfaceId)) in.surface = s->mesh();
    if (auto c = coverageOfSurface(study, p->data().surfaceId); c && c->seenPercent() >= 0) {
      in.coverageSeenPercent = c->seenPercent();
      in.coverageReviewedPercent = 100.0 * c->reviewedAreaMm2() / c->wallAreaMm2();
      in.coverageFlown = c->flown();
    }
    break;
  }
  if (!in.lumen)
    for (const auto& l : study.itemsOf<LumenItem>())
      if (onVolume(study, l->id(), volume)) {
        in.lumen = l->lumen();
        break;
      }
  if (!in.surface)
    for (const auto& s : study.itemsOf<SurfaceItem>())
      if (onVolume(study, s->id(), volume)) {
        in.surface = s->mesh();
        break;
      }

  for (const auto& lm : study.itemsOf<LabelMapItem>()) {
    if (!onVolume(study, lm->id(), volume) || !lm->volume()) continue;
    // A single label names the organ; several: the label map's name, every label counted.
    const auto& labels = lm->labels();
    in.label = labels.size() == 1 ? labels.front().value : 0;
    in.organ =
        labels.size() == 1 && !labels.front().name.empty() ? labels.front().name : lm->name();
    in.segmentationVolumeMl = maskVolumeMl(*lm->volume(), in.label);
    // The label map's voxels change in place while it is edited: the report takes a copy, and
    // only when it must prepare the lumen from it.
    if (!in.lumen) in.mask = std::make_shared<const Volume>(lm->volume()->clone());
    break;
  }
  if (in.organ.empty() && in.lumen) {
    in.organ = "lumen";
    in.segmentationVolumeMl = maskVolumeMl(*in.lumen, 0);
  }

  // Findings of this volume, and those that name no volume (marked without provenance).
  for (const auto& f : findingsInPathOrder(study)) {
    if (!onVolume(study, f->id(), volume)) continue;
    in.findings.push_back(f->data());
    in.findingSizesMm.push_back(findingSizeMm(study, f->data()));
  }
  for (const auto& m : study.itemsOf<MeasurementItem>())
    if (onVolume(study, m->id(), volume)) in.measurements.push_back({m->name(), m->data()});
  return in;
}

ReportContent buildContent(const ReportInput& in, const ReportOptions& o,
                           const Progress::Range& progress) {
  ReportContent c;
  const VolumeMetadata& md = in.metadata;
  c.anonymized = o.anonymize;
  c.impression = o.impression;
  c.created = QDateTime::currentDateTime().toString(Qt::ISODate).toStdString();
  if (o.anonymize) {
    c.header.emplace_back("Patient", "anonymized");
  } else {
    c.header.emplace_back("Patient name", orUnknown(personName(md.patientName)));
    c.header.emplace_back("Patient ID", orUnknown(md.patientId));
    c.header.emplace_back("Birth date", orUnknown(isoDate(md.patientBirthDate)));
  }
  c.header.emplace_back("Sex", orUnknown(md.patientSex));
  c.header.emplace_back("Study date", orUnknown(isoDate(md.studyDate)));
  c.header.emplace_back("Modality", orUnknown(md.modality));
  c.header.emplace_back("Series description", orUnknown(md.seriesDescription));
  c.header.emplace_back("Institution", orUnknown(md.institutionName));

  auto& d = c.dicom;
  if (auto it = md.extra.find("study_instance_uid"); it != md.extra.end())
    d.studyInstanceUid = it->second;
  if (!o.anonymize) {
    d.patientName = md.patientName;
    d.patientId = md.patientId;
    d.patientBirthDate = md.patientBirthDate;
  }
  d.patientSex = md.patientSex;
  d.studyDate = md.studyDate;
  d.studyDescription = md.studyDescription;
  d.institutionName = md.institutionName;
  d.modality = md.modality;
  d.seriesDescription = md.seriesDescription;

  c.procedure.emplace_back("Organ", orUnknown(in.organ));
  c.procedure.emplace_back("Segmentation volume", in.segmentationVolumeMl >= 0
                                                      ? oneDecimal(in.segmentationVolumeMl) + " ml"
                                                      : std::string("-"));
  c.procedure.emplace_back("Path length",
                           in.hasPath ? oneDecimal(in.path.lengthMm()) + " mm" : std::string("-"));
  if (in.coverageSeenPercent >= 0) {
    std::string v = oneDecimal(in.coverageSeenPercent) + " %";
    if (in.coverageReviewedPercent > 0)
      v += ", " + oneDecimal(in.coverageReviewedPercent) + " % more reviewed";
    if (!in.coverageFlown.empty()) v += " (" + in.coverageFlown + ")";
    c.procedure.emplace_back("Wall seen", v);
  }
  c.procedure.emplace_back("Findings", std::to_string(in.findings.size()));

  for (std::size_t i = 0; i < in.findings.size(); ++i) {
    const FindingData& f = in.findings[i];
    FindingRow r;
    r.number = static_cast<int>(i) + 1;
    r.category = f.category;
    r.locationMm = f.arcLengthMm;
    r.sizeMm = i < in.findingSizesMm.size() ? in.findingSizesMm[i] : f.sizeMm;
    r.note = f.note;
    r.confidence = confidenceName(f.confidence);
    r.keyImages = f.keyImages;
    c.findings.push_back(std::move(r));
  }
  for (const auto& m : in.measurements) {
    MeasurementRow r{m.name, measurementKindName(m.data.kind), "", ""};
    if (auto v = measurementValue(m.data)) {
      r.value = oneDecimal(v->value);
      r.unit = v->unit;
    }
    c.measurements.push_back(std::move(r));
  }
  progress.setFraction(0.05);

  // The lumen profile: the path's lumen, or the one the path was computed in prepared again from
  // the mask (the one preparation, Centerline.h).
  if (in.hasPath && (in.lumen || in.mask)) {
    std::string why;
    try {
      std::shared_ptr<const Volume> lumen = in.lumen;
      if (!lumen)
        lumen = std::make_shared<const Volume>(
            path::prepareLumen(measure::selectLabel(*in.mask, in.label),
                               {in.path.fillCavities, in.path.closeMm}, progress.sub(0.05, 0.3)));
      const measure::LumenProfile profile =
          measure::computeProfile(*lumen, in.path.pointsMm, {}, progress.sub(0.3, 0.9));
      c.stenoses = profile.stenoses;
      c.profilePng = detail::encodePng(detail::profilePlot(profile, c.findings));
    } catch (const Canceled&) {
      throw;
    } catch (const Error& e) {
      why = e.what();
    }
    if (!why.empty()) c.procedure.emplace_back("Lumen profile", "not available: " + why);
  }
  c.procedure.emplace_back("Stenoses (diameter >= 20 %)", c.profilePng.empty()
                                                              ? std::string("-")
                                                              : std::to_string(c.stenoses.size()));
  c.overviewPng = in.overviewPng;
  progress.setFraction(1);
  return c;
}

}  // namespace viren::report
