#include "viren/measure/Profile.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "viren/core/Error.h"
#include "viren/nav/PathFrames.h"

namespace viren::measure {

namespace {

QJsonArray vec(const Vec3& v) { return QJsonArray{v[0], v[1], v[2]}; }

std::string mm(double v) {
  std::ostringstream s;
  s << std::setprecision(1) << std::fixed << v;
  return s.str();
}

}  // namespace

Volume selectLabel(const Volume& mask, int label) {
  Volume out(mask.geometry(), ScalarType::UInt8);
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  const std::int64_t n = mask.geometry().voxelCount();
  std::int64_t selected = 0;
  dispatchScalar(mask.scalarType(), const_cast<void*>(mask.data()), [&](auto* p) {
    for (std::int64_t i = 0; i < n; ++i) {
      const double v = static_cast<double>(p[i]);
      // NaN compares unequal to everything, so it is background in both branches.
      const bool in = label > 0 ? v == label : (v != 0 && !std::isnan(v));
      o[i] = in ? 1 : 0;
      selected += in ? 1 : 0;
    }
  });
  if (selected == 0)
    throw Error(label > 0 ? "the mask has no voxel of label " + std::to_string(label)
                          : std::string("the mask has no object voxels"));
  out.metadata() = mask.metadata();
  return out;
}

LumenProfile computeProfile(const Volume& lumen, const std::vector<Vec3>& pathMm,
                            const ProfileOptions& o, const Progress::Range& progress) {
  if (!(o.stepMm > 0) || !std::isfinite(o.stepMm))
    throw Error("the profile's step must be a positive number of mm");
  const nav::PathFrames frames(pathMm);  // throws for fewer than two distinct points
  if (!std::isfinite(frames.length()))
    throw Error("the path's length is not a finite number of mm: its points are not in one volume");
  LumenProfile profile;
  profile.lengthMm = frames.length();
  profile.stepMm = o.stepMm;
  const double count = std::floor(profile.lengthMm / o.stepMm + 1e-9) + 1;
  if (count > 100000)
    throw Error("a step of " + std::to_string(o.stepMm) +
                " mm gives more than 100000 samples on a " + mm(profile.lengthMm) +
                " mm path: use a larger step");
  const LinearSampler sampler(lumen, 0);
  const auto n = static_cast<std::size_t>(count);
  profile.samples.reserve(n);
  CrossSectionOptions section = o.section;
  for (std::size_t k = 0; k < n; ++k) {
    progress.throwIfCanceled();
    const double s = std::min(static_cast<double>(k) * o.stepMm, profile.lengthMm);
    const nav::PathFrame f = frames.at(s);
    ProfileSample sample;
    sample.sMm = s;
    sample.section = measureCrossSection(sampler, nav::fromGlm(f.position), nav::fromGlm(f.tangent),
                                         nav::fromGlm(f.normal), section);
    if (!sample.section.inObject) {
      const Vec3 p = sample.section.pointMm;
      throw Error("the path leaves the mask's object at s = " + mm(s) + " mm (" + mm(p[0]) + ", " +
                  mm(p[1]) + ", " + mm(p[2]) +
                  "): is it the path of this mask (and of this label)?");
    }
    // The next plane starts at a square that holds this section with a margin, so a narrow
    // vessel is not sampled on a colon-sized square; it still doubles where the lumen widens.
    section.initialHalfWidthMm =
        std::max(4.0, 0.75 * sample.section.maxDiameterMm + 2 * lumen.geometry().spacing[0]);
    profile.samples.push_back(std::move(sample));
    progress.setFraction(static_cast<double>(k + 1) / static_cast<double>(n));
  }
  profile.stenoses = findStenoses(profile.samples, o.stenosis);
  return profile;
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  const double upper = *mid;
  return (*std::max_element(v.begin(), mid) + upper) / 2;
}

/// Linear interpolation of a sample quantity at arc length s.
template <typename F>
double interpolateAt(const std::vector<ProfileSample>& samples, double s, F value) {
  if (s <= samples.front().sMm) return value(samples.front());
  for (std::size_t k = 1; k < samples.size(); ++k)
    if (samples[k].sMm >= s) {
      const double a = samples[k - 1].sMm, b = samples[k].sMm;
      const double t = b > a ? (s - a) / (b - a) : 0;
      return value(samples[k - 1]) * (1 - t) + value(samples[k]) * t;
    }
  return value(samples.back());
}

Stenosis makeStenosis(const std::vector<ProfileSample>& samples, std::size_t i, double dRef,
                      double aRef) {
  const CrossSection& c = samples[i].section;
  Stenosis st;
  st.sMm = samples[i].sMm;
  st.pointMm = c.pointMm;
  st.minDiameterMm = c.equivalentDiameterMm;
  st.minAreaMm2 = c.areaMm2;
  st.referenceDiameterMm = dRef;
  st.referenceAreaMm2 = aRef;
  st.diameterStenosisPercent = dRef > 0 ? 100 * (1 - c.equivalentDiameterMm / dRef) : 0;
  st.areaStenosisPercent = aRef > 0 ? 100 * (1 - c.areaMm2 / aRef) : 0;
  return st;
}

}  // namespace

