#include "viren/seg/LabelMapIO.h"

#include <cstring>

#include "viren/core/ByteScan.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>

#include "viren/core/Error.h"
#include "viren/io/ByteSource.h"
#include "viren/io/HeaderText.h"
#include "viren/io/NiftiFormat.h"
#include "viren/io/NrrdFormat.h"
#include "viren/seg/Morphology.h"

namespace viren::seg {

namespace {

// By name only: .hdr is the header of an Analyze/NIfTI pair, which saveLabelMap does not write
// (it refuses it below) but loadLabelMap reads.
bool isNifti(const std::string& path) {
  return io::hasExtension(path, ".nii") || io::hasExtension(path, ".nii.gz") ||
         io::hasExtension(path, ".hdr");
}
bool isNrrdName(const std::string& path) {
  return io::hasExtension(path, ".nrrd") || io::hasExtension(path, ".nhdr");
}

/// True for the keys saveLabelMap owns: SegmentN_* and Segmentation_*.
// Any other key of the volume's metadata (the source's own NRRD fields) is kept across a save;
// only these are replaced, so stale segments of an earlier save cannot survive in the header.
// The digit test keeps keys that merely start with "Segment" but are not per-segment.
bool isSegKey(const std::string& key) {
  if (key.rfind("Segmentation_", 0) == 0) return true;
  return key.size() > 7 && key.rfind("Segment", 0) == 0 &&
         std::isdigit(static_cast<unsigned char>(key[7]));
}

// Slicer's SegmentN_Color: three 0..1 components separated by spaces.
std::string formatColor(const std::array<double, 3>& c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.6g %.6g %.6g", std::clamp(c[0], 0.0, 1.0),
                std::clamp(c[1], 0.0, 1.0), std::clamp(c[2], 0.0, 1.0));
  return buf;
}

/// Which of the 256 values occur.
std::array<bool, 256> presentValues(const Volume& labels) {
  std::array<std::int64_t, 256> hist{};
  const std::uint8_t* m = labels.dataAs<std::uint8_t>();
  const std::int64_t n = labels.geometry().voxelCount();
  for (std::int64_t i = 0; i < n;) {
    // Skip the background eight bytes at a time (masks are mostly zero).
    if (i + 8 <= n) {
      std::uint64_t w;
      std::memcpy(&w, m + i, 8);
      if (!w) {
        hist[0] += 8;
        i += 8;
        continue;
      }
    }
    ++hist[m[i]];
    ++i;
  }
  std::array<bool, 256> present{};
  for (int v = 0; v < 256; ++v) present[v] = hist[v] > 0;
  return present;
}

/// `infos` checked, plus defaults for values present without an info, ordered by value.
// Slicer keys segments by their label value, so a duplicate or a segment for the background
// would make an ambiguous file: refused before anything is written.
std::vector<LabelInfo> completeInfos(const Volume& labels, const std::vector<LabelInfo>& infos) {
  std::set<int> seen;
  for (const auto& li : infos) {
    if (li.value == 0) throw Error("label value 0 is the background and cannot be a segment");
    if (!seen.insert(li.value).second)
      throw Error("label value " + std::to_string(li.value) + " is listed twice");
  }
  std::vector<LabelInfo> out = infos;
  const auto present = presentValues(labels);
  for (int v = 1; v < 256; ++v)
    if (present[v] && !seen.count(v))
      out.push_back({static_cast<std::uint8_t>(v), "Segment_" + std::to_string(v),
                     defaultLabelColor(static_cast<std::uint8_t>(v))});
  std::stable_sort(out.begin(), out.end(),
                   [](const LabelInfo& a, const LabelInfo& b) { return a.value < b.value; });
  return out;
}

// One extent for all segments ("i0 i1 j0 j1 k0 k1", voxel indices inclusive): they share one
// layer, and Slicer crops a layer to its first segment's extent (see LabelMapIO.h). An empty map
// gets Slicer's empty extent.
std::string extentString(const Volume& labels) {
  const Dims3& d = labels.geometry().dimensions;
  const std::uint8_t* m = labels.dataAs<std::uint8_t>();
  std::int64_t lo[3] = {d[0], d[1], d[2]}, hi[3] = {-1, -1, -1};
  for (std::int64_t k = 0; k < d[2]; ++k)
    for (std::int64_t j = 0; j < d[1]; ++j) {
      const std::uint8_t* row = m + d[0] * (j + d[1] * k);
      const std::int64_t first = firstNonZeroByte(row, d[0]);
      if (first < 0) continue;
      const std::int64_t last = lastNonZeroByte(row, d[0]);
      lo[0] = std::min(lo[0], first);
      hi[0] = std::max(hi[0], last);
      lo[1] = std::min(lo[1], j);
      hi[1] = std::max(hi[1], j);
      lo[2] = std::min(lo[2], k);
      hi[2] = std::max(hi[2], k);
    }
  if (hi[0] < 0) return "0 -1 0 -1 0 -1";
  std::string s;
  for (int a = 0; a < 3; ++a)
    s += (a ? " " : "") + std::to_string(lo[a]) + " " + std::to_string(hi[a]);
  return s;
}

/// A uint8 copy of an integer label volume with values in 0..255.
// Label maps from other tools are often int16 or float: accepted as long as every value is a
// whole number 0..255, so no label is silently truncated or wrapped. NaN fails the test too.
Volume toUInt8(const Volume& v, const std::string& path) {
  if (v.scalarType() == ScalarType::UInt8) return v;
  Volume out(v.geometry(), ScalarType::UInt8);
  out.metadata() = v.metadata();
  std::uint8_t* o = out.dataAs<std::uint8_t>();
  const std::int64_t n = v.geometry().voxelCount();
  dispatchScalar(v.scalarType(), const_cast<void*>(v.data()), [&](auto* p) {
    for (std::int64_t i = 0; i < n; ++i) {
      const double x = static_cast<double>(p[i]);
      if (!(x >= 0 && x <= 255 && x == std::floor(x)))
        throw IoError(path + ": not a label map: voxel value " + std::to_string(x) +
                      " is not a whole number from 0 to 255");
      o[i] = static_cast<std::uint8_t>(x);
    }
  });
  return out;
}

}  // namespace

