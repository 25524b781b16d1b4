#include "viren/io/DicomSeriesReader.h"

#include <gdcmDataSet.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmPhotometricInterpretation.h>
#include <gdcmPixelFormat.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <new>
#include <numbers>
#include <sstream>
#include <thread>

#include "DicomScan.h"
#include "DicomStructure.h"
#include "viren/core/Error.h"
#include "viren/core/Vec3.h"
#include "viren/io/HeaderText.h"

namespace fs = std::filesystem;

namespace viren::io {

using dicom::checkStructure;
using dicom::isDicomdirName;
using dicom::mayBeDicom;
using dicom::StructureCheck;

namespace {

/// Integral within rounding of the decimal text a DS value was written as ("1.000000" or
/// "-1024.0000001"): such a rescale keeps integer voxels integers.
bool isIntegral(double v) { return std::fabs(v - std::round(v)) < 1e-9 && std::fabs(v) < 1e9; }

// Once per process: GDCM's trace switches are global, and DicomSeriesReader objects may be
// constructed on several threads.
void silenceGdcm() {
  static std::once_flag once;
  std::call_once(once, [] {
    // GDCM prints warnings and errors on stderr; the reader turns failures into IoErrors.
    gdcm::Trace::DebugOff();
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
  });
}

// ---------------------------------------------------------------------------------------------
// Decoding
// ---------------------------------------------------------------------------------------------

/// The voxel type of a series: int16 (HU of CT fit it) unless a slice's values do not, then the
/// whole series is decoded again as float32.
enum class Target { Int16, Float32 };

/// Stored pixels to HU: MONOCHROME1 inverted within the pixel format's range first (its black is
/// the high value), then slope and intercept. In integer arithmetic for int16, so that a value
/// just outside int16 is caught exactly and reported (false) rather than rounded into range.
template <typename S>
bool convertSlice(const S* src, std::size_t n, Target target, void* dst, double slope,
                  double intercept, bool invert, std::int64_t minv, std::int64_t maxv) {
  // Integer path: slope and intercept are rounded to integers only after isIntegral confirmed
  // they are, so the int64 products are exact (a 32-bit stored value times a slope below 1e9
  // stays within int64).
  if (target == Target::Int16) {
    if constexpr (std::is_floating_point_v<S>) {
      return false;
    } else {
      if (!isIntegral(slope) || !isIntegral(intercept)) return false;
      const auto is = static_cast<std::int64_t>(std::llround(slope));
      const auto ii = static_cast<std::int64_t>(std::llround(intercept));
      auto* out = static_cast<std::int16_t*>(dst);
      for (std::size_t q = 0; q < n; ++q) {
        std::int64_t raw = static_cast<std::int64_t>(src[q]);
        if (invert) raw = minv + maxv - raw;
        const std::int64_t v = raw * is + ii;
        if (v < -32768 || v > 32767) return false;
        out[q] = static_cast<std::int16_t>(v);
      }
      return true;
    }
  }
  // Float path: float input is never inverted, since MONOCHROME1 is defined on stored integer
  // values.
  auto* out = static_cast<float*>(dst);
  for (std::size_t q = 0; q < n; ++q) {
    double raw = static_cast<double>(src[q]);
    if constexpr (!std::is_floating_point_v<S>) {
      if (invert) raw = static_cast<double>(minv + maxv) - raw;
    }
    out[q] = static_cast<float>(raw * slope + intercept);
  }
  return true;
}

/// Decodes one slice into dst (columns*rows voxels of `target`). Returns false when the values
/// do not fit `target` == Int16 (the caller then reads the series again as float32).
bool decodeSlice(const DicomSliceInfo& s, Target target, void* dst, std::vector<char>& buf) {
  const std::string& path = s.path;
  // The structure is checked by our own parser (DicomStructure) first, so that a truncated or
  // corrupt file gets a precise message (sc.error) rather than GDCM's bare failure.
  StructureCheck sc = checkStructure(path);
  if (!sc.ok) throw IoError("DICOM file '" + path + "' is truncated or corrupt (" + sc.error + ")");
  gdcm::ImageReader reader;
  reader.SetFileName(path.c_str());
  if (!reader.Read())
    throw IoError("cannot read DICOM file '" + path +
                  "' (corrupt pixel data or unsupported transfer syntax " + sc.transferSyntax +
                  ")");
  const gdcm::Image& img = reader.GetImage();
  const gdcm::PixelFormat pf = img.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1)
    throw IoError("DICOM file '" + path + "' is a colour image (" +
                  std::to_string(pf.GetSamplesPerPixel()) +
                  " samples per pixel); colour images are not supported");
  const unsigned int* dims = img.GetDimensions();
  const unsigned frames = img.GetNumberOfDimensions() > 2 ? dims[2] : 1;
  // Not what the scan saw (readSeries refused multi-frame files): the file changed since.
  if (static_cast<int>(dims[0]) != s.columns || static_cast<int>(dims[1]) != s.rows || frames != 1)
    throw IoError("DICOM file '" + path + "' changed or has an unexpected size");
  const std::size_t n = static_cast<std::size_t>(s.columns) * static_cast<std::size_t>(s.rows);
  const unsigned long len = img.GetBufferLength();
  if (len != n * pf.GetPixelSize())
    throw IoError("DICOM file '" + path + "': decoded pixel data has " + std::to_string(len) +
                  " bytes, expected " + std::to_string(n * pf.GetPixelSize()));
  buf.resize(len);  // reused from slice to slice: no allocation and page faults per file
  if (!img.GetBuffer(buf.data()))
    throw IoError("cannot decode the pixel data of DICOM file '" + path +
                  "' (truncated or corrupt)");
  // Per slice: Rescale Slope/Intercept may differ from slice to slice (some PET and older CT
  // series), so the value of each file is applied to that file's pixels.
  auto [slope, intercept] = dicom::rescaleOf(reader.GetFile().GetDataSet());
  const bool invert =
      img.GetPhotometricInterpretation() == gdcm::PhotometricInterpretation::MONOCHROME1;
  const std::int64_t minv = pf.GetMin(), maxv = pf.GetMax();
  const char* p = buf.data();
  // GDCM counts 12-bit pixels as 2 bytes (GetPixelSize), so UINT12/INT12 are read as 16-bit
  // words; the length check above holds the buffer to that size.
  switch (pf.GetScalarType()) {
    case gdcm::PixelFormat::UINT8:
      return convertSlice(reinterpret_cast<const std::uint8_t*>(p), n, target, dst, slope,
                          intercept, invert, minv, maxv);
    case gdcm::PixelFormat::INT8:
      return convertSlice(reinterpret_cast<const std::int8_t*>(p), n, target, dst, slope, intercept,
                          invert, minv, maxv);
    case gdcm::PixelFormat::UINT12:
    case gdcm::PixelFormat::UINT16:
      return convertSlice(reinterpret_cast<const std::uint16_t*>(p), n, target, dst, slope,
                          intercept, invert, minv, maxv);
    case gdcm::PixelFormat::INT12:
    case gdcm::PixelFormat::INT16:
      return convertSlice(reinterpret_cast<const std::int16_t*>(p), n, target, dst, slope,
                          intercept, invert, minv, maxv);
    case gdcm::PixelFormat::UINT32:
      return convertSlice(reinterpret_cast<const std::uint32_t*>(p), n, target, dst, slope,
                          intercept, invert, minv, maxv);
    case gdcm::PixelFormat::INT32:
      return convertSlice(reinterpret_cast<const std::int32_t*>(p), n, target, dst, slope,
                          intercept, invert, minv, maxv);
    case gdcm::PixelFormat::FLOAT32:
      return convertSlice(reinterpret_cast<const float*>(p), n, target, dst, slope, intercept,
                          false, 0, 0);
    case gdcm::PixelFormat::FLOAT64:
      return convertSlice(reinterpret_cast<const double*>(p), n, target, dst, slope, intercept,
                          false, 0, 0);
    default:
      break;
  }
  throw IoError("DICOM file '" + path + "' has an unsupported pixel format (" +
                std::string(pf.GetScalarTypeAsString()) + ", " +
                std::to_string(pf.GetBitsAllocated()) + " bits allocated)");
}

/// Decodes all slices (in order) into `base`, on up to `threads` threads. Returns false when
/// Int16 does not fit. Rethrows the first error (IoError, Canceled).
bool decodeAll(const std::vector<const DicomSliceInfo*>& order, Target target, char* base,
               std::size_t sliceBytes, const Progress::Range& progress, unsigned threads) {
  const std::size_t n = order.size();
  // Work sharing: each thread takes the next slice index from `next`, so slow files (JPEG
  // 2000) do not stall a fixed partition. Each slice has its own destination, so the threads
  // write disjoint memory and need no lock; only the first error is kept (under `mutex`).
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false}, doesNotFit{false};
  std::exception_ptr error;
  std::mutex mutex;
  auto work = [&] {
    // Per thread: the decode buffer is reused from slice to slice (see decodeSlice).
    std::vector<char> scratch;
    while (!stop.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= n) return;
      try {
        progress.throwIfCanceled();
        const DicomSliceInfo& s = *order[k];
        bool ok;
        try {
          ok = decodeSlice(s, target, base + k * sliceBytes, scratch);
        } catch (const Error&) {
          throw;
        } catch (const std::bad_alloc&) {
          throw IoError("not enough memory to decode DICOM file '" + s.path + "'");
        } catch (const std::exception& e) {
          throw IoError("cannot decode DICOM file '" + s.path + "': " + e.what());
        }
        if (!ok) {
          doesNotFit = true;
          stop = true;
          return;
        }
        const std::size_t d = done.fetch_add(1) + 1;
        // Called from the worker threads: Progress keeps its fraction in an atomic, and an observer
        // must be thread-safe (Progress.h).
        progress.setFraction(static_cast<double>(d) / static_cast<double>(n));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  // No more threads than slices; a single thread runs on the caller's thread, without spawning.
  threads = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), n));
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
  return !doesNotFit.load();
}