std::vector<Stenosis> findStenoses(const std::vector<ProfileSample>& samples,
                                   const StenosisOptions& o) {
  std::vector<Stenosis> found;
  const std::size_t n = samples.size();
  if (n < 3) return found;
  std::vector<double> d(n), a(n);
  for (std::size_t k = 0; k < n; ++k) {
    d[k] = samples[k].section.equivalentDiameterMm;
    a[k] = samples[k].section.areaMm2;
  }
  const auto diameterOf = [](const ProfileSample& p) { return p.section.equivalentDiameterMm; };
  const auto areaOf = [](const ProfileSample& p) { return p.section.areaMm2; };

  if (o.referenceS.first <= o.referenceS.second) {
    // Two references the user picked: the narrowest sample between them against their mean.
    const double s0 = o.referenceS.first, s1 = o.referenceS.second;
    std::size_t best = n;
    for (std::size_t k = 0; k < n; ++k)
      if (samples[k].sMm >= s0 && samples[k].sMm <= s1 && (best == n || d[k] < d[best])) best = k;
    if (best == n) return found;
    const double dRef =
        (interpolateAt(samples, s0, diameterOf) + interpolateAt(samples, s1, diameterOf)) / 2;
    const double aRef =
        (interpolateAt(samples, s0, areaOf) + interpolateAt(samples, s1, areaOf)) / 2;
    Stenosis st = makeStenosis(samples, best, dRef, aRef);
    st.startMm = s0;
    st.endMm = s1;
    found.push_back(st);
    return found;
  }

  const double step = std::max(1e-9, samples[1].sMm - samples[0].sMm);
  const double window =
      o.referenceWindowMm > 0 ? o.referenceWindowMm : std::max(5.0, 2 * median(d));
  const auto windowSamples = static_cast<std::ptrdiff_t>(std::ceil(window / step));
  const std::ptrdiff_t m = std::max<std::ptrdiff_t>(1, windowSamples / 4);
  const double threshold = o.minStenosisPercent / 100;
  // A sample belongs to a narrowing while it is this much below the reference.
  const double healthy = 1 - std::max(0.05, threshold / 2);
  const auto last = static_cast<std::ptrdiff_t>(n) - 1;

  // Candidates: samples that are the minimum of their neighbourhood, deepest first, so a
  // narrowing is graded at its narrowest point and its shallower minima are skipped.
  std::vector<std::size_t> candidates;
  for (std::ptrdiff_t i = 0; i <= last; ++i) {
    bool minimum = d[i] > 0;
    for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, i - m);
         minimum && j <= std::min(last, i + m); ++j)
      if (d[j] < d[i]) minimum = false;
    if (minimum) candidates.push_back(static_cast<std::size_t>(i));
  }
  std::sort(candidates.begin(), candidates.end(),
            [&](std::size_t x, std::size_t y) { return d[x] < d[y]; });
  std::vector<char> used(n, 0);
  for (const std::size_t c : candidates) {
    if (used[c]) continue;
    const auto i = static_cast<std::ptrdiff_t>(c);
    std::ptrdiff_t lo = i, hi = i;
    double dRef = 0, aRef = 0;
    // The narrowing's extent and its reference depend on each other: the reference is the
    // median of the healthy windows beside the extent, the extent is where the diameter stays
    // below the reference. A few rounds settle it (a Gaussian narrowing in two or three).
    for (int round = 0; round < 5; ++round) {
      std::vector<double> refD, refA;
      for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, lo - windowSamples); j < lo; ++j)
        refD.push_back(d[j]), refA.push_back(a[j]);
      for (std::ptrdiff_t j = hi + 1; j <= std::min(last, hi + windowSamples); ++j)
        refD.push_back(d[j]), refA.push_back(a[j]);
      if (refD.empty()) break;
      dRef = median(refD);
      aRef = median(refA);
      std::ptrdiff_t nlo = i, nhi = i;
      while (nlo > 0 && d[nlo - 1] < healthy * dRef) --nlo;
      while (nhi < last && d[nhi + 1] < healthy * dRef) ++nhi;
      if (nlo == lo && nhi == hi) break;
      lo = nlo, hi = nhi;
    }
    for (std::ptrdiff_t j = lo; j <= hi; ++j) used[j] = 1;
    if (!(dRef > 0) || 1 - d[i] / dRef < threshold) continue;
    Stenosis st = makeStenosis(samples, c, dRef, aRef);
    st.startMm = samples[lo].sMm;
    st.endMm = samples[hi].sMm;
    found.push_back(st);
  }
  std::sort(found.begin(), found.end(),
            [](const Stenosis& x, const Stenosis& y) { return x.sMm < y.sMm; });
  return found;
}