std::array<double, 3> defaultLabelColor(std::uint8_t value) {
  // 3D Slicer's GenericAnatomyColors, first entries (0..255 RGB).
  // Value 0 (background) and value 1 share the first entry; only the 16 first colours are kept,
  // so values beyond 16 cycle through them.
  static const int kPalette[][3] = {
      {128, 174, 128}, {241, 214, 145}, {177, 122, 101}, {111, 184, 210},
      {216, 101, 79},  {221, 130, 101}, {144, 238, 144}, {192, 104, 88},
      {220, 245, 20},  {78, 63, 0},     {255, 250, 220}, {230, 220, 70},
      {200, 200, 235}, {250, 250, 210}, {244, 214, 49},  {0, 151, 206}};
  constexpr int n = sizeof kPalette / sizeof kPalette[0];
  const int* c = kPalette[(value == 0 ? 0 : value - 1) % n];
  return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
}

std::map<std::string, std::string> segNrrdKeyValues(const Volume& labels,
                                                    const std::vector<LabelInfo>& infos) {
  requireMask(labels, "label map");
  const std::vector<LabelInfo> all = completeInfos(labels, infos);
  std::map<std::string, std::string> kv;
  // Fixed fields of a single-layer binary labelmap segmentation, as Slicer writes them.
  kv["Segmentation_MasterRepresentation"] = "Binary labelmap";
  kv["Segmentation_ContainedRepresentationNames"] = "Binary labelmap|";
  kv["Segmentation_ReferenceImageExtentOffset"] = "0 0 0";
  const std::string extent = extentString(labels);
  for (std::size_t n = 0; n < all.size(); ++n) {
    const LabelInfo& li = all[n];
    const std::string p = "Segment" + std::to_string(n) + "_";
    std::string name = li.name.empty() ? "Segment_" + std::to_string(li.value) : li.name;
    // A line break in a name would end the NRRD header's key/value line and corrupt the header.
    std::replace(name.begin(), name.end(), '\n', ' ');
    std::replace(name.begin(), name.end(), '\r', ' ');
    kv[p + "ID"] = "Segment_" + std::to_string(li.value);
    kv[p + "Name"] = name;
    kv[p + "NameAutoGenerated"] = "0";
    kv[p + "Color"] = formatColor(li.color);
    kv[p + "ColorAutoGenerated"] = "0";
    kv[p + "LabelValue"] = std::to_string(li.value);
    kv[p + "Layer"] = "0";
    kv[p + "Extent"] = extent;
  }
  return kv;
}

std::vector<std::string> labelMapOutputFiles(const std::string& path) {
  // The same writer (true: compressed) as saveLabelMap, so the list matches what it writes.
  if (isNrrdName(path)) return io::NrrdWriter(true).filesWritten(path);
  return {path};
}

