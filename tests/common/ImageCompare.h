#pragma once
// Screenshot comparison against stored baselines (tests/baselines/NAME.png), f3d style: a
// missing baseline fails and saves the image so it can be reviewed and committed; setting
// VIREN_UPDATE_BASELINES=1 rewrites baselines.
#include <QColor>
#include <QDir>
#include <QImage>
#include <QString>
#include <algorithm>
#include <cstdlib>
#include <string>

namespace viren::test {

/// Mean brightness of an image (0..255).
inline double meanLevel(const QImage& img0) {
  const QImage img = img0.convertToFormat(QImage::Format_RGB32);
  double sum = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QRgb p = img.pixel(x, y);
      sum += (qRed(p) + qGreen(p) + qBlue(p)) / 3.0;
    }
  return sum / std::max(1, img.width() * img.height());
}

struct ImageDiff {
  bool sameSize = false;
  double fractionDifferent = 1.0;  ///< pixels whose max channel difference exceeds the tolerance
  double meanAbsDiff = 255.0;      ///< mean absolute difference over all channels
};

inline ImageDiff compareImages(const QImage& a0, const QImage& b0, int channelTolerance) {
  ImageDiff d;
  const QImage a = a0.convertToFormat(QImage::Format_RGB32);
  const QImage b = b0.convertToFormat(QImage::Format_RGB32);
  if (a.size() != b.size() || a.isNull()) return d;
  d.sameSize = true;
  long long differing = 0;
  double sum = 0;
  for (int y = 0; y < a.height(); ++y) {
    const QRgb* la = reinterpret_cast<const QRgb*>(a.constScanLine(y));
    const QRgb* lb = reinterpret_cast<const QRgb*>(b.constScanLine(y));
    for (int x = 0; x < a.width(); ++x) {
      const int dr = std::abs(qRed(la[x]) - qRed(lb[x]));
      const int dg = std::abs(qGreen(la[x]) - qGreen(lb[x]));
      const int db = std::abs(qBlue(la[x]) - qBlue(lb[x]));
      sum += dr + dg + db;
      if (std::max({dr, dg, db}) > channelTolerance) ++differing;
    }
  }
  const double n = double(a.width()) * a.height();
  d.fractionDifferent = differing / n;
  d.meanAbsDiff = sum / (3 * n);
  return d;
}

/// Pixels of `img` within `tol` of `c` in every channel.
inline int countColourPixels(const QImage& img0, const QColor& c, int tol) {
  const QImage img = img0.convertToFormat(QImage::Format_RGB32);
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QRgb p = img.pixel(x, y);
      n += std::abs(qRed(p) - c.red()) <= tol && std::abs(qGreen(p) - c.green()) <= tol &&
           std::abs(qBlue(p) - c.blue()) <= tol;
    }
  return n;
}

/// Compares `actual` with tests/baselines/<name>.png. Returns an empty string when it matches
/// (at most `maxFraction` of pixels differ by more than `channelTolerance`), else the reason.
inline std::string checkBaseline(const QImage& actual, const QString& name, int channelTolerance,
                                 double maxFraction) {
  const QString baseline = QString(VIREN_SOURCE_DIR) + "/tests/baselines/" + name + ".png";
  const QString outDir = QString(VIREN_BINARY_DIR) + "/tests/output";
  QDir().mkpath(outDir);
  const QString outPath = outDir + "/" + name + ".png";
  actual.save(outPath);
  const char* update = std::getenv("VIREN_UPDATE_BASELINES");
  if (update && std::string(update) == "1") {
    actual.save(baseline);
    return {};
  }
  QImage base(baseline);
  if (base.isNull())
    return "no baseline " + baseline.toStdString() + "; the rendered image is in " +
           outPath.toStdString() + " (review it, then copy it there)";
  const ImageDiff d = compareImages(actual, base, channelTolerance);
  if (!d.sameSize)
    return "size differs from the baseline: " + std::to_string(actual.width()) + "x" +
           std::to_string(actual.height()) + " vs " + std::to_string(base.width()) + "x" +
           std::to_string(base.height()) + " (actual: " + outPath.toStdString() + ")";
  if (d.fractionDifferent > maxFraction)
    return std::to_string(d.fractionDifferent * 100) + " % of pixels differ from the baseline (" +
           "allowed " + std::to_string(maxFraction * 100) + " %, mean abs diff " +
           std::to_string(d.meanAbsDiff) + "); actual: " + outPath.toStdString();
  return {};
}

}  // namespace viren::test
