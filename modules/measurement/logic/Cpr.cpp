#include "viren/measure/Cpr.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "PlaneAxes.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"
#include "viren/measure/Sampling.h"
#include "viren/nav/PathFrames.h"

namespace viren::measure {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxPixels = 64.0 * 1024 * 1024;

/// `v` rotated by `angle` (radians) about the unit axis `a` (Rodrigues).
Vec3 rotateAbout(const Vec3& v, const Vec3& a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return add(add(scale(v, c), scale(cross(a, v), s)), scale(a, dot(a, v) * (1 - c)));
}

Vec3 unit(const Vec3& v) {
  const double l = norm(v);
  return l > 0 ? scale(v, 1 / l) : v;
}

void checkSize(double columns, double rows) {
  if (!(columns * rows <= kMaxPixels)) {
    std::ostringstream s;
    s.precision(0);
    s << std::fixed << "the reformatted image would have " << columns << " x " << rows
      << " pixels (at most 64 Mi): use a larger spacing or a smaller width";
    throw Error(s.str());
  }
}

void fillRows(const Volume& volume, CprImage& img, const Progress::Range& progress) {
  const double low = volume.range().first;
  const LinearSampler sampler(volume, low);
  img.values.resize(static_cast<std::size_t>(img.columns) * img.rows);
  for (int r = 0; r < img.rows; ++r) {
    progress.throwIfCanceled();
    const Vec3 i0 =
        sampler.index(add(img.rowPointMm[r], scale(img.rowDirection[r], img.rowOffsetMm[r])));
    const Vec3 di = sampler.indexOffset(scale(img.rowDirection[r], img.spacingMm));
    for (int c = 0; c < img.columns; ++c)
      img.values[static_cast<std::size_t>(r) * img.columns + c] =
          static_cast<float>(sampler.atIndex(add(i0, scale(di, c))));
    progress.setFraction(static_cast<double>(r + 1) / img.rows);
  }
}

}  // namespace

const char* cprModeName(CprMode m) {
  return m == CprMode::Stretched ? "stretched" : "straightened";
}

CprMode parseCprMode(const std::string& s) {
  if (s == "straightened") return CprMode::Straightened;
  if (s == "stretched") return CprMode::Stretched;
  throw Error("unknown CPR mode '" + s + "': use straightened or stretched");
}

Vec3 CprImage::worldAt(double column, int row) const {
  return add(rowPointMm[row], scale(rowDirection[row], rowOffsetMm[row] + column * spacingMm));
}