void saveLabelMap(const Volume& labels, const std::vector<LabelInfo>& infos,
                  const std::string& path, const Progress::Range& progress) {
  requireMask(labels, "label map");
  if (isNifti(path) && !io::hasExtension(path, ".hdr")) {
    completeInfos(labels, infos);  // same checks as for NRRD
    io::NiftiWriter().write(labels, path, progress);
    return;
  }
  if (!isNrrdName(path))
    throw IoError("cannot tell the label map format from '" + path +
                  "': use .seg.nrrd, .nrrd, .nhdr, .nii or .nii.gz");
  // The caller's volume keeps its metadata; only the copy written gets the segmentation keys.
  Volume out = labels;  // shares the voxels; only the metadata differs
  std::map<std::string, std::string>& extra = out.metadata().extra;
  std::erase_if(extra, [](const auto& e) { return isSegKey(e.first); });
  for (auto& [k, v] : segNrrdKeyValues(labels, infos)) extra[k] = v;
  io::NrrdWriter(true).write(out, path, progress);
}

std::pair<Volume, std::vector<LabelInfo>> loadLabelMap(const std::string& path,
                                                       const Progress::Range& progress,
                                                       const ReadOptions& options) {
  Volume raw;
  // The extension decides when it is known; otherwise the content (canRead == 2 meaning "this is
  // my format") picks the reader, so a label map with an unusual name still loads.
  if (isNifti(path)) {
    raw = io::NiftiReader().read(path, progress, options);
  } else {
    const io::NrrdReader nrrd;
    if (isNrrdName(path) || nrrd.canRead(path) == 2) {
      raw = nrrd.read(path, progress, options);
    } else if (io::NiftiReader().canRead(path) == 2) {
      raw = io::NiftiReader().read(path, progress, options);
    } else {
      throw IoError("cannot tell the label map format of '" + path +
                    "': expected NRRD (.seg.nrrd, .nrrd, .nhdr) or NIfTI (.nii, .nii.gz)");
    }
  }
  Volume labels = toUInt8(raw, path);
  std::map<std::string, std::string>& extra = labels.metadata().extra;
  std::vector<LabelInfo> infos;
  std::set<int> seen;
  // Segments are numbered from 0 without gaps in Slicer's files; the first missing index ends the
  // list. At most 255 segments can have distinct label values 1..255.
  for (int n = 0; n < 256; ++n) {
    const std::string p = "Segment" + std::to_string(n) + "_";
    auto get = [&](const char* key) -> const std::string* {
      auto it = extra.find(p + key);
      return it == extra.end() ? nullptr : &it->second;
    };
    if (!get("ID") && !get("LabelValue")) break;
    LabelInfo li;
    // Older files without SegmentN_LabelValue number their segments' values from 1.
    int value = n + 1;
    if (const std::string* lv = get("LabelValue")) {
      const auto parsed = io::parseInt(io::trim(*lv));
      if (!parsed || *parsed < 1 || *parsed > 255)
        throw IoError(path + ": segment " + std::to_string(n) + " has label value '" +
                      io::printable(*lv) + "'; VirEn reads label values 1 to 255");
      value = static_cast<int>(*parsed);
    }
    // Segments in other layers would overlap voxels of this layer, which one uint8 volume cannot
    // hold: refused rather than merged wrongly.
    if (const std::string* layer = get("Layer")) {
      const auto parsed = io::parseInt(io::trim(*layer));
      if (parsed && *parsed != 0)
        throw IoError(path + ": segment " + std::to_string(n) + " lies in layer " +
                      std::to_string(*parsed) +
                      "; VirEn reads segmentations whose segments share one layer");
    }
    if (!seen.insert(value).second)
      throw IoError(path + ": label value " + std::to_string(value) + " belongs to two segments");
    li.value = static_cast<std::uint8_t>(value);
    if (const std::string* name = get("Name")) {
      li.name = *name;
    } else if (const std::string* id = get("ID")) {
      li.name = *id;
    } else {
      li.name = "Segment_" + std::to_string(value);
    }
    // A missing or malformed colour falls back to the default instead of failing the load: the
    // voxels are what matters.
    li.color = defaultLabelColor(li.value);
    if (const std::string* color = get("Color")) {
      const auto parts = io::splitWhitespace(*color);
      if (parts.size() >= 3) {
        std::array<double, 3> c;
        bool ok = true;
        for (int i = 0; i < 3; ++i) {
          const auto x = io::parseDouble(parts[i]);
          ok = ok && x && std::isfinite(*x);
          if (ok) c[i] = std::clamp(*x, 0.0, 1.0);
        }
        if (ok) li.color = c;
      }
    }
    infos.push_back(li);
  }
  // The keys now live in `infos`; keeping them in the metadata too would let them go stale after
  // the label map is edited.
  std::erase_if(extra, [](const auto& e) { return isSegKey(e.first); });
  if (infos.empty()) infos = completeInfos(labels, {});
  return {std::move(labels), std::move(infos)};
}

}  // namespace viren::seg
