#include "viren/core/VolumeIO.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "viren/core/Error.h"

namespace viren {

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
}  // namespace

// A detached header (NRRD .nhdr, MetaImage .mhd) may name any file as its data; reading one
// from elsewhere (say ~/.ssh or another patient's folder) merely because a received header
// says so would be a quiet information leak, hence the explicit opt-in.
ExternalDataRefused::ExternalDataRefused(const std::string& header, const std::string& dataFile)
    : IoError("'" + header + "' names the data file '" + dataFile +
              "', outside the header's folder; it is not read unless you allow data files "
              "outside the folder (viren-cli --allow-external-data, or confirm in the "
              "workstation)"),
      header_(header),
      dataFile_(dataFile) {}

std::string resolveDataFile(const std::string& headerPath, const std::string& name,
                            const ReadOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path header = fs::absolute(headerPath, ec);
  const fs::path folder = header.parent_path();
  const fs::path given(name);
  // Relative names are relative to the header's folder, not to the current directory.
  const fs::path joined = given.is_absolute() ? given : folder / given;
  if (options.allowExternalData) return joined.string();
  // Inside means: the name is relative, has no '..' step, and (after symbolic links) still lies
  // in the header's folder.
  bool inside = !given.is_absolute();
  for (const auto& part : given)
    if (part == "..") inside = false;
  fs::path realData;
  if (inside) {
    const fs::path realFolder = fs::weakly_canonical(folder, ec);
    realData = fs::weakly_canonical(joined, ec);
    // Component by component (a prefix of the string would fail for the folder "/").
    const fs::path rel = realData.lexically_relative(realFolder);
    // `rel == "."` would be the folder itself, not a file inside it.
    inside = !ec && !rel.empty() && rel != "." && *rel.begin() != "..";
  }
  if (!inside) throw ExternalDataRefused(headerPath, name);
  // The resolved file, so that a link changed after this check is not followed out.
  return realData.string();
}

// The reader most sure of the file wins (content beats name, see VolumeReader::canRead);
// among equal scores the first registered. A reader that throws while sniffing (an unreadable
// file) is treated as "cannot read" so another reader, or the error below, can take over.
const VolumeReader* findReader(const ReaderRegistry& readers, const std::string& path) {
  const VolumeReader* best = nullptr;
  int bestScore = 0;
  for (auto* r : readers.all()) {
    int score = 0;
    try {
      score = r->canRead(path);
    } catch (...) {
      score = 0;
    }
    if (score > bestScore) {
      bestScore = score;
      best = r;
    }
  }
  return best;
}

// By extension, case-insensitive; the longest matching extension wins, so ".seg.nrrd" or
// ".nii.gz" is not taken by the writer of ".nrrd" or ".gz".
const VolumeWriter* findWriter(const WriterRegistry& writers, const std::string& path) {
  const std::string p = lower(path);
  const VolumeWriter* best = nullptr;
  std::size_t bestLen = 0;
  for (auto* w : writers.all())
    for (const auto& ext : w->extensions()) {
      const std::string e = lower(ext);
      // Strictly longer than the extension: a file named just ".nrrd" has no name.
      if (p.size() > e.size() && p.compare(p.size() - e.size(), e.size(), e) == 0 &&
          e.size() > bestLen) {
        best = w;
        bestLen = e.size();
      }
    }
  return best;
}

Volume readVolume(const ReaderRegistry& readers, const std::string& path,
                  const Progress::Range& progress, const ReadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError("no such file or folder: " + path);
  const VolumeReader* reader = findReader(readers, path);
  if (!reader && std::filesystem::is_directory(path, ec)) {
    // Counted for the message, inside the job that reads: busy, canceled within 256 entries.
    progress.setBusy("Counting the files of " + path);
    std::size_t files = 0, entries = 0;
    // Capped so a huge tree (a home folder dropped by mistake) does not take minutes just to
    // word the error message.
    for (auto it = std::filesystem::recursive_directory_iterator(path, ec);
         it != std::filesystem::recursive_directory_iterator() && files < 100000;
         it.increment(ec)) {
      if ((++entries & 255) == 0) progress.throwIfCanceled();
      files += it->is_regular_file(ec);
    }
    throw IoError("no DICOM files found in " + path + " (the folder holds " +
                  std::to_string(files) + " files, none of them DICOM)");
  }
  if (!reader) {
    std::string formats;
    for (auto* r : readers.all()) formats += (formats.empty() ? "" : ", ") + r->formatName();
    throw IoError("unknown format: no reader recognises " + path + " (supported: " + formats + ")");
  }
  Volume v = reader->read(path, progress, options);
  // Every reader's result is checked here once, so no plugin reader can hand the views or the
  // algorithms a zero spacing or a singular direction matrix.
  const std::string why = v.geometry().validate();
  if (!why.empty()) throw IoError(path + ": invalid geometry: " + why);
  // Provenance defaults for readers that do not fill it: Save and the output checks use it to
  // know which files the study was read from.
  if (v.metadata().sourcePath.empty()) v.metadata().sourcePath = path;
  if (v.metadata().sourceFormat.empty()) v.metadata().sourceFormat = reader->formatName();
  if (v.metadata().sourceFiles.empty() && !std::filesystem::is_directory(path, ec))
    v.metadata().sourceFiles = {path};
  return v;
}

void writeVolume(const WriterRegistry& writers, const Volume& volume, const std::string& path,
                 const Progress::Range& progress) {
  const VolumeWriter* writer = findWriter(writers, path);
  if (!writer) {
    std::string exts;
    for (auto* w : writers.all())
      for (const auto& e : w->extensions()) exts += (exts.empty() ? "" : ", ") + e;
    throw IoError("cannot tell the output format from " + path + " (use one of: " + exts + ")");
  }
  writer->write(volume, path, progress);
}

}  // namespace viren

namespace viren {

// With no writer for the name, the name itself is the only file that would be written.
std::vector<std::string> volumeOutputFiles(const WriterRegistry& writers, const std::string& path) {
  const VolumeWriter* w = findWriter(writers, path);
  return w ? w->filesWritten(path) : std::vector<std::string>{path};
}

// Every file the volume was read from (all slices of a DICOM series), else its path.
std::vector<std::string> sourceFilesOf(const Volume& volume) {
  const VolumeMetadata& md = volume.metadata();
  if (!md.sourceFiles.empty()) return md.sourceFiles;
  if (!md.sourcePath.empty()) return {md.sourcePath};
  return {};
}

}  // namespace viren
