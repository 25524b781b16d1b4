// The NRRD writer (split from NrrdFormat.cpp, the reader): a detached or attached header with
// the volume's full geometry, written through AtomicFile.
#include "viren/io/NrrdFormat.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "viren/core/AtomicFile.h"
#include "viren/core/Error.h"
#include "viren/io/ByteSource.h"
#include "viren/io/GzipStream.h"
#include "viren/io/HeaderGeometry.h"
#include "viren/io/HeaderText.h"
#include "viren/io/Inflate.h"
#include "viren/io/RawVoxels.h"

namespace viren::io {

namespace {

// The NRRD `type:` spelling for each ScalarType, as teem writes it. The fall-back after the
// switch only silences the compiler's missing-return warning.
std::string nrrdTypeName(ScalarType t) {
  switch (t) {
    case ScalarType::UInt8:
      return "unsigned char";
    case ScalarType::Int8:
      return "signed char";
    case ScalarType::UInt16:
      return "unsigned short";
    case ScalarType::Int16:
      return "short";
    case ScalarType::UInt32:
      return "unsigned int";
    case ScalarType::Int32:
      return "int";
    case ScalarType::Float32:
      return "float";
    case ScalarType::Float64:
      return "double";
  }
  return "short";
}

/// Header-safe single-line text.
/// A newline in a value would end the field and could even end the header early (blank line),
/// so values written into the header are flattened to one line and bounded in length.
std::string oneLine(const std::string& s) {
  std::string out;
  for (char c : s) out += (c == '\n' || c == '\r') ? ' ' : c;
  return trim(out).substr(0, 1000);
}

}  // namespace

// The space is always LPS, VirEn's world: no sign flips are needed and 3D Slicer reads it
// as is. Each `space directions` vector is a direction column scaled by its spacing, the
// inverse of what readNrrd does.
std::string NrrdWriter::header(const Volume& volume, bool compress, const std::string& dataFile) {
  const ImageGeometry& g = volume.geometry();
  std::string h = "NRRD0004\n";
  h += "# Complete NRRD file format specification at:\n";
  h += "# http://teem.sourceforge.net/nrrd/format.html\n";
  h += "type: " + nrrdTypeName(volume.scalarType()) + "\n";
  h += "dimension: 3\n";
  h += "space: left-posterior-superior\n";
  h += "sizes: " + std::to_string(g.dimensions[0]) + " " + std::to_string(g.dimensions[1]) + " " +
       std::to_string(g.dimensions[2]) + "\n";
  h += "space directions:";
  for (int c = 0; c < 3; ++c) {
    h += " (";
    for (int r = 0; r < 3; ++r) {
      if (r) h += ",";
      h += formatDouble(g.direction[r * 3 + c] * g.spacing[c]);
    }
    h += ")";
  }
  h += "\n";
  h += "kinds: domain domain domain\n";
  h += "endian: little\n";
  h += std::string("encoding: ") + (compress ? "gzip" : "raw") + "\n";
  h += "space origin: (" + formatDouble(g.origin[0]) + "," + formatDouble(g.origin[1]) + "," +
       formatDouble(g.origin[2]) + ")\n";
  const VolumeMetadata& md = volume.metadata();
  if (!md.seriesDescription.empty()) h += "content: " + oneLine(md.seriesDescription) + "\n";
  if (!dataFile.empty()) h += "data file: " + dataFile + "\n";
  if (!md.modality.empty()) h += "modality:=" + oneLine(md.modality) + "\n";
  // Other key/value pairs (3D Slicer's seg.nrrd segment descriptions, keys read from a NRRD).
  // Keys the readers synthesise to describe the file they read are not written back.
  static const char* const kSynthesised[] = {"warning",       "modality",     "qform_code",
                                             "sform_code",    "scl_slope",    "scl_inter",
                                             "skipped_files", "other_series", "ElementDataFile"};
  // Keys that cannot be written as a NRRD key (empty, too long, holding white space or ':', or
  // starting with '#', which would make the line a comment) are skipped rather than escaped:
  // NRRD has no escaping for keys.
  for (const auto& [key, value] : md.extra) {
    if (key.empty() || key.size() > 200 || key[0] == '#') continue;
    if (key.find_first_of(" \t\r\n:") != std::string::npos) continue;
    const std::string lowerKey = toLower(key);  // (clang 14 cannot capture a binding)
    if (std::find_if(std::begin(kSynthesised), std::end(kSynthesised), [&](const char* s) {
          return lowerKey == toLower(s);
        }) != std::end(kSynthesised))
      continue;
    std::string v;
    for (char c : value) v += (c == '\n' || c == '\r') ? ' ' : c;
    h += key + ":=" + v.substr(0, 2000) + "\n";
  }
  // The blank line ends the header of a .nrrd; the attached data follow it directly. A .nhdr
  // ends at end of file instead.
  if (dataFile.empty()) h += "\n";
  return h;
}

// Callers (volumeOutputFiles, the label map writer) rely on this naming exactly the files
// write() creates or replaces.
std::vector<std::string> NrrdWriter::filesWritten(const std::string& path) const {
  if (!hasExtension(path, ".nhdr")) return {path};
  const std::filesystem::path p(path);
  return {path,
          (p.parent_path() / (p.stem().string() + (compress_ ? ".raw.gz" : ".raw"))).string()};
}

void NrrdWriter::write(const Volume& volume, const std::string& path,
                       const Progress::Range& progress) const {
  if (!volume.data()) throw IoError("NRRD: cannot write an empty volume");
  progress.setMessage("Writing " + path);
  const auto files = filesWritten(path);
  const bool detached = files.size() > 1;
  // Data and header are each written to a temporary file and renamed only when complete; the
  // data file goes first, so a header never names data that is not there.
  AtomicFile data(files.back());
  std::unique_ptr<AtomicFile> head;
  if (detached) {
    head = std::make_unique<AtomicFile>(path);
    head->write(header(volume, compress_, std::filesystem::path(files[1]).filename().string()));
  } else {
    data.write(header(volume, compress_, ""));
  }
  writeVoxelsLittleEndian(volume, data, compress_, progress);
  AtomicFile::commitTogether({&data, head.get()});
  progress.setFraction(1.0);
}

}  // namespace viren::io
