#include "Thumbnail.h"

#include <gdcmAttribute.h>
#include <gdcmImageReader.h>
#include <gdcmPhotometricInterpretation.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

namespace viren::dicomnet {

namespace {

/// The first number of a multi-valued decimal string ("40\400" -> 40); false when absent.
bool firstNumber(const gdcm::DataSet& ds, const gdcm::Tag& tag, double* out) {
  if (!ds.FindDataElement(tag)) return false;
  const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
  if (!bv) return false;
  std::string s(bv->GetPointer(), bv->GetLength());
  s = s.substr(0, s.find('\\'));
  std::istringstream in(s);
  double v = 0;
  if (!(in >> v) || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

template <typename T>
void toDoubles(const char* p, std::size_t n, std::vector<double>& out) {
  const T* v = reinterpret_cast<const T*>(p);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(v[i]);
}

bool decodeGrey(const gdcm::PixelFormat& pf, const char* p, std::size_t n,
                std::vector<double>& out) {
  switch (pf.GetScalarType()) {
    case gdcm::PixelFormat::UINT8:
      toDoubles<std::uint8_t>(p, n, out);
      return true;
    case gdcm::PixelFormat::INT8:
      toDoubles<std::int8_t>(p, n, out);
      return true;
    case gdcm::PixelFormat::UINT12:
    case gdcm::PixelFormat::UINT16:
      toDoubles<std::uint16_t>(p, n, out);
      return true;
    case gdcm::PixelFormat::INT12:
    case gdcm::PixelFormat::INT16:
      toDoubles<std::int16_t>(p, n, out);
      return true;
    case gdcm::PixelFormat::UINT32:
      toDoubles<std::uint32_t>(p, n, out);
      return true;
    case gdcm::PixelFormat::INT32:
      toDoubles<std::int32_t>(p, n, out);
      return true;
    case gdcm::PixelFormat::FLOAT32:
      toDoubles<float>(p, n, out);
      return true;
    case gdcm::PixelFormat::FLOAT64:
      toDoubles<double>(p, n, out);
      return true;
    default:
      return false;
  }
}

QImage fail(std::string* why, const std::string& text) {
  if (why) *why = text;
  return {};
}

}  // namespace

QImage renderThumbnail(const std::string& file, int size, std::string* why) {
  gdcm::Trace::WarningOff();
  gdcm::ImageReader reader;
  reader.SetFileName(file.c_str());
  if (!reader.Read()) return fail(why, "GDCM cannot read an image from " + file);
  const gdcm::Image& img = reader.GetImage();
  const unsigned* dims = img.GetDimensions();
  const int cols = static_cast<int>(dims[0]), rows = static_cast<int>(dims[1]);
  if (cols <= 0 || rows <= 0) return fail(why, file + " has no image");
  const gdcm::PixelFormat pf = img.GetPixelFormat();
  std::vector<char> buf(img.GetBufferLength());
  if (buf.empty() || !img.GetBuffer(buf.data()))
    return fail(why, "cannot decode the pixel data of " + file);
  const std::size_t n = static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  QImage out;
  if (pf.GetSamplesPerPixel() == 3 && pf.GetBitsAllocated() == 8) {
    if (buf.size() < 3 * n) return fail(why, file + ": short colour pixel data");
    out = QImage(reinterpret_cast<const uchar*>(buf.data()), cols, rows, 3 * cols,
                 QImage::Format_RGB888)
              .copy();
  } else if (pf.GetSamplesPerPixel() == 1) {
    if (buf.size() < n * pf.GetPixelSize()) return fail(why, file + ": short pixel data");
    std::vector<double> v;
    if (!decodeGrey(pf, buf.data(), n, v))
      return fail(why, file + ": unsupported pixel format " + pf.GetScalarTypeAsString());
    // The window is in rescaled units (HU for CT); the stored values are rescaled first.
    const double slope = img.GetSlope(), intercept = img.GetIntercept();
    if (slope != 1.0 || intercept != 0.0)
      for (double& x : v) x = x * slope + intercept;
    const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
    double centre = 0, width = 0, lo = 0, hi = 0;
    if (firstNumber(ds, gdcm::Tag(0x0028, 0x1050), &centre) &&
        firstNumber(ds, gdcm::Tag(0x0028, 0x1051), &width) && width >= 1) {
      lo = centre - width / 2;
      hi = centre + width / 2;
    } else {
      const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
      lo = *mn;
      hi = *mx;
    }
    const double scale = hi > lo ? 255.0 / (hi - lo) : 0.0;
    const bool invert =
        img.GetPhotometricInterpretation() == gdcm::PhotometricInterpretation::MONOCHROME1;
    out = QImage(cols, rows, QImage::Format_Grayscale8);
    for (int y = 0; y < rows; ++y) {
      uchar* line = out.scanLine(y);
      for (int x = 0; x < cols; ++x) {
        const double g =
            std::clamp((v[static_cast<std::size_t>(y) * cols + x] - lo) * scale, 0.0, 255.0);
        line[x] = static_cast<uchar>(std::lround(invert ? 255.0 - g : g));
      }
    }
  } else {
    return fail(why, file + ": " + std::to_string(pf.GetSamplesPerPixel()) +
                         " samples per pixel are not shown");
  }
  return out.scaled(size, size, Qt::KeepAspectRatio, Qt::SmoothTransformation);
}

bool ThumbnailCache::contains(const QString& uid) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return images_.contains(uid);
}

QImage ThumbnailCache::get(const QString& uid) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return images_.value(uid);
}

void ThumbnailCache::put(const QString& uid, const QImage& image) {
  std::lock_guard<std::mutex> lock(mutex_);
  images_.insert(uid, image);
}

void ThumbnailCache::putFailed(const QString& uid) { put(uid, QImage()); }

bool ThumbnailCache::failed(const QString& uid) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = images_.find(uid);
  return it != images_.end() && it->isNull();
}

void ThumbnailCache::remove(const QString& uid) {
  std::lock_guard<std::mutex> lock(mutex_);
  images_.remove(uid);
}

}  // namespace viren::dicomnet
