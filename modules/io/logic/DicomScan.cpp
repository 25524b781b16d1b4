#include "DicomScan.h"

#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmReader.h>
#include <gdcmTag.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

#include "DicomStructure.h"
#include "viren/core/Error.h"
#include "viren/io/HeaderText.h"

namespace fs = std::filesystem;

namespace viren::io::dicom {

namespace {

/// Splits a multi-valued DICOM string ("a\\b\\c") into numbers; nullopt when any part is not a
/// finite number (a DS value of "inf" or "1e999" is as unusable as a missing one).
std::optional<std::vector<double>> parseDoubles(const std::string& text) {
  std::vector<double> out;
  for (const std::string& part : split(text, '\\')) {
    const auto v = parseDouble(part);
    if (!v || !std::isfinite(*v)) return std::nullopt;
    out.push_back(*v);
  }
  return out;
}

}  // namespace

// The value's raw bytes with the padding trimmed: for the string VRs read through it, the
// text.
std::string getString(const gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e) {
  const gdcm::Tag tag(g, e);
  if (!ds.FindDataElement(tag)) return {};
  const gdcm::DataElement& de = ds.GetDataElement(tag);
  const gdcm::ByteValue* bv = de.GetByteValue();
  if (!bv || bv->GetLength() == 0) return {};
  return trimPadding(std::string_view(bv->GetPointer(), bv->GetLength()));
}

// Decoded from the value bytes in the byte order the structure check found (big endian only
// for the retired Explicit VR Big Endian syntax).
std::optional<int> getUS(const gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e,
                         bool bigEndian) {
  const gdcm::Tag tag(g, e);
  if (!ds.FindDataElement(tag)) return std::nullopt;
  const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
  if (!bv || bv->GetLength() < 2) return std::nullopt;
  const auto* p = reinterpret_cast<const unsigned char*>(bv->GetPointer());
  return bigEndian ? (p[0] << 8) | p[1] : p[0] | (p[1] << 8);
}

std::optional<double> getDS(const gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e) {
  auto s = getString(ds, g, e);
  if (s.empty()) return std::nullopt;
  auto v = parseDoubles(s);
  if (!v || v->empty()) return std::nullopt;
  return (*v)[0];
}

std::optional<std::vector<double>> getDSs(const gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e,
                                          std::size_t count) {
  auto s = getString(ds, g, e);
  if (s.empty()) return std::nullopt;
  auto v = parseDoubles(s);
  if (!v || v->size() < count) return std::nullopt;
  return v;
}

// A slope of 0 would map every pixel to the intercept: such a header is broken, and the
// identity rescale is the only sensible reading of it.
std::pair<double, double> rescaleOf(const gdcm::DataSet& ds) {
  double slope = getDS(ds, 0x0028, 0x1053).value_or(1.0);
  double intercept = getDS(ds, 0x0028, 0x1052).value_or(0.0);
  if (slope == 0.0) slope = 1.0;
  return {slope, intercept};
}

bool isDicomdirName(const std::string& path) {
  return toLower(fs::path(path).filename().string()) == "dicomdir";
}

namespace {

/// ISO_IR 100 (Latin-1), the default character repertoire of most scanners' non-ASCII names, to
/// UTF-8: each byte is the code point of the same value.
/// Latin-1 bytes 0x80..0xFF are the code points U+0080..U+00FF, each two bytes in UTF-8:
/// 110000xx 10xxxxxx.
std::string latin1ToUtf8(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (unsigned char c : s) {
    if (c < 0x80) {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back(static_cast<char>(0xC0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
    }
  }
  return out;
}

/// Everything the scan keeps of one file: the slice facts and the grouping attributes.
struct ProbedFile {
  DicomSliceInfo slice;
  std::string seriesUid, studyUid, frameOfReference, seriesNumber, description, modality;
  std::string patientName, patientId, patientBirthDate, patientSex, studyDate, studyDescription;
  std::string institutionName, manufacturer;
};

/// Text of a value in UTF-8 by the file's Specific Character Set (0008,0005): ASCII and UTF-8
/// as they are, Latin-1 (ISO_IR 100, or no character set with 8-bit bytes) converted; other
/// repertoires are kept as stored.
/// Repertoires other than Latin-1 and UTF-8 (ISO 2022 escapes for Japanese, GB18030, ...) would
/// need a real converter; keeping the bytes loses nothing.
std::string decodeText(const std::string& s, const std::string& charset) {
  bool ascii = std::all_of(s.begin(), s.end(), [](char c) { return (c & 0x80) == 0; });
  if (ascii) return s;
  if (charset.find("192") != std::string::npos) return s;  // ISO_IR 192 = UTF-8
  if (charset.empty() || charset.find("IR 100") != std::string::npos ||
      charset.find("IR_100") != std::string::npos)
    return latin1ToUtf8(s);
  return s;
}

/// What the scan makes of a file: not DICOM (skipped silently), DICOM but cut or malformed
/// before its pixel data (skipped and counted), a DICOM object without an image (SR, DICOMDIR,
/// presentation state: skipped silently), or an image of some series.
enum class ProbeStatus { NotDicom, Unreadable, NotImage, Image };

/// Checks the file's structure, then parses its header (everything before the pixel data) with
/// GDCM and collects the slice facts and the grouping and identity attributes.
/// Only the header is read: the pixel data are decoded later, by DicomSeriesReader, for the
/// chosen series only.
ProbeStatus probeFile(const std::string& path, ProbedFile& out) {
  StructureCheck sc = checkStructure(path);
  if (!sc.dicom) return ProbeStatus::NotDicom;
  if (!sc.ok && !sc.pixelDataTruncated) return ProbeStatus::Unreadable;
  if (sc.directory) return ProbeStatus::NotImage;
  // An image's header (Rows) that ends cleanly before its pixel data: a file cut at an element
  // boundary, counted with the truncated ones rather than taken for an object without pixels.
  if (!sc.hasPixelData) return sc.hasRows ? ProbeStatus::Unreadable : ProbeStatus::NotImage;

  // GDCM parses only the bytes before the pixel data: they were checked element by element, so
  // GDCM never meets a truncated element, and the pixel data is not read while scanning.
  gdcm::Reader reader;
  std::ifstream file;
  std::istringstream header;
  // A deflated data set cannot be cut at a byte offset (the offsets are in inflated data), so
  // GDCM reads that file itself, up to the pixel data tag.
  if (sc.deflated) {
    reader.SetFileName(path.c_str());
  } else {
    file.open(path, std::ios::binary);
    std::string bytes(static_cast<std::size_t>(sc.pixelDataStart), '\0');
    file.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (static_cast<std::uint64_t>(file.gcount()) != sc.pixelDataStart)
      return ProbeStatus::Unreadable;
    header.str(std::move(bytes));
    reader.SetStream(header);
  }
  try {
    if (!(sc.deflated ? reader.ReadUpToTag(gdcm::Tag(0x7FE0, 0x0010), {gdcm::Tag(0x7FE0, 0x0010)})
                      : reader.Read()))
      return ProbeStatus::Unreadable;
  } catch (const std::exception&) {
    return ProbeStatus::Unreadable;
  }
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  const bool be = sc.bigEndian;
  DicomSliceInfo& s = out.slice;
  s.path = path;
  s.complete = sc.ok;
  s.pixelDataBytes = sc.pixelDataBytes;
  s.rows = getUS(ds, 0x0028, 0x0010, be).value_or(0);
  s.columns = getUS(ds, 0x0028, 0x0011, be).value_or(0);
  // Pixel data without Rows/Columns cannot be stacked: treated as a non-image object.
  if (s.rows <= 0 || s.columns <= 0) return ProbeStatus::NotImage;
  s.samplesPerPixel = getUS(ds, 0x0028, 0x0002, be).value_or(1);
  s.bitsAllocated = getUS(ds, 0x0028, 0x0100, be).value_or(16);
  s.photometric = getString(ds, 0x0028, 0x0004);
  s.frames = static_cast<int>(parseInt(getString(ds, 0x0028, 0x0008)).value_or(1));
  if (s.frames < 1) s.frames = 1;
  if (auto ipp = getDSs(ds, 0x0020, 0x0032, 3)) {
    s.hasPosition = true;
    s.position = {(*ipp)[0], (*ipp)[1], (*ipp)[2]};
  }
  if (auto iop = getDSs(ds, 0x0020, 0x0037, 6)) {
    s.hasOrientation = true;
    for (int i = 0; i < 6; ++i) s.orientation[i] = (*iop)[i];
  }
  // Pixel Spacing is in the patient plane; projection radiographs may give only Imager Pixel
  // Spacing (at the detector), which is still better than assuming 1 mm.
  auto ps = getDSs(ds, 0x0028, 0x0030, 2);
  if (!ps) ps = getDSs(ds, 0x0018, 0x1164, 2);  // Imager Pixel Spacing
  if (ps && (*ps)[0] > 0 && (*ps)[1] > 0) {
    s.hasPixelSpacing = true;
    s.rowSpacing = (*ps)[0];
    s.columnSpacing = (*ps)[1];
  }
  s.sliceThickness = getDS(ds, 0x0018, 0x0050).value_or(0.0);
  s.spacingBetweenSlices = getDS(ds, 0x0018, 0x0088).value_or(0.0);
  if (auto in = parseInt(getString(ds, 0x0020, 0x0013))) {
    s.hasInstanceNumber = true;
    s.instanceNumber = static_cast<int>(*in);
  }
  std::tie(s.slope, s.intercept) = rescaleOf(ds);

  const std::string charset = getString(ds, 0x0008, 0x0005);
  out.seriesUid = getString(ds, 0x0020, 0x000E);
  out.studyUid = getString(ds, 0x0020, 0x000D);
  out.frameOfReference = getString(ds, 0x0020, 0x0052);
  out.seriesNumber = getString(ds, 0x0020, 0x0011);
  out.description = decodeText(getString(ds, 0x0008, 0x103E), charset);
  out.modality = getString(ds, 0x0008, 0x0060);
  // Identity as stored (trimmed of padding, text in UTF-8): the name keeps its '^' between
  // family and given names, so that a display can order and format its parts.
  out.patientName = decodeText(getString(ds, 0x0010, 0x0010), charset);
  out.patientId = decodeText(getString(ds, 0x0010, 0x0020), charset);
  out.patientBirthDate = getString(ds, 0x0010, 0x0030);
  out.patientSex = getString(ds, 0x0010, 0x0040);
  out.studyDate = getString(ds, 0x0008, 0x0020);
  out.institutionName = decodeText(getString(ds, 0x0008, 0x0080), charset);
  out.studyDescription = decodeText(getString(ds, 0x0008, 0x1030), charset);
  out.manufacturer = decodeText(getString(ds, 0x0008, 0x0070), charset);
  return ProbeStatus::Image;
}

/// The grouping key of a file: its Series Instance UID, or what is present when that is empty.
/// Files without a Series Instance UID are grouped by
/// the attributes that must agree within one stackable series: study, series number and
/// description, frame of reference, orientation, size and pixel spacing. Numbers are rounded
/// so that decimal noise in the DS strings does not split a series.
std::string groupingKey(const ProbedFile& f, bool& synthesized) {
  if (!f.seriesUid.empty()) {
    synthesized = false;
    return f.seriesUid;
  }
  synthesized = true;
  std::ostringstream key;
  key << "generated:" << f.studyUid << '|' << f.seriesNumber << '|' << f.description << '|'
      << f.frameOfReference << '|';
  if (f.slice.hasOrientation)
    for (double v : f.slice.orientation) key << formatFixed(v, 3) << ',';
  key << '|' << f.slice.rows << 'x' << f.slice.columns << '|';
  if (f.slice.hasPixelSpacing)
    key << formatFixed(f.slice.rowSpacing, 4) << ',' << formatFixed(f.slice.columnSpacing, 4);
  return key.str();
}

/// Regular files under dir (sorted), DICOMDIR excluded. Listing a huge folder takes a while and
/// cannot say how far it is: a busy stage with the count so far; canceled within 256 entries.
/// The list is sorted so that the scan does not depend on the file system's directory order.
/// Unreadable sub-folders are skipped (skip_permission_denied) rather than failing the whole scan.
std::vector<std::string> listFiles(const fs::path& dir, bool recursive,
                                   const Progress::Range& progress) {
  std::vector<std::string> files;
  std::error_code ec;
  std::size_t entries = 0;
  auto add = [&](const fs::directory_entry& entry) {
    if ((++entries & 255) == 0) {
      progress.throwIfCanceled();
      if ((entries & 4095) == 0)
        progress.setBusy("Listing the files of " + dir.string() + " (" +
                         std::to_string(files.size()) + " so far)");
    }
    std::error_code e2;
    if (entry.is_regular_file(e2) && !isDicomdirName(entry.path().string()))
      files.push_back(entry.path().string());
  };
  if (recursive) {
    fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec),
        end;
    for (; !ec && it != end; it.increment(ec)) add(*it);
  } else {
    fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end;
    for (; !ec && it != end; it.increment(ec)) add(*it);
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

// Groups the images of a folder into series by grouping key; the series with the most files
// comes first (a stable sort keeps the folder order among equals), which is what read() opens
// when the user picks a folder.
std::vector<DicomSeriesInfo> scanFolder(const std::string& dir, bool recursive,
                                        const Progress::Range& progress) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError("not a folder: " + dir);
  progress.setBusy("Listing the files of " + dir);
  const std::vector<std::string> files = listFiles(dir, recursive, progress);

  // Every file is looked at, to the end of the folder (a series may come after any number of
  // other files); a file that cannot be DICOM costs one read of 132 bytes.
  std::vector<DicomSeriesInfo> series;
  std::map<std::string, std::size_t> index;
  int unreadable = 0;
  std::size_t dicomFiles = 0;
  progress.setFraction(0.0);
  for (std::size_t f = 0; f < files.size(); ++f) {
    progress.throwIfCanceled();
    ProbedFile probe;
    const ProbeStatus st =
        mayBeDicom(files[f]) ? probeFile(files[f], probe) : ProbeStatus::NotDicom;
    dicomFiles += st == ProbeStatus::Image;
    if (st == ProbeStatus::Unreadable) ++unreadable;
    if (st == ProbeStatus::Image) {
      bool synthesized = false;
      const std::string key = groupingKey(probe, synthesized);
      auto it = index.find(key);
      if (it == index.end()) {
        DicomSeriesInfo info;
        info.uid = key;
        info.uidSynthesized = synthesized;
        info.description = probe.description;
        info.modality = probe.modality;
        info.seriesNumber = probe.seriesNumber;
        info.patientName = probe.patientName;
        info.patientId = probe.patientId;
        info.patientBirthDate = probe.patientBirthDate;
        info.patientSex = probe.patientSex;
        info.studyDate = probe.studyDate;
        info.institutionName = probe.institutionName;
        info.studyDescription = probe.studyDescription;
        info.studyInstanceUid = probe.studyUid;
        info.manufacturer = probe.manufacturer;
        info.folder = dir;
        info.dimensions = {probe.slice.columns, probe.slice.rows, 0};
        it = index.emplace(key, series.size()).first;
        series.push_back(std::move(info));
      }
      DicomSeriesInfo& s = series[it->second];
      s.slices.push_back(std::move(probe.slice));
      s.dimensions[2] = static_cast<std::int64_t>(s.slices.size());
    }
    // The message is rebuilt only every 16 files (and for the last); the fraction is set for each.
    if ((f & 15) == 0 || f + 1 == files.size())
      progress.setMessage("DICOM search: " + std::to_string(f + 1) + " of " +
                          std::to_string(files.size()) + " files looked at, " +
                          std::to_string(dicomFiles) + " images");
    progress.setFraction(static_cast<double>(f + 1) / static_cast<double>(files.size()));
  }
  if (series.empty()) {
    std::string msg = "no DICOM files found in " + dir + " (" + std::to_string(files.size()) +
                      (files.size() == 1 ? " file" : " files") + " looked at";
    if (unreadable > 0)
      msg += ", " + std::to_string(unreadable) + " truncated or corrupt DICOM file" +
             (unreadable == 1 ? "" : "s") + " skipped";
    throw IoError(msg + ")");
  }
  // Skipped files cannot be attributed to a series (they could not be parsed), so every series
  // reports the folder's count.
  for (auto& s : series) s.skippedFiles = unreadable;
  std::stable_sort(series.begin(), series.end(),
                   [](const DicomSeriesInfo& a, const DicomSeriesInfo& b) {
                     return a.fileCount() > b.fileCount();
                   });
  return series;
}

}  // namespace viren::io::dicom