std::string profileToJson(const LumenProfile& p) {
  QJsonObject root;
  root["length_mm"] = p.lengthMm;
  root["step_mm"] = p.stepMm;
  QJsonArray samples;
  for (const ProfileSample& s : p.samples) {
    const CrossSection& c = s.section;
    QJsonObject j;
    j["s_mm"] = s.sMm;
    j["point_mm"] = vec(c.pointMm);
    j["tangent"] = vec(c.tangent);
    j["area_mm2"] = c.areaMm2;
    j["perimeter_mm"] = c.perimeterMm;
    j["equivalent_diameter_mm"] = c.equivalentDiameterMm;
    j["min_diameter_mm"] = c.minDiameterMm;
    j["max_diameter_mm"] = c.maxDiameterMm;
    j["inscribed_diameter_mm"] = c.inscribedDiameterMm;
    j["min_caliper_mm"] =
        QJsonArray{vec(c.toWorld(c.feret.minCaliper[0])), vec(c.toWorld(c.feret.minCaliper[1]))};
    j["max_caliper_mm"] =
        QJsonArray{vec(c.toWorld(c.feret.maxCaliper[0])), vec(c.toWorld(c.feret.maxCaliper[1]))};
    j["truncated"] = c.truncated;
    samples.append(j);
  }
  root["samples"] = samples;
  QJsonArray stenoses;
  for (const Stenosis& st : p.stenoses) {
    QJsonObject j;
    j["s_mm"] = st.sMm;
    j["point_mm"] = vec(st.pointMm);
    j["min_diameter_mm"] = st.minDiameterMm;
    j["reference_diameter_mm"] = st.referenceDiameterMm;
    j["diameter_stenosis_percent"] = st.diameterStenosisPercent;
    j["area_stenosis_percent"] = st.areaStenosisPercent;
    j["min_area_mm2"] = st.minAreaMm2;
    j["reference_area_mm2"] = st.referenceAreaMm2;
    j["start_mm"] = st.startMm;
    j["end_mm"] = st.endMm;
    stenoses.append(j);
  }
  root["stenoses"] = stenoses;
  return QJsonDocument(root).toJson(QJsonDocument::Indented).toStdString();
}

std::string profileToCsv(const LumenProfile& p) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "s_mm,point_mm_x,point_mm_y,point_mm_z,tangent_x,tangent_y,tangent_z,area_mm2,"
         "perimeter_mm,equivalent_diameter_mm,min_diameter_mm,max_diameter_mm,"
         "inscribed_diameter_mm\n";
  for (const ProfileSample& s : p.samples) {
    const CrossSection& c = s.section;
    out << s.sMm << ',' << c.pointMm[0] << ',' << c.pointMm[1] << ',' << c.pointMm[2] << ','
        << c.tangent[0] << ',' << c.tangent[1] << ',' << c.tangent[2] << ',' << c.areaMm2 << ','
        << c.perimeterMm << ',' << c.equivalentDiameterMm << ',' << c.minDiameterMm << ','
        << c.maxDiameterMm << ',' << c.inscribedDiameterMm << '\n';
  }
  return out.str();
}

}  // namespace viren::measure