CprImage curvedPlanarReformation(const Volume& volume, const std::vector<Vec3>& pathMm,
                                 const CprOptions& o, const Progress::Range& progress) {
  if (!(o.widthMm > 0) || !std::isfinite(o.widthMm))
    throw Error("the CPR's width must be positive");
  if (!std::isfinite(o.angleDeg)) throw Error("the CPR's angle must be a finite number");
  const Vec3& sp = volume.geometry().spacing;
  const double h = o.spacingMm > 0 ? o.spacingMm : std::min({sp[0], sp[1], sp[2]});
  if (!std::isfinite(h)) throw Error("the CPR's spacing must be a positive number of mm");
  const nav::PathFrames frames(pathMm);
  if (!std::isfinite(frames.length()))
    throw Error("the path's length is not a finite number of mm: its points are not in one volume");
  const double angle = o.angleDeg * kPi / 180;
  CprImage img;
  img.spacingMm = h;
  img.mode = o.mode;
  img.angleDeg = o.angleDeg;

  if (o.mode == CprMode::Straightened) {
    const double half = std::round(o.widthMm / (2 * h));
    const double rows = std::floor(frames.length() / h + 1e-9) + 1;
    checkSize(2 * half + 1, rows);
    img.columns = static_cast<int>(2 * half + 1);
    img.rows = static_cast<int>(rows);
    for (int r = 0; r < img.rows; ++r) {
      const nav::PathFrame f = frames.at(r * h);
      const Vec3 t = nav::fromGlm(f.tangent), n = nav::fromGlm(f.normal);
      img.rowS.push_back(f.s);
      img.rowPointMm.push_back(nav::fromGlm(f.position));
      img.rowDirection.push_back(rotateAbout(n, t, angle));
      img.rowOffsetMm.push_back(-half * h);
      img.pathColumn.push_back(half);
    }
  } else {
    // The vector of interest: across the chord from the first to the last point (the path's
    // overall direction), starting from the first frame's normal, rotated about the chord.
    const auto& fr = frames.frames();
    Vec3 axis = unit(sub(nav::fromGlm(fr.back().position), nav::fromGlm(fr.front().position)));
    if (!(norm(axis) > 0.5)) axis = nav::fromGlm(fr.front().tangent);  // a closed loop
    const Vec3 v0 = detail::unitAcross(nav::fromGlm(fr.front().normal), axis);
    const Vec3 v = unit(rotateAbout(v0, axis, angle));
    // Length across v along the path, per frame: rows are spaced evenly in it.
    const Vec3 p0 = nav::fromGlm(fr.front().position);
    std::vector<double> across(fr.size(), 0.0);
    for (std::size_t k = 1; k < fr.size(); ++k) {
      const Vec3 d = sub(nav::fromGlm(fr[k].position), nav::fromGlm(fr[k - 1].position));
      across[k] = across[k - 1] + norm(sub(d, scale(v, dot(d, v))));
    }
    const double rows = std::floor(across.back() / h + 1e-9) + 1;
    if (!(across.back() > 0))
      throw Error("the path runs along the CPR's direction: rotate it (--angle)");
    double lo = 0, hi = 0;
    for (const auto& f : fr) {
      const double x = dot(sub(nav::fromGlm(f.position), p0), v);
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    const double first = lo - o.widthMm / 2;
    const double columns = std::floor((hi - lo + o.widthMm) / h) + 1;
    checkSize(columns, rows);
    img.columns = static_cast<int>(columns);
    img.rows = static_cast<int>(rows);
    std::size_t k = 1;
    for (int r = 0; r < img.rows; ++r) {
      const double want = r * h;
      while (k + 1 < fr.size() && across[k] < want) ++k;
      const double span = across[k] - across[k - 1];
      const double t = span > 0 ? std::clamp((want - across[k - 1]) / span, 0.0, 1.0) : 0;
      const Vec3 a = nav::fromGlm(fr[k - 1].position), b = nav::fromGlm(fr[k].position);
      const Vec3 p = add(a, scale(sub(b, a), t));
      const double x = dot(sub(p, p0), v);
      img.rowS.push_back(fr[k - 1].s + t * (fr[k].s - fr[k - 1].s));
      img.rowPointMm.push_back(p);
      img.rowDirection.push_back(v);
      img.rowOffsetMm.push_back(first - x);
      img.pathColumn.push_back((x - first) / h);
    }
  }
  fillRows(volume, img, progress);
  return img;
}

void writeCprNrrd(const CprImage& img, const std::string& file) {
  std::ostringstream header;
  header.precision(12);
  header << "NRRD0004\n"
         << "# curved planar reformation (viren-cli cpr): rows along the path, columns across\n"
         << "type: float\ndimension: 2\n"
         << "sizes: " << img.columns << ' ' << img.rows << '\n'
         << "spacings: " << img.spacingMm << ' ' << img.spacingMm << '\n'
         << "units: \"mm\" \"mm\"\nkinds: domain domain\n"
         << "labels: \"across the path\" \"along the path\"\n"
         << "endian: little\nencoding: raw\n"
         << "viren_mode:=" << cprModeName(img.mode) << '\n'
         << "viren_angle_deg:=" << img.angleDeg << "\n\n";
  std::string bytes = header.str();
  const std::size_t offset = bytes.size();
  bytes.resize(offset + img.values.size() * sizeof(float));
  // x86 and ARM Linux are little-endian, as the header says.
  std::copy_n(reinterpret_cast<const char*>(img.values.data()), img.values.size() * sizeof(float),
              bytes.begin() + static_cast<std::ptrdiff_t>(offset));
  writeFileAtomically(file, bytes);
}

}  // namespace viren::measure