// How a series is named in messages: its description, else its number, else its folder.
std::string seriesName(const DicomSeriesInfo& s) {
  if (!s.description.empty()) return "'" + s.description + "'";
  if (!s.seriesNumber.empty()) return "number " + s.seriesNumber;
  return "in " + s.folder;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// DicomSeriesInfo / DicomSeriesReader
// ---------------------------------------------------------------------------------------------

// One line per series for the series chooser and the "other_series" note.
std::string DicomSeriesInfo::label() const {
  std::ostringstream o;
  if (!seriesNumber.empty()) o << '#' << seriesNumber << ' ';
  o << (modality.empty() ? "?" : modality) << " \"" << description << "\", " << fileCount()
    << (fileCount() == 1 ? " file, " : " files, ") << dimensions[0] << " x " << dimensions[1];
  return o.str();
}

// Decoding threads: as many as the hardware has, at most 4 (each holds its own GDCM reader and
// slice buffer while it decodes).
DicomSeriesReader::DicomSeriesReader() {
  silenceGdcm();
  const unsigned hw = std::thread::hardware_concurrency();
  maxThreads_ = std::clamp(hw == 0 ? 1u : hw, 1u, 4u);
}

// A file we can read as a slice: DICOM, structurally complete, not a DICOMDIR, with pixel
// data (structured reports and presentation states in a series folder are not slices).
bool DicomSeriesReader::isDicomFile(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  StructureCheck sc = checkStructure(path);
  return sc.dicom && sc.ok && !sc.directory && sc.hasPixelData;
}

int DicomSeriesReader::canRead(const std::string& path) const {
  try {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      // A quick look only: canRead has no progress or cancel and may run before any progress
      // bar is shown. Up to kQuickLookFiles files (kQuickLookEntries entries) are sniffed: a
      // DICOM file among them is a sure answer; a folder seen to its end without one is not
      // DICOM; a larger folder may be, and read() searches all of it (progress and cancel).
      constexpr int kQuickLookFiles = 256, kQuickLookEntries = 2048;
      int files = 0, entries = 0;
      fs::recursive_directory_iterator it(path, fs::directory_options::skip_permission_denied, ec),
          end;
      for (; !ec && it != end; it.increment(ec)) {
        if (++entries > kQuickLookEntries || files >= kQuickLookFiles) return 1;
        std::error_code e2;
        if (!it->is_regular_file(e2) || isDicomdirName(it->path().string())) continue;
        ++files;
        const std::string file = it->path().string();
        if (mayBeDicom(file) && isDicomFile(file)) return 2;
      }
      return 0;
    }
    // mayBeDicom, a cheap look at the first 132 bytes, spares parsing every non-DICOM file.
    return mayBeDicom(path) && isDicomFile(path) ? 2 : 0;
  } catch (...) {
    // canRead must never throw: it is asked of every registered reader for every path.
    return 0;
  }
}

std::vector<DicomSeriesInfo> DicomSeriesReader::scanFolder(const std::string& dir,
                                                           const Progress::Range& progress) const {
  return dicom::scanFolder(dir, true, progress);
}

// A folder is scanned and the first series of the scan read (the one with the most files, see
// the header); a single file selects the series it belongs to among all series of its folder
// (scanned without recursion), so that opening one slice opens the whole stack.
Volume DicomSeriesReader::read(const std::string& path, const Progress::Range& progress,
                               const ReadOptions& /*options*/) const {
  std::error_code ec;
  std::vector<DicomSeriesInfo> series;
  std::size_t chosen = 0;
  // The scan's share of the bar: parsing the headers costs about a third of reading a series,
  // and a folder with many other files is all scan.
  constexpr double kScan = 0.3;
  if (fs::is_directory(path, ec)) {
    series = dicom::scanFolder(path, true, progress.sub(0.0, kScan));
  } else if (fs::is_regular_file(path, ec)) {
    if (!isDicomFile(path)) throw IoError("not a DICOM file (or truncated): " + path);
    fs::path parent = fs::path(path).parent_path();
    if (parent.empty()) parent = ".";
    series = dicom::scanFolder(parent.string(), false, progress.sub(0.0, kScan));
    // Paths are compared canonically: the user's path and the scan's may differ by "./", a
    // symbolic link or redundant separators.
    const fs::path self = fs::weakly_canonical(path, ec);
    bool found = false;
    for (std::size_t s = 0; s < series.size() && !found; ++s)
      for (const auto& slice : series[s].slices)
        if (fs::weakly_canonical(slice.path, ec) == self) {
          chosen = s;
          found = true;
          break;
        }
    if (!found) throw IoError("DICOM file '" + path + "' holds no readable image");
  } else {
    throw IoError("no such file or folder: " + path);
  }

  Volume v = readSeries(series[chosen], progress.sub(kScan, 1.0));
  // Other series of the folder are listed in the metadata (other_series), so the user can tell
  // that the folder held more than the one read.
  std::string others;
  for (std::size_t s = 0; s < series.size(); ++s) {
    if (s == chosen) continue;
    if (!others.empty()) others += "; ";
    others += series[s].label();
  }
  if (!others.empty()) v.metadata().extra["other_series"] = others;
  v.metadata().sourcePath = path;
  return v;
}

// Builds one volume from the slices of a series: checks that they form a regular stack, orders
// them along the slice normal, derives the geometry in world LPS mm (DICOM patient
// coordinates are LPS already) and decodes the pixels to HU.
Volume DicomSeriesReader::readSeries(const DicomSeriesInfo& series,
                                     const Progress::Range& progress) const {
  if (series.slices.empty()) throw IoError("DICOM series " + seriesName(series) + " has no files");
  const std::string name = seriesName(series);
  const DicomSliceInfo& ref = series.slices.front();
  std::vector<std::string> warnings;

  // Consistency of the slices.
  // A Volume has one geometry and one voxel type: slices that differ in size, orientation or
  // pixel spacing cannot be stacked and are refused rather than resampled. The 1e-4 tolerances
  // absorb the decimal rounding of the DS strings the values were written as.
  for (const auto& s : series.slices) {
    if (s.samplesPerPixel != 1)
      throw IoError("DICOM series " + name + " is a colour series (" +
                    std::to_string(s.samplesPerPixel) + " samples per pixel, " + s.photometric +
                    "); colour images are not supported");
    if (s.frames > 1)
      throw IoError("DICOM series " + name + " holds multi-frame files (" +
                    std::to_string(s.frames) + " frames in '" + s.path +
                    "'); multi-frame DICOM is not supported yet");
    if (s.rows != ref.rows || s.columns != ref.columns)
      throw IoError("the slices of DICOM series " + name + " have different sizes: " +
                    std::to_string(ref.columns) + " x " + std::to_string(ref.rows) + " in '" +
                    ref.path + "', " + std::to_string(s.columns) + " x " + std::to_string(s.rows) +
                    " in '" + s.path + "'");
    if (s.hasOrientation != ref.hasOrientation)
      throw IoError("the slices of DICOM series " + name +
                    " have different orientations (some without Image Orientation)");
    for (int q = 0; q < 6; ++q)
      if (std::fabs(s.orientation[q] - ref.orientation[q]) > 1e-4)
        throw IoError("the slices of DICOM series " + name +
                      " have different orientations (Image Orientation Patient of '" + s.path +
                      "' differs from '" + ref.path + "')");
    if (s.hasPixelSpacing != ref.hasPixelSpacing ||
        std::fabs(s.rowSpacing - ref.rowSpacing) > 1e-4 * std::max(1.0, ref.rowSpacing) ||
        std::fabs(s.columnSpacing - ref.columnSpacing) > 1e-4 * std::max(1.0, ref.columnSpacing))
      throw IoError("the slices of DICOM series " + name + " have different pixel spacings (" +
                    formatFixed(ref.rowSpacing, 4) + "\\" + formatFixed(ref.columnSpacing, 4) +
                    " in '" + ref.path + "', " + formatFixed(s.rowSpacing, 4) + "\\" +
                    formatFixed(s.columnSpacing, 4) + " in '" + s.path + "')");
  }
  if (!ref.hasPixelSpacing) warnings.push_back("Pixel Spacing missing: 1 mm assumed");
  // Truncated or short pixel data: refuse before allocating anything.
  for (const auto& s : series.slices) {
    if (!s.complete)
      throw IoError("DICOM file '" + s.path + "' of series " + name +
                    " is truncated (its pixel data is incomplete)");
    // Bits Allocated, not Bits Stored, sets the size of native pixel data; +7 rounds up to whole
    // bytes (1-bit data). pixelDataBytes < 0 means encapsulated (compressed) data, whose size
    // says nothing about the pixel count.
    const std::int64_t expected =
        (static_cast<std::int64_t>(s.rows) * s.columns * s.bitsAllocated * s.samplesPerPixel + 7) /
        8;
    if (s.pixelDataBytes >= 0 && s.pixelDataBytes < expected)
      throw IoError("DICOM file '" + s.path + "' of series " + name +
                    " is corrupt: its pixel data has " + std::to_string(s.pixelDataBytes) +
                    " bytes, " + std::to_string(s.columns) + " x " + std::to_string(s.rows) +
                    " pixels need " + std::to_string(expected));
  }

  // Axes from Image Orientation (Patient).
  // Image Orientation (Patient) holds the direction cosines of the first row (x, increasing
  // column index) and the first column (y, increasing row index). Values written with few
  // decimals are slightly non-orthogonal, so col is re-orthogonalised against row (Gram-Schmidt)
  // once it is known to be close to perpendicular.
  Vec3 row{ref.orientation[0], ref.orientation[1], ref.orientation[2]};
  Vec3 col{ref.orientation[3], ref.orientation[4], ref.orientation[5]};
  if (norm(row) < 1e-6 || norm(col) < 1e-6)
    throw IoError("DICOM series " + name + " has an invalid Image Orientation (Patient)");
  row = scale(row, 1.0 / norm(row));
  col = scale(col, 1.0 / norm(col));
  if (std::fabs(dot(row, col)) > 1e-3)
    throw IoError("DICOM series " + name +
                  " has an Image Orientation (Patient) whose directions are not perpendicular");
  col = sub(col, scale(row, dot(row, col)));
  col = scale(col, 1.0 / norm(col));
  const Vec3 normal = cross(row, col);

  // Order the slices.
  // Slices are ordered by their position projected on the normal, not by Instance Number or
  // file name: those are not reliable, and the projection also gives the spacing.
  const bool allPositions = std::all_of(series.slices.begin(), series.slices.end(),
                                        [](const DicomSliceInfo& s) { return s.hasPosition; });
  std::vector<const DicomSliceInfo*> order;
  for (const auto& s : series.slices) order.push_back(&s);
  auto byInstanceThenPath = [](const DicomSliceInfo* a, const DicomSliceInfo* b) {
    if (a->hasInstanceNumber && b->hasInstanceNumber && a->instanceNumber != b->instanceNumber)
      return a->instanceNumber < b->instanceNumber;
    return a->path < b->path;
  };
  double sliceSpacing = 1.0;
  if (allPositions) {
    auto proj = [&](const DicomSliceInfo* s) { return dot(s->position, normal); };
    std::sort(order.begin(), order.end(), [&](const DicomSliceInfo* a, const DicomSliceInfo* b) {
      const double pa = proj(a), pb = proj(b);
      if (pa != pb) return pa < pb;
      return byInstanceThenPath(a, b);
    });
    // Duplicate positions: keep the first (lowest Instance Number), warn.
    std::vector<const DicomSliceInfo*> unique;
    std::size_t duplicates = 0;
    for (const auto* s : order) {
      if (!unique.empty() && proj(s) - proj(unique.back()) < 1e-3) {
        ++duplicates;
        continue;
      }
      unique.push_back(s);
    }
    if (duplicates > 0)
      warnings.push_back(std::to_string(duplicates) +
                         " slice(s) at an already used position ignored (kept the lowest "
                         "Instance Number)");
    order = std::move(unique);

    if (order.size() >= 2) {
      // Gantry tilt / shear: positions must lie along the slice normal.
      const Vec3 p0 = order.front()->position;
      double worstAngle = 0.0;
      bool tilted = false;
      for (const auto* s : order) {
        const Vec3 d = sub(s->position, p0);
        const double along = dot(d, normal);
        const double lateral = norm(sub(d, scale(normal, along)));
        // A tolerance of 0.05 mm plus 0.2 % of the distance absorbs the rounding of positions
        // written with few decimals without accepting a real gantry tilt, which would need a
        // sheared geometry that ImageGeometry cannot express.
        if (lateral > 0.05 + 0.002 * std::fabs(along)) {
          tilted = true;
          worstAngle = std::max(worstAngle,
                                std::atan2(lateral, std::fabs(along)) * 180.0 / std::numbers::pi);
        }
      }
      if (tilted)
        throw IoError("the slice positions of DICOM series " + name +
                      " are not along the slice normal (gantry tilt or shear of about " +
                      formatFixed(worstAngle, 1) + " degrees); tilted series are not supported");
      // Spacing consistency.
      double gmin = 1e300, gmax = -1e300;
      for (std::size_t k = 0; k + 1 < order.size(); ++k) {
        const double g = proj(order[k + 1]) - proj(order[k]);
        gmin = std::min(gmin, g);
        gmax = std::max(gmax, g);
      }
      const double mean =
          (proj(order.back()) - proj(order.front())) / static_cast<double>(order.size() - 1);
      // Gaps may differ by 1 % plus 0.01 mm; more means missing slices or mixed acquisitions, which
      // a constant slice spacing would misplace.
      if (gmax - gmin > 0.01 * mean + 0.01)
        throw IoError("inconsistent slice spacing in DICOM series " + name +
                      ": the gaps between consecutive slice positions range from " +
                      formatFixed(gmin, 3) + " to " + formatFixed(gmax, 3) +
                      " mm (missing slices or several acquisitions in one series?)");
      sliceSpacing = mean;
    }
  } else {
    if (series.slices.size() > 1)
      warnings.push_back(
          "Image Position (Patient) missing: slices ordered by Instance Number, spacing from "
          "the header");
    std::sort(order.begin(), order.end(), byInstanceThenPath);
  }
  // Without positions (or for a single slice) the spacing comes from the header: Spacing Between
  // Slices first, as Slice Thickness may differ from the spacing of overlapping slices; a single
  // slice uses its thickness.
  if (order.size() == 1 || !allPositions) {
    const double th = ref.spacingBetweenSlices > 0 ? ref.spacingBetweenSlices
                      : ref.sliceThickness > 0     ? ref.sliceThickness
                                                   : 1.0;
    sliceSpacing = order.size() == 1 && ref.sliceThickness > 0 ? ref.sliceThickness : th;
  }

  // Absurd sizes are refused before allocating (the same voxel limit as the other readers:
  // 2^31 voxels).
  const std::size_t sliceVoxels =
      static_cast<std::size_t>(ref.columns) * static_cast<std::size_t>(ref.rows);
  const std::uint64_t totalVoxels = static_cast<std::uint64_t>(sliceVoxels) * order.size();
  if (totalVoxels > (std::uint64_t(1) << 31))
    throw IoError("DICOM series " + name + " is too large (" + std::to_string(ref.columns) + " x " +
                  std::to_string(ref.rows) + " x " + std::to_string(order.size()) + ")");

  // Index axes: i along the row direction (spacing = distance between columns), j along the
  // column direction, k along the normal. The origin is the centre of the first voxel of the
  // lowest slice along the normal.
  ImageGeometry g;
  g.dimensions = {ref.columns, ref.rows, static_cast<std::int64_t>(order.size())};
  g.origin = order.front()->hasPosition ? order.front()->position : Vec3{0, 0, 0};
  g.spacing = {ref.columnSpacing, ref.rowSpacing, sliceSpacing};
  g.direction = {row[0], col[0], normal[0], row[1], col[1], normal[1], row[2], col[2], normal[2]};
  if (std::string why = g.validate(); !why.empty())
    throw IoError("DICOM series " + name + " has an invalid geometry: " + why);

  // Voxel type: int16 when every slice has an integral rescale and all values fit.
  // int16 halves the memory of float32 and holds every CT value in HU; the decode still checks
  // each value and falls back to float32 if one does not fit.
  const bool int16Candidate = std::all_of(order.begin(), order.end(), [](const DicomSliceInfo* s) {
    return isIntegral(s->slope) && isIntegral(s->intercept) && s->bitsAllocated <= 16;
  });

  auto allocate = [&](ScalarType t) {
    try {
      return Volume(g, t);
    } catch (const std::bad_alloc&) {
      throw IoError("not enough memory for DICOM series " + name + " (" +
                    std::to_string(ref.columns) + " x " + std::to_string(ref.rows) + " x " +
                    std::to_string(order.size()) + ")");
    }
  };
  progress.setMessage("Reading DICOM series " + name);
  Volume volume;
  bool done = false;
  if (int16Candidate) {
    volume = allocate(ScalarType::Int16);
    done = decodeAll(order, Target::Int16, static_cast<char*>(volume.data()), sliceVoxels * 2,
                     progress, maxThreads_);
  }
  if (!done) {
    volume = Volume();  // release the int16 attempt first
    volume = allocate(ScalarType::Float32);
    decodeAll(order, Target::Float32, static_cast<char*>(volume.data()), sliceVoxels * 4, progress,
              maxThreads_);
  }
  volume.invalidateRange();

  VolumeMetadata& md = volume.metadata();
  md.modality = series.modality;
  md.seriesDescription = series.description;
  md.patientName = series.patientName;
  md.patientId = series.patientId;
  md.patientBirthDate = series.patientBirthDate;
  md.patientSex = series.patientSex;
  md.studyDate = series.studyDate;
  md.studyDescription = series.studyDescription;
  md.seriesNumber = series.seriesNumber;
  md.institutionName = series.institutionName;
  md.sourceFormat = "DICOM";
  md.sourcePath = series.folder;
  // Every slice file, so that no output replaces one of them (checkOutputsAgainstInputs).
  md.sourceFiles.reserve(series.slices.size());
  for (const auto& sl : series.slices) md.sourceFiles.push_back(sl.path);
  auto put = [&](const char* key, const std::string& value) {
    if (!value.empty()) md.extra[key] = value;
  };
  // A UID the scan made up for files without one is not written out: it would look like a real
  // DICOM identifier.
  put("series_instance_uid", series.uidSynthesized ? std::string() : series.uid);
  put("series_number", series.seriesNumber);
  put("study_instance_uid", series.studyInstanceUid);
  put("study_description", series.studyDescription);
  put("patient_id", series.patientId);
  put("manufacturer", series.manufacturer);
  if (ref.sliceThickness > 0) put("slice_thickness", formatFixed(ref.sliceThickness, 3));
  put("number_of_files", std::to_string(series.fileCount()));
  if (series.skippedFiles > 0)
    put("skipped_files", std::to_string(series.skippedFiles) +
                             " truncated or corrupt DICOM file(s) in the folder were skipped");
  std::string w;
  for (const auto& x : warnings) w += (w.empty() ? "" : "; ") + x;
  put("warning", w);
  return volume;
}

}  // namespace viren::io
